// The clinic's records behind `handsplatter serve`: users and their sessions, patients, visits
// (each a measurement with its uploads, its place in the queue and, once measured, its angles)
// and the audit log, in one SQLite database (server/database.h) under the data folder. Every
// change is one transaction; every method is safe to call from any thread (one mutex
// serialises the connection). Text from a request reaches SQL only as a bound value.
//
// Who sees what: patients belong to the clinic, not to a user: every signed-in user sees and
// measures every patient, as with a paper chart in the clinic's cabinet; managing accounts and
// reading the audit log are for administrators (docs/SECURITY.md).
#pragma once

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "handsplatter/server/database.h"

namespace hs::server {

struct User {
  std::int64_t id = 0;
  std::string name;
  bool admin = false;
};

struct Session {
  User user;
  std::string csrf;
  std::int64_t expires_at = 0;  // Unix seconds
};

struct Patient {
  std::int64_t id = 0;
  std::string clinic_id;  // the clinic's own id for the patient (a chart number)
  std::string name;       // optional
  std::string created_at;
};

struct PatientSummary {
  Patient patient;
  std::int64_t visits = 0;
  std::string last_date;  // of the latest visit; empty without one
};

struct Visit {
  std::int64_t id = 0;
  std::int64_t patient_id = 0;
  std::string date;  // YYYY-MM-DD
  std::string side;  // left or right
  std::string pose;  // server/forms.h kPoses
  std::string note;
  std::string status;  // queued, running, done, failed
  std::string error;   // why it failed, in the measurement's words
  std::int64_t queued_at = 0;
  std::optional<std::int64_t> started_at, finished_at;
  std::optional<std::int64_t> process_group;  // of the running measurement
};

struct Upload {
  std::string stored_name;  // the server's name: sha256 and the kind's extension
  std::string sha256;
  std::string kind;  // image or video
  std::int64_t bytes = 0;
  std::string client_name;  // as the browser sent it: shown, never used as a path
};

struct VisitAngle {
  std::string finger, joint;
  std::optional<double> angle_deg, ci95_low, ci95_high;
  std::string qc, why;
};

struct AuditEntry {
  std::string at, user_name, action, object, detail;
};

struct NewVisit {
  std::int64_t patient_id = 0;
  std::string date, side, pose, note;
};

class Store {
 public:
  // Opens (creating) data_dir/handsplatter.db.
  explicit Store(const std::filesystem::path& data_dir);

  static std::int64_t now();  // Unix seconds
  static std::string now_text();  // UTC, ISO 8601
  static std::string today();     // the clinic's date (local time), YYYY-MM-DD

  // Users. add_user throws hs::Error when the name is taken, empty or the password too short.
  std::int64_t add_user(const std::string& name, const std::string& password, bool admin);
  std::optional<User> login(const std::string& name, const std::string& password);
  std::vector<User> users();
  // A new password; every session of the user ends but `keep_token`'s (the one that asked).
  void set_password(std::int64_t user_id, const std::string& password, const std::string& keep_token = {});
  std::int64_t user_count();

  // Sessions: the token goes to the browser, only its digest into the database.
  std::string start_session(std::int64_t user_id, std::int64_t ttl_s, std::string& csrf);
  std::optional<Session> session(const std::string& token);
  void end_session(const std::string& token);

  // Patients. add_patient throws hs::Error when the clinic id is taken.
  std::int64_t add_patient(const std::string& clinic_id, const std::string& name);
  std::optional<Patient> patient(std::int64_t id);
  // Every patient with their visit count and latest visit's date, in one query (the list page).
  std::vector<PatientSummary> patient_summaries();

  // Visits. add_visit records the visit, its uploads (already stored under their names) and
  // queues it, in one transaction.
  std::int64_t add_visit(const NewVisit& visit, const std::vector<Upload>& uploads);
  std::optional<Visit> visit(std::int64_t id);
  std::vector<Visit> visits(std::int64_t patient_id);  // by date, then id
  std::vector<Upload> uploads(std::int64_t visit_id);
  std::vector<std::int64_t> visit_ids();
  void delete_visit(std::int64_t id);
  // Whether any visit still has the stored file.
  bool upload_in_use(const std::string& stored_name);

  // The queue. claim_next: the oldest queued visit, now running. requeue_running: the visits a
  // stopped or killed server left running go back to the queue (returned as they were).
  std::optional<Visit> claim_next();
  void set_process_group(std::int64_t visit_id, std::int64_t group);
  void finish(std::int64_t visit_id, const std::vector<VisitAngle>& angles);
  void fail(std::int64_t visit_id, const std::string& error);
  std::vector<Visit> requeue_running();
  // Visits ahead of this one (queued before it, or running).
  int ahead_of(std::int64_t visit_id);
  // The median seconds a measurement took, over the last 20; nullopt before the first.
  std::optional<double> typical_seconds();

  std::vector<VisitAngle> angles(std::int64_t visit_id);

  void audit(const std::string& user_name, const std::string& action, const std::string& object,
             const std::string& detail = {});
  std::vector<AuditEntry> audit_log(int limit);

  void backup_to(const std::filesystem::path& target);

 private:
  std::mutex mutex_;
  Database db_;
};

}  // namespace hs::server
