// `handsplatter synth` and `handsplatter synth-cohort`: synthetic hand captures with exact ground
// truth (photos on a 180-degree arc, true cameras, masks, joints, angles), see synth/capture.h.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/log.h"
#include "handsplatter/synth/capture.h"
#include "flags.h"

namespace hs::cli {
namespace {

struct SynthArgs {
  std::filesystem::path out;
  std::string size = "1280x960";
  std::string hand = "left";
  std::string model = "webxr";
  CaptureOptions options;
};

void parse_size(const std::string& text, CaptureOptions& options) {
  int w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(text.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X')) {
    throw UsageError("--size must look like 1280x960, not '" + text + "'", "--size");
  }
  options.width = w;
  options.height = h;
}

// The options a single capture and a cohort share.
void add_render_options(CLI::App* cmd, SynthArgs& args) {
  add_bound(*cmd, "--out", args.out, "Output folder (must not exist, or be empty)")->required();
  add_bound(*cmd, "--views", args.options.views, "Number of views along the arc (photos)")
      ->capture_default_str();
  add_bound(*cmd, "--size", args.size, "Image size WxH")->capture_default_str();
  remember_flag(&args.options.width, "--size");  // parse_size fills both from it
  remember_flag(&args.options.height, "--size");
  add_bound(*cmd, "--seed", args.options.seed, "Seed of the subject (anatomy, pose spread, skin) and, unless --capture-seed, of the capture: everything is deterministic for it")
      ->capture_default_str();
  add_bound(*cmd, "--samples", args.options.samples_per_axis,
                  "Antialiasing: samples per pixel along each axis (3 -> 9 per pixel)")
      ->capture_default_str();
  add_bound(*cmd, "--noise", args.options.noise_sigma, "Sensor noise, 8-bit levels at mid grey")
      ->capture_default_str();
  add_bound(*cmd, "--blur", args.options.blur_sigma_px, "Extra Gaussian blur in pixels (0: none)")
      ->capture_default_str();
  add_bound(*cmd, "--realism", args.options.realism,
                  "studio (a still hand, a clean camera on an even arc), clinic (all of the "
                  "following), or a comma-separated list of: handheld (a phone carried round the "
                  "hand), phone (focal length, distortion, blur, exposure drift, JPEG with EXIF), "
                  "tremor (a live hand drifting and jittering), setting (tables, clutter, sleeve, "
                  "window or ceiling light)")
      ->capture_default_str();
  add_bound(*cmd, "--video", args.options.video,
                  "Film a continuous sweep instead of taking photos: a file name (.mp4, .mov, "
                  ".mkv) written in --out beside truth/, H.264 by ffmpeg; the truth is per frame");
  SweepOptions& sweep = args.options.sweep;
  add_bound(*cmd, "--video-seconds", sweep.seconds, "Length of the sweep")
      ->check(CLI::Range(1.0, 120.0))->capture_default_str();
  add_bound(*cmd, "--video-fps", sweep.fps, "Frames a second")->check(CLI::Range(2.0, 120.0))
      ->capture_default_str();
  add_bound(*cmd, "--video-shutter", sweep.shutter_s,
                  "Exposure of a frame in seconds: its motion blur (0: none)")
      ->check(CLI::Range(0.0, 0.5))->capture_default_str();
  add_bound(*cmd, "--video-readout", sweep.readout_s,
                  "Rolling shutter: seconds from the top row to the bottom row (0: global shutter)")
      ->check(CLI::Range(0.0, 0.5))->capture_default_str();
  add_bound(*cmd, "--video-shake", sweep.shake_deg,
                  "The holder's hand shake: peak turn of the phone in degrees")
      ->check(CLI::Range(0.0, 5.0))->capture_default_str();
  add_bound(*cmd, "--video-rotation", sweep.rotation_deg,
                  "Rotation tag of the file (0, 90, 180, 270), over frames stored turned the other "
                  "way, as a phone filming upright writes them")
      ->check(CLI::IsMember({0, 90, 180, 270}))->capture_default_str();
  add_bound(*cmd, "--capture-seed", args.options.capture_seed,
                  "Seed of the capture (camera path, camera, light, setting, tremor, noise); "
                  "default: the subject's --seed. The same --seed with another --capture-seed "
                  "photographs the same hand in the same pose again");
}

}  // namespace

void register_synth(CLI::App& app) {
  auto args = std::make_shared<SynthArgs>();
  CLI::App* cmd = app.add_subcommand(
      "synth", "Render a synthetic hand capture with exact ground truth (photos, true cameras, "
               "masks, joints, angles)");
  add_render_options(cmd, *args);
  add_bound(*cmd, "--pose", args->options.pose,
                  "extended, rest, fist (composite), hook, tabletop, claw, isolated (one finger "
                  "flexed), opposition, hyperextended, random, or a pose .json file")
      ->capture_default_str();
  add_bound(*cmd, "--pose-spread", args->options.pose_spread_deg,
                  "SD in degrees of each joint about the pose's definition, drawn from --seed "
                  "(0: the definition itself)")
      ->capture_default_str();
  add_bound(*cmd, "--anatomy", args->options.anatomy,
                  "Hand proportions: default (the model's), random (an adult's, drawn from "
                  "--seed), child, wide (each kind of bone scaled by up to 25%: training data), or an "
                  "anatomy .json file")
      ->capture_default_str();
  add_bound(*cmd, "--hand", args->hand, "left or right")->capture_default_str();
  add_bound(*cmd, "--model", args->model,
                  "The hand mesh: webxr (the WebXR generic hand) or makehuman (MakeHuman's hand, "
                  "an independent model for checking what was tuned on the other)")
      ->capture_default_str();
  remember_flag(&args->options.model, "--model");
  add_bound(*cmd, "--skin-tone", args->options.skin_tone, "1 (very light) .. 6 (very dark)")
      ->capture_default_str();
  add_bound(*cmd, "--subject-scale", args->options.subject_scale, "Hand size, about 0.85..1.15")
      ->capture_default_str();
  add_bound(*cmd, "--subject", args->options.subject, "Subject name for angles.csv")
      ->capture_default_str();
  cmd->callback([args] {
    parse_size(args->size, args->options);
    const auto hand = handedness_from_name(args->hand);
    if (!hand) throw UsageError("--hand must be left or right, not '" + args->hand + "'", "--hand");
    args->options.hand = *hand;
    const auto model = hand_mesh_from_name(args->model);
    if (!model) {
      throw UsageError("--model must be webxr or makehuman, not '" + args->model + "'", "--model");
    }
    args->options.model = *model;
    write_capture(args->options, args->out);
    log_info("wrote " + args->out.string());
  });

  auto cohort = std::make_shared<SynthArgs>();
  auto c = std::make_shared<CohortOptions>();
  cohort->options.pose_spread_deg = 5.0;
  CLI::App* ccmd = app.add_subcommand(
      "synth-cohort", "Render a cohort of varied synthetic subjects (size, anatomy, skin tone, "
                      "hand, pose) with one combined truth_angles.csv");
  add_bound(*ccmd, "--n", c->n, "Number of subjects")->capture_default_str();
  add_render_options(ccmd, *cohort);
  add_bound(*ccmd, "--mix", c->mix,
                   "Poses: clinical (each clinical position in turn, resting hands twice as "
                   "often), rest, or random")
      ->capture_default_str();
  add_bound(*ccmd, "--anatomy", c->anatomy,
                   "default (the model's proportions), random (adults'), child (children's), wide "
                   "(each kind of bone scaled by up to 25%: a landmark network's training data)")
      ->capture_default_str();
  add_bound(*ccmd, "--first-capture", c->first_capture,
                   "Render from this capture on (2: only the retakes, for a cohort rendered "
                   "before with one capture a subject)")
      ->capture_default_str();
  add_bound(*ccmd, "--model", c->model,
                   "The hand mesh: webxr, makehuman, or mixed (the two in turn); the subjects, "
                   "poses and cameras are the same for any model with the same --seed")
      ->capture_default_str();
  add_bound(*ccmd, "--captures", c->captures,
                   "Captures of each subject: the same hand and pose photographed again with "
                   "another capture seed (subject_01_retake2, ...), for repeatability")
      ->capture_default_str();
  add_bound(*ccmd, "--pose-spread", cohort->options.pose_spread_deg,
                   "SD in degrees of each subject's joints about its pose's definition (a relaxed "
                   "cascade differs by about 10 degrees a joint between people)")
      ->capture_default_str();
  ccmd->callback([cohort, c] {
    parse_size(cohort->size, cohort->options);
    c->seed = cohort->options.seed;
    write_cohort(*c, cohort->options, cohort->out);
    log_info("wrote " + cohort->out.string());
  });
}

}  // namespace hs::cli
