#include "handsplatter/server/app.h"

#include <httplib.h>

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <nlohmann/json.hpp>
#include <set>

#include "handsplatter/core/assets.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/log.h"
#include "handsplatter/report/html.h"
#include "handsplatter/server/static_files.h"
#include "handsplatter/server/trend.h"

namespace hs::server {

namespace {

// A refusal the page or the JSON answer says in words; `field` names the form field.
struct HttpError {
  int status;
  std::string message;
  std::string field;
};

constexpr std::string_view kCookie = "hs_session";
const std::vector<std::string> kPoses = {"extension",   "composite fist", "hook fist", "tabletop", "straight fist",
                                         "claw",        "opposition",     "rest",      "other"};

std::string esc(std::string_view s) { return html_escape(s); }

// JSON text whatever bytes the values hold (a path or a tool's message need not be UTF-8).
std::string json_text(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

// Printable, well-formed UTF-8 (no overlongs, no surrogates, nothing past U+10FFFF): what the
// pages, the database and the CSV may hold. Line breaks and tabs only where `multiline`.
bool valid_utf8_text(std::string_view s, bool multiline) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if ((c < 0x20 && !(multiline && (c == '\n' || c == '\r' || c == '\t'))) || c == 0x7F) return false;
      ++i;
      continue;
    }
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xBF;  // the first continuation byte's range
    if (c >= 0xC2 && c <= 0xDF) {
      n = 1;
    } else if (c >= 0xE0 && c <= 0xEF) {
      n = 2;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      n = 3;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return false;
    }
    if (i + n >= s.size()) return false;
    for (std::size_t k = 1; k <= n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return false;
    }
    i += n + 1;
  }
  return true;
}

std::string form_value(const httplib::Request& r, const std::string& name) {
  if (r.has_param(name.c_str())) return r.get_param_value(name.c_str());
  if (r.has_file(name.c_str())) return r.get_file_value(name.c_str()).content;
  return {};
}

// A text field: trimmed, at most `max` bytes, printable UTF-8; required ones non-empty.
std::string text_field(const httplib::Request& r, const std::string& name, std::size_t max, bool required,
                       bool multiline = false) {
  const std::string value = trim(form_value(r, name));
  if (value.size() > max) throw HttpError{400, "at most " + std::to_string(max) + " characters", name};
  if (!valid_utf8_text(value, multiline)) throw HttpError{400, "holds characters that are not text", name};
  if (required && value.empty()) throw HttpError{400, "is required", name};
  return value;
}

bool valid_date(const std::string& s) {
  if (s.size() != 10 || s[4] != '-' || s[7] != '-') return false;
  for (int i : {0, 1, 2, 3, 5, 6, 8, 9}) {
    if (s[static_cast<std::size_t>(i)] < '0' || s[static_cast<std::size_t>(i)] > '9') return false;
  }
  std::tm tm{};
  tm.tm_year = std::stoi(s.substr(0, 4)) - 1900;
  tm.tm_mon = std::stoi(s.substr(5, 2)) - 1;
  tm.tm_mday = std::stoi(s.substr(8, 2));
  tm.tm_hour = 12;
  std::tm copy = tm;
  if (timegm(&copy) == -1) return false;
  return copy.tm_mday == tm.tm_mday && copy.tm_mon == tm.tm_mon && tm.tm_year >= 0 && tm.tm_year < 200;
}

bool valid_clinic_id(const std::string& s) {
  if (s.empty() || s.size() > 40) return false;
  return std::all_of(s.begin(), s.end(), [](char ch) {
    return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') || ch == '-' ||
           ch == '_' || ch == '.';
  });
}

std::optional<std::int64_t> parse_id(const std::string& s) {
  if (s.empty() || s.size() > 15 || !std::all_of(s.begin(), s.end(), [](char ch) { return ch >= '0' && ch <= '9'; })) {
    return std::nullopt;
  }
  return std::stoll(s);
}

std::string degrees(const std::optional<double>& v) {
  if (!v) return "&ndash;";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f&deg;", *v);
  return buffer;
}

std::string cookie_value(const httplib::Request& r, std::string_view name) {
  const std::string header = r.get_header_value("Cookie");
  std::size_t at = 0;
  while (at < header.size()) {
    const std::size_t end = std::min(header.find(';', at), header.size());
    const std::string part = trim(header.substr(at, end - at));
    if (part.size() > name.size() && part.compare(0, name.size(), name) == 0 && part[name.size()] == '=') {
      return part.substr(name.size() + 1);
    }
    at = end + 1;
  }
  return {};
}

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t at = 1;
  while (at <= path.size()) {
    const std::size_t end = std::min(path.find('/', at), path.size());
    if (end > at) parts.push_back(path.substr(at, end - at));
    at = end + 1;
  }
  return parts;
}

