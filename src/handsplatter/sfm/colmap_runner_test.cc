// The COLMAP runner on a real (synthetic) capture with the real binary: registration and
// camera centres against the true cameras, and the failure modes a user meets.
#include "handsplatter/sfm/colmap_runner.h"

#include <gtest/gtest.h>

#include "handsplatter/core/subprocess.h"

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <set>

#include <Eigen/Geometry>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/image.h"
#include "handsplatter/sfm/pose_error.h"
#include "handsplatter/sfm/sift_matching.h"
#include "handsplatter/synth/test_capture.h"

namespace hs {
namespace {

const std::filesystem::path& capture_dir() { return testing::shared_test_capture(); }

std::vector<std::string> names_in(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& p : list_images(dir)) names.push_back(p.filename().string());
  return names;
}

TEST(ColmapRunner, RegistersTheCaptureWithTheTrueCameraCentres) {
  const auto images = capture_dir() / "images";
  const auto workspace = std::filesystem::temp_directory_path() / "hs_colmap_runner_test_ws";
  std::filesystem::remove_all(workspace);
  const auto before = names_in(images);
  const SfmResult result = run_colmap(images, before, workspace, ColmapOptions{});
  EXPECT_EQ(names_in(images), before);  // the image folder is only read
  EXPECT_GE(result.registered, 22) << "of " << result.total;  // 90% of 24
  EXPECT_FALSE(result.widened) << "a walk around the hand registers from neighbouring photos";
  EXPECT_EQ(result.matched_pairs, 24 * ColmapOptions{}.neighbours);
  // COLMAP's glog files go beside its log in the workspace, not into /tmp.
  std::size_t glog_files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(workspace)) {
    glog_files += entry.path().filename().string().rfind("colmap.", 0) == 0 &&
                  entry.path().filename() != "colmap.log";
  }
  EXPECT_GT(glog_files, 0u);

  // COLMAP's frame is arbitrary: compare after the best similarity onto the truth.
  const PoseErrorReport error = compare_poses(result.model, read_colmap_model(capture_dir() / "truth"));
  double extent = 0;
  for (const auto& [id, image] : result.model.images) {
    extent = std::max(extent, (camera_centre(image.cam_from_world) -
                               camera_centre(result.model.images.begin()->second.cam_from_world)).norm());
  }
  extent *= error.scale;
  // Within 2% of the arc's extent (a few millimetres on a ~40 cm arc), and within a degree.
  EXPECT_LT(error.max_centre_error, 0.02 * extent) << "worst centre error " << error.max_centre_error << " mm over " << extent;
  EXPECT_LT(error.max_rotation_deg, 1.0);

  // The same photos again, in a fresh workspace: the same model to the byte, however loaded the
  // machine (our matcher, one-thread verification and bundle adjustment, images numbered by
  // name, the descriptors COLMAP computes from past an image's last row blanked).
  const auto again = std::filesystem::temp_directory_path() / "hs_colmap_runner_test_ws_again";
  std::filesystem::remove_all(again);
  const SfmResult repeat = run_colmap(images, before, again, ColmapOptions{});
  EXPECT_EQ(repeat.registered, result.registered);
  auto bytes = [](const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const char* file : {"cameras", "images", "points3D"}) {
    const std::string first = bytes(result.model_folder / (std::string(file) + ".bin"));
    EXPECT_FALSE(first.empty()) << file;
    EXPECT_TRUE(first == bytes(repeat.model_folder / (std::string(file) + ".bin"))) << file << " differs";
  }
  std::filesystem::remove_all(again);
}

TEST(ColmapRunner, NeighbourPairsWrapRoundAndNeverRepeat) {
  const auto pairs = neighbour_pairs(24, 5);
  EXPECT_EQ(pairs.size(), 24u * 5);
  std::set<std::pair<int, int>> unique(pairs.begin(), pairs.end());
  EXPECT_EQ(unique.size(), pairs.size());
  std::vector<int> degree(24, 0);
  for (const auto& [i, j] : pairs) {
    EXPECT_LT(i, j);
    ++degree[i];
    ++degree[j];
  }
  for (int d : degree) EXPECT_EQ(d, 10);
  EXPECT_TRUE(unique.count({0, 23}) && unique.count({0, 19}) && unique.count({3, 8}));
  EXPECT_FALSE(unique.count({0, 18}) || unique.count({3, 9}));
  EXPECT_EQ(neighbour_pairs(9, 4).size(), 36u) << "every pair, once";
  EXPECT_EQ(neighbour_pairs(9, 40).size(), 36u);
  EXPECT_EQ(neighbour_pairs(2, 1), (std::vector<std::pair<int, int>>{{0, 1}}));
  // Without wrapping (COLMAP's sequential matcher): the first and last images lose their pairs
  // across the ends.
  EXPECT_EQ(neighbour_pairs(24, 5, false).size(), 24u * 5 - 15);
  EXPECT_EQ(neighbour_pairs(9, 8, false).size(), 36u);
}

