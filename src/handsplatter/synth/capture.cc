#include "handsplatter/synth/capture.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/image.h"
#include "handsplatter/core/log.h"
#include "handsplatter/core/progress.h"
#include "handsplatter/core/subprocess.h"
#include "handsplatter/io/colmap_model.h"
#include "handsplatter/io/mesh_ply.h"
#include "handsplatter/synth/json_object.h"
#include "handsplatter/synth/materials.h"
#include "handsplatter/synth/noise.h"
#include "handsplatter/synth/photo_file.h"
#include "handsplatter/synth/pose.h"
#include "handsplatter/synth/realism.h"
#include "handsplatter/synth/renderer.h"

namespace hs {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// How deep under the skin a joint may lie and still count as seen when the camera ray meets
// the skin over it: about the soft-tissue radius at that joint (adult hand, scale 1).
double visibility_radius_mm(int landmark) {
  if (landmark == 0) return 25.0;  // the rig's wrist node sits inside the forearm
  if (landmark == 1) return 20.0;  // thumb CMC, under the thenar eminence
  if (landmark % 4 == 1) return 15.0;  // MCPs
  return 12.0;
}

std::string view_name(int i, const char* extension = ".png") {
  char buf[32];
  std::snprintf(buf, sizeof buf, "view_%03d%s", i, extension);
  return buf;
}

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

// A folder written under a temporary name and renamed into place by commit(); removed if the
// writer throws before that.
class StagedFolder {
 public:
  explicit StagedFolder(const fs::path& dir) : dir_(dir) {
    if (fs::exists(dir_) && !(fs::is_directory(dir_) && fs::is_empty(dir_))) {
      throw Error("output folder already exists and is not empty", dir_.string());
    }
    const fs::path parent = dir_.has_parent_path() ? dir_.parent_path() : fs::path(".");
    fs::create_directories(parent);
    tmp_ = parent / ("." + dir_.filename().string() + ".partial-" + std::to_string(::getpid()));
    fs::remove_all(tmp_);
    fs::create_directories(tmp_);
  }
  ~StagedFolder() {
    if (!committed_) {
      std::error_code ec;
      fs::remove_all(tmp_, ec);
    }
  }
  const fs::path& path() const { return tmp_; }
  void commit() {
    if (fs::exists(dir_)) fs::remove(dir_);  // empty, checked above
    fs::rename(tmp_, dir_);
    committed_ = true;
  }

 private:
  fs::path dir_, tmp_;
  bool committed_ = false;
};

JointAngles resolve_pose(const CaptureOptions& o, const HandRig& rig, Finger& isolated) {
  const JointAngles bind = rig.bind_angles();
  if (fs::path(o.pose).extension() == ".json") return read_pose_file(o.pose, bind);
  // Unknown names reach named_pose, which throws the usage error listing the choices.
  return pose_family(o.pose, o.seed, o.pose_spread_deg, bind, &isolated);
}

// One view's pose under tremor: the mean pose plus the view's offsets.
JointAngles add_offsets(const JointAngles& mean, const JointAngles& offset) {
  JointAngles a = mean;
  for (int f = 0; f < kFingerCount; ++f) {
    for (int s = 0; s < kJointsPerFinger; ++s) a.flexion[f][s] += offset.flexion[f][s];
    a.abduction[f] += offset.abduction[f];
  }
  return a;
}

// The hand's rigid drift of one view: a turn about the vertical through `centre`, then a shift in
// the table plane.
Eigen::Isometry3d drift_motion(const ViewConditions& v, const Eigen::Vector3d& centre) {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.translate(centre + Eigen::Vector3d(v.drift_mm.x(), v.drift_mm.y(), 0));
  m.rotate(Eigen::AngleAxisd(v.drift_yaw_deg * 3.14159265358979323846 / 180.0, Eigen::Vector3d::UnitZ()));
  m.translate(-centre);
  return m;
}

std::string frame_name(int i) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%05d.png", i);
  return buf;
}

