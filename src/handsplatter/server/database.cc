#include "handsplatter/server/database.h"

#include <sqlite3.h>

#include <utility>

#include "handsplatter/core/error.h"

namespace hs::server {

namespace {

// Version 1: the clinic's records. Users own nothing: patients are the clinic's, and who did
// what is in the audit log, which keeps the user's name as text so that it outlives the account.
constexpr std::string_view kSchemaV1 = R"sql(
CREATE TABLE users (
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  password_hash TEXT NOT NULL,
  is_admin INTEGER NOT NULL DEFAULT 0 CHECK (is_admin IN (0, 1)),
  created_at TEXT NOT NULL
);
CREATE TABLE sessions (
  token_hash TEXT PRIMARY KEY,
  user_id INTEGER NOT NULL REFERENCES users(id) ON DELETE CASCADE,
  csrf TEXT NOT NULL,
  expires_at INTEGER NOT NULL
);
CREATE TABLE patients (
  id INTEGER PRIMARY KEY,
  clinic_id TEXT NOT NULL UNIQUE,
  name TEXT NOT NULL DEFAULT '',
  created_at TEXT NOT NULL
);
CREATE TABLE visits (
  id INTEGER PRIMARY KEY,
  patient_id INTEGER NOT NULL REFERENCES patients(id) ON DELETE CASCADE,
  date TEXT NOT NULL,
  side TEXT NOT NULL CHECK (side IN ('left', 'right')),
  pose TEXT NOT NULL,
  note TEXT NOT NULL DEFAULT '',
  status TEXT NOT NULL CHECK (status IN ('queued', 'running', 'done', 'failed')),
  error TEXT NOT NULL DEFAULT '',
  queued_at INTEGER NOT NULL,
  started_at INTEGER,
  finished_at INTEGER,
  process_group INTEGER
);
CREATE TABLE uploads (
  id INTEGER PRIMARY KEY,
  visit_id INTEGER NOT NULL REFERENCES visits(id) ON DELETE CASCADE,
  stored_name TEXT NOT NULL,
  sha256 TEXT NOT NULL,
  kind TEXT NOT NULL CHECK (kind IN ('image', 'video')),
  bytes INTEGER NOT NULL,
  client_name TEXT NOT NULL DEFAULT '',
  UNIQUE (visit_id, stored_name)
);
CREATE TABLE angles (
  visit_id INTEGER NOT NULL REFERENCES visits(id) ON DELETE CASCADE,
  finger TEXT NOT NULL,
  joint TEXT NOT NULL,
  angle_deg REAL,
  ci95_low REAL,
  ci95_high REAL,
  qc TEXT NOT NULL,
  why TEXT NOT NULL DEFAULT '',
  PRIMARY KEY (visit_id, finger, joint)
);
CREATE TABLE audit (
  id INTEGER PRIMARY KEY,
  at TEXT NOT NULL,
  user_name TEXT NOT NULL,
  action TEXT NOT NULL,
  object TEXT NOT NULL,
  detail TEXT NOT NULL DEFAULT ''
);
)sql";

// Version 2: the lookups every page makes (a patient's visits by date, the queue's next job).
constexpr std::string_view kSchemaV2 = R"sql(
CREATE INDEX visits_by_patient ON visits(patient_id, date, id);
CREATE INDEX visits_by_status ON visits(status, queued_at, id);
CREATE INDEX sessions_by_expiry ON sessions(expires_at);
)sql";

}  // namespace

const std::vector<std::string_view>& Database::migrations() {
  static const std::vector<std::string_view> all = {kSchemaV1, kSchemaV2};
  return all;
}

Statement::Statement(const Database& db, sqlite3_stmt* stmt) : db_(&db), stmt_(stmt) {}
Statement::Statement(Statement&& other) noexcept
    : db_(other.db_), stmt_(std::exchange(other.stmt_, nullptr)) {}
Statement::~Statement() { sqlite3_finalize(stmt_); }

void Statement::check(int code) const {
  if (code != SQLITE_OK) db_->fail(code, sqlite3_sql(stmt_));
}

Statement& Statement::bind(int index, std::int64_t value) {
  check(sqlite3_bind_int64(stmt_, index, value));
  return *this;
}
Statement& Statement::bind(int index, double value) {
  check(sqlite3_bind_double(stmt_, index, value));
  return *this;
}
Statement& Statement::bind(int index, std::string_view text) {
  check(sqlite3_bind_text64(stmt_, index, text.data(), text.size(), SQLITE_TRANSIENT, SQLITE_UTF8));
  return *this;
}
Statement& Statement::bind(int index, std::nullopt_t) {
  check(sqlite3_bind_null(stmt_, index));
  return *this;
}
Statement& Statement::bind(int index, const std::optional<double>& value) {
  return value ? bind(index, *value) : bind(index, std::nullopt);
}
Statement& Statement::bind(int index, const std::optional<std::string>& value) {
  return value ? bind(index, std::string_view(*value)) : bind(index, std::nullopt);
}

