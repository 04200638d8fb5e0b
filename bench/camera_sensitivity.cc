// bench_camera_sensitivity OUT WORKSPACE... [--trials N] [--rotation-deg S] [--centre-share F]
//                                          [--methods T+R,...] [--seed K] [--set PATH=VALUE]...
//
// How far the angles move when the cameras move as little as COLMAP's run-to-run changes do
// (issue 14 part 4: after a similarity, about 0.3% of the arc's radius and 0.2-0.4 degrees).
// Every registered camera of each finished `measure` workspace is moved N times by its own
// random rigid motion (a turn of normal size S degrees about a random axis through its centre,
// the centre shifted by a normal F x the radius in each axis; the radius is the median camera
// distance to the hand), and the joints and angles are re-run per method on the moved cameras
// (the landmarks and masks stay as the workspace has them). Writes OUT/spread.csv: per subject,
// method and joint, the angle on the workspace's own cameras, how many trials measured it, and
// the trials' mean, SD, min and max; prints per method the median and 90th percentile SD, the
// share of joints under 1 degree, the largest range, and how many joints the QC passes in some
// trials and not in others. Nothing is written into the workspaces.
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "bench_main.h"
#include "methods.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/settings.h"
#include "handsplatter/core/numeric.h"
#include "handsplatter/pipeline/angle_rows.h"
#include "handsplatter/pipeline/joint_inputs.h"

namespace {

struct Spread {
  std::optional<double> base;
  std::vector<double> trials;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(std::min<double>(v.size() - 1, p * (v.size() - 1) + 0.5))];
}