json rigid_json(const Rigid3& r) {
  const Eigen::Vector4d q = quat_to_wxyz(r.rotation);
  return {{"q", {q[0], q[1], q[2], q[3]}}, {"t", vec(r.translation)}};
}

// The frames (frame_00000.png ...) as H.264 in an ordinary phone-like file; a rotation tag is
// written the way phones do, over frames stored turned the other way.
void encode_video(const fs::path& frames, const SweepOptions& sweep, const fs::path& out,
                  const fs::path& log) {
  if (!find_executable("ffmpeg")) {
    throw Error("ffmpeg is not on PATH: install Debian's ffmpeg package (scripts/setup.sh does)",
                out.string());
  }
  const fs::path raw = sweep.rotation_deg == 0 ? out : out.parent_path() / (".raw" + out.extension().string());
  std::vector<std::string> argv = {"ffmpeg", "-nostdin", "-loglevel", "error", "-y", "-framerate",
                                   std::to_string(sweep.fps), "-i", (frames / "frame_%05d.png").string()};
  // Stored turned against the tag: a 90 tag (shown turned a quarter clockwise) over frames
  // turned a quarter anticlockwise.
  if (sweep.rotation_deg == 90) argv.insert(argv.end(), {"-vf", "transpose=2"});
  if (sweep.rotation_deg == 180) argv.insert(argv.end(), {"-vf", "hflip,vflip"});
  if (sweep.rotation_deg == 270) argv.insert(argv.end(), {"-vf", "transpose=1"});
  argv.insert(argv.end(), {"-c:v", "libx264", "-preset", "medium", "-crf", "20", "-pix_fmt", "yuv420p",
                           raw.string()});
  auto run = [&](const std::vector<std::string>& args) {
    const ProcessResult r = run_process(args, log);
    if (r.exit_code != 0) {
      throw Error("ffmpeg failed (exit " + std::to_string(r.exit_code) + "): " + tail_of_file(log, 5),
                  out.string());
    }
  };
  run(argv);
  if (raw != out) {
    run({"ffmpeg", "-nostdin", "-loglevel", "error", "-y", "-i", raw.string(), "-c", "copy",
         "-metadata:s:v:0", "rotate=" + std::to_string(sweep.rotation_deg), out.string()});
    fs::remove(raw);
  }
}

// 35 mm-equivalent over true focal length of a phone's main camera (a 1/1.7" class sensor).
constexpr double kPhoneCropFactor = 5.6;

json angles_json(const JointAngles& a) {
  json out = json::object();
  for (int f = 0; f < kFingerCount; ++f) {
    const Finger finger = static_cast<Finger>(f);
    json j = json::object();
    for (int s = 0; s < kJointsPerFinger; ++s) j[std::string(joint_slot_name(finger, s))] = a.flexion[f][s];
    j["abduction"] = a.abduction[f];
    out[std::string(finger_name(finger))] = j;
  }
  return out;
}

void write_json(const fs::path& path, const json& doc) { write_text_atomic(path, doc.dump(1) + "\n"); }

std::uint8_t to_srgb8(double linear) {
  const double c = linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055;
  return static_cast<std::uint8_t>(std::clamp(std::lround(255.0 * c), 0L, 255L));
}

}  // namespace

int rig_joint_of_landmark(int landmark) {
  return landmark <= 4 ? landmark : landmark + (landmark - 5) / 4 + 1;
}

