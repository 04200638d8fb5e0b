// The forearm the WebXR hand lacks: its mesh stops just above the wrist with a flat cap, which
// in a photo reads as a severed hand. A tapered elliptic tube continues it along the hand's long
// axis (world -x), resting on the table on its ulnar border like the hand, and runs out of frame.
//
// The tube starts inside the hand at the rig's wrist node with a cross-section slightly smaller
// than the skin there (measured from the hand's own vertices), so the seam is hidden, reaches the
// skin's size where the hand's cap ends and widens by a fifth towards the elbow.
#pragma once

#include "handsplatter/synth/scene.h"

namespace hs {

// Lift of the lowest skin point (and the forearm's resting border) above the table: a tenth of
// a millimetre keeps the contact shadow without the two surfaces fighting for the same pixels.
inline constexpr double kTableGapMm = 0.1;

// Appends the tube to scene.vertices / faces / bind_positions (bind positions through
// world_from_rig, so the skin material sees a forearm continuing the palm's sides).
// With `sleeve_from_mm` >= 0, a looser tube over it from that far proximal of the wrist node to
// the end goes to scene.sleeve_vertices / sleeve_faces. Call before normals are computed.
void append_forearm(HandScene& scene, double length_mm, double sleeve_from_mm = -1.0);

}  // namespace hs
