// `handsplatter measure PHOTOS_DIR|VIDEO --out OUT`: joint angles of one hand from its photos
// or a video sweep (pipeline/measure.h). Every parameter of every stage is an option here.
#include <cstdio>
#include <string>

#include "commands.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/log.h"
#include "handsplatter/pipeline/measure.h"
#include "measure_options.h"
#include "flags.h"

namespace hs::cli {

void register_measure(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "measure",
      "Measure the joint angles of one hand from its photos (15-30 views along a 180 degree arc, "
      "palmar to dorsal, the hand resting ulnar side down), or from a video filmed along that arc.");
  auto args = std::make_shared<MeasureArgs>();
  add_bound(*cmd, "photos", args->photos,
                  "Folder of photos of one hand, or a video file (.mp4 .mov .m4v .mkv .webm .avi) "
                  "sweeping round it; never written to")
      ->required();
  add_bound(*cmd, "--out,-o", args->out,
                  "Workspace folder: stages, angles.csv, angles_all.csv, result.json, report.html, PLYs. "
                  "Re-running skips stages whose inputs have not changed")
      ->required();
  add_measure_options(*cmd, *args);
  cmd->footer(
      "Angles are in degrees, 0 = straight, flexion positive, hyperextension negative. A joint "
      "that fails the quality checks keeps its row in angles.csv with an empty angle and the "
      "reason in the qc column.");
  cmd->callback([args] {
    const MeasureOptions options = resolve_measure_options(*args);
    const MeasureResult result = run_measure(args->photos, args->out, options);
    print_angle_table(result);
    log_info("results in " + args->out + " (angles.csv, angles_all.csv, result.json, report.html)");
    if (const auto why = result.nothing_measured()) {
      throw Error("no joint could be measured: " + *why, args->out);
    }
  });
}

}  // namespace hs::cli
