#include "handsplatter/server/data_folder.h"

#include <set>

#include "handsplatter/core/error.h"

namespace hs::server {

std::filesystem::path uploads_folder(const std::filesystem::path& data_dir) { return data_dir / "uploads"; }
std::filesystem::path visit_folder(const std::filesystem::path& data_dir, std::int64_t visit_id) {
  return data_dir / "visits" / std::to_string(visit_id);
}
std::filesystem::path visit_inputs(const std::filesystem::path& data_dir, std::int64_t visit_id) {
  return visit_folder(data_dir, visit_id) / "photos";
}
std::filesystem::path visit_workspace(const std::filesystem::path& data_dir, std::int64_t visit_id) {
  return visit_folder(data_dir, visit_id) / "work";
}
std::filesystem::path visit_log(const std::filesystem::path& data_dir, std::int64_t visit_id) {
  return visit_folder(data_dir, visit_id) / "measure.log";
}

int tidy_data_folder(Store& store, const std::filesystem::path& data_dir) {
  int removed = 0;
  std::error_code ec;
  std::set<std::string> kept_visits;
  std::set<std::string> kept_files;
  for (const std::int64_t id : store.visit_ids()) {
    kept_visits.insert(std::to_string(id));
    for (const Upload& u : store.uploads(id)) kept_files.insert(u.stored_name);
  }
  if (std::filesystem::is_directory(uploads_folder(data_dir))) {
    for (const auto& entry : std::filesystem::directory_iterator(uploads_folder(data_dir))) {
      if (!kept_files.contains(entry.path().filename().string())) removed += std::filesystem::remove(entry.path(), ec);
    }
  }
  if (std::filesystem::is_directory(data_dir / "visits")) {
    for (const auto& entry : std::filesystem::directory_iterator(data_dir / "visits")) {
      if (!kept_visits.contains(entry.path().filename().string())) {
        removed += std::filesystem::remove_all(entry.path(), ec) > 0;
      }
    }
  }
  return removed;
}

void backup_data_folder(const std::filesystem::path& data_dir, const std::filesystem::path& target) {
  if (!std::filesystem::exists(data_dir / "handsplatter.db")) {
    throw Error("not a HandSplatter data folder (no handsplatter.db)", data_dir.string());
  }
  if (std::filesystem::exists(target)) throw Error("the backup folder already exists", target.string());
  std::filesystem::create_directories(target);
  {
    Store store(data_dir);
    store.backup_to(target / "handsplatter.db");
  }
  // Files are written once under their final names and never changed; the temporary ones
  // (a leading dot) are left behind.
  const auto copy_options = std::filesystem::copy_options::recursive | std::filesystem::copy_options::skip_existing;
  for (const char* folder : {"uploads", "visits"}) {
    if (!std::filesystem::exists(data_dir / folder)) continue;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(data_dir / folder)) {
      const auto relative = std::filesystem::relative(entry.path(), data_dir);
      if (entry.path().filename().string().starts_with(".")) continue;
      if (entry.is_directory()) {
        std::filesystem::create_directories(target / relative);
      } else if (entry.is_regular_file()) {
        std::filesystem::create_directories((target / relative).parent_path());
        std::filesystem::copy(entry.path(), target / relative, copy_options);
      }
    }
  }
}

}  // namespace hs::server