// The form field for a new password, with the rule the store enforces (acceptable_password).
std::string new_password_input() {
  return "<label>New password (at least 10 characters) <input name=\"password\" type=\"password\" required "
         "minlength=\"10\" autocomplete=\"new-password\"></label>";
}

std::string status_words(const Visit& v) {
  if (v.status == "done") return "measured";
  if (v.status == "failed") return "failed";
  if (v.status == "running") return "measuring";
  return "waiting";
}

}  // namespace

struct App::Context {
  const httplib::Request& req;
  httplib::Response& res;
  std::optional<Session> session;
  std::string token;
  bool data_route = false;  // answers JSON/CSV/files: a 401 instead of a redirect

  const User& user() const { return session->user; }
  std::string csrf_input() const {
    return "<input type=\"hidden\" name=\"csrf\" value=\"" + esc(session->csrf) + "\">";
  }
};

App::App(Store& store, MeasureQueue* queue, AppOptions options)
    : store_(store), queue_(queue), options_(std::move(options)) {}

namespace {

void security_headers(httplib::Response& res) {
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("X-Frame-Options", "DENY");
  res.set_header("Referrer-Policy", "no-referrer");
  res.set_header("Cache-Control", "no-store");
}

std::string page(const std::optional<Session>& session, const std::string& title, const std::string& body) {
  std::string nav;
  if (session) {
    nav = "<nav><a href=\"/\">Patients</a><a href=\"/account\">Account</a>";
    if (session->user.admin) nav += "<a href=\"/users\">Users</a><a href=\"/audit\">Audit log</a>";
    nav += "<form method=\"post\" action=\"/logout\" class=\"inline\"><input type=\"hidden\" name=\"csrf\" value=\"" +
           esc(session->csrf) + "\"><button type=\"submit\">Sign out " + esc(session->user.name) + "</button></form></nav>";
  }
  return "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
         "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
         "<title>" + esc(title) + " - HandSplatter</title><link rel=\"stylesheet\" href=\"/style.css\"><link rel=\"icon\" href=\"data:,\"></head>"
         "<body><header><a class=\"brand\" href=\"/\">HandSplatter</a>" + nav + "</header><main>" + body +
         "</main><script src=\"/app.js\"></script></body></html>\n";
}

void send_page(App::Context& c, int status, const std::string& title, const std::string& body) {
  c.res.status = status;
  c.res.set_header("Content-Security-Policy",
                   "default-src 'self'; img-src 'self' data:; script-src 'self'; style-src 'self'; "
                   "frame-ancestors 'none'; form-action 'self'; base-uri 'none'");
  c.res.set_content(page(c.session, title, body), "text/html; charset=utf-8");
}

void redirect(App::Context& c, const std::string& to) {
  c.res.status = 303;
  c.res.set_header("Location", to);
  c.res.set_content("", "text/plain");
}

}  // namespace

void App::handle(const httplib::Request& request, httplib::Response& response) {
  Context c{request, response, std::nullopt, {}, false};
  response.status = 200;
  security_headers(response);
  // A refusal in words: a JSON error for the data routes, a page for the others.
  auto refuse = [&](int status, const std::string& message, const std::string& after) {
    if (c.data_route) {
      response.status = status;
      response.set_content(json_text({{"error", message}}), "application/json");
    } else {
      send_page(c, status, "Not done", "<h1>Not done</h1><p class=\"error\">" + esc(message) + "</p>" + after);
    }
  };
  try {
    route(c);
  } catch (const HttpError& e) {
    refuse(e.status, e.field.empty() ? e.message : e.field + ": " + e.message, "<p><a href=\"/\">Back to the patients</a></p>");
  } catch (const Error& e) {
    // Input the libraries refused (an upload, a duplicate id): the user's to fix.
    refuse(400, e.what_part() + (e.where().empty() ? "" : " (" + e.where() + ")"), "");
  } catch (const std::exception& e) {
    log_warning(std::string("serve: ") + request.method + " " + request.path + ": " + e.what());
    response.status = 500;
    response.set_content(json_text({{"error", "the server could not answer; the log has the details"}}),
                         "application/json");
  }
}

