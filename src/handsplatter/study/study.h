// A study: the hands to measure, and what became of each. The `study` command and the workflow
// (workflow/Snakefile) share these definitions; the workflow reads only the manifest written here.
//
//   std::vector<StudyHand> hands = discover_study("trial/");   // or "trial/manifest.csv"
//   write_text_atomic("out/manifest.csv", manifest_csv(hands));
//
// A study is either
//   a folder: SUBJECT/HAND/photos/, or SUBJECT/HAND/ holding the photos itself, or SUBJECT/HAND/
//     holding one video; HAND is left or right (any case); hidden entries are skipped;
//   a CSV manifest with columns subject,hand,photos (others ignored), photos a folder or a video,
//     relative to the manifest's folder or absolute.
// Subject names become folder names and workflow wildcards, so they are limited to letters,
// digits, '.', '_' and '-' (not starting with '.'). Every problem is an hs::Error naming the
// folder or the manifest line. The manifest written holds absolute paths, sorted by subject and
// hand. HandOutcome is what the workflow records of one hand's `measure`: a hand whose photos
// fail is reported in the study, not a reason to stop the others.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "handsplatter/core/describe.h"

namespace hs::study {

struct StudyHand {
  std::string subject;
  std::string hand;             // "left" or "right"
  std::filesystem::path input;  // a folder of photos or a video file
};

std::vector<StudyHand> discover_study(const std::filesystem::path& study);

// The manifest's text (subject,hand,photos); the caller writes it (the `study` command only when
// it changed, so the workflow sees no new file).
std::string manifest_csv(const std::vector<StudyHand>& hands);
// Reads a manifest as discover_study does (relative paths against its folder).
std::vector<StudyHand> read_manifest(const std::filesystem::path& path);

// hs::UsageError when `out` is inside the study folder or inside a hand's photos: nothing is
// ever written there.
void check_output_folder(const std::filesystem::path& out, const std::filesystem::path& study,
                         const std::vector<StudyHand>& hands);

// Where the workflow puts one hand's workspace, relative to the study's output folder.
std::filesystem::path hand_workspace(const StudyHand& hand);  // hands/SUBJECT/HAND

struct HandOutcome {
  std::string status;  // "measured" or "failed"
  int exit_code = 0;   // measure's exit code
  std::string error;   // the last lines measure printed when it failed
  double seconds = 0.0;

  bool measured() const { return status == "measured"; }
};
HS_DESCRIBE(HandOutcome, status, exit_code, error, seconds)

// hs::Error naming the file when it is missing or not an outcome.
HandOutcome read_outcome(const std::filesystem::path& path);

// workflow.json: the Snakefile's config, written by the `study` command into the output folder.
struct WorkflowConfig {
  std::string handsplatter;               // the binary the jobs run
  std::string manifest = "manifest.csv";  // relative to the output folder
  std::string reference;                  // goniometer CSV, or empty
  std::string estimator = "ba2007";       // repeated-measures limits (stats::parse_estimator)
  std::string include = "ok";             // verdicts compared (stats::parse_included_verdicts)
  std::vector<std::string> measure_args;
  int threads_per_hand = 0;  // 0: the cores shared among the hands that run at once
};
HS_DESCRIBE(WorkflowConfig, handsplatter, manifest, reference, estimator, include, measure_args,
            threads_per_hand)

WorkflowConfig read_workflow_config(const std::filesystem::path& path);

}  // namespace hs::study
