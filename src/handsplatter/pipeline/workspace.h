// The `measure` workspace: one folder per stage, each either complete or absent.
//
// A stage's key is a digest of everything its output depends on: its own parameters and the keys
// of the stages it reads. A stage whose folder holds a stamp with the same key is skipped, so
// changing a parameter re-runs only the stages it reaches. A stage is built in a hidden
// `.NAME.partial` folder and renamed into place with its stamp only when it succeeded: a crash
// leaves no folder that looks complete. A Workspace holds the folder's lock (.lock) while it
// lives: a second run on the same folder is refused with a clear error instead of the two
// overwriting each other's stages.
//
//   Workspace ws(out);
//   const std::string key = stage_key("masks", params, {landmarks_key});
//   if (!ws.is_current("masks", key)) {
//     auto dir = ws.begin("masks");   // fresh empty .masks.partial
//     ... write into dir ...
//     ws.commit("masks", key);        // renames to masks/ with masks/.stage.json
//   }
#pragma once

#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace hs {

class FileLock;

// A stable digest (hex) of a stage's name, parameters and upstream keys.
std::string stage_key(const std::string& stage, const nlohmann::json& parameters,
                      const std::vector<std::string>& upstream_keys);

// The digest of bytes in memory (e.g. a decoded photo's pixels).
std::string bytes_digest(const void* data, std::size_t size);

// The digest of files' names, sizes and contents (for the photos a run starts from).
std::string files_digest(const std::vector<std::filesystem::path>& files);

class Workspace {
 public:
  // Creates the folder when needed; hs::Error when it cannot, when it is a file, or when another
  // run holds its lock.
  explicit Workspace(std::filesystem::path root);
  ~Workspace();

  const std::filesystem::path& root() const { return root_; }
  std::filesystem::path stage_dir(const std::string& stage) const { return root_ / stage; }

  bool is_current(const std::string& stage, const std::string& key) const;
  // An empty folder to build the stage in (any earlier partial one is removed).
  std::filesystem::path begin(const std::string& stage);
  // Writes the stamp and puts the stage in place, replacing an older one.
  void commit(const std::string& stage, const std::string& key,
              const nlohmann::json& summary = nlohmann::json::object());
  // The summary stored by commit(); hs::Error when the stage is missing.
  nlohmann::json summary(const std::string& stage) const;

 private:
  std::filesystem::path root_;
  std::unique_ptr<FileLock> lock_;
};

}  // namespace hs