// A fold (COLMAP's mirror ambiguity on a sweep: half the cameras turned at once) against a
// hand-held arc, on the true cameras of the test capture taken as a sweep's frames.
TEST(ColmapRunner, SweepJumpFindsAFoldNotTheArc) {
  ColmapModel model = read_colmap_model(capture_dir() / "truth");
  std::vector<std::string> names;
  for (const auto& [id, image] : model.images) names.push_back(image.name);
  std::sort(names.begin(), names.end());
  ASSERT_EQ(names.size(), 24u);
  std::vector<double> times;  // a 12-second sweep
  for (std::size_t k = 0; k < names.size(); ++k) times.push_back(0.5 * k);
  EXPECT_FALSE(sweep_jump(model, names, times, 4, 20)) << "24 views on 180 degrees: 15 degrees a second";
  // A frame that did not register: its neighbours' turn counts per second between them.
  std::erase_if(model.images, [](const auto& entry) { return entry.second.name == "view_005.png"; });
  EXPECT_FALSE(sweep_jump(model, names, times, 4, 20));
  // Half the sweep's phone turned upside down (about its own view), as a person filming upright
  // does over the top of the arc: the picture rolls, the view does not jump.
  const Eigen::Quaterniond roll(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitZ()));
  ColmapModel rolled = model;
  for (auto& [id, image] : rolled.images) {
    if (image.name >= "view_012.png") image.cam_from_world.rotation = roll * image.cam_from_world.rotation;
  }
  EXPECT_FALSE(sweep_jump(rolled, names, times, 4, 20));

  const Eigen::Quaterniond fold(Eigen::AngleAxisd(110 * std::numbers::pi / 180, Eigen::Vector3d(1, 1, 1).normalized()));
  for (auto& [id, image] : model.images) {
    if (image.name >= "view_012.png") image.cam_from_world.rotation = image.cam_from_world.rotation * fold;
  }
  const auto jump = sweep_jump(model, names, times, 4, 20);
  ASSERT_TRUE(jump);
  EXPECT_EQ(jump->from, "view_011.png");
  EXPECT_EQ(jump->to, "view_012.png");
  EXPECT_GT(jump->turn_deg_s, 120);
  EXPECT_NEAR(jump->median_deg_s, 15, 5);
  EXPECT_FALSE(sweep_jump(model, names, times, 4, 500)) << "no turn over the least one";
  // The same views filmed four times as slowly: the jump is slower, and still found.
  std::vector<double> slow;
  for (double t : times) slow.push_back(4 * t);
  EXPECT_TRUE(sweep_jump(model, names, slow, 4, 20));

  // Photos in another order than the sweep's look folded: why only a sweep is checked.
  std::reverse(names.begin() + 6, names.begin() + 18);
  EXPECT_TRUE(sweep_jump(read_colmap_model(capture_dir() / "truth"), names, times, 4, 20));
  ColmapModel two;
  for (const auto& [id, image] : model.images) {
    if (two.images.size() < 2) two.images[id] = image;
  }
  EXPECT_FALSE(sweep_jump(two, names, times, 4, 0)) << "two frames have one turn: nothing to compare";
  EXPECT_THROW(sweep_jump(model, names, {1.0}, 4, 20), Error);
}

TEST(ColmapRunner, MissingBinaryAndTooFewImagesAreClearErrors) {
  const auto workspace = std::filesystem::temp_directory_path() / "hs_colmap_runner_test_err";
  ColmapOptions options;
  options.binary = "hs-no-such-colmap";
  try {
    run_colmap(capture_dir() / "images", names_in(capture_dir() / "images"), workspace, options);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(e.what_part().find("COLMAP not found"), std::string::npos);
  }
  EXPECT_THROW(run_colmap(capture_dir() / "images", {"view_000.png"}, workspace, ColmapOptions{}),
               Error);
}

