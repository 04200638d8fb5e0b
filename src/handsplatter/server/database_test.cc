// The database against SQLite itself (its own C API opens what we wrote): migrations from an
// older schema keep the data, a newer schema or a damaged file is refused, a failed transaction
// leaves nothing, the backup is a database with the same rows; the store's records round-trip.
#include "handsplatter/server/database.h"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <fstream>

#include "handsplatter/core/error.h"
#include "handsplatter/server/data_folder.h"
#include "handsplatter/server/store.h"

namespace hs::server {
namespace {

namespace fs = std::filesystem;

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("hs_server_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Runs SQL through SQLite's own API, not ours.
void raw_sql(const fs::path& db, const std::string& sql) {
  sqlite3* handle = nullptr;
  ASSERT_EQ(sqlite3_open(db.c_str(), &handle), SQLITE_OK);
  char* message = nullptr;
  const int code = sqlite3_exec(handle, sql.c_str(), nullptr, nullptr, &message);
  const std::string text = message != nullptr ? message : "";
  sqlite3_free(message);
  sqlite3_close(handle);
  ASSERT_EQ(code, SQLITE_OK) << text;
}

std::int64_t raw_count(const fs::path& db, const std::string& table) {
  sqlite3* handle = nullptr;
  sqlite3_open(db.c_str(), &handle);
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(handle, ("SELECT COUNT(*) FROM " + table).c_str(), -1, &stmt, nullptr);
  std::int64_t n = -1;
  if (sqlite3_step(stmt) == SQLITE_ROW) n = sqlite3_column_int64(stmt, 0);
  sqlite3_finalize(stmt);
  sqlite3_close(handle);
  return n;
}

TEST(Database, MigratesAVersionOneDatabaseKeepingItsRows) {
  const fs::path dir = fresh_dir("migrate");
  const fs::path db = dir / "handsplatter.db";
  raw_sql(db, std::string(Database::migrations()[0]) + "PRAGMA user_version = 1;"
              "INSERT INTO patients(clinic_id, name, created_at) VALUES ('P1', 'Ann', 'then');");
  Database d(db);
  EXPECT_EQ(d.schema_version(), static_cast<int>(Database::migrations().size()));
  Statement s = d.prepare("SELECT name FROM patients WHERE clinic_id = ?");
  ASSERT_TRUE(s.bind(1, "P1").step());
  EXPECT_EQ(s.text(0), "Ann");
  // Version 2's indexes exist.
  Statement index = d.prepare("SELECT COUNT(*) FROM sqlite_master WHERE type = 'index' AND name = 'visits_by_patient'");
  index.step();
  EXPECT_EQ(index.integer(0), 1);
}

TEST(Database, OpensInWalWithForeignKeysOn) {
  const fs::path dir = fresh_dir("pragmas");
  Database d(dir / "x.db");
  Statement mode = d.prepare("PRAGMA journal_mode");
  mode.step();
  EXPECT_EQ(mode.text(0), "wal");
  Statement keys = d.prepare("PRAGMA foreign_keys");
  keys.step();
  EXPECT_EQ(keys.integer(0), 1);
  EXPECT_THROW(d.prepare("INSERT INTO visits(patient_id, date, side, pose, status, queued_at) VALUES (99, 'd', 'left', 'rest', 'queued', 0)").run(),
               Error);
}

TEST(Database, RefusesANewerSchemaAndADamagedFile) {
  const fs::path dir = fresh_dir("refuse");
  raw_sql(dir / "newer.db", "CREATE TABLE t(x); PRAGMA user_version = 99;");
  try {
    Database d(dir / "newer.db");
    FAIL() << "a newer schema was opened";
  } catch (const Error& e) {
    EXPECT_NE(e.what_part().find("newer than this build knows"), std::string::npos) << e.what();
    EXPECT_EQ(e.where(), (dir / "newer.db").string());
  }
  EXPECT_EQ(raw_count(dir / "newer.db", "t"), 0);  // untouched
  std::ofstream(dir / "junk.db") << "this is not a database, but it is long enough to look like a header......";
  EXPECT_THROW(Database(dir / "junk.db"), Error);
}

TEST(Database, AFailedTransactionLeavesNothing) {
  const fs::path dir = fresh_dir("rollback");
  Database d(dir / "x.db");
  EXPECT_THROW(d.transaction([&] {
    d.prepare("INSERT INTO patients(clinic_id, created_at) VALUES ('A', 'now')").run();
    d.prepare("INSERT INTO patients(clinic_id, created_at) VALUES ('A', 'now')").run();  // not unique
  }),
               Error);
  Statement s = d.prepare("SELECT COUNT(*) FROM patients");
  s.step();
  EXPECT_EQ(s.integer(0), 0);
}

TEST(Database, TextIsBoundNeverSpliced) {
  const fs::path dir = fresh_dir("inject");
  Store store(dir);
  const std::string evil = "x'); DROP TABLE patients; --";
  const auto id = store.add_patient("P-1", evil);
  EXPECT_EQ(store.patient(id)->name, evil);
  EXPECT_EQ(raw_count(dir / "handsplatter.db", "patients"), 1);
}

TEST(Store, UsersSessionsAndTheQueue) {
  const fs::path dir = fresh_dir("store");
  Store store(dir);
  EXPECT_THROW(store.add_user("ann", "short", true), Error);
  const auto ann = store.add_user("ann", "a long enough password", true);
  EXPECT_THROW(store.add_user("ann", "another long password", false), Error);
  EXPECT_FALSE(store.login("ann", "a wrong password!"));
  EXPECT_FALSE(store.login("nobody", "a long enough password"));
  ASSERT_TRUE(store.login("ann", "a long enough password"));
  std::string csrf;
  const std::string token = store.start_session(ann, 3600, csrf);
  ASSERT_TRUE(store.session(token));
  EXPECT_EQ(store.session(token)->csrf, csrf);
  // The database keeps only the token's digest.
  EXPECT_EQ(raw_count(dir / "handsplatter.db", "sessions WHERE token_hash = '" + token + "'"), 0);
  store.end_session(token);
  EXPECT_FALSE(store.session(token));
  const std::string expired = store.start_session(ann, -1, csrf);
  EXPECT_FALSE(store.session(expired));

  const auto patient = store.add_patient("P-2", "");
  const auto first = store.add_visit({patient, "2026-01-02", "left", "rest", ""}, {{"a.png", "aa", "image", 1, "a.png"}});
  const auto second = store.add_visit({patient, "2026-02-02", "left", "rest", ""}, {});
  EXPECT_EQ(store.ahead_of(second), 1);
  const auto claimed = store.claim_next();
  ASSERT_TRUE(claimed);
  EXPECT_EQ(claimed->id, first);
  EXPECT_EQ(store.visit(first)->status, "running");
  store.set_process_group(first, 4242);
  const auto interrupted = store.requeue_running();
  ASSERT_EQ(interrupted.size(), 1u);
  EXPECT_EQ(interrupted[0].process_group, 4242);
  EXPECT_EQ(store.visit(first)->status, "queued");
  store.claim_next();
  store.finish(first, {{"index", "PIP", 45.0, 40.0, 50.0, "ok", ""}});
  EXPECT_EQ(store.visit(first)->status, "done");
  ASSERT_EQ(store.angles(first).size(), 1u);
  EXPECT_EQ(store.angles(first)[0].angle_deg, 45.0);
  // The list page's one query says what the visits themselves say.
  store.add_patient("P-0", "");
  const auto summaries = store.patient_summaries();
  ASSERT_EQ(summaries.size(), 2u);
  EXPECT_EQ(summaries[0].patient.clinic_id, "P-0");
  EXPECT_EQ(summaries[0].visits, 0);
  EXPECT_EQ(summaries[0].last_date, "");
  EXPECT_EQ(summaries[1].visits, static_cast<std::int64_t>(store.visits(patient).size()));
  EXPECT_EQ(summaries[1].last_date, store.visits(patient).back().date);
  EXPECT_TRUE(store.upload_in_use("a.png"));
  store.delete_visit(first);
  EXPECT_FALSE(store.upload_in_use("a.png"));
  EXPECT_TRUE(store.angles(first).empty());  // cascaded
}

TEST(DataFolder, BackupIsAConsistentCopyAndTidyingKeepsWhatTheDatabaseHas) {
  const fs::path dir = fresh_dir("backup");
  {
    Store store(dir);
    const auto p = store.add_patient("P-3", "Bo");
    fs::create_directories(uploads_folder(dir));
    std::ofstream(uploads_folder(dir) / "kept.png") << "kept";
    std::ofstream(uploads_folder(dir) / "orphan.png") << "never committed";
    std::ofstream(uploads_folder(dir) / ".kept.tmp123") << "half written";
    const auto v = store.add_visit({p, "2026-03-04", "right", "extension", ""}, {{"kept.png", "k", "image", 4, "k.png"}});
    fs::create_directories(visit_folder(dir, v));
    fs::create_directories(visit_folder(dir, v + 100));  // a deletion cut short
    EXPECT_EQ(tidy_data_folder(store, dir), 3);
    EXPECT_TRUE(fs::exists(uploads_folder(dir) / "kept.png"));
    EXPECT_TRUE(fs::exists(visit_folder(dir, v)));
    EXPECT_FALSE(fs::exists(visit_folder(dir, v + 100)));
    // While the store is open (as in a running server).
    backup_data_folder(dir, dir / "copy");
  }
  EXPECT_EQ(raw_count(dir / "copy" / "handsplatter.db", "patients"), 1);
  EXPECT_EQ(raw_count(dir / "copy" / "handsplatter.db", "visits"), 1);
  EXPECT_TRUE(fs::exists(dir / "copy" / "uploads" / "kept.png"));
  EXPECT_THROW(backup_data_folder(dir, dir / "copy"), Error);  // never over an existing folder
  EXPECT_THROW(backup_data_folder(dir / "uploads", dir / "copy2"), Error);
}

}  // namespace
}  // namespace hs::server
