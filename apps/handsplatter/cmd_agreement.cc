// `handsplatter agreement`: agreement of measured joint angles with a reference (goniometer)
// table: Bland-Altman limits with exact or approximate intervals, repeated-measures limits, ICCs,
// error summaries; a terminal table, optional CSV/JSON files and Bland-Altman plots.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <nlohmann/json.hpp>
#include <vector>

#include "commands.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/log.h"
#include "handsplatter/stats/agreement.h"
#include "handsplatter/stats/agreement_output.h"
#include "handsplatter/stats/bland_altman_plot.h"
#include "flags.h"

extern char** environ;

namespace hs::cli {

namespace {

struct AgreementArgs {
  std::filesystem::path reference;
  std::filesystem::path measured;
  std::string by = "finger,joint";
  std::string ci = "exact";
  std::string repeated = "ba2007";
  std::string include = "ok";
  double agreement = 0.95;
  double confidence = 0.95;
  std::filesystem::path csv;
  std::filesystem::path json;
  std::filesystem::path plot_dir;
};

std::filesystem::path find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::string dirs = path;
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::filesystem::path candidate =
        std::filesystem::path(dirs.substr(start, end - start)) / program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return {};
}

// ImageMagick renders the SVG to PNG when it is installed; without it the SVGs are the plots.
// Run without a shell so file names need no quoting.
void render_png(const std::filesystem::path& convert, const std::filesystem::path& svg,
                const std::filesystem::path& png) {
  write_via_temp_path(png, [&](const std::filesystem::path& tmp) {
    std::vector<std::string> args = {convert.string(), "-density", "144", svg.string(),
                                     tmp.string()};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    int status = 0;
    const bool ok = posix_spawn(&pid, argv[0], nullptr, nullptr, argv.data(), environ) == 0 &&
                    waitpid(pid, &status, 0) == pid && WIFEXITED(status) &&
                    WEXITSTATUS(status) == 0 && std::filesystem::exists(tmp);
    if (!ok) throw Error("convert could not render the plot", svg.string());
  });
}

void make_folder(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw Error("cannot create the folder (" + ec.message() + ")", dir.string());
}

void write_plots(const stats::AgreementReport& report, stats::PrintedCi ci,
                 const std::filesystem::path& dir) {
  make_folder(dir);
  const std::filesystem::path convert = find_on_path("convert");
  if (convert.empty()) log_info("convert (ImageMagick) not found: plots are SVG only");
  for (const stats::GroupResult& group : report.groups) {
    const std::filesystem::path svg = dir / stats::plot_file_name(group);
    write_text_atomic(svg, stats::bland_altman_svg(group, ci, report.options.loa));
    if (!convert.empty()) {
      std::filesystem::path png = svg;
      png.replace_extension(".png");
      try {
        render_png(convert, svg, png);
      } catch (const Error& e) {
        log_warning(std::string(e.what()) + " (the SVG is complete)");  // the PNG is a convenience
      }
    }
  }
  log_info("plots written to " + dir.string());
}

void run(const AgreementArgs& args) {
  stats::AgreementOptions options;
  options.loa.agreement = args.agreement;
  options.loa.confidence = args.confidence;
  stats::PrintedCi printed = stats::PrintedCi::kExact;
  if (args.ci == "approx") {
    printed = stats::PrintedCi::kApprox;
  } else if (args.ci == "approx1986") {
    printed = stats::PrintedCi::kApprox;
    options.loa.approx = stats::ApproxCi::kBlandAltman1986;
  }
  options.groupings = stats::parse_groupings(args.by);
  options.repeated = stats::parse_estimator(args.repeated);
  options.check();

  const stats::AngleTable reference = stats::read_angle_table(args.reference);
  const stats::AngleTable measured = stats::read_angle_table(args.measured);
  stats::Matching matching = stats::match_tables(
      reference, measured, stats::parse_included_verdicts(args.include, "--include"));
  if (matching.pairs.empty() && !matching.left_out.empty()) {
    // Readings there are, none precise enough for what was asked: an answer, not a failure (a
    // study's workflow goes on), with what to do; the outputs say the same.
    const std::string why = "no pair to compare: every reading that matches the reference has a "
                            "verdict outside --include " + args.include + " (" +
                            std::to_string(matching.left_out.size()) +
                            " left out); --include ok,wide compares the wide ones";
    std::cout << why << "\n" << std::flush;
    log_warning(why);
    for (const std::filesystem::path& file : {args.csv, args.json}) {
      if (!file.empty() && file.has_parent_path()) make_folder(file.parent_path());
    }
    if (!args.csv.empty()) write_text_atomic(args.csv, "pairs,left_out,include\n0," + std::to_string(matching.left_out.size()) + "," + args.include + "\n");
    if (!args.json.empty()) {
      write_text_atomic(args.json, nlohmann::json{{"pairs", 0}, {"left_out", matching.left_out.size()},
                                                  {"include", args.include}, {"why", why}}.dump(2) + "\n");
    }
    if (!args.plot_dir.empty()) make_folder(args.plot_dir);
    return;
  }
  if (matching.pairs.empty()) {
    throw Error("no row of the measured table matches a row of the reference table",
                args.measured.string());
  }
  const stats::AgreementReport report = stats::analyse_agreement(std::move(matching), options);
  std::cout << stats::format_agreement_table(report, printed) << std::flush;
  for (const std::filesystem::path& file : {args.csv, args.json}) {
    if (!file.empty() && file.has_parent_path()) make_folder(file.parent_path());
  }
  if (!args.csv.empty()) stats::write_agreement_csv(args.csv, report);
  if (!args.json.empty()) stats::write_agreement_json(args.json, report, printed);
  if (!args.plot_dir.empty()) write_plots(report, printed, args.plot_dir);
}

}  // namespace