TEST(ColmapRunner, TooFewRegisteredRetriesAndKeepsTheLargerModel) {
  // Eight neighbouring views, the next one faint (its contrast cut to a sixth) and a blank image:
  // at most 9 of 10 can register, and at COLMAP's contrast threshold the faint view's few features
  // keep it out, so every retry runs.
  const auto dir = std::filesystem::temp_directory_path() / "hs_colmap_runner_test_retry";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "images");
  std::vector<std::string> names(names_in(capture_dir() / "images"));
  names.resize(8);
  for (const auto& name : names) {
    std::filesystem::copy_file(capture_dir() / "images" / name, dir / "images" / name);
  }
  const cv::Mat first = read_image_rgb(dir / "images" / names.front());
  {
    const cv::Mat next = read_image_rgb(capture_dir() / "images" / names_in(capture_dir() / "images")[8]);
    cv::Mat faint;
    next.convertTo(faint, -1, 1.0 / 6, 0.5 * cv::mean(next)[0]);
    names.push_back("view_faint.png");
    write_image(dir / "images" / names.back(), faint);
  }
  names.push_back("blank image.png");  // a space: COLMAP's pair list cannot name it
  write_image(dir / "images" / names.back(), cv::Mat(first.size(), CV_8UC3, cv::Scalar(90, 90, 90)));
  const SfmResult result = run_colmap(dir / "images", names, dir / "ws", ColmapOptions{});
  EXPECT_TRUE(result.widened) << "still too few after every retry, so every pair is matched";
  EXPECT_TRUE(result.finer) << "and then features are extracted again, finer";
  EXPECT_EQ(result.retries, 5) << "the blank image never registers, so every looser mapping runs, "
                                  "on the first matches, after guided matching and on finer features";
  EXPECT_GE(result.registered, result.first_registered);
  for (const auto& [id, image] : result.model.images) EXPECT_NE(image.name, "blank image.png");
  EXPECT_FALSE(std::filesystem::exists(dir / "ws" / "features.db"));
  EXPECT_TRUE(std::filesystem::exists(dir / "ws" / "database_retry.db"));
  EXPECT_TRUE(std::filesystem::exists(dir / "ws" / "sparse_looser2"));
  EXPECT_TRUE(std::filesystem::exists(dir / "ws" / "sparse_retry2"));
  EXPECT_TRUE(std::filesystem::exists(dir / "ws" / "sparse_all_pairs"));
  EXPECT_TRUE(std::filesystem::exists(dir / "ws" / "sparse_finer"));
  // Finer: with a third of the contrast threshold SIFT finds several times the features on the
  // faint view.
  auto features = [&](const std::string& database) {
    std::map<std::string, long> rows;
    for (const auto& [name, descriptors] : read_sift_descriptors(dir / "ws" / database)) {
      rows[name] = descriptors.rows();
    }
    return rows;
  };
  const auto default_rows = features("database.db");
  const auto finer_rows = features("database_finer.db");
  EXPECT_GT(finer_rows.at("view_faint.png"), 10 * default_rows.at("view_faint.png"));
  // Every earlier mapping left it out (the finer retry ran: fewer than 9 registered), the finer
  // features register it.
  EXPECT_EQ(result.registered, 9);
  EXPECT_TRUE(std::any_of(result.model.images.begin(), result.model.images.end(),
                          [](const auto& entry) { return entry.second.name == "view_faint.png"; }));

  ColmapOptions never;
  never.retry_below = 0;
  EXPECT_EQ(run_colmap(dir / "images", names, dir / "ws", never).retries, 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "ws" / "database_retry.db"));  // a re-run starts over
  EXPECT_FALSE(std::filesystem::exists(dir / "ws" / "sparse_retry1"));
  EXPECT_FALSE(std::filesystem::exists(dir / "ws" / "sparse_looser1"));
  EXPECT_FALSE(std::filesystem::exists(dir / "ws" / "database_finer.db"));
  EXPECT_FALSE(std::filesystem::exists(dir / "ws" / "sparse_finer"));
}

// A COLMAP that crashes or hangs, stood in for by a script in the binary's place.
TEST(ColmapRunner, ACrashingOrHangingColmapIsAClearError) {
  const auto dir = std::filesystem::temp_directory_path() / "hs_colmap_runner_test_faults";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  auto script = [&](const std::string& name, const std::string& body) {
    const auto path = dir / name;
    std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
    std::filesystem::permissions(path, std::filesystem::perms::owner_all);
    return path.string();
  };
  const auto names = names_in(capture_dir() / "images");
  ColmapOptions crash;
  crash.binary = script("crash", "echo 'reading images'; kill -SEGV $$");
  try {
    run_colmap(capture_dir() / "images", names, dir / "ws1", crash);
    FAIL() << "a crash must be an error";
  } catch (const Error& e) {
    EXPECT_NE(e.what_part().find("colmap feature_extractor failed with exit code 139"), std::string::npos)
        << e.what_part();
    EXPECT_NE(e.what_part().find("reading images"), std::string::npos) << "quotes the log";
    EXPECT_EQ(e.where(), (dir / "ws1" / "colmap.log").string());
  }
  ColmapOptions hang;
  hang.binary = script("hang", "sleep 60");
  hang.step_timeout_s = 0.5;
  try {
    run_colmap(capture_dir() / "images", names, dir / "ws2", hang);
    FAIL() << "a hang must be an error";
  } catch (const Error& e) {
    EXPECT_NE(e.what_part().find("colmap feature_extractor did not finish within 0.5 s and was stopped"),
              std::string::npos)
        << e.what_part();
  }
  std::filesystem::remove_all(dir);
}

