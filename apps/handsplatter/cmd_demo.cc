// `handsplatter demo`: the whole method on a synthetic hand whose angles are known exactly.
// A rest-pose capture is rendered, `measure` runs on its images alone (no truth is used), and
// the measured angles and their intervals are printed beside the true ones.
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

// The default method's angles beside the truth, each with its verdict and interval and whether
// the true angle lies inside it; a failed joint shows why, and the truth it would have missed.
void print_comparison(const std::filesystem::path& truth_csv, const MeasureResult& result) {
  const stats::AngleTable truth = stats::read_angle_table(truth_csv);
  auto true_angle = [&](const ResultAngle& a) -> std::optional<double> {
    for (const auto& row : truth.rows) {
      if (row.key.finger == a.finger && row.key.joint == a.joint) return row.angle_deg;
    }
    return std::nullopt;
  };
  std::printf("\n%-8s %-5s %-6s %9s %16s %7s %7s  %s\n", "finger", "joint", "qc", "measured",
              "95% interval", "true", "error", "true angle inside the interval");
  int measured = 0, ok = 0, with_interval = 0, inside = 0, ok_inside = 0;
  double sum_abs = 0, sum = 0;
  for (const ResultAngle& a : result.angles) {
    const auto reference = true_angle(a);
    if (!reference) continue;
    char angle[16] = "-", interval[40] = "-", error[16] = "-";
    const bool has_interval = a.angle_deg && a.ci95_low && a.ci95_high;
    const bool covered = has_interval && *a.ci95_low <= *reference && *reference <= *a.ci95_high;
    if (has_interval) std::snprintf(interval, sizeof interval, "%.1f to %.1f", *a.ci95_low, *a.ci95_high);
    if (a.angle_deg) {
      std::snprintf(angle, sizeof angle, "%.1f", *a.angle_deg);
      std::snprintf(error, sizeof error, "%+.1f", *a.angle_deg - *reference);
      ++measured;
      sum_abs += std::abs(*a.angle_deg - *reference);
      sum += *a.angle_deg - *reference;
      if (a.qc == "ok") {
        ++ok;
        ok_inside += covered;
      }
    }
    with_interval += has_interval;
    inside += covered;
    const char* verdict = !has_interval ? "" : covered ? "yes" : "no";
    const std::string why = a.angle_deg ? "" : " (failed: " + a.why + ")";
    std::printf("%-8s %-5s %-6s %9s %16s %7.1f %7s  %s%s\n", a.finger.c_str(), a.joint.c_str(),
                a.qc.c_str(), angle, interval, *reference, error, verdict, why.c_str());
  }
  if (measured > 0) {
    std::printf("\n%d of %zu joints have a value (%d ok, %d wide): mean absolute error %.1f deg, "
                "bias %+.1f deg; the true angle inside the 95%% interval for %d of %d (%d of the %d "
                "ok)\n",
                measured, result.angles.size(), ok, measured - ok, sum_abs / measured,
                sum / measured, inside, with_interval, ok_inside, ok);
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
    print_comparison(capture_dir / "truth" / "angles.csv", result);
    log_info("demo: the measurement is in " + measure_dir.string() + " (open " +
             (measure_dir / "report.html").string() + " in a browser), the truth in " +
             (capture_dir / "truth").string());
  });
}

}  // namespace hs::cli
