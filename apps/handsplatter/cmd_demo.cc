// `handsplatter demo`: the whole method on a synthetic hand whose angles are known exactly.
// A rest-pose capture is rendered, `measure` runs on its images alone (no truth is used), and
// the measured angles are printed beside the true ones.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "commands.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/log.h"
#include "handsplatter/pipeline/measure.h"
#include "handsplatter/stats/angle_table.h"
#include "handsplatter/synth/capture.h"
#include "measure_options.h"
#include "flags.h"

namespace hs::cli {

namespace {

struct DemoArgs {
  std::string out = "demo";
  int views = 24;
  // Smaller than a phone's photos so the whole demo stays within a few minutes on two cores.
  std::string size = "960x720";
  std::uint64_t seed = 1;
  bool splats = false;
  int iterations = 1000;
  MeasureArgs measure;
};

void print_comparison(const std::filesystem::path& truth_csv, const std::filesystem::path& measured_csv) {
  stats::AngleTable truth = stats::read_angle_table(truth_csv);
  stats::AngleTable measured = stats::read_angle_table(measured_csv);
  // The demo compares angles, not MediaPipe's handedness vote: match without the hand column.
  truth.has_hand = measured.has_hand = false;
  for (auto* table : {&truth, &measured}) {
    for (auto& row : table->rows) row.key.hand.clear();
  }
  const stats::Matching m = stats::match_tables(truth, measured);
  std::printf("\n%-8s %-5s %9s %9s %8s\n", "finger", "joint", "measured", "true", "error");
  double sum_abs = 0, sum = 0;
  for (const auto& p : m.pairs) {
    std::printf("%-8s %-5s %9.1f %9.1f %+8.1f\n", p.key.finger.c_str(), p.key.joint.c_str(),
                p.measured, p.reference, p.difference());
    sum_abs += std::abs(p.difference());
    sum += p.difference();
  }
  for (const auto& e : m.excluded) {
    if (e.side == stats::Side::kMeasured) {
      std::printf("%-8s %-5s %9s   (excluded by QC: see angles.csv)\n", e.row.key.finger.c_str(),
                  e.row.key.joint.c_str(), "-");
    }
  }
  if (!m.pairs.empty()) {
    std::printf("\n%zu joints measured: mean absolute error %.1f deg, bias %+.1f deg\n",
                m.pairs.size(), sum_abs / m.pairs.size(), sum / m.pairs.size());
  }
}

}  // namespace

void register_demo(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "demo",
      "Render a synthetic hand with known joint angles, measure it from its photos alone, and "
      "print the measured angles beside the true ones.");
  auto args = std::make_shared<DemoArgs>();
  add_bound(*cmd, "--out,-o", args->out, "Folder for the capture and the measurement")
      ->capture_default_str();
  add_bound(*cmd, "--views", args->views, "Photos along the arc (15-30)")->capture_default_str();
  add_bound(*cmd, "--size", args->size, "Photo size WxH")->capture_default_str();
  add_bound(*cmd, "--seed", args->seed, "Seed of the synthetic capture")->capture_default_str();
  cmd->add_flag("--splats", args->splats,
                "Also train the Gaussian splats and carve the hand cloud (the cloud methods in "
                "angles_all.csv; the default method does not read them)");
  add_bound(*cmd, "--iterations", args->iterations, "Splat training iterations (with --splats)")
      ->capture_default_str();
  cmd->callback([args] {
    CaptureOptions capture;
    capture.pose = "rest";
    capture.views = args->views;
    capture.seed = args->seed;
    if (std::sscanf(args->size.c_str(), "%dx%d", &capture.width, &capture.height) != 2) {
      throw UsageError("size must look like 1280x960", "--size");
    }
    capture.subject = "demo";
    capture.validate();
    const std::filesystem::path out = args->out;
    const auto capture_dir = out / "capture";
    if (!std::filesystem::exists(capture_dir / "truth" / "angles.csv")) {
      std::filesystem::remove_all(capture_dir);
      std::filesystem::create_directories(out);
      log_info("demo: rendering a synthetic capture of " + std::to_string(capture.views) +
               " views into " + capture_dir.string());
      write_capture(capture, capture_dir);
    } else {
      log_info("demo: reusing the capture in " + capture_dir.string());
    }
    MeasureOptions options = resolve_measure_options(args->measure);
    options.subject = "demo";
    options.max_size = std::max(capture.width, capture.height);
    options.splats = args->splats;
    options.train.iterations = args->iterations;
    const auto measure_dir = out / "measure";
    const MeasureResult result = run_measure(capture_dir / "images", measure_dir, options);
    print_angle_table(result);
    print_comparison(capture_dir / "truth" / "angles.csv", measure_dir / "angles.csv");
    log_info("demo: the measurement is in " + measure_dir.string() + " (open " +
             (measure_dir / "report.html").string() + " in a browser), the truth in " +
             (capture_dir / "truth").string());
  });
}

}  // namespace hs::cli
