#include "handsplatter/server/store.h"

#include <algorithm>
#include <chrono>
#include <ctime>

#include "handsplatter/core/error.h"
#include "handsplatter/server/credentials.h"

namespace hs::server {

namespace {

constexpr std::string_view kVisitColumns =
    "id, patient_id, date, side, pose, note, status, error, queued_at, started_at, finished_at, process_group";

std::optional<std::int64_t> optional_integer(const Statement& s, int column) {
  if (s.is_null(column)) return std::nullopt;
  return s.integer(column);
}

Visit read_visit(const Statement& s) {
  Visit v;
  v.id = s.integer(0);
  v.patient_id = s.integer(1);
  v.date = s.text(2);
  v.side = s.text(3);
  v.pose = s.text(4);
  v.note = s.text(5);
  v.status = s.text(6);
  v.error = s.text(7);
  v.queued_at = s.integer(8);
  v.started_at = optional_integer(s, 9);
  v.finished_at = optional_integer(s, 10);
  v.process_group = optional_integer(s, 11);
  return v;
}

std::vector<Visit> read_visits(Statement& s) {
  std::vector<Visit> out;
  while (s.step()) out.push_back(read_visit(s));
  return out;
}

}  // namespace

Store::Store(const std::filesystem::path& data_dir) : db_(data_dir / "handsplatter.db") {}

std::int64_t Store::now() {
  return std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

namespace {

std::string formatted_now(const char* format, bool utc) {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  if (utc) {
    gmtime_r(&t, &tm);
  } else {
    localtime_r(&t, &tm);
  }
  char buffer[32];
  std::strftime(buffer, sizeof buffer, format, &tm);
  return buffer;
}

}  // namespace

std::string Store::now_text() { return formatted_now("%Y-%m-%dT%H:%M:%SZ", true); }
std::string Store::today() { return formatted_now("%Y-%m-%d", false); }

std::int64_t Store::add_user(const std::string& name, const std::string& password, bool admin) {
  if (name.empty() || name.size() > 64) throw Error("a user name needs 1 to 64 characters", "user name");
  if (!acceptable_password(password)) throw Error("a password needs 10 to 1024 characters", "password");
  const std::string hash = hash_password(password);
  std::lock_guard lock(mutex_);
  Statement exists = db_.prepare("SELECT 1 FROM users WHERE name = ?");
  if (exists.bind(1, name).step()) throw Error("the user already exists", name);
  db_.prepare("INSERT INTO users(name, password_hash, is_admin, created_at) VALUES (?, ?, ?, ?)")
      .bind(1, name)
      .bind(2, hash)
      .bind(3, std::int64_t{admin})
      .bind(4, now_text())
      .run();
  return db_.last_insert_id();
}

std::optional<User> Store::login(const std::string& name, const std::string& password) {
  // A made-up hash for unknown names, so that the answer takes as long either way.
  static const std::string decoy = hash_password("not anybody's password");
  std::optional<User> user;
  std::string hash = decoy;
  {
    std::lock_guard lock(mutex_);
    Statement s = db_.prepare("SELECT id, name, is_admin, password_hash FROM users WHERE name = ?");
    if (s.bind(1, name).step()) {
      user = User{s.integer(0), s.text(1), s.integer(2) != 0};
      hash = s.text(3);
    }
  }
  const bool ok = acceptable_password(password) ? verify_password(password, hash) : false;
  return ok ? user : std::nullopt;
}

std::vector<User> Store::users() {
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare("SELECT id, name, is_admin FROM users ORDER BY name");
  std::vector<User> out;
  while (s.step()) out.push_back(User{s.integer(0), s.text(1), s.integer(2) != 0});
  return out;
}

void Store::set_password(std::int64_t user_id, const std::string& password, const std::string& keep_token) {
  if (!acceptable_password(password)) throw Error("a password needs 10 to 1024 characters", "password");
  const std::string hash = hash_password(password);
  std::lock_guard lock(mutex_);
  db_.transaction([&] {
    db_.prepare("UPDATE users SET password_hash = ? WHERE id = ?").bind(1, hash).bind(2, user_id).run();
    db_.prepare("DELETE FROM sessions WHERE user_id = ? AND token_hash != ?")
        .bind(1, user_id)
        .bind(2, keep_token.empty() ? std::string() : token_digest(keep_token))
        .run();
  });
}

std::int64_t Store::user_count() {
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare("SELECT COUNT(*) FROM users");
  s.step();
  return s.integer(0);
}

std::string Store::start_session(std::int64_t user_id, std::int64_t ttl_s, std::string& csrf) {
  const std::string token = random_token();
  csrf = random_token();
  std::lock_guard lock(mutex_);
  db_.transaction([&] {
    db_.prepare("DELETE FROM sessions WHERE expires_at <= ?").bind(1, now()).run();
    db_.prepare("INSERT INTO sessions(token_hash, user_id, csrf, expires_at) VALUES (?, ?, ?, ?)")
        .bind(1, token_digest(token))
        .bind(2, user_id)
        .bind(3, csrf)
        .bind(4, now() + ttl_s)
        .run();
  });
  return token;
}

std::optional<Session> Store::session(const std::string& token) {
  if (token.size() != 64) return std::nullopt;
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare(
      "SELECT u.id, u.name, u.is_admin, s.csrf, s.expires_at FROM sessions s JOIN users u ON u.id = s.user_id "
      "WHERE s.token_hash = ? AND s.expires_at > ?");
  if (!s.bind(1, token_digest(token)).bind(2, now()).step()) return std::nullopt;
  return Session{User{s.integer(0), s.text(1), s.integer(2) != 0}, s.text(3), s.integer(4)};
}

void Store::end_session(const std::string& token) {
  std::lock_guard lock(mutex_);
  db_.prepare("DELETE FROM sessions WHERE token_hash = ?").bind(1, token_digest(token)).run();
}

std::int64_t Store::add_patient(const std::string& clinic_id, const std::string& name) {
  std::lock_guard lock(mutex_);
  Statement exists = db_.prepare("SELECT 1 FROM patients WHERE clinic_id = ?");
  if (exists.bind(1, clinic_id).step()) throw Error("a patient with this id already exists", clinic_id);
  db_.prepare("INSERT INTO patients(clinic_id, name, created_at) VALUES (?, ?, ?)")
      .bind(1, clinic_id)
      .bind(2, name)
      .bind(3, now_text())
      .run();
  return db_.last_insert_id();
}

std::optional<Patient> Store::patient(std::int64_t id) {
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare("SELECT id, clinic_id, name, created_at FROM patients WHERE id = ?");
  if (!s.bind(1, id).step()) return std::nullopt;
  return Patient{s.integer(0), s.text(1), s.text(2), s.text(3)};
}

std::vector<PatientSummary> Store::patient_summaries() {
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare(
      "SELECT p.id, p.clinic_id, p.name, p.created_at, COUNT(v.id), IFNULL(MAX(v.date), '') FROM patients p "
      "LEFT JOIN visits v ON v.patient_id = p.id GROUP BY p.id ORDER BY p.clinic_id");
  std::vector<PatientSummary> out;
  while (s.step()) out.push_back({Patient{s.integer(0), s.text(1), s.text(2), s.text(3)}, s.integer(4), s.text(5)});
  return out;
}

std::int64_t Store::add_visit(const NewVisit& visit, const std::vector<Upload>& uploads) {
  std::lock_guard lock(mutex_);
  std::int64_t id = 0;
  db_.transaction([&] {
    db_.prepare("INSERT INTO visits(patient_id, date, side, pose, note, status, queued_at) VALUES (?, ?, ?, ?, ?, 'queued', ?)")
        .bind(1, visit.patient_id)
        .bind(2, visit.date)
        .bind(3, visit.side)
        .bind(4, visit.pose)
        .bind(5, visit.note)
        .bind(6, now())
        .run();
    id = db_.last_insert_id();
    for (const Upload& u : uploads) {
      db_.prepare("INSERT INTO uploads(visit_id, stored_name, sha256, kind, bytes, client_name) VALUES (?, ?, ?, ?, ?, ?)")
          .bind(1, id)
          .bind(2, u.stored_name)
          .bind(3, u.sha256)
          .bind(4, u.kind)
          .bind(5, u.bytes)
          .bind(6, u.client_name)
          .run();
    }
  });
  return id;
}

std::optional<Visit> Store::visit(std::int64_t id) {
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare("SELECT " + std::string(kVisitColumns) + " FROM visits WHERE id = ?");
  if (!s.bind(1, id).step()) return std::nullopt;
  return read_visit(s);
}

std::vector<Visit> Store::visits(std::int64_t patient_id) {
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare("SELECT " + std::string(kVisitColumns) +
                            " FROM visits WHERE patient_id = ? ORDER BY date, id");
  s.bind(1, patient_id);
  return read_visits(s);
}

std::vector<Upload> Store::uploads(std::int64_t visit_id) {
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare(
      "SELECT stored_name, sha256, kind, bytes, client_name FROM uploads WHERE visit_id = ? ORDER BY id");
  s.bind(1, visit_id);
  std::vector<Upload> out;
  while (s.step()) out.push_back(Upload{s.text(0), s.text(1), s.text(2), s.integer(3), s.text(4)});
  return out;
}

std::vector<std::int64_t> Store::visit_ids() {
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare("SELECT id FROM visits");
  std::vector<std::int64_t> out;
  while (s.step()) out.push_back(s.integer(0));
  return out;
}

void Store::delete_visit(std::int64_t id) {
  std::lock_guard lock(mutex_);
  db_.prepare("DELETE FROM visits WHERE id = ?").bind(1, id).run();
}

bool Store::upload_in_use(const std::string& stored_name) {
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare("SELECT 1 FROM uploads WHERE stored_name = ? LIMIT 1");
  return s.bind(1, stored_name).step();
}

std::optional<Visit> Store::claim_next() {
  std::lock_guard lock(mutex_);
  std::optional<Visit> claimed;
  db_.transaction([&] {
    Statement s = db_.prepare("SELECT " + std::string(kVisitColumns) +
                              " FROM visits WHERE status = 'queued' ORDER BY queued_at, id LIMIT 1");
    if (!s.step()) return;
    claimed = read_visit(s);
    claimed->status = "running";
    claimed->started_at = now();
    db_.prepare("UPDATE visits SET status = 'running', started_at = ? WHERE id = ?")
        .bind(1, *claimed->started_at)
        .bind(2, claimed->id)
        .run();
  });
  return claimed;
}

void Store::set_process_group(std::int64_t visit_id, std::int64_t group) {
  std::lock_guard lock(mutex_);
  db_.prepare("UPDATE visits SET process_group = ? WHERE id = ?").bind(1, group).bind(2, visit_id).run();
}

void Store::finish(std::int64_t visit_id, const std::vector<VisitAngle>& angles) {
  std::lock_guard lock(mutex_);
  db_.transaction([&] {
    db_.prepare("DELETE FROM angles WHERE visit_id = ?").bind(1, visit_id).run();
    for (const VisitAngle& a : angles) {
      db_.prepare("INSERT INTO angles(visit_id, finger, joint, angle_deg, ci95_low, ci95_high, qc, why) "
                  "VALUES (?, ?, ?, ?, ?, ?, ?, ?)")
          .bind(1, visit_id)
          .bind(2, a.finger)
          .bind(3, a.joint)
          .bind(4, a.angle_deg)
          .bind(5, a.ci95_low)
          .bind(6, a.ci95_high)
          .bind(7, a.qc)
          .bind(8, a.why)
          .run();
    }
    db_.prepare("UPDATE visits SET status = 'done', error = '', finished_at = ?, process_group = NULL WHERE id = ?")
        .bind(1, now())
        .bind(2, visit_id)
        .run();
  });
}

void Store::fail(std::int64_t visit_id, const std::string& error) {
  std::lock_guard lock(mutex_);
  db_.prepare("UPDATE visits SET status = 'failed', error = ?, finished_at = ?, process_group = NULL WHERE id = ?")
      .bind(1, error)
      .bind(2, now())
      .bind(3, visit_id)
      .run();
}

std::vector<Visit> Store::requeue_running() {
  std::lock_guard lock(mutex_);
  std::vector<Visit> running;
  db_.transaction([&] {
    Statement s = db_.prepare("SELECT " + std::string(kVisitColumns) + " FROM visits WHERE status = 'running'");
    running = read_visits(s);
    db_.execute("UPDATE visits SET status = 'queued', started_at = NULL, process_group = NULL WHERE status = 'running'");
  });
  return running;
}

int Store::ahead_of(std::int64_t visit_id) {
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare(
      "SELECT COUNT(*) FROM visits v, visits me WHERE me.id = ? AND v.id != me.id AND "
      "(v.status = 'running' OR (v.status = 'queued' AND (v.queued_at < me.queued_at OR "
      "(v.queued_at = me.queued_at AND v.id < me.id))))");
  s.bind(1, visit_id).step();
  return static_cast<int>(s.integer(0));
}

std::optional<double> Store::typical_seconds() {
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare(
      "SELECT finished_at - started_at FROM visits WHERE status = 'done' AND started_at IS NOT NULL "
      "ORDER BY finished_at DESC LIMIT 20");
  std::vector<double> seconds;
  while (s.step()) seconds.push_back(static_cast<double>(s.integer(0)));
  if (seconds.empty()) return std::nullopt;
  std::sort(seconds.begin(), seconds.end());
  return seconds[seconds.size() / 2];
}

std::vector<VisitAngle> Store::angles(std::int64_t visit_id) {
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare(
      "SELECT finger, joint, angle_deg, ci95_low, ci95_high, qc, why FROM angles WHERE visit_id = ? ORDER BY rowid");
  s.bind(1, visit_id);
  std::vector<VisitAngle> out;
  while (s.step()) {
    out.push_back(VisitAngle{s.text(0), s.text(1), s.optional_real(2), s.optional_real(3), s.optional_real(4),
                             s.text(5), s.text(6)});
  }
  return out;
}

void Store::audit(const std::string& user_name, const std::string& action, const std::string& object,
                  const std::string& detail) {
  std::lock_guard lock(mutex_);
  db_.prepare("INSERT INTO audit(at, user_name, action, object, detail) VALUES (?, ?, ?, ?, ?)")
      .bind(1, now_text())
      .bind(2, user_name)
      .bind(3, action)
      .bind(4, object)
      .bind(5, detail)
      .run();
}

std::vector<AuditEntry> Store::audit_log(int limit) {
  std::lock_guard lock(mutex_);
  Statement s = db_.prepare("SELECT at, user_name, action, object, detail FROM audit ORDER BY id DESC LIMIT ?");
  s.bind(1, std::int64_t{limit});
  std::vector<AuditEntry> out;
  while (s.step()) out.push_back(AuditEntry{s.text(0), s.text(1), s.text(2), s.text(3), s.text(4)});
  return out;
}

void Store::backup_to(const std::filesystem::path& target) {
  std::lock_guard lock(mutex_);
  db_.backup_to(target);
}

}  // namespace hs::server