void App::route(Context& c) {
  const std::string& method = c.req.method;
  const std::string& path = c.req.path;
  const bool get = method == "GET" || method == "HEAD";
  const bool post = method == "POST";
  if (get && path == "/style.css") {
    c.res.set_content(std::string(kStyleCss), "text/css; charset=utf-8");
    return;
  }
  if (get && path == "/app.js") {
    c.res.set_content(std::string(kAppJs), "text/javascript; charset=utf-8");
    return;
  }
  // A request from another site's page is refused before anything else is read.
  if (post) {
    const std::string origin = c.req.get_header_value("Origin");
    const std::string host = c.req.get_header_value("Host");
    if (!origin.empty() && origin != "null") {
      const std::size_t scheme = origin.find("://");
      if (scheme == std::string::npos || origin.substr(scheme + 3) != host) {
        throw HttpError{403, "a form from another site cannot change anything here", "Origin"};
      }
    }
  }
  if (path == "/login") {
    if (get) return login_page(c, "", 200);
    if (post) return login(c);
    throw HttpError{405, "use GET or POST", "method"};
  }

  const std::vector<std::string> parts = split_path(path);
  c.data_route = (parts.size() == 3 && parts[0] == "visits" && (parts[2] == "status" || parts[2] == "report")) ||
                 path.ends_with(".csv");
  c.token = cookie_value(c.req, kCookie);
  c.session = store_.session(c.token);
  if (!c.session) {
    if (get && !c.data_route) return redirect(c, "/login");
    throw HttpError{401, "sign in first", "session"};
  }
  if (post) {
    std::string sent = form_value(c.req, "csrf");
    if (sent.empty()) sent = c.req.get_header_value("X-CSRF-Token");
    if (!same_secret(sent, c.session->csrf)) {
      throw HttpError{403, "the form is stale or did not come from this server: reload the page and try again", "csrf"};
    }
  }
  auto id_at = [&](std::size_t i) {
    const auto id = parse_id(parts[i]);
    if (!id) throw HttpError{404, "no such record", path};
    return *id;
  };
  if (parts.empty()) {
    if (get) return patients_page(c);
  } else if (parts[0] == "logout" && parts.size() == 1 && post) {
    return logout(c);
  } else if (parts[0] == "patients") {
    if (parts.size() == 1 && post) return add_patient(c);
    if (parts.size() == 2 && get) return patient_page(c, id_at(1));
    if (parts.size() == 3 && parts[2] == "visits" && post) return add_visit(c, id_at(1));
    if (parts.size() == 3 && parts[2] == "history.csv" && get) return history_csv(c, id_at(1));
  } else if (parts[0] == "visits" && parts.size() >= 2) {
    if (parts.size() == 2 && get) return visit_page(c, id_at(1));
    if (parts.size() == 3 && parts[2] == "status" && get) return visit_status(c, id_at(1));
    if (parts.size() == 3 && parts[2] == "report" && get) return visit_report(c, id_at(1));
    if (parts.size() == 3 && parts[2] == "delete" && post) return delete_visit(c, id_at(1));
  } else if (parts[0] == "study.csv" && parts.size() == 1 && get) {
    return study_csv(c);
  } else if (parts[0] == "account" && parts.size() == 1) {
    if (get) return account_page(c, "", 200);
    if (post) return change_password(c);
  } else if (parts[0] == "users") {
    if (!c.user().admin) throw HttpError{403, "only an administrator manages accounts", "users"};
    if (parts.size() == 1 && get) return users_page(c, "");
    if (parts.size() == 1 && post) return add_user(c);
    if (parts.size() == 2 && parts[1] == "password" && post) return reset_password(c);
  } else if (parts[0] == "audit" && parts.size() == 1 && get) {
    if (!c.user().admin) throw HttpError{403, "only an administrator reads the audit log", "audit"};
    return audit_page(c);
  }
  throw HttpError{404, "no such page", path};
}

bool App::take_attempt(const std::string& address, const std::string& name) {
  // Checked and counted in one step, so that requests arriving together cannot all pass the
  // check before any of them is counted; a sign-in that succeeds takes its count back.
  std::lock_guard lock(failures_mutex_);
  if (failures_.size() > 100000) failures_.clear();  // a flood of made-up names cannot fill memory
  const auto now = std::chrono::steady_clock::now();
  const auto cutoff = now - std::chrono::seconds(options_.login_window_s);
  for (const std::string* key : {&address, &name}) {
    auto& times = failures_[*key];
    while (!times.empty() && times.front() < cutoff) times.pop_front();
    if (static_cast<int>(times.size()) >= options_.login_failures) return false;
  }
  failures_[address].push_back(now);
  failures_[name].push_back(now);
  return true;
}

void App::attempt_succeeded(const std::string& address, const std::string& name) {
  std::lock_guard lock(failures_mutex_);
  failures_.erase(name);
  auto& times = failures_[address];
  if (!times.empty()) times.pop_back();
}

void App::login_page(Context& c, const std::string& message, int status) {
  std::string body = "<h1>Sign in</h1>";
  if (!message.empty()) body += "<p class=\"error\">" + esc(message) + "</p>";
  body += "<form method=\"post\" action=\"/login\" class=\"card\">"
          "<label>User <input name=\"user\" autocomplete=\"username\" required maxlength=\"64\" autofocus></label>"
          "<label>Password <input name=\"password\" type=\"password\" autocomplete=\"current-password\" required></label>"
          "<button type=\"submit\">Sign in</button></form>";
  send_page(c, status, "Sign in", body);
}

