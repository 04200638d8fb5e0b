// `handsplatter study STUDY --out OUT`: a whole study through the Snakemake workflow
// (workflow/Snakefile): checks the study and the reference, writes OUT/manifest.csv and
// OUT/workflow.json, and runs Snakemake in OUT, resuming whatever an earlier run left.
// `handsplatter study-page OUT` is the workflow's last step (study.html), hidden from --help.
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/log.h"
#include "handsplatter/core/subprocess.h"
#include "handsplatter/report/study_page.h"
#include "handsplatter/stats/angle_table.h"
#include "handsplatter/study/study.h"
#include "flags.h"

namespace hs::cli {

namespace {

namespace fs = std::filesystem;

struct StudyArgs {
  fs::path study;
  fs::path out;
  fs::path reference;
  int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string estimator = "ba2007";
  std::string include = "ok";
  std::string measure;
  int threads_per_hand = 0;
  fs::path profile;
  bool dry_run = false;
  std::vector<std::string> snakemake_args;
};

fs::path workflow_dir() {
  if (const char* env = std::getenv("HANDSPLATTER_WORKFLOW"); env != nullptr && *env != '\0') {
    return env;
  }
  return HS_WORKFLOW_DIR;
}

// Rewrites a file only when its text changes, so Snakemake sees no new input.
void write_if_changed(const fs::path& path, const std::string& text) {
  std::error_code ec;
  if (fs::is_regular_file(path, ec) && read_file(path) == text) return;
  write_text_atomic(path, text);
}

std::vector<std::string> split_words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

void run_study(const StudyArgs& args) {
  const std::vector<study::StudyHand> hands = study::discover_study(args.study);
  study::check_output_folder(args.out, args.study, hands);
  std::error_code ec;
  study::WorkflowConfig config;
  if (!args.reference.empty()) {
    stats::read_angle_table(args.reference);  // a malformed reference fails now, not in an hour
    config.reference = fs::absolute(args.reference).lexically_normal().string();
    config.measure_args.push_back("--splats");  // the sweep refines toward the hand cloud
  }
  config.estimator = args.estimator;
  stats::parse_included_verdicts(args.include, "--include");  // a bad list fails now, not in an hour
  config.include = args.include;
  for (const std::string& w : split_words(args.measure)) config.measure_args.push_back(w);
  config.threads_per_hand = args.threads_per_hand;
  config.handsplatter = fs::canonical("/proc/self/exe").string();

  const fs::path snakefile = workflow_dir() / "Snakefile";
  if (!fs::is_regular_file(snakefile, ec)) {
    throw Error("the study workflow is missing (set HANDSPLATTER_WORKFLOW to its folder)",
                snakefile.string());
  }
  const auto snakemake = find_executable("snakemake");
  if (!snakemake) {
    throw Error("snakemake not found on PATH (Debian: apt-get install snakemake; "
                "scripts/setup.sh installs it)",
                "snakemake");
  }
  fs::create_directories(args.out, ec);
  if (ec) throw Error("cannot create the folder (" + ec.message() + ")", args.out.string());
  const FileLock lock(args.out / ".study.lock", "another `handsplatter study` is running here");
  write_if_changed(args.out / "manifest.csv", study::manifest_csv(hands));
  write_if_changed(args.out / "workflow.json", nlohmann::json(config).dump(2) + "\n");
  log_info(std::to_string(hands.size()) + " hands; workflow in " + args.out.string());

  std::vector<std::string> base = {snakemake->string(), "--snakefile", snakefile.string(),
                                   "--directory", args.out.string(), "--configfile",
                                   (args.out / "workflow.json").string()};
  // We hold the study's lock, so a Snakemake lock left in OUT is a killed run's: lift it.
  if (fs::is_directory(args.out / ".snakemake/locks", ec) &&
      !fs::is_empty(args.out / ".snakemake/locks", ec)) {
    std::vector<std::string> unlock = base;
    unlock.push_back("--unlock");
    run_process(unlock, args.out / "logs/unlock.log");
  }
  std::vector<std::string> argv = base;
  if (args.profile.empty()) {
    argv.insert(argv.end(), {"--cores", std::to_string(args.cores), "--keep-going",
                             "--rerun-incomplete"});
  } else {
    argv.insert(argv.end(), {"--profile", fs::absolute(args.profile).string()});
  }
  if (args.dry_run) argv.insert(argv.end(), {"--dry-run", "--printshellcmds"});
  argv.insert(argv.end(), args.snakemake_args.begin(), args.snakemake_args.end());
  const ProcessResult result = run_process(argv, {});
  if (!result.started) throw Error("snakemake could not be started", snakemake->string());
  if (args.dry_run && result.exit_code == 0) return;
  std::size_t failed = 0;
  std::size_t done = 0;
  for (const study::StudyHand& h : hands) {
    const fs::path path = args.out / study::hand_workspace(h) / "outcome.json";
    if (!fs::exists(path, ec)) continue;
    const study::HandOutcome o = study::read_outcome(path);
    ++done;
    if (!o.measured()) {
      ++failed;
      log_warning(h.subject + " " + h.hand + " could not be measured: " + o.error);
    }
  }
  if (result.exit_code != 0) {
    throw Error("the study workflow failed (Snakemake's messages above; each hand's log in "
                "logs/measure/)",
                args.out.string());
  }
  std::cout << done - failed << " of " << hands.size() << " hands measured; "
            << (args.out / "study.html").string() << "\n";
}

}  // namespace

void register_study(CLI::App& app) {
  auto args = std::make_shared<StudyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "study",
      "Measure every hand of a study and score it against a goniometer: one measure workspace "
      "per hand, the cohort's angles, the agreement report, the paper's Table I and study.html "
      "(a Snakemake workflow: parallel, resumable, runs on a SLURM cluster too).");
  cmd->footer(
      "STUDY is a folder SUBJECT/HAND/photos (or SUBJECT/HAND holding the photos or one video; "
      "HAND left or right) or a CSV manifest subject,hand,photos. OUT/hands/SUBJECT/HAND is each "
      "hand's workspace, OUT/cohort/angles.csv the cohort's table, OUT/agreement/ and "
      "OUT/sweep/ the scores (with --reference). Run it again to resume or after adding "
      "subjects: only what changed is redone. Arguments after -- go to snakemake.");
  add_bound(*cmd, "study", args->study, "Study folder or manifest CSV")->required();
  add_bound(*cmd, "-o,--out", args->out, "Output folder (not inside the study)")->required();
  add_bound(*cmd, "--reference", args->reference,
                  "Goniometer angles CSV (subject,hand,finger,joint,angle_deg) to score against")
      ->check(CLI::ExistingFile);
  add_bound(*cmd, "-j,--cores", args->cores,
                  "Cores to use: hands run side by side, each given its share of the cores")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  add_bound(*cmd, "--threads-per-hand", args->threads_per_hand,
                  "Threads of each hand's measure (0: the cores split among the hands)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  add_bound(*cmd, "--repeated", args->estimator,
                  "Repeated-measures limits: ba2007 or zou2013 (see `agreement --help`)")
      ->check(CLI::IsMember({"ba2007", "zou2013"}))
      ->capture_default_str();
  add_bound(*cmd, "--include", args->include,
                  "Verdicts compared with the reference: ok, or ok,wide (see `agreement --help`)")
      ->capture_default_str();
  add_bound(*cmd, "--measure", args->measure,
                  "Options for every hand's measure, in one quoted string (e.g. \"--handfit\")");
  add_bound(*cmd, "--profile", args->profile,
                  "A Snakemake profile folder, e.g. workflow/profiles/slurm to run each hand as "
                  "a SLURM job")
      ->check(CLI::ExistingDirectory);
  cmd->add_flag("-n,--dry-run", args->dry_run, "Print the jobs and their resources; run nothing");
  add_bound(*cmd, "snakemake", args->snakemake_args, "Arguments for snakemake (after --)");
  cmd->callback([args] { run_study(*args); });

  auto page_dir = std::make_shared<fs::path>();
  auto page_out = std::make_shared<fs::path>();
  CLI::App* page = app.add_subcommand("study-page", "The study workflow's last step: study.html");
  page->group("");  // an internal step of `study`
  add_bound(*page, "folder", *page_dir, "A study's output folder")
      ->required()
      ->check(CLI::ExistingDirectory);
  add_bound(*page, "-o,--out", *page_out, "The page to write")->required();
  page->callback([page_dir, page_out] {
    write_text_atomic(*page_out, study_page_html(load_study_page(*page_dir)));
  });
}

}  // namespace hs::cli