bool Statement::step() {
  const int code = sqlite3_step(stmt_);
  if (code == SQLITE_ROW) return true;
  if (code == SQLITE_DONE) return false;
  db_->fail(code, sqlite3_sql(stmt_));
}
void Statement::run() {
  while (step()) {
  }
}

std::int64_t Statement::integer(int column) const { return sqlite3_column_int64(stmt_, column); }
double Statement::real(int column) const { return sqlite3_column_double(stmt_, column); }
std::string Statement::text(int column) const {
  const auto* bytes = sqlite3_column_text(stmt_, column);
  if (bytes == nullptr) return {};
  return std::string(reinterpret_cast<const char*>(bytes),
                     static_cast<std::size_t>(sqlite3_column_bytes(stmt_, column)));
}
bool Statement::is_null(int column) const { return sqlite3_column_type(stmt_, column) == SQLITE_NULL; }
std::optional<double> Statement::optional_real(int column) const {
  if (is_null(column)) return std::nullopt;
  return real(column);
}

Database::Database(const std::filesystem::path& path) : path_(path) {
  const int code = sqlite3_open_v2(path.c_str(), &db_,
                                   SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                                   nullptr);
  if (code != SQLITE_OK) {
    const std::string message = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(code);
    sqlite3_close(db_);
    db_ = nullptr;
    throw Error("cannot open the database (" + message + ")", path.string());
  }
  try {
    sqlite3_busy_timeout(db_, 5000);
    sqlite3_extended_result_codes(db_, 1);
    execute("PRAGMA journal_mode = WAL; PRAGMA synchronous = FULL; PRAGMA foreign_keys = ON;");
    Statement check = prepare("PRAGMA quick_check");
    if (!check.step() || check.text(0) != "ok") {
      throw Error("the database is damaged (SQLite's quick_check: " + check.text(0) + ")", path.string());
    }
    migrate();
  } catch (...) {
    sqlite3_close(db_);
    throw;
  }
}

Database::~Database() { sqlite3_close(db_); }

void Database::fail(int code, std::string_view doing) const {
  std::string message = sqlite3_errmsg(db_);
  if (message.empty()) message = sqlite3_errstr(code);
  std::string where = path_.string();
  if (!doing.empty()) {
    const std::string_view first_line = doing.substr(0, doing.find('\n'));
    where += " (" + std::string(first_line.substr(0, 80)) + ")";
  }
  throw Error("database: " + message, where);
}

Statement Database::prepare(std::string_view sql) const {
  sqlite3_stmt* stmt = nullptr;
  const int code = sqlite3_prepare_v3(db_, sql.data(), static_cast<int>(sql.size()),
                                      SQLITE_PREPARE_PERSISTENT, &stmt, nullptr);
  if (code != SQLITE_OK) fail(code, sql);
  return Statement(*this, stmt);
}

void Database::execute(std::string_view sql) const {
  const std::string text(sql);
  char* message = nullptr;
  const int code = sqlite3_exec(db_, text.c_str(), nullptr, nullptr, &message);
  if (code != SQLITE_OK) {
    const std::string what = message != nullptr ? message : sqlite3_errstr(code);
    sqlite3_free(message);
    throw Error("database: " + what, path_.string());
  }
}

void Database::transaction(const std::function<void()>& body) const {
  execute("BEGIN IMMEDIATE");
  try {
    body();
    execute("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
    throw;
  }
}

std::int64_t Database::last_insert_id() const { return sqlite3_last_insert_rowid(db_); }
int Database::changes() const { return sqlite3_changes(db_); }

int Database::schema_version() const {
  Statement s = prepare("PRAGMA user_version");
  s.step();
  return static_cast<int>(s.integer(0));
}

void Database::migrate() {
  const int known = static_cast<int>(migrations().size());
  const int version = schema_version();
  if (version > known) {
    throw Error("the database's schema is version " + std::to_string(version) + ", newer than this build knows (" +
                    std::to_string(known) + "): use the HandSplatter that wrote it",
                path_.string());
  }
  for (int v = version; v < known; ++v) {
    transaction([&] {
      execute(migrations()[static_cast<std::size_t>(v)]);
      execute("PRAGMA user_version = " + std::to_string(v + 1));
    });
  }
}

void Database::backup_to(const std::filesystem::path& target) const {
  const std::filesystem::path tmp = target.string() + ".partial";
  std::filesystem::remove(tmp);
  sqlite3* out = nullptr;
  int code = sqlite3_open(tmp.c_str(), &out);
  if (code == SQLITE_OK) {
    sqlite3_backup* backup = sqlite3_backup_init(out, "main", db_, "main");
    if (backup == nullptr) {
      code = sqlite3_errcode(out);
    } else {
      sqlite3_backup_step(backup, -1);
      code = sqlite3_backup_finish(backup);
    }
  }
  const std::string message = out != nullptr ? sqlite3_errmsg(out) : sqlite3_errstr(code);
  sqlite3_close(out);
  if (code != SQLITE_OK) {
    std::filesystem::remove(tmp);
    throw Error("backup failed (" + message + ")", target.string());
  }
  std::filesystem::rename(tmp, target);
}

}  // namespace hs::server