void App::login(Context& c) {
  const std::string name = trim(form_value(c.req, "user"));
  const std::string password = form_value(c.req, "password");
  const std::string by_address = "address " + c.req.remote_addr;
  const std::string by_name = "user " + name;
  if (!take_attempt(by_address, by_name)) {
    store_.audit(name, "login refused", "session", "too many failed sign-ins from " + c.req.remote_addr);
    return login_page(c, "Too many failed sign-ins: wait a quarter of an hour and try again.", 429);
  }
  const std::optional<User> user = name.size() <= 64 ? store_.login(name, password) : std::nullopt;
  if (!user) {
    store_.audit(valid_utf8_text(name, false) ? name : "?", "login failed", "session", "from " + c.req.remote_addr);
    return login_page(c, "Wrong user name or password.", 401);
  }
  attempt_succeeded(by_address, by_name);
  std::string csrf;
  const std::string token = store_.start_session(user->id, options_.session_seconds, csrf);
  c.res.set_header("Set-Cookie", std::string(kCookie) + "=" + token + "; Path=/; HttpOnly; SameSite=Strict; Max-Age=" +
                                     std::to_string(options_.session_seconds) +
                                     (options_.secure_cookies ? "; Secure" : ""));
  store_.audit(user->name, "login", "session", "from " + c.req.remote_addr);
  redirect(c, "/");
}

void App::logout(Context& c) {
  store_.end_session(c.token);
  store_.audit(c.user().name, "logout", "session");
  c.res.set_header("Set-Cookie", std::string(kCookie) + "=; Path=/; HttpOnly; SameSite=Strict; Max-Age=0" +
                                     std::string(options_.secure_cookies ? "; Secure" : ""));
  redirect(c, "/login");
}

void App::patients_page(Context& c) {
  std::string body = "<h1>Patients</h1>";
  const auto patients = store_.patient_summaries();
  if (patients.empty()) {
    body += "<p>No patients yet.</p>";
  } else {
    body += "<table><thead><tr><th>Patient</th><th>Name</th><th>Visits</th><th>Last visit</th></tr></thead><tbody>";
    for (const PatientSummary& p : patients) {
      body += "<tr><td><a href=\"/patients/" + std::to_string(p.patient.id) + "\">" + esc(p.patient.clinic_id) +
              "</a></td><td>" + esc(p.patient.name) + "</td><td>" + std::to_string(p.visits) + "</td><td>" +
              (p.last_date.empty() ? std::string("&ndash;") : esc(p.last_date)) + "</td></tr>";
    }
    body += "</tbody></table>";
  }
  body += "<h2>New patient</h2><form method=\"post\" action=\"/patients\" class=\"card\">" + c.csrf_input() +
          "<label>Patient id (the clinic's: letters, digits, - _ .) <input name=\"clinic_id\" required maxlength=\"40\" "
          "pattern=\"[A-Za-z0-9._\\-]+\"></label>"
          "<label>Name (optional) <input name=\"name\" maxlength=\"200\"></label>"
          "<button type=\"submit\">Add patient</button></form>";
  store_.audit(c.user().name, "view", "patient list");
  send_page(c, 200, "Patients", body);
}

void App::add_patient(Context& c) {
  const std::string clinic_id = text_field(c.req, "clinic_id", 40, true);
  if (!valid_clinic_id(clinic_id)) throw HttpError{400, "letters, digits, '-', '_' and '.' only", "clinic_id"};
  const std::string name = text_field(c.req, "name", 200, false);
  const std::int64_t id = store_.add_patient(clinic_id, name);
  store_.audit(c.user().name, "create", "patient " + std::to_string(id), clinic_id);
  redirect(c, "/patients/" + std::to_string(id));
}