int run(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::vector<hs::EstimationMethod> methods = hs::bench::parse_methods("robust+none,robust+handfit");
  int trials = 20;
  double rotation_deg = 0.3, centre_share = 0.003;
  std::uint64_t seed = 1;
  std::vector<std::filesystem::path> workspaces;
  std::vector<std::string> settings;  // --set PATH=VALUE on JointEstimationOptions
  std::filesystem::path out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    auto value = [&]() -> const std::string& {
      if (i + 1 >= args.size()) throw hs::UsageError("needs a value", args[i]);
      return args[++i];
    };
    if (args[i] == "--trials") trials = std::stoi(value());
    else if (args[i] == "--rotation-deg") rotation_deg = std::stod(value());
    else if (args[i] == "--centre-share") centre_share = std::stod(value());
    else if (args[i] == "--seed") seed = std::stoull(value());
    else if (args[i] == "--set") settings.push_back(value());
    else if (args[i] == "--methods") methods = hs::bench::parse_methods(value());
    else if (out.empty()) out = args[i];
    else workspaces.push_back(args[i]);
  }
  if (out.empty() || workspaces.empty() || trials < 2) {
    std::fprintf(stderr, "usage: bench_camera_sensitivity OUT WORKSPACE... [--trials N>=2] [--rotation-deg S] "
                         "[--centre-share F] [--methods T+R,...] [--seed K] [--set PATH=VALUE]...\n");
    return 2;
  }
  std::filesystem::create_directories(out);
  hs::JointEstimationOptions options;
  hs::set_options(options, settings);
  // subject, method, joint -> spread
  std::map<std::tuple<std::string, std::string, std::string>, Spread> spreads;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (const auto& workspace : workspaces) {
    const hs::WorkspaceSubject s = hs::load_workspace_subject(workspace);
    auto estimate = [&](const hs::JointInputs& inputs, const hs::EstimationMethod& m) {
      return hs::estimate_from_inputs(inputs, m.triangulation, m.refinement, nullptr, s.hand, options);
    };
    auto record = [&](const hs::HandEstimate& e, const hs::EstimationMethod& m, bool base) {
      const std::string method = hs::method_name(m.triangulation, m.refinement, hs::AngleDefinition::kAnatomical);
      for (const auto& row : hs::angle_rows(e, hs::AngleDefinition::kAnatomical, s.hand, s.name)) {
        Spread& sp = spreads[{s.name, method, std::string(hs::finger_name(row.joint.finger)) + " " +
                                                  std::string(hs::joint_name(row.joint.joint))}];
        if (base) sp.base = row.angle_deg;
        else if (row.angle_deg) sp.trials.push_back(*row.angle_deg);
      }
    };
    // The radius: the median camera distance to the hand the default method places.
    const hs::HandEstimate base = estimate(s.inputs, methods.front());
    Eigen::Vector3d hand = Eigen::Vector3d::Zero();
    int points = 0;
    for (const auto& p : base.points) {
      if (!p.triangulated.valid) continue;
      hand += p.position;
      ++points;
    }
    if (points == 0) throw hs::Error("the default method placed no joint", workspace.string());
    hand /= points;
    std::vector<double> distances;
    for (const auto& v : s.inputs.registered.views) distances.push_back((hs::camera_centre(v.cam_from_world) - hand).norm());
    const double radius = hs::median(distances);
    for (const hs::EstimationMethod& m : methods) record(estimate(s.inputs, m), m, true);
    for (int t = 0; t < trials; ++t) {
      hs::JointInputs moved = s.inputs;
      for (auto& v : moved.registered.views) {
        const Eigen::Vector3d axis = Eigen::Vector3d{normal(rng), normal(rng), normal(rng)}.normalized();
        const double angle = rotation_deg * normal(rng) * 3.14159265358979323846 / 180.0;
        const Eigen::Vector3d centre = hs::camera_centre(v.cam_from_world) +
                                       centre_share * radius * Eigen::Vector3d{normal(rng), normal(rng), normal(rng)};
        const Eigen::Quaterniond rotation = Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis)) * v.cam_from_world.rotation;
        v.cam_from_world = hs::Rigid3(rotation.normalized(), -(rotation.normalized() * centre));
      }
      for (const hs::EstimationMethod& m : methods) record(estimate(moved, m), m, false);
    }
    std::fprintf(stderr, "%s: %d trials, radius %.3f (model units)\n", s.name.c_str(), trials, radius);
  }
  std::ofstream csv(out / "spread.csv");
  csv << "subject,method,finger_joint,base_deg,trials_measured,mean_deg,sd_deg,min_deg,max_deg\n";
  std::map<std::string, std::vector<double>> sds, ranges;
  std::map<std::string, int> flipping;  // measured on the own cameras or in some trials, not in all
  for (const auto& [key, sp] : spreads) {
    const auto& [subject, method, joint] = key;
    const int measured = static_cast<int>(sp.trials.size());
    if ((sp.base || measured > 0) && !(sp.base && measured == trials)) ++flipping[method];
    csv << subject << ',' << method << ',' << joint << ',' << (sp.base ? std::to_string(*sp.base) : "") << ','
        << sp.trials.size();
    if (sp.trials.size() >= 2) {
      double mean = 0;
      for (double a : sp.trials) mean += a / sp.trials.size();
      double var = 0;
      for (double a : sp.trials) var += (a - mean) * (a - mean) / (sp.trials.size() - 1);
      const auto [lo, hi] = std::minmax_element(sp.trials.begin(), sp.trials.end());
      csv << ',' << mean << ',' << std::sqrt(var) << ',' << *lo << ',' << *hi;
      // Joints the workspace's own cameras measure, that the trials measured every time.
      if (sp.base && static_cast<int>(sp.trials.size()) == trials) {
        sds[method].push_back(std::sqrt(var));
        ranges[method].push_back(*hi - *lo);
      }
    }
    csv << '\n';
  }
  std::printf("| method | joints measured every time | median SD | 90th pct SD | SD < 1 deg | largest range | joints that come and go |\n"
              "| --- | --- | --- | --- | --- | --- | --- |\n");
  for (const auto& [method, v] : sds) {
    const double under = std::count_if(v.begin(), v.end(), [](double x) { return x < 1.0; });
    std::printf("| %s | %zu | %.2f | %.2f | %.0f%% | %.1f | %d |\n", method.c_str(), v.size(), hs::median(v),
                percentile(v, 0.9), 100.0 * under / v.size(),
                *std::max_element(ranges[method].begin(), ranges[method].end()), flipping[method]);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) { return hs::bench::bench_main("bench_camera_sensitivity", run, argc, argv); }
