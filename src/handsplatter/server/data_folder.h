// The server's data folder, the one place a clinic's records live (copy it, and everything is
// copied):
//
//   handsplatter.db          the database (server/database.h), with its WAL files beside it
//   uploads/<sha256>.<ext>   every uploaded file, once, whatever visits share it
//   visits/<id>/photos/      hard links to the visit's uploads: what `measure` reads
//   visits/<id>/work/        the measure workspace (report.html, angles.csv, result.json)
//   visits/<id>/measure.log  what the measurement printed
#pragma once

#include <cstdint>
#include <filesystem>

#include "handsplatter/server/store.h"

namespace hs::server {

std::filesystem::path uploads_folder(const std::filesystem::path& data_dir);
std::filesystem::path visit_folder(const std::filesystem::path& data_dir, std::int64_t visit_id);
std::filesystem::path visit_inputs(const std::filesystem::path& data_dir, std::int64_t visit_id);
std::filesystem::path visit_workspace(const std::filesystem::path& data_dir, std::int64_t visit_id);
std::filesystem::path visit_log(const std::filesystem::path& data_dir, std::int64_t visit_id);

// At start, before any request: what a killed server left half done goes. An upload written
// but never committed to the database (its request did not finish: the user was not told it
// was kept), a temporary file, the folder of a visit whose deletion was cut short. Nothing the
// database refers to is touched. Returns how many files and folders went.
int tidy_data_folder(Store& store, const std::filesystem::path& data_dir);

// A copy of a live data folder into `target` (which must not exist): the database through
// SQLite's online backup API (consistent even while the server writes), then the uploads and
// the visits' folders. hs::Error naming the folder when it exists or cannot be written.
void backup_data_folder(const std::filesystem::path& data_dir, const std::filesystem::path& target);

}  // namespace hs::server