void register_agreement(CLI::App& app) {
  auto args = std::make_shared<AgreementArgs>();
  CLI::App* cmd = app.add_subcommand(
      "agreement",
      "Agreement of measured joint angles with a reference table (Bland-Altman, repeated-measures "
      "limits, ICC, MAE/RMSE)");
  cmd->footer(
      "Both CSVs have columns subject,finger,joint,angle_deg (hand optional, others ignored); an "
      "empty angle_deg excludes a row. Difference = measured - reference, in degrees.");
  add_bound(*cmd, "--reference", args->reference, "Reference angles CSV (e.g. goniometer)")
      ->required();
  add_bound(*cmd, "--measured", args->measured, "Measured angles CSV (e.g. HandSplatter)")
      ->required();
  add_bound(*cmd, "--by", args->by,
                  "Groupings besides all pairs: comma list of finger, joint, finger-joint")
      ->capture_default_str();
  add_bound(*cmd, "--ci", args->ci,
                  "Interval of the limits shown on the terminal and the plots: exact (Carkeet "
                  "2015), approx (Bland & Altman 1999) or approx1986 (their Lancet rule); CSV "
                  "and JSON hold exact and approximate")
      ->check(CLI::IsMember({"exact", "approx", "approx1986"}))
      ->capture_default_str();
  add_bound(*cmd, "--repeated", args->repeated,
                  "Estimator of the repeated-measures limits (the joints of a hand are not "
                  "independent): ba2007 (Bland & Altman 2007, every pair weighted alike) or zou2013 "
                  "(Zou 2013, every hand weighted alike; SimplyAgree's agree_nest). They differ "
                  "when hands have different numbers of joints, e.g. after QC exclusions")
      ->check(CLI::IsMember({"ba2007", "zou2013"}))
      ->capture_default_str();
  add_bound(*cmd, "--include", args->include,
                  "Verdicts of the measured table's qc column to compare: ok, or ok,wide (wide "
                  "readings have intervals too broad for a clinical decision); the others are "
                  "counted and listed as left out")
      ->capture_default_str();
  add_bound(*cmd, "--agreement", args->agreement, "Share of differences inside the limits")
      ->capture_default_str();
  add_bound(*cmd, "--confidence", args->confidence, "Level of every confidence interval")
      ->capture_default_str();
  add_bound(*cmd, "--csv", args->csv, "Write one row per group to this CSV file");
  add_bound(*cmd, "--json", args->json, "Write every statistic to this JSON file");
  add_bound(*cmd, "--plot", args->plot_dir,
                  "Write Bland-Altman plots (SVG, and PNG when ImageMagick is installed) here");
  cmd->callback([args] { run(*args); });
}

}  // namespace hs::cli