void App::patient_page(Context& c, std::int64_t id) {
  const auto patient = store_.patient(id);
  if (!patient) throw HttpError{404, "no such patient", c.req.path};
  const auto visits = store_.visits(id);
  std::string side = c.req.has_param("side") ? c.req.get_param_value("side") : "";
  if (side != "left" && side != "right") {
    side = "left";
    for (const Visit& v : visits) side = v.side;  // the latest visit's
  }
  std::string body = "<h1>" + esc(patient->clinic_id) + (patient->name.empty() ? "" : " <small>" + esc(patient->name) + "</small>") + "</h1>";

  std::vector<VisitAngles> measured;
  for (const Visit& v : visits) {
    if (v.status == "done" && v.side == side) measured.push_back({v, store_.angles(v.id)});
  }
  body += "<h2>Progress, " + esc(side) + " hand</h2><p class=\"sides\">Show: <a href=\"?side=left\">left</a> "
          "<a href=\"?side=right\">right</a></p>";
  if (measured.empty()) {
    body += "<p>No measured visit of this hand yet.</p>";
  } else {
    body += "<figure>" + trend_svg(measured) +
            "<figcaption>Each joint's angle at every measured visit (dots; none where the measurement failed) with its "
            "95% interval (bars). Flexion positive, hyperextension negative.</figcaption></figure>";
  }
  if (measured.size() >= 2) {
    const VisitAngles& a = measured[measured.size() - 2];
    const VisitAngles& b = measured.back();
    body += "<h2>Change from " + esc(a.visit.date) + " to " + esc(b.visit.date) + "</h2><table class=\"change\"><thead><tr>"
            "<th>Joint</th><th>Before</th><th>After</th><th>Change</th><th>Verdict</th></tr></thead><tbody>";
    for (const JointChange& j : change_between(a, b)) {
      std::string verdict = j.verdict;
      if (j.verdict == "changed") {
        char buffer[96];
        std::snprintf(buffer, sizeof buffer, "larger than the two measurements' uncertainty (&plusmn;%.1f&deg;)", *j.uncertainty_deg);
        verdict = buffer;
      } else if (j.verdict == "within uncertainty") {
        char buffer[96];
        std::snprintf(buffer, sizeof buffer, "not larger than their uncertainty (&plusmn;%.1f&deg;)", *j.uncertainty_deg);
        verdict = buffer;
      } else {
        verdict = esc(verdict);
      }
      // A reading that is not "ok" says so beside its number: wide is not precise enough for a
      // clinical decision on its own.
      auto reading = [](const std::optional<double>& deg, const std::string& qc) {
        return degrees(deg) + (qc.empty() || qc == "ok" ? std::string() : " <span class=\"qc\">" + esc(qc) + "</span>");
      };
      body += "<tr class=\"" + (j.verdict == "changed" ? std::string("changed") : std::string("same")) + "\"><td>" +
              esc(j.finger + " " + j.joint) + "</td><td>" + reading(j.before_deg, j.before_qc) + "</td><td>" +
              reading(j.after_deg, j.after_qc) +
              "</td><td>" + degrees(j.change_deg) + "</td><td>" + verdict + "</td></tr>";
    }
    body += "</tbody></table>";
  }

  body += "<h2>Visits</h2>";
  if (visits.empty()) {
    body += "<p>No visits yet.</p>";
  } else {
    body += "<form method=\"get\" action=\"/study.csv\"><table><thead><tr><th></th><th>Date</th><th>Hand</th><th>Pose</th>"
            "<th>Status</th><th>Note</th></tr></thead><tbody>";
    for (auto v = visits.rbegin(); v != visits.rend(); ++v) {
      body += "<tr><td>" + (v->status == "done" ? "<input type=\"checkbox\" name=\"visit\" value=\"" + std::to_string(v->id) + "\" aria-label=\"select\">" : std::string()) +
              "</td><td><a href=\"/visits/" + std::to_string(v->id) + "\">" + esc(v->date) + "</a></td><td>" + esc(v->side) +
              "</td><td>" + esc(v->pose) + "</td><td class=\"status " + esc(v->status) + "\">" + status_words(*v) +
              "</td><td>" + esc(v->note.substr(0, 80)) + "</td></tr>";
    }
    body += "</tbody></table><p><button type=\"submit\">Export the selected visits as a study (CSV)</button> "
            "<a href=\"/patients/" + std::to_string(id) + "/history.csv\">Export the whole history (CSV)</a></p></form>";
  }

  body += "<h2>New visit</h2><form method=\"post\" action=\"/patients/" + std::to_string(id) +
          "/visits\" enctype=\"multipart/form-data\" class=\"card\" id=\"new-visit\">" + c.csrf_input() +
          "<label>Date <input type=\"date\" name=\"date\" required value=\"" + Store::today() + "\"></label>"
          "<label>Hand <select name=\"side\"><option" + (side == "left" ? " selected" : "") + ">left</option><option" +
          (side == "right" ? " selected" : "") + ">right</option></select></label><label>Pose asked for <select name=\"pose\">";
  for (const std::string& p : kPoses) body += "<option>" + esc(p) + "</option>";
  body += "</select></label><label>Note <textarea name=\"note\" maxlength=\"2000\" rows=\"2\"></textarea></label>"
          "<label>Photos (15-30 along the arc) or one sweep video <input type=\"file\" name=\"photos\" multiple "
          "accept=\"image/*,video/*\" required></label><button type=\"submit\">Upload and measure</button></form>";
  store_.audit(c.user().name, "view", "patient " + std::to_string(id));
  send_page(c, 200, patient->clinic_id, body);
}

