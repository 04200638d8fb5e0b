// Landmarks as JSON lines, one object per image: image, width, height, hands[] with handedness
// {index, score, label}, landmarks 21 x [x, y, z] normalised, world_landmarks 21 x [x, y, z]
// metres: the fields of the official @mediapipe/hands solution's results (multiHandedness,
// multiHandLandmarks, multiHandWorldLandmarks), the form of the reference landmarks in
// data/testdata/mediapipe/ (SOURCES.md). `handsplatter landmarks` writes it; the tests read the
// golden files with it.
//
// An image that could not be processed is written as {"image", "error"} so that every input
// keeps its line. Reading checks every field's type, count and finiteness: a malformed line is an
// hs::Error naming the file and line.
#pragma once

#include <filesystem>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

#include "handsplatter/hands/hand.h"
#include "handsplatter/hands/hand_landmarker.h"

namespace hs::hands {

struct ImageLandmarks {
  std::string image;  // as given on the command line
  int width = 0;
  int height = 0;
  // Only the schema's fields are read back (handedness, landmarks, world landmarks); presence,
  // roi and palm_score are not part of it and read as zero.
  std::vector<Hand> hands;
};

std::string to_json_line(const ImageLandmarks& landmarks);  // no trailing newline
std::string error_json_line(const std::string& image, const std::string& message);

// The trace of one detect() as one JSON object: palms (score, box, 7 keypoints), rects (centre,
// size, rotation in radians), the indices of the associated rects; all normalised to the image.
std::string trace_json(const HandTrace& trace);

// `where` names the line in errors, e.g. at_line(file, 3). A line recording an error is an
// hs::Error carrying that line's message.
ImageLandmarks parse_json_line(std::string_view line, const std::string& where);

// Every non-empty line of a .jsonl stream or file.
std::vector<ImageLandmarks> read_landmarks_jsonl(std::istream& in, const std::string& name);
std::vector<ImageLandmarks> read_landmarks_jsonl(const std::filesystem::path& path);

}  // namespace hs::hands
