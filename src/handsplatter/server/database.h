// The server's SQLite database: one connection, opened in WAL mode with foreign keys on, its
// schema brought up to date by numbered migrations (PRAGMA user_version), and statements that
// are always prepared with their values bound, never spliced into SQL text.
//
//   Database db(path);                   // opens, migrates
//   db.transaction([&] {
//     Statement s = db.prepare("INSERT INTO patients(clinic_id) VALUES (?)");
//     s.bind(1, id).run();
//   });
//
// A failing call is an hs::Error naming the database file and SQLite's message. Not thread-safe:
// the owner (server/store.h) serialises every use behind its own mutex.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace hs::server {

class Database;

class Statement {
 public:
  Statement(Statement&& other) noexcept;
  Statement& operator=(Statement&&) = delete;
  Statement(const Statement&) = delete;
  ~Statement();

  // Parameters are numbered from 1, as in SQL's `?`.
  Statement& bind(int index, std::int64_t value);
  Statement& bind(int index, double value);
  Statement& bind(int index, std::string_view text);
  Statement& bind(int index, const char* text) { return bind(index, std::string_view(text)); }
  Statement& bind(int index, const std::string& text) { return bind(index, std::string_view(text)); }
  Statement& bind(int index, std::nullopt_t);
  Statement& bind(int index, const std::optional<double>& value);
  Statement& bind(int index, const std::optional<std::string>& value);

  // The next row: true while there is one. run(): to the end, for statements without rows.
  bool step();
  void run();

  // Columns of the current row, numbered from 0.
  std::int64_t integer(int column) const;
  double real(int column) const;
  std::string text(int column) const;                   // "" for NULL
  std::optional<double> optional_real(int column) const;
  bool is_null(int column) const;

 private:
  friend class Database;
  Statement(const Database& db, sqlite3_stmt* stmt);
  void check(int code) const;
  const Database* db_;
  sqlite3_stmt* stmt_;
};

class Database {
 public:
  // Opens (creating when missing) and migrates. A database of a newer schema than this build
  // knows is refused, never written to.
  explicit Database(const std::filesystem::path& path);
  ~Database();
  Database(const Database&) = delete;
  Database& operator=(const Database&) = delete;

  Statement prepare(std::string_view sql) const;
  void execute(std::string_view sql) const;  // one or more statements without values
  // BEGIN IMMEDIATE ... COMMIT around `body`; ROLLBACK and rethrow when it throws.
  void transaction(const std::function<void()>& body) const;
  std::int64_t last_insert_id() const;
  int changes() const;
  int schema_version() const;
  // A consistent copy of the live database (SQLite's online backup API), written to a temporary
  // file beside `target` and renamed over it.
  void backup_to(const std::filesystem::path& target) const;
  const std::filesystem::path& path() const { return path_; }

  // The migrations in order; migration i brings the schema from version i to i + 1.
  static const std::vector<std::string_view>& migrations();

 private:
  friend class Statement;
  [[noreturn]] void fail(int code, std::string_view doing) const;
  void migrate();
  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
};

}  // namespace hs::server