void CaptureOptions::validate() const {
  if (views < 1 || views > 200) throw OptionError("the view count must be 1..200", &views, "CaptureOptions::views");
  if (!video.empty()) {
    sweep.check();
    const fs::path file(video);
    const std::string ext = file.extension().string();
    if (file.has_parent_path() || (ext != ".mp4" && ext != ".mov" && ext != ".mkv")) {
      throw OptionError("the video is a file name ending .mp4, .mov or .mkv (it is written in the "
                       "output folder), not '" + video + "'", &video, "CaptureOptions::video");
    }
  }
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    throw OptionError("the image size must be between 16x16 and 8192x8192", &width, "CaptureOptions::width");
  }
  if (skin_tone < 1 || skin_tone > 6) throw OptionError("the skin tone must be 1..6 (Fitzpatrick)", &skin_tone, "CaptureOptions::skin_tone");
  if (!(subject_scale >= 0.5 && subject_scale <= 2.0)) {
    throw OptionError("the hand's scale must be within 0.5..2", &subject_scale, "CaptureOptions::subject_scale");
  }
  if (!(pose_spread_deg >= 0 && pose_spread_deg <= 20)) {
    throw OptionError("the pose spread must be 0..20 degrees", &pose_spread_deg, "CaptureOptions::pose_spread_deg");
  }
  parse_realism(realism);
  if (samples_per_axis < 1 || samples_per_axis > 16) {
    throw OptionError("the samples per pixel axis must be 1..16", &samples_per_axis, "CaptureOptions::samples_per_axis");
  }
  if (!(noise_sigma >= 0 && noise_sigma <= 50)) throw OptionError("the sensor noise must be 0..50", &noise_sigma, "CaptureOptions::noise_sigma");
  if (!(blur_sigma_px >= 0 && blur_sigma_px <= 10)) throw OptionError("the blur must be 0..10 px", &blur_sigma_px, "CaptureOptions::blur_sigma_px");
  if (subdivision_levels < 0 || subdivision_levels > 3) {
    throw OptionError("subdivision levels must be 0..3", &subdivision_levels, "CaptureOptions::subdivision_levels");
  }
}

std::string angles_csv(const std::vector<AngleRow>& rows) {
  std::ostringstream out;
  out << "subject,hand,finger,joint,angle_deg\n";
  char buf[64];
  for (const AngleRow& r : rows) {
    std::snprintf(buf, sizeof buf, "%.4f", r.angle_deg);
    out << r.subject << ',' << r.hand << ',' << r.finger << ',' << r.joint << ',' << buf << '\n';
  }
  return out.str();
}

