// `handsplatter sweep WORKSPACE... --reference REF.csv`: the paper's Table I. Re-runs only the
// joints and angles of finished `measure` workspaces over a grid of hill-climbing radius and
// iterations, and prints bias and 95% limits of agreement against the reference for each
// setting and for the unadjusted control, marking the setting with the narrowest limits.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/log.h"
#include "handsplatter/pipeline/joint_inputs.h"
#include "handsplatter/stats/angle_table.h"
#include "handsplatter/stats/limits_of_agreement.h"
#include "flags.h"

namespace hs::cli {

namespace {

struct SweepArgs {
  std::vector<std::string> workspaces;
  std::string reference;
  std::vector<double> radii = {0.015, 0.02, 0.025, 0.03};
  std::vector<int> iterations = {10, 15, 20};
  std::string triangulation = "paper";
  std::string definition = "paper";
  std::string csv;
};

struct Subject {
  std::string name;
  Handedness hand = Handedness::kRight;
  JointInputs inputs;
  std::unique_ptr<DensityField> field;
};

Subject load_subject(const std::string& workspace) {
  Subject s;
  WorkspaceSubject w = load_workspace_subject(workspace);
  s.name = std::move(w.name);
  s.hand = w.hand;
  s.inputs = std::move(w.inputs);
  // Hill climbing moves toward the cloud, which `measure` makes only when asked to.
  if (!s.inputs.has_cloud) {
    throw UsageError("this workspace has no hand cloud: measure it again with --splats", workspace);
  }
  s.field = cloud_density(s.inputs);
  return s;
}

// The rows of one setting over every subject, matched with the reference.
std::vector<double> differences(const std::vector<Subject>& subjects,
                                const stats::AngleTable& reference, Triangulation triangulation,
                                Refinement refinement, AngleDefinition definition,
                                const JointEstimationOptions& options) {
  stats::AngleTable measured;
  measured.source = "sweep";
  measured.has_hand = reference.has_hand;
  for (const Subject& s : subjects) {
    const HandEstimate hand =
        estimate_from_inputs(s.inputs, triangulation, refinement, s.field.get(), s.hand, options);
    for (const MeasuredAngle& row : angle_rows(hand, definition, s.hand, s.name)) {
      stats::AngleRow r;
      r.key = {s.name, reference.has_hand ? std::string(handedness_name(s.hand)) : "",
               std::string(finger_name(row.joint.finger)), std::string(joint_name(row.joint.joint))};
      r.angle_deg = row.angle_deg;
      measured.rows.push_back(r);
    }
  }
  std::vector<double> d;
  for (const auto& pair : stats::match_tables(reference, measured).pairs) d.push_back(pair.difference());
  return d;
}

void run_sweep(const SweepArgs& args) {
  const auto triangulation = triangulation_from_name(args.triangulation);
  const auto definition = angle_definition_from_name(args.definition);
  if (!triangulation) throw UsageError("unknown triangulation " + args.triangulation, "--triangulation");
  if (!definition) throw UsageError("unknown angle definition " + args.definition, "--definition");
  const stats::AngleTable reference = stats::read_angle_table(args.reference);
  std::vector<Subject> subjects;
  for (const auto& w : args.workspaces) subjects.push_back(load_subject(w));

  std::printf("Bland-Altman analysis: %s vs HandSplatter (%s triangulation, %s angles), %zu hands\n",
              args.reference.c_str(), args.triangulation.c_str(), args.definition.c_str(),
              subjects.size());
  std::printf("%-8s %-10s %5s %8s %10s %10s %8s\n", "radius", "iterations", "n", "bias",
              "upper LOA", "lower LOA", "range");
  struct Row { std::string radius, iterations; stats::LimitsOfAgreement loa; };
  std::vector<Row> rows;
  JointEstimationOptions options;
  for (double r : args.radii) {
    for (int it : args.iterations) {
      options.hill_climb.radius = r;
      options.hill_climb.iterations = it;
      const auto d = differences(subjects, reference, *triangulation, Refinement::kHillClimb,
                                 *definition, options);
      char radius[16];
      std::snprintf(radius, sizeof radius, "%.3f", r);
      rows.push_back({radius, std::to_string(it), stats::limits_of_agreement(d)});
    }
  }
  const auto control =
      differences(subjects, reference, *triangulation, Refinement::kNone, *definition, options);
  rows.push_back({"control", "no adj.", stats::limits_of_agreement(control)});
  std::size_t best = 0;
  for (std::size_t i = 0; i + 1 < rows.size(); ++i) {
    // Settings within 0.005 degrees of each other tie (summation order alone differs by less);
    // a tie goes to the smaller bias, then to the earlier setting.
    const auto width = [&](std::size_t k) { return rows[k].loa.upper - rows[k].loa.lower; };
    constexpr double kTie = 0.005;
    if (width(i) < width(best) - kTie ||
        (std::abs(width(i) - width(best)) <= kTie &&
         std::abs(rows[i].loa.bias) < std::abs(rows[best].loa.bias) - kTie)) {
      best = i;
    }
  }
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& l = rows[i].loa;
    std::printf("%-8s %-10s %5zu %8.2f %10.2f %10.2f %8.2f%s\n", rows[i].radius.c_str(),
                rows[i].iterations.c_str(), l.n, l.bias, l.upper, l.lower, l.upper - l.lower,
                i == best ? "  <- narrowest limits" : "");
  }
  if (!args.csv.empty()) {
    write_file_atomic(args.csv, [&](std::ostream& out) {
      out << "radius,iterations,n,bias,upper_loa,lower_loa,range,narrowest\n";
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const auto& l = rows[i].loa;
        out << rows[i].radius << "," << rows[i].iterations << "," << l.n << "," << l.bias << ","
            << l.upper << "," << l.lower << "," << l.upper - l.lower << ","
            << (i == best ? "yes" : "no") << "\n";
      }
    });
  }
}

}  // namespace

void register_sweep(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "sweep",
      "Re-run the hill-climbing refinement of finished measure workspaces over a grid of radius "
      "and iterations, and print the paper's Table I against a reference (goniometer) CSV.");
  auto args = std::make_shared<SweepArgs>();
  add_bound(*cmd, "workspaces", args->workspaces, "Folders written by `handsplatter measure`")
      ->required()->check(CLI::ExistingDirectory);
  add_bound(*cmd, "--reference", args->reference,
                  "Reference angles CSV (subject,hand,finger,joint,angle_deg)")
      ->required()->check(CLI::ExistingFile);
  add_bound(*cmd, "--radii", args->radii, "Hill-climbing radii r (hand lengths)")->capture_default_str();
  add_bound(*cmd, "--iterations", args->iterations, "Hill-climbing iteration counts")->capture_default_str();
  add_bound(*cmd, "--triangulation", args->triangulation, "paper or robust")
      ->check(CLI::IsMember({"paper", "robust"}))->capture_default_str();
  add_bound(*cmd, "--definition", args->definition, "Angle definition: paper or anatomical")
      ->check(CLI::IsMember({"paper", "anatomical"}))->capture_default_str();
  add_bound(*cmd, "--csv", args->csv, "Also write the table to this CSV file (one row a setting)");
  cmd->callback([args] { run_sweep(*args); });
}

}  // namespace hs::cli
