// The web application of `handsplatter serve`: every route, behind the login but the login page
// itself and the two static files. One entry point, handle(), takes a request that the HTTP
// library (cpp-httplib) has already parsed, multipart bodies included, so that the routes can be
// driven without a socket (the tests and the libFuzzer target do) exactly as the server drives
// them.
//
// Rules every route keeps (docs/SECURITY.md): a signed-in session (an HttpOnly, SameSite=Strict
// cookie, Secure under TLS; the database keeps only the token's digest) or 303 to /login (401
// for data: JSON, CSV, the report); a CSRF token, bound to the session, on every POST, and an
// Origin, when the browser sends one, that is this server; every value from the request checked
// and bound into SQL, never spliced; every text escaped into HTML; bad input a 4xx page or JSON
// error naming the field, never a 500 with a trace; every view, change and deletion audited.
#pragma once

#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <map>
#include <mutex>
#include <string>

#include "handsplatter/server/queue.h"
#include "handsplatter/server/store.h"
#include "handsplatter/server/uploads.h"

namespace httplib {
struct Request;
struct Response;
}  // namespace httplib

namespace hs::server {

struct AppOptions {
  std::filesystem::path data_dir;
  std::int64_t session_seconds = 8 * 3600;  // a clinic day; then sign in again
  bool secure_cookies = false;              // set under TLS
  UploadLimits uploads;
  int login_failures = 5;      // this many wrong passwords from one address or for one name ...
  int login_window_s = 15 * 60;  // ... within this many seconds: 429 until the window has passed
};

class App {
 public:
  // `queue` may be null (a server that only shows records, and the fuzzer): visits then wait.
  App(Store& store, MeasureQueue* queue, AppOptions options);

  void handle(const httplib::Request& request, httplib::Response& response);

  struct Context;  // one request's: its session, its answer

 private:
  void route(Context& c);
  void login_page(Context& c, const std::string& message, int status);
  void login(Context& c);
  void logout(Context& c);
  void patients_page(Context& c);
  void add_patient(Context& c);
  void patient_page(Context& c, std::int64_t id);
  void add_visit(Context& c, std::int64_t patient_id);
  void visit_page(Context& c, std::int64_t id);
  void visit_status(Context& c, std::int64_t id);
  void visit_report(Context& c, std::int64_t id);
  void delete_visit(Context& c, std::int64_t id);
  void history_csv(Context& c, std::int64_t patient_id);
  void study_csv(Context& c);
  void users_page(Context& c, const std::string& message);
  void add_user(Context& c);
  void account_page(Context& c, const std::string& message, int status);
  void change_password(Context& c);
  void reset_password(Context& c);
  void audit_page(Context& c);
  // Whether a sign-in may be tried (and counts it as failed until attempt_succeeded).
  bool take_attempt(const std::string& address, const std::string& name);
  void attempt_succeeded(const std::string& address, const std::string& name);

  Store& store_;
  MeasureQueue* queue_;
  AppOptions options_;
  std::mutex failures_mutex_;
  std::map<std::string, std::deque<std::chrono::steady_clock::time_point>> failures_;
};

}  // namespace hs::server