void App::add_visit(Context& c, std::int64_t patient_id) {
  if (!store_.patient(patient_id)) throw HttpError{404, "no such patient", c.req.path};
  NewVisit v;
  v.patient_id = patient_id;
  v.date = text_field(c.req, "date", 10, true);
  if (!valid_date(v.date)) throw HttpError{400, "not a date (YYYY-MM-DD)", "date"};
  v.side = text_field(c.req, "side", 5, true);
  if (v.side != "left" && v.side != "right") throw HttpError{400, "left or right", "side"};
  v.pose = text_field(c.req, "pose", 40, true);
  if (std::find(kPoses.begin(), kPoses.end(), v.pose) == kPoses.end()) throw HttpError{400, "not a pose this form offers", "pose"};
  v.note = text_field(c.req, "note", 2000, false, true);

  const auto files = c.req.files.equal_range("photos");
  const auto count = static_cast<int>(std::distance(files.first, files.second));
  if (count == 0) throw HttpError{400, "choose the photos or the video", "photos"};
  if (count > options_.uploads.max_files) {
    throw HttpError{413, std::to_string(count) + " files, more than the " + std::to_string(options_.uploads.max_files) + " a visit takes", "photos"};
  }
  const std::filesystem::path folder = uploads_folder(options_.data_dir);
  std::filesystem::create_directories(folder);
  std::vector<Upload> uploads;
  std::set<std::string> seen;
  int videos = 0;
  for (auto it = files.first; it != files.second; ++it) {
    const httplib::MultipartFormData& file = it->second;
    std::string shown = file.filename.substr(0, 200);
    if (!valid_utf8_text(shown, false)) shown = "(a name that is not text)";
    const StoredFile f = store_upload(file.content, shown, folder, options_.uploads);
    if (!seen.insert(f.stored_name).second) continue;  // the same photo chosen twice
    videos += f.kind == "video";
    uploads.push_back(Upload{f.stored_name, f.sha256, f.kind, f.bytes, shown});
  }
  if (videos > 1 || (videos == 1 && uploads.size() > 1)) {
    throw HttpError{400, "either photos or one video, not both", "photos"};
  }
  if (videos == 0 && uploads.size() < 8) {
    throw HttpError{400, std::to_string(uploads.size()) + " different photos; a measurement needs at least 8 (15-30 is best)", "photos"};
  }
  const std::int64_t id = store_.add_visit(v, uploads);
  // A visit deleted meanwhile that had the same photo may have taken the file between its
  // storing and this commit (it was not yet in use); now that it is, put it back.
  for (const Upload& u : uploads) {
    if (std::filesystem::exists(folder / u.stored_name)) continue;
    for (auto it = files.first; it != files.second; ++it) {
      if (sha256_hex_of_bytes(it->second.content) != u.sha256) continue;
      write_file_atomic(folder / u.stored_name, [&](std::ostream& out) {
        out.write(it->second.content.data(), static_cast<std::streamsize>(it->second.content.size()));
      });
      break;
    }
  }
  store_.audit(c.user().name, "create", "visit " + std::to_string(id),
               "patient " + std::to_string(patient_id) + ", " + std::to_string(uploads.size()) + " files");
  if (queue_ != nullptr) queue_->notify();
  redirect(c, "/visits/" + std::to_string(id));
}

void App::visit_page(Context& c, std::int64_t id) {
  const auto v = store_.visit(id);
  if (!v) throw HttpError{404, "no such visit", c.req.path};
  const auto patient = store_.patient(v->patient_id);
  std::string body = "<p><a href=\"/patients/" + std::to_string(v->patient_id) + "\">&larr; " + esc(patient->clinic_id) +
                     "</a></p><h1>Visit of " + esc(v->date) + " <small>" + esc(v->side) + " hand, " + esc(v->pose) +
                     "</small></h1>";
  if (!v->note.empty()) body += "<p class=\"note\">" + esc(v->note) + "</p>";
  if (v->status == "queued" || v->status == "running") {
    body += "<div id=\"progress\" data-visit=\"" + std::to_string(id) + "\"><p class=\"stage\">" + status_words(*v) +
            "</p><progress max=\"100\" value=\"0\"></progress><p class=\"wait\"></p></div>"
            "<p>This page follows the measurement; it may be closed and opened again.</p>";
  } else if (v->status == "failed") {
    body += "<p class=\"error\">The measurement failed: " + esc(v->error) + "</p>";
  } else {
    body += "<p><a class=\"button\" href=\"/visits/" + std::to_string(id) +
            "/report\">Open the report (3-D view, overlays on the photos)</a></p><table class=\"angles\"><thead><tr>"
            "<th>Joint</th><th>Angle</th><th>95% interval</th><th>QC</th></tr></thead><tbody>";
    for (const VisitAngle& a : store_.angles(id)) {
      const std::string interval = a.ci95_low && a.ci95_high ? degrees(a.ci95_low) + " to " + degrees(a.ci95_high) : "&ndash;";
      body += "<tr><td>" + esc(a.finger + " " + a.joint) + "</td><td>" + degrees(a.angle_deg) + "</td><td>" + interval +
              "</td><td>" + esc(a.why.empty() ? a.qc : a.qc + ": " + a.why) + "</td></tr>";
    }
    body += "</tbody></table>";
  }
  const auto uploads = store_.uploads(id);
  body += "<h2>Uploads</h2><p>" + std::to_string(uploads.size()) + " files kept by their content's sha256:</p><ul class=\"uploads\">";
  for (const Upload& u : uploads) {
    body += "<li>" + esc(u.client_name) + " <code>" + esc(u.sha256.substr(0, 12)) + "</code></li>";
  }
  body += "</ul><form method=\"post\" action=\"/visits/" + std::to_string(id) + "/delete\" class=\"danger\">" + c.csrf_input() +
          "<button type=\"submit\">Delete this visit</button></form>";
  store_.audit(c.user().name, "view", "visit " + std::to_string(id));
  send_page(c, 200, "Visit " + v->date, body);
}