std::vector<AngleRow> write_capture(const CaptureOptions& o, const fs::path& dir) {
  o.validate();
  const std::uint64_t capture_seed = o.capture_seed.value_or(o.seed);
  SubjectShape shape;
  shape.scale = o.subject_scale;
  shape.anatomy = resolve_anatomy(o.anatomy, mix_hash(o.seed + 105));
  check_anatomy(shape.anatomy, "anatomy " + o.anatomy);
  const HandAsset asset = load_hand_asset(o.hand, o.model);
  const HandRig rig(asset, shape);
  Finger isolated = Finger::kIndex;
  const JointAngles requested = resolve_pose(o, rig, isolated);
  check_pose(requested, "pose " + o.pose);

  const bool video = !o.video.empty();
  ArcOptions arc;
  // A video's conditions are drawn once a second and joined smoothly (synth/sweep.h).
  arc.views = video ? sweep_keyframes(o.sweep) : o.views;
  arc.width = o.width;
  arc.height = o.height;
  const CaptureConditions conditions =
      draw_capture_conditions(parse_realism(o.realism), arc, o.noise_sigma, capture_seed);
  const bool tremor = conditions.realism.tremor;
  const HandScene scene = build_hand_scene(rig, requested, o.skin_tone, o.subdivision_levels,
                                           o.seed, conditions.setting);
  // The truth is what the posed skeleton measures, not what was asked for.
  const JointAngles truth = rig.measure(rig.pose(requested));

  // Photos: the arc's views with their conditions. A video: the sweep's frames.
  std::vector<View> views;
  std::vector<ViewConditions> view_conditions;
  std::vector<SweepFrame> frames;
  if (video) {
    frames = make_sweep(scene, conditions, o.sweep, mix_hash(capture_seed + 7));
    for (const SweepFrame& f : frames) {
      views.push_back(f.view);
      view_conditions.push_back(f.conditions);
    }
  } else {
    views = make_arc_views(scene, conditions.arc, mix_hash(capture_seed + 7));
    view_conditions = conditions.views;
  }
  const Renderer still_renderer(scene);

  StagedFolder staged(dir);
  // A video's frames are lossless PNGs until ffmpeg encodes them.
  const fs::path images = staged.path() / (video ? ".frames" : "images"), truth_dir = staged.path() / "truth";
  fs::create_directories(images);
  fs::create_directories(truth_dir / "masks");

  ColmapModel model;
  model.cameras[1] = views.front().camera;
  json landmark_views = json::array(), view_poses = json::array(), frame_records = json::array();
  const bool jpeg = conditions.jpeg && !video;
  const char* extension = jpeg ? ".jpg" : ".png";
  Progress progress("rendering " + dir.filename().string(), views.size());
  for (int i = 0; i < static_cast<int>(views.size()); ++i) {
    const View& view = views[i];
    const ViewConditions& vc = view_conditions[i];
    // A live hand is posed and placed anew for every view; a still one is the same scene.
    std::optional<HandScene> moved;
    std::optional<Renderer> moved_renderer;
    const JointAngles view_angles = tremor ? add_offsets(requested, vc.pose_offset) : requested;
    if (tremor) {
      moved.emplace(build_hand_scene(rig, view_angles, o.skin_tone,
                                     o.subdivision_levels, o.seed, conditions.setting,
                                     &scene.world_from_rig));
      move_hand(*moved, drift_motion(vc, scene.centre));
      moved_renderer.emplace(*moved);
    }
    const HandScene& here = tremor ? *moved : scene;
    const Renderer& renderer = tremor ? *moved_renderer : still_renderer;
    RenderOptions ro;
    ro.samples_per_axis = o.samples_per_axis;
    ro.noise_sigma = conditions.noise_sigma;
    ro.blur_sigma_px = o.blur_sigma_px;
    ro.exposure = vc.exposure;
    ro.white_balance = vc.white_balance;
    ro.defocus_sigma_px = vc.defocus_sigma_px;
    ro.motion_blur_px = vc.motion_blur_px;
    ro.motion_blur_angle_deg = vc.motion_blur_angle_deg;
    ro.view_index = i;
    ro.seed = capture_seed;
    if (video && o.sweep.readout_s > 0) ro.rolling_shutter = frames[i].rows;
    const RenderedView rendered = renderer.render(view, ro);
    const std::string name = video ? frame_name(i) : view_name(i, extension);
    const std::string mask_name = video ? name : view_name(i);
    if (jpeg) {
      PhotoExif exif;
      exif.make = conditions.camera_make;
      exif.model = conditions.camera_model;
      exif.focal_35mm = static_cast<int>(std::lround(conditions.arc.focal_35mm));
      exif.focal_mm = conditions.arc.focal_35mm / kPhoneCropFactor;
      exif.orientation = vc.exif_orientation;
      write_phone_jpeg(images / name, rendered.rgb, conditions.jpeg_quality, exif);
    } else {
      write_image(images / name, rendered.rgb);
    }
    write_image(truth_dir / "masks" / mask_name, rendered.mask);
    if (video) {
      frame_records.push_back({{"image", name}, {"time_s", frames[i].time_s},
                               {"motion_blur_px", vc.motion_blur_px},
                               {"motion_blur_angle_deg", vc.motion_blur_angle_deg},
                               {"first_row_cam_from_world", rigid_json(frames[i].rows.first_row)},
                               {"last_row_cam_from_world", rigid_json(frames[i].rows.last_row)}});
    }

    ColmapImage image;
    image.camera_id = 1;
    image.name = name;
    image.cam_from_world = view.cam_from_world;
    model.images[static_cast<std::uint32_t>(i + 1)] = image;

    const Eigen::Vector3d centre = camera_centre(view.cam_from_world);
    json points = json::array();
    for (int l = 0; l < kNumLandmarks; ++l) {
      const Eigen::Vector3d x = here.joints[rig_joint_of_landmark(l)];
      const Eigen::Vector3d in_cam = view.cam_from_world * x;
      json p;
      p["index"] = l;
      p["name"] = std::string(landmark_name(l));
      bool in_image = false, visible = false;
      if (in_cam.z() > 0) {
        const Eigen::Vector2d px = view.camera.img_from_cam(in_cam);
        p["xy"] = json::array({px.x(), px.y()});
        in_image = px.x() >= 0 && px.y() >= 0 && px.x() < o.width && px.y() < o.height;
        const double distance = (x - centre).norm();
        const auto hit = renderer.first_hit(centre, (x - centre) / distance);
        visible = in_image && hit && hit->hand &&
                  std::abs(distance - hit->distance) < visibility_radius_mm(l) * o.subject_scale;
      } else {
        p["xy"] = nullptr;
      }
      p["depth_mm"] = in_cam.z();
      p["in_image"] = in_image;
      p["occluded"] = !visible;
      points.push_back(p);
    }
    landmark_views.push_back({{"image", name}, {"arc_deg", view.arc_deg}, {"landmarks", points}});
    if (tremor) {
      json mp = json::array();
      for (int l = 0; l < kNumLandmarks; ++l) mp.push_back(vec(here.joints[rig_joint_of_landmark(l)]));
      view_poses.push_back({{"image", name},
                            {"angles_deg", angles_json(rig.measure(rig.pose(view_angles)))},
                            {"drift_mm", {vc.drift_mm.x(), vc.drift_mm.y()}},
                            {"drift_yaw_deg", vc.drift_yaw_deg},
                            {"mediapipe21_xyz", mp}});
    }
    progress.update(i + 1);
  }
  progress.finish();
  if (video) {
    encode_video(images, o.sweep, staged.path() / o.video, truth_dir / "ffmpeg.log");
    fs::remove_all(images);
    write_json(truth_dir / "frames.json",
               {{"video", o.video},
                {"fps", o.sweep.fps},
                {"note", "cameras are each frame's middle row; first/last_row are the rolling "
                         "shutter's ends (w, x, y, z quaternion, translation)"},
                {"frames", frame_records}});
  }
  if (tremor) {
    write_json(truth_dir / "view_poses.json",
               {{"units", "mm, degrees"},
                {"note", "each view's own pose; truth/angles.csv and joints3d.json are the mean pose"},
                {"views", view_poses}});
  }
  write_colmap_model(model, truth_dir, ColmapFormat::kText);

  json landmarks;
  landmarks["pixel_convention"] = "corner-origin: the centre of pixel (col, row) is (col + 0.5, row + 0.5)";
  landmarks["occluded_means"] =
      "the first surface on the camera ray to the joint is not the skin over that joint "
      "(within a per-joint tissue radius), or the point is outside the image";
  landmarks["width"] = o.width;
  landmarks["height"] = o.height;
  landmarks["views"] = landmark_views;
  write_json(truth_dir / "landmarks2d.json", landmarks);

  json joints;
  joints["units"] = "mm";
  joints["frame"] = "world: table top z = 0, z up, hand long axis +x, radial side up";
  json rig_joints = json::array(), mp = json::array();
  for (int j = 0; j < kRigJointCount; ++j) {
    rig_joints.push_back({{"index", j}, {"name", std::string(rig_joint_name(j))}, {"xyz", vec(scene.joints[j])}});
  }
  for (int l = 0; l < kNumLandmarks; ++l) {
    mp.push_back({{"index", l}, {"name", std::string(landmark_name(l))},
                  {"rig_joint", std::string(rig_joint_name(rig_joint_of_landmark(l)))},
                  {"xyz", vec(scene.joints[rig_joint_of_landmark(l)])}});
  }
  joints["rig_joints"] = rig_joints;
  joints["mediapipe21"] = mp;
  joints["model"] = std::string(hand_mesh_name(o.model));
  if (o.model == HandMesh::kWebXR) {
    joints["mediapipe_offsets_note"] =
        "MediaPipe's own wrist landmark sits about 30 mm distal of the rig wrist node and its "
        "finger MCP landmarks about 10 mm distal of the rig MCPs; PIP, DIP and tips agree within a "
        "few mm, the thumb within about 10 mm (measured on renders of the WebXR hand only)";
  }
  joints["angles_deg"] = angles_json(truth);
  write_json(truth_dir / "joints3d.json", joints);

  std::vector<AngleRow> rows;
  for (int f = 0; f < kFingerCount; ++f) {
    const Finger finger = static_cast<Finger>(f);
    for (int s = 0; s < kJointsPerFinger; ++s) {
      rows.push_back({o.subject, std::string(handedness_name(o.hand)), std::string(finger_name(finger)),
                      std::string(joint_slot_name(finger, s)), truth.flexion[f][s]});
    }
  }
  write_text_atomic(truth_dir / "angles.csv", angles_csv(rows));

  TriangleMesh mesh;
  const SkinMaterial skin(scene);
  for (std::size_t v = 0; v < scene.vertices.size(); ++v) {
    mesh.vertices.push_back(scene.vertices[v]);
    const Eigen::Vector3d albedo = skin.at(scene.bind_positions[v].cast<double>()).albedo;
    mesh.rgb.push_back({to_srgb8(albedo.x()), to_srgb8(albedo.y()), to_srgb8(albedo.z())});
  }
  mesh.faces = scene.faces;
  write_mesh_ply(mesh, truth_dir / "hand_mesh.ply");

  json capture;
  capture["tool"] = "handsplatter synth";
  capture["seed"] = o.seed;
  capture["capture_seed"] = capture_seed;
  capture["subject"] = o.subject;
  capture["pose"] = o.pose;
  capture["pose_spread_deg"] = o.pose_spread_deg;
  if (o.pose == "isolated") capture["isolated_finger"] = std::string(finger_name(isolated));
  capture["anatomy_source"] = o.anatomy;
  capture["anatomy"] = anatomy_to_json(shape.anatomy);
  capture["realism"] = conditions_to_json(conditions);
  capture["hand"] = std::string(handedness_name(o.hand));
  capture["model"] = std::string(hand_mesh_name(o.model));
  capture["skin_tone"] = o.skin_tone;
  capture["subject_scale"] = o.subject_scale;
  if (video) {
    const SweepOptions& v = o.sweep;
    capture["video"] = {{"file", o.video}, {"seconds", v.seconds}, {"fps", v.fps}, {"frames", v.frames()},
                        {"shutter_s", v.shutter_s}, {"readout_s", v.readout_s},
                        {"shake_deg", v.shake_deg}, {"rotation_deg", v.rotation_deg}};
  } else {
    capture["views"] = o.views;
  }
  capture["width"] = o.width;
  capture["height"] = o.height;
  capture["samples_per_pixel"] = o.samples_per_axis * o.samples_per_axis;
  capture["noise_sigma"] = o.noise_sigma;
  capture["blur_sigma_px"] = o.blur_sigma_px;
  capture["subdivision_levels"] = o.subdivision_levels;
  const ArcOptions& a = conditions.arc;
  capture["arc"] = {{"focal_35mm", a.focal_35mm}, {"end_margin_deg", a.end_margin_deg},
                    {"distance_mm", a.distance_mm}, {"distance_jitter", a.distance_jitter},
                    {"height_jitter_mm", a.height_jitter_mm}, {"roll_jitter_deg", a.roll_jitter_deg},
                    {"aim_jitter_mm", a.aim_jitter_mm}, {"aim_jitter_deg", a.aim_jitter_deg},
                    {"spacing_jitter", a.spacing_jitter}, {"repeated_views", a.repeated_views},
                    {"radial_k", a.radial_k}, {"upright", a.upright}};
  capture["requested_angles_deg"] = angles_json(requested);
  capture["truth_angles_deg"] = angles_json(truth);
  write_json(truth_dir / "capture.json", capture);

  staged.commit();
  return rows;
}