// A first mapping that finds no initial pair (COLMAP's exit 1, as on a video's frames whose
// neighbours matched too little) goes on to the retries instead of failing the run. The real
// COLMAP behind a script that fails its first mapper call that way.
TEST(ColmapRunner, AMappingThatFindsNoInitialPairGoesOnToTheRetries) {
  const auto dir = std::filesystem::temp_directory_path() / "hs_colmap_runner_test_no_pair";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto real = find_executable("colmap");
  ASSERT_TRUE(real);
  const auto wrapper = dir / "colmap";
  std::ofstream(wrapper) << "#!/bin/sh\n"
                         << "if [ \"$1\" = mapper ] && [ ! -e " << (dir / "failed_once") << " ]; then\n"
                         << "  touch " << (dir / "failed_once") << "\n"
                         << "  echo '  => No good initial image pair found.'\n"
                         << "  echo 'ERROR: failed to create sparse model'; exit 1\nfi\n"
                         << "exec " << *real << " \"$@\"\n";
  std::filesystem::permissions(wrapper, std::filesystem::perms::owner_all);
  auto names = names_in(capture_dir() / "images");
  names.resize(10);
  ColmapOptions o;
  o.binary = wrapper.string();
  const SfmResult result = run_colmap(capture_dir() / "images", names, dir / "ws", o);
  EXPECT_TRUE(std::filesystem::exists(dir / "failed_once"));
  EXPECT_EQ(result.first_registered, 0);
  EXPECT_GE(result.retries, 1);
  EXPECT_GE(result.registered, 9);
  std::filesystem::remove_all(dir);
}

// A mapper that exits 0 but leaves its model half written (images.bin cut short, as a crash
// or a full disk after its last log line would): that model is passed over for the retries',
// and when no complete model is left the error says so, naming the cut file.
TEST(ColmapRunner, AHalfWrittenModelIsPassedOverAndNamed) {
  const auto dir = std::filesystem::temp_directory_path() / "hs_colmap_runner_test_partial";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto real = find_executable("colmap");
  ASSERT_TRUE(real);
  // A COLMAP whose first `limit` mapper calls leave every model's images.bin at 10 bytes.
  auto wrapper = [&](const std::string& name, int limit) {
    const auto path = dir / name;
    const auto count = dir / (name + ".count");
    std::ofstream(path) << "#!/bin/sh\n"
                        << "count=$(cat " << count << " 2>/dev/null || echo 0)\n"
                        << "if [ \"$1\" = mapper ] && [ $count -lt " << limit << " ]; then\n"
                        << "  echo $((count + 1)) > " << count << "\n"
                        << "  " << *real << " \"$@\" || exit $?\n"
                        << "  while [ $# -gt 0 ]; do [ \"$1\" = --output_path ] && out=$2; shift; done\n"
                        << "  for f in \"$out\"/*/images.bin; do truncate -s 10 \"$f\"; done\n"
                        << "  exit 0\nfi\n"
                        << "exec " << *real << " \"$@\"\n";
    std::filesystem::permissions(path, std::filesystem::perms::owner_all);
    return path.string();
  };
  auto names = names_in(capture_dir() / "images");
  names.resize(10);
  ColmapOptions o;
  o.binary = wrapper("cut_first", 1);
  const SfmResult result = run_colmap(capture_dir() / "images", names, dir / "ws", o);
  EXPECT_EQ(result.first_registered, 0);
  EXPECT_GE(result.retries, 1);
  EXPECT_GE(result.registered, 9);

  ColmapOptions once;
  once.binary = wrapper("cut_all", 1000);
  once.retries.clear();
  once.finer_peak_threshold = 0;
  once.matcher = ColmapMatcher::kSequential;
  try {
    run_colmap(capture_dir() / "images", names, dir / "ws_all", once);
    FAIL() << "a run with no complete model succeeded";
  } catch (const Error& e) {
    EXPECT_NE(e.what_part().find("COLMAP wrote no complete model"), std::string::npos) << e.what();
    EXPECT_NE(e.where().find("images.bin"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(ColmapRunner, ImagesWithoutTextureRegisterNothing) {
  const auto dir = std::filesystem::temp_directory_path() / "hs_colmap_runner_test_blank";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "images");
  std::vector<std::string> names;
  for (int k = 0; k < 4; ++k) {
    names.push_back("blank_" + std::to_string(k) + ".png");
    write_image(dir / "images" / names.back(), cv::Mat(120, 160, CV_8UC3, cv::Scalar(90, 90, 90)));
  }
  try {
    run_colmap(dir / "images", names, dir / "ws", ColmapOptions{});
    FAIL() << "COLMAP cannot register featureless images";
  } catch (const Error& e) {
    EXPECT_FALSE(e.where().empty());  // names the log
  }
}

}  // namespace
}  // namespace hs