void App::visit_status(Context& c, std::int64_t id) {
  const auto v = store_.visit(id);
  if (!v) throw HttpError{404, "no such visit", c.req.path};
  nlohmann::json j{{"status", v->status}, {"words", status_words(*v)}, {"error", v->error}};
  const MeasureProgress p = read_progress(visit_log(options_.data_dir, id));
  j["stage"] = v->status == "queued" ? "waiting" : p.stage;
  j["percent"] = v->status == "done" ? 100 : v->status == "queued" ? 0 : p.percent;
  if (v->status == "queued" || v->status == "running") {
    const int ahead = store_.ahead_of(id);
    const double each = store_.typical_seconds().value_or(60.0);
    const int workers = queue_ != nullptr ? queue_->workers() : 1;
    const double remaining = v->status == "running" ? each * (100 - p.percent) / 100.0
                                                    : each * (1.0 + static_cast<double>(ahead) / workers);
    j["ahead"] = ahead;
    j["wait_s"] = static_cast<int>(remaining);
  }
  c.res.set_content(json_text(j), "application/json");
}

void App::visit_report(Context& c, std::int64_t id) {
  const auto v = store_.visit(id);
  if (!v) throw HttpError{404, "no such visit", c.req.path};
  const std::filesystem::path report = visit_workspace(options_.data_dir, id) / "report.html";
  if (v->status != "done" || !std::filesystem::exists(report)) throw HttpError{404, "the visit has no report yet", c.req.path};
  store_.audit(c.user().name, "view", "report of visit " + std::to_string(id));
  // The report is one self-contained page of ours: its scripts and images are inline.
  c.res.set_header("Content-Security-Policy",
                   "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:; "
                   "frame-ancestors 'none'; base-uri 'none'; form-action 'none'");
  c.res.set_content(read_file(report), "text/html; charset=utf-8");
}

void App::delete_visit(Context& c, std::int64_t id) {
  const auto v = store_.visit(id);
  if (!v) throw HttpError{404, "no such visit", c.req.path};
  if (v->status == "running") throw HttpError{409, "the visit is being measured; delete it when it has finished", "visit"};
  const auto uploads = store_.uploads(id);
  store_.delete_visit(id);
  std::error_code ec;
  std::filesystem::remove_all(visit_folder(options_.data_dir, id), ec);
  // A photo is kept while another visit still has it.
  for (const Upload& u : uploads) {
    if (!store_.upload_in_use(u.stored_name)) std::filesystem::remove(uploads_folder(options_.data_dir) / u.stored_name, ec);
  }
  store_.audit(c.user().name, "delete", "visit " + std::to_string(id), "patient " + std::to_string(v->patient_id) + ", " + v->date);
  redirect(c, "/patients/" + std::to_string(v->patient_id));
}

void App::history_csv(Context& c, std::int64_t patient_id) {
  const auto patient = store_.patient(patient_id);
  if (!patient) throw HttpError{404, "no such patient", c.req.path};
  std::vector<std::pair<Patient, VisitAngles>> rows;
  for (const Visit& v : store_.visits(patient_id)) {
    if (v.status == "done") rows.push_back({*patient, {v, store_.angles(v.id)}});
  }
  store_.audit(c.user().name, "export", "patient " + std::to_string(patient_id), std::to_string(rows.size()) + " visits");
  c.res.set_header("Content-Disposition", "attachment; filename=\"" + patient->clinic_id + "_history.csv\"");
  c.res.set_content(angles_csv(rows, false), "text/csv; charset=utf-8");
}

