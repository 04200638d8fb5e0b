#include "handsplatter/sfm/colmap_runner.h"

#include <fstream>

#include "handsplatter/core/error.h"
#include "handsplatter/core/log.h"
#include "handsplatter/core/subprocess.h"

namespace hs {

void ColmapOptions::check() const {
  if (max_image_size < 100) throw UsageError("the SIFT image size cap is too small", "--sfm-max-size");
  if (max_features < 100) throw UsageError("at least 100 SIFT features per image are needed", "--sfm-features");
  if (exhaustive_up_to < 2) throw UsageError("exhaustive_up_to must be at least 2", "colmap options");
}

namespace {

class ColmapSession {
 public:
  ColmapSession(const ColmapOptions& options, std::filesystem::path workspace)
      : options_(options), workspace_(std::move(workspace)), log_(workspace_ / "colmap.log") {
    if (!find_executable(options_.binary)) {
      throw Error("COLMAP not found (install it with `bash scripts/setup.sh`)", options_.binary);
    }
  }

  void step(const std::string& command, std::vector<std::string> args) {
    log_verbose("colmap " + command);
    {
      std::ofstream log(log_, std::ios::app);
      log << "\n=== colmap " << command << " ===\n";
    }
    args.insert(args.begin(), {options_.binary, command});
    // Qt must not look for a display: COLMAP links it even for the command-line tools.
    const ProcessResult result = run_process(args, log_, {{"QT_QPA_PLATFORM", "offscreen"}});
    if (!result.started) throw Error("cannot run COLMAP", options_.binary);
    if (result.exit_code != 0) {
      throw Error("colmap " + command + " failed with exit code " +
                      std::to_string(result.exit_code) + "; its log ends:\n" +
                      tail_of_file(log_, 8),
                  log_.string());
    }
  }

  const std::filesystem::path& log() const { return log_; }

 private:
  const ColmapOptions& options_;
  std::filesystem::path workspace_;
  std::filesystem::path log_;
};

}  // namespace

SfmResult run_colmap(const std::filesystem::path& image_folder,
                     const std::vector<std::string>& image_names,
                     const std::filesystem::path& workspace, const ColmapOptions& options) {
  options.check();
  if (image_names.size() < 2) throw Error("COLMAP needs at least 2 images", image_folder.string());
  std::filesystem::create_directories(workspace);
  const auto database = workspace / "database.db";
  const auto sparse = workspace / "sparse";
  const auto list = workspace / "image_list.txt";
  // A re-run starts over: COLMAP would otherwise add to the old database and models.
  std::filesystem::remove(database);
  std::filesystem::remove_all(sparse);
  std::filesystem::create_directories(sparse);
  {
    std::ofstream out(list);
    for (const auto& name : image_names) out << name << "\n";
    if (!out) throw Error("cannot write the image list", list.string());
  }
  ColmapSession colmap(options, workspace);
  const std::string threads = std::to_string(options.threads);
  colmap.step("feature_extractor",
              {"--database_path", database.string(), "--image_path", image_folder.string(),
               "--image_list_path", list.string(), "--ImageReader.single_camera", "1",
               "--ImageReader.camera_model", options.camera_model, "--SiftExtraction.use_gpu", "0",
               "--SiftExtraction.num_threads", threads, "--SiftExtraction.max_image_size",
               std::to_string(options.max_image_size), "--SiftExtraction.max_num_features",
               std::to_string(options.max_features)});
  const bool exhaustive =
      options.matcher == ColmapMatcher::kExhaustive ||
      (options.matcher == ColmapMatcher::kAuto &&
       static_cast<int>(image_names.size()) <= options.exhaustive_up_to);
  if (exhaustive) {
    colmap.step("exhaustive_matcher", {"--database_path", database.string(),
                                       "--SiftMatching.use_gpu", "0", "--SiftMatching.num_threads",
                                       threads});
  } else {
    colmap.step("sequential_matcher", {"--database_path", database.string(),
                                       "--SiftMatching.use_gpu", "0", "--SiftMatching.num_threads",
                                       threads, "--SequentialMatching.overlap", "10"});
  }
  colmap.step("mapper", {"--database_path", database.string(), "--image_path",
                         image_folder.string(), "--output_path", sparse.string(),
                         "--Mapper.num_threads", threads});

  SfmResult result;
  result.total = static_cast<int>(image_names.size());
  for (const auto& entry : std::filesystem::directory_iterator(sparse)) {
    if (!entry.is_directory()) continue;
    ColmapModel model = read_colmap_model(entry.path());
    if (static_cast<int>(model.images.size()) > result.registered) {
      result.registered = static_cast<int>(model.images.size());
      result.model = std::move(model);
      result.model_folder = entry.path();
    }
  }
  if (result.registered == 0) {
    throw Error("COLMAP registered no images (too little texture or overlap between the photos?)",
                colmap.log().string());
  }
  return result;
}

}  // namespace hs