void write_cohort(const CohortOptions& c, const CaptureOptions& base, const fs::path& dir) {
  if (c.n < 1 || c.n > 99) throw OptionError("the cohort's size must be 1..99 subjects", &c.n, "CohortOptions::n");
  if (c.captures < 1 || c.captures > 5) throw OptionError("the captures per subject must be 1..5", &c.captures, "CohortOptions::captures");
  if (c.first_capture < 1 || c.first_capture > c.captures) {
    throw OptionError("the first capture to render must be 1.." + std::to_string(c.captures), &c.first_capture, "CohortOptions::first_capture");
  }
  if (c.mix != "clinical" && c.mix != "rest" && c.mix != "random") {
    throw OptionError("the pose mix must be clinical, rest or random, not '" + c.mix + "'", &c.mix, "CohortOptions::mix");
  }
  if (c.model != "webxr" && c.model != "makehuman" && c.model != "mixed") {
    throw OptionError("a cohort's hand model must be webxr, makehuman or mixed, not '" + c.model + "'", &c.model, "CohortOptions::model");
  }
  if (!named_anatomy(c.anatomy, 0)) {
    throw OptionError("a cohort's anatomy must be default, random, child or wide, not '" + c.anatomy + "'", &c.anatomy, "CohortOptions::anatomy");
  }
  base.validate();
  StagedFolder staged(dir);
  std::mt19937_64 rng(c.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // Tones cycle through all six before repeating, in a seeded order; so do the clinical poses.
  std::array<int, 6> tones = {1, 2, 3, 4, 5, 6};
  std::vector<std::string> clinical;
  for (const std::string& p : pose_names()) {
    if (p != "random") clinical.push_back(p);
  }
  clinical.push_back("rest");
  std::vector<AngleRow> all;
  std::string manifest = "subject,hand,photos\n";  // the cohort as a study (`handsplatter study`)
  const bool child = c.anatomy == "child";
  for (int i = 0; i < c.n; ++i) {
    if (i % 6 == 0) std::shuffle(tones.begin(), tones.end(), rng);
    if (i % clinical.size() == 0) std::shuffle(clinical.begin(), clinical.end(), rng);
    CaptureOptions o = base;
    char name[32];
    std::snprintf(name, sizeof name, "subject_%02d", i + 1);
    o.subject = name;
    o.seed = mix_hash(c.seed * 1000 + static_cast<std::uint64_t>(i));
    o.capture_seed = base.capture_seed ? std::optional(mix_hash(*base.capture_seed * 1000 + i)) : std::nullopt;
    o.skin_tone = tones[i % 6];
    o.subject_scale = child ? 0.68 + 0.20 * unit(rng) : 0.85 + 0.30 * unit(rng);
    o.anatomy = c.anatomy;
    o.hand = unit(rng) < 0.5 ? Handedness::kLeft : Handedness::kRight;
    o.pose = c.mix == "clinical" ? clinical[i % clinical.size()] : c.mix;
    o.model = c.model == "mixed" ? (i % 2 == 0 ? HandMesh::kWebXR : HandMesh::kMakeHuman)
                                 : *hand_mesh_from_name(c.model);
    log_info(std::string(name) + ": " + std::string(hand_mesh_name(o.model)) + " " +
             std::string(handedness_name(o.hand)) + " hand, tone " +
             std::to_string(o.skin_tone) + ", pose " + o.pose);
    for (int k = c.first_capture - 1; k < c.captures; ++k) {
      CaptureOptions take = o;
      if (k > 0) {
        take.subject = std::string(name) + "_retake" + std::to_string(k + 1);
        take.capture_seed = mix_hash(o.capture_seed.value_or(o.seed) + 1000 * static_cast<std::uint64_t>(k));
      }
      const std::vector<AngleRow> rows = write_capture(take, staged.path() / take.subject);
      all.insert(all.end(), rows.begin(), rows.end());
      manifest += take.subject + "," + std::string(handedness_name(take.hand)) + "," + take.subject +
                  "/" + (take.video.empty() ? std::string("images") : take.video) + "\n";
    }
  }
  write_text_atomic(staged.path() / "truth_angles.csv", angles_csv(all));
  write_text_atomic(staged.path() / "study.csv", manifest);
  staged.commit();
}

std::vector<TrueViewLandmarks> parse_true_landmarks(const std::string& text, const std::string& where) {
  const json root = synth_detail::parse_json_object(text, where, "landmarks2d");
  try {
    std::vector<TrueViewLandmarks> out;
    for (const json& v : root.at("views")) {
      TrueViewLandmarks view;
      view.image = v.at("image").get<std::string>();
      const json& points = v.at("landmarks");
      if (!points.is_array() || points.size() != kNumLandmarks) {
        throw Error("view " + view.image + " does not have 21 landmarks", where);
      }
      for (int l = 0; l < kNumLandmarks; ++l) {
        const json& xy = points[l].at("xy");
        if (!xy.is_null()) {
          const auto p = xy.get<std::array<double, 2>>();
          if (!std::isfinite(p[0]) || !std::isfinite(p[1])) {
            throw Error("view " + view.image + " has a landmark that is not finite", where);
          }
          view.pixels[l] = Eigen::Vector2d(p[0], p[1]);
        }
        view.occluded[l] = points[l].at("occluded").get<bool>();
      }
      out.push_back(std::move(view));
    }
    return out;
  } catch (const json::exception& e) {
    throw Error(std::string("not a landmarks2d file: ") + e.what(), where);
  }
}

std::vector<TrueViewLandmarks> read_true_landmarks(const fs::path& file) {
  return parse_true_landmarks(read_file(file), file.string());
}

const std::array<Eigen::Vector3d, kNumLandmarks>& TrueJoints::view(const std::string& image) const {
  const auto it = per_view.find(image);
  return it == per_view.end() ? mean : it->second;
}

namespace {

std::array<Eigen::Vector3d, kNumLandmarks> points_xyz(const json& points, bool bare, const std::string& where) {
  if (!points.is_array() || points.size() != kNumLandmarks) throw Error("does not hold 21 points", where);
  std::array<Eigen::Vector3d, kNumLandmarks> out;
  for (int l = 0; l < kNumLandmarks; ++l) {
    const auto p = (bare ? points[l] : points[l].at("xyz")).get<std::array<double, 3>>();
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      throw Error("point " + std::to_string(l) + " is not finite", where);
    }
    out[l] = {p[0], p[1], p[2]};
  }
  return out;
}

}  // namespace

TrueJoints parse_true_joints(const std::string& joints3d, const std::string& view_poses, const std::string& where) {
  TrueJoints out;
  try {
    const json root = synth_detail::parse_json_object(joints3d, where, "joints3d");
    out.mean = points_xyz(root.at("mediapipe21"), false, where);
    if (!view_poses.empty()) {
      const json per = synth_detail::parse_json_object(view_poses, where, "view_poses");
      for (const json& v : per.at("views")) {
        out.per_view[v.at("image").get<std::string>()] = points_xyz(v.at("mediapipe21_xyz"), true, where);
      }
    }
  } catch (const json::exception& e) {
    throw Error(std::string("not a capture's joints: ") + e.what(), where);
  }
  return out;
}

TrueJoints read_true_joints(const fs::path& truth_dir) {
  const fs::path views = truth_dir / "view_poses.json";
  return parse_true_joints(read_file(truth_dir / "joints3d.json"), fs::exists(views) ? read_file(views) : "",
                           truth_dir.string());
}

}  // namespace hs