void App::study_csv(Context& c) {
  const auto count = c.req.get_param_value_count("visit");
  if (count == 0) throw HttpError{400, "select at least one measured visit", "visit"};
  if (count > 10000) throw HttpError{400, "too many visits in one export", "visit"};
  std::vector<std::pair<Patient, VisitAngles>> rows;
  std::string ids;
  for (std::size_t i = 0; i < count; ++i) {
    const auto id = parse_id(c.req.get_param_value("visit", i));
    if (!id) throw HttpError{400, "not a visit id", "visit"};
    const auto v = store_.visit(*id);
    if (!v || v->status != "done") throw HttpError{400, "visit " + std::to_string(*id) + " is not a measured visit", "visit"};
    rows.push_back({*store_.patient(v->patient_id), {*v, store_.angles(*id)}});
    ids += (ids.empty() ? "" : " ") + std::to_string(*id);
  }
  store_.audit(c.user().name, "export", "study", "visits " + ids);
  c.res.set_header("Content-Disposition", "attachment; filename=\"study.csv\"");
  c.res.set_content(angles_csv(rows, true), "text/csv; charset=utf-8");
}

void App::users_page(Context& c, const std::string& message) {
  std::string body = "<h1>Users</h1>";
  if (!message.empty()) body += "<p class=\"ok\">" + esc(message) + "</p>";
  body += "<table><thead><tr><th>User</th><th>Role</th></tr></thead><tbody>";
  for (const User& u : store_.users()) {
    body += "<tr><td>" + esc(u.name) + "</td><td>" + (u.admin ? "administrator" : "clinician") + "</td></tr>";
  }
  body += "</tbody></table><h2>New user</h2><form method=\"post\" action=\"/users\" class=\"card\">" + c.csrf_input() +
          "<label>User <input name=\"user\" required maxlength=\"64\" autocomplete=\"off\"></label>" +
          new_password_input() +
          "<label><input type=\"checkbox\" name=\"admin\" value=\"1\"> administrator</label>"
          "<button type=\"submit\">Add user</button></form>"
          "<h2>Set a user's password</h2><form method=\"post\" action=\"/users/password\" class=\"card\">" + c.csrf_input() +
          "<label>User <input name=\"user\" required maxlength=\"64\" autocomplete=\"off\"></label>" +
          new_password_input() + "<button type=\"submit\">Set the password</button></form>";
  store_.audit(c.user().name, "view", "users");
  send_page(c, 200, "Users", body);
}

void App::add_user(Context& c) {
  const std::string name = text_field(c.req, "user", 64, true);
  const std::string password = form_value(c.req, "password");
  const bool admin = form_value(c.req, "admin") == "1";
  const std::int64_t id = store_.add_user(name, password, admin);
  store_.audit(c.user().name, "create", "user " + std::to_string(id), name + (admin ? " (administrator)" : ""));
  users_page(c, "Added " + name + ".");
}

void App::account_page(Context& c, const std::string& message, int status) {
  std::string body = "<h1>Account</h1><p>Signed in as " + esc(c.user().name) + (c.user().admin ? " (administrator)" : "") + ".</p>";
  if (!message.empty()) body += "<p class=\"" + std::string(status == 200 ? "ok" : "error") + "\">" + esc(message) + "</p>";
  body += "<h2>Change your password</h2><form method=\"post\" action=\"/account\" class=\"card\">" + c.csrf_input() +
          "<label>Current password <input name=\"current\" type=\"password\" required autocomplete=\"current-password\"></label>" +
          new_password_input() + "<button type=\"submit\">Change the password</button></form>";
  send_page(c, status, "Account", body);
}

void App::change_password(Context& c) {
  if (!store_.login(c.user().name, form_value(c.req, "current"))) {
    store_.audit(c.user().name, "password change refused", "user " + std::to_string(c.user().id), "wrong current password");
    return account_page(c, "The current password is not right.", 403);
  }
  store_.set_password(c.user().id, form_value(c.req, "password"), c.token);
  store_.audit(c.user().name, "change", "user " + std::to_string(c.user().id), "password; other sessions ended");
  account_page(c, "Password changed; your other sessions are signed out.", 200);
}

void App::reset_password(Context& c) {
  const std::string name = text_field(c.req, "user", 64, true);
  std::optional<User> user;
  for (const User& u : store_.users()) {
    if (u.name == name) user = u;
  }
  if (!user) throw HttpError{404, "no such user", "user"};
  store_.set_password(user->id, form_value(c.req, "password"));
  store_.audit(c.user().name, "change", "user " + std::to_string(user->id), "password set by an administrator; sessions ended");
  users_page(c, "New password set for " + name + "; their sessions are signed out.");
}

void App::audit_page(Context& c) {
  std::string body = "<h1>Audit log</h1><p>The last 500 entries, newest first.</p><table><thead><tr><th>When (UTC)</th>"
                     "<th>User</th><th>Action</th><th>Record</th><th>Detail</th></tr></thead><tbody>";
  for (const AuditEntry& e : store_.audit_log(500)) {
    body += "<tr><td>" + esc(e.at) + "</td><td>" + esc(e.user_name) + "</td><td>" + esc(e.action) + "</td><td>" +
            esc(e.object) + "</td><td>" + esc(e.detail) + "</td></tr>";
  }
  body += "</tbody></table>";
  send_page(c, 200, "Audit log", body);
}

}  // namespace hs::server
