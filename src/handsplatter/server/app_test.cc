// The web application's routes driven as the HTTP library hands them over (no socket), against
// the security list of docs/SECURITY.md: every route refused without a session, CSRF and a
// foreign Origin refused, accounts and the audit log for administrators only, the login
// rate-limited, uploads decided by content and stored under the server's names whatever the
// client calls them (path traversal, NUL), size and pixel limits (a PNG bomb), SQL and HTML in
// every text field kept as text and escaped; then the trend, the change verdict and the CSV,
// read back by the angle-table reader `agreement` uses.
#include "handsplatter/server/app.h"

#include <gtest/gtest.h>
#include <httplib.h>
#include <unistd.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "handsplatter/server/trend.h"
#include "handsplatter/stats/angle_table.h"

namespace hs::server {
namespace {

namespace fs = std::filesystem;

std::string png(int seed, int w = 64, int h = 48) {
  cv::Mat image(h, w, CV_8UC3, cv::Scalar(seed * 7 % 256, seed * 31 % 256, seed * 59 % 256));
  cv::circle(image, {w / 2, h / 2}, 5 + seed % 7, cv::Scalar(255, 255, 255), -1);
  std::vector<unsigned char> bytes;
  cv::imencode(".png", image, bytes);
  return std::string(bytes.begin(), bytes.end());
}

// A PNG header that claims 100000 x 100000 pixels (ten gigapixels): the bomb's promise.
std::string png_bomb() {
  std::string bytes = png(1);
  const unsigned char size[8] = {0x00, 0x01, 0x86, 0xA0, 0x00, 0x01, 0x86, 0xA0};
  bytes.replace(16, 8, reinterpret_cast<const char*>(size), 8);
  return bytes;
}

class AppTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("hs_server_app_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    store_ = std::make_unique<Store>(dir_);
    AppOptions options;
    options.data_dir = dir_;
    options.uploads.max_file_bytes = 200'000;
    options.uploads.max_files = 20;
    app_ = std::make_unique<App>(*store_, nullptr, options);
    admin_ = store_->add_user("admin", "the admin's password", true);
    clinician_ = store_->add_user("clinician", "the clinician's password", false);
    admin_token_ = store_->start_session(admin_, 3600, admin_csrf_);
    clinician_token_ = store_->start_session(clinician_, 3600, clinician_csrf_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  httplib::Response send(const std::string& method, const std::string& path, const std::string& token,
                         const std::multimap<std::string, std::string>& params = {},
                         const std::vector<httplib::MultipartFormData>& files = {},
                         const std::map<std::string, std::string>& headers = {}) {
    httplib::Request r;
    r.method = method;
    r.path = path;
    r.remote_addr = "192.0.2.7";
    r.headers.emplace("Host", "clinic.example:8080");
    if (!token.empty()) r.headers.emplace("Cookie", "theme=dark; hs_session=" + token);
    for (const auto& [k, v] : headers) r.headers.emplace(k, v);
    for (const auto& [k, v] : params) r.params.emplace(k, v);
    for (const auto& f : files) r.files.emplace(f.name, f);
    httplib::Response res;
    app_->handle(r, res);
    return res;
  }
  httplib::Response admin_post(const std::string& path, std::multimap<std::string, std::string> params,
                               const std::vector<httplib::MultipartFormData>& files = {}) {
    params.emplace("csrf", admin_csrf_);
    return send("POST", path, admin_token_, params, files);
  }
  std::vector<httplib::MultipartFormData> photos(int n, const std::string& name = "view") {
    std::vector<httplib::MultipartFormData> files;
    for (int i = 0; i < n; ++i) files.push_back({"photos", png(i), name + std::to_string(i) + ".png", "image/png"});
    return files;
  }
  std::multimap<std::string, std::string> visit_form(const std::string& note = "") {
    return {{"date", "2026-12-01"}, {"side", "left"}, {"pose", "composite fist"}, {"note", note}};
  }
  std::int64_t patient(const std::string& id = "P-1", const std::string& name = "") {
    const auto res = admin_post("/patients", {{"clinic_id", id}, {"name", name}});
    EXPECT_EQ(res.status, 303) << res.body;
    return std::stoll(res.get_header_value("Location").substr(10));
  }

  fs::path dir_;
  std::unique_ptr<Store> store_;
  std::unique_ptr<App> app_;
  std::int64_t admin_ = 0, clinician_ = 0;
  std::string admin_token_, admin_csrf_, clinician_token_, clinician_csrf_;
};

TEST_F(AppTest, EveryRouteIsRefusedWithoutASession) {
  const auto id = patient("P-SECRET", "Secret Name");
  store_->add_visit({id, "2026-01-01", "left", "rest", "secret note"}, {});
  const std::vector<std::pair<std::string, std::string>> routes = {
      {"GET", "/"},          {"GET", "/patients/1"},      {"GET", "/patients/1/history.csv"},
      {"GET", "/visits/1"},  {"GET", "/visits/1/status"}, {"GET", "/visits/1/report"},
      {"GET", "/study.csv"}, {"GET", "/users"},           {"GET", "/audit"},
      {"POST", "/patients"}, {"POST", "/patients/1/visits"}, {"POST", "/visits/1/delete"},
      {"POST", "/users"},    {"POST", "/logout"},         {"GET", "/no/such/page"},
      {"GET", "/account"},   {"POST", "/account"},        {"POST", "/users/password"}};
  for (const std::string& token : {std::string(), std::string(64, 'a'), std::string("x")}) {
    for (const auto& [method, path] : routes) {
      const auto res = send(method, path, token, {{"csrf", admin_csrf_}});
      EXPECT_TRUE(res.status == 303 || res.status == 401) << method << " " << path << ": " << res.status;
      if (res.status == 303) {
        EXPECT_EQ(res.get_header_value("Location"), "/login");
      }
      EXPECT_EQ(res.body.find("SECRET"), std::string::npos) << path;
      EXPECT_EQ(res.body.find("secret"), std::string::npos) << path;
    }
  }
  EXPECT_EQ(send("GET", "/login", "").status, 200);
  EXPECT_EQ(send("GET", "/style.css", "").status, 200);
}

TEST_F(AppTest, ChangesNeedTheSessionsCsrfTokenAndThisServersOrigin) {
  EXPECT_EQ(send("POST", "/patients", admin_token_, {{"clinic_id", "A"}}).status, 403);
  EXPECT_EQ(send("POST", "/patients", admin_token_, {{"clinic_id", "A"}, {"csrf", clinician_csrf_}}).status, 403);
  EXPECT_EQ(send("POST", "/patients", admin_token_, {{"clinic_id", "A"}, {"csrf", admin_csrf_}}, {},
                 {{"Origin", "https://evil.example"}})
                .status,
            403);
  EXPECT_TRUE(store_->patient_summaries().empty());
  EXPECT_EQ(send("POST", "/patients", admin_token_, {{"clinic_id", "A"}, {"csrf", admin_csrf_}}, {},
                 {{"Origin", "http://clinic.example:8080"}})
                .status,
            303);
  EXPECT_EQ(send("POST", "/patients", admin_token_, {{"clinic_id", "B"}}, {}, {{"X-CSRF-Token", admin_csrf_}}).status, 303);
  EXPECT_EQ(store_->patient_summaries().size(), 2u);
}

TEST_F(AppTest, AccountsAndTheAuditLogAreForAdministrators) {
  EXPECT_EQ(send("GET", "/users", clinician_token_).status, 403);
  EXPECT_EQ(send("GET", "/audit", clinician_token_).status, 403);
  EXPECT_EQ(send("POST", "/users", clinician_token_, {{"csrf", clinician_csrf_}, {"user", "mallory"}, {"password", "mallory's password"}, {"admin", "1"}}).status, 403);
  EXPECT_EQ(store_->users().size(), 2u);
  EXPECT_EQ(send("GET", "/users", admin_token_).status, 200);
  const auto added = admin_post("/users", {{"user", "bea"}, {"password", "bea's long password"}});
  EXPECT_EQ(added.status, 200);
  EXPECT_TRUE(store_->login("bea", "bea's long password"));
  const auto audit = send("GET", "/audit", admin_token_);
  EXPECT_NE(audit.body.find("user 3"), std::string::npos);
  // Clinicians see every patient: the clinic's records are shared (docs/SECURITY.md).
  const auto id = patient("P-9");
  EXPECT_EQ(send("GET", "/patients/" + std::to_string(id), clinician_token_).status, 200);
}

TEST_F(AppTest, LoginSetsAStrictHttpOnlyCookieAndIsRateLimited) {
  const auto ok = send("POST", "/login", "", {{"user", "clinician"}, {"password", "the clinician's password"}});
  EXPECT_EQ(ok.status, 303);
  const std::string cookie = ok.get_header_value("Set-Cookie");
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
  const std::string token = cookie.substr(cookie.find('=') + 1, 64);
  EXPECT_EQ(send("GET", "/", token).status, 200);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(send("POST", "/login", "", {{"user", "clinician"}, {"password", "a wrong password " + std::to_string(i)}}).status, 401);
  }
  // Blocked now, even with the right password.
  const auto blocked = send("POST", "/login", "", {{"user", "clinician"}, {"password", "the clinician's password"}});
  EXPECT_EQ(blocked.status, 429);
  EXPECT_TRUE(blocked.get_header_value("Set-Cookie").empty());
  // Logging out ends the session in the database.
  std::string csrf;
  const std::string other = store_->start_session(clinician_, 3600, csrf);
  EXPECT_EQ(send("POST", "/logout", other, {{"csrf", csrf}}).status, 303);
  EXPECT_EQ(send("GET", "/", other).status, 303);
}

TEST_F(AppTest, PasswordsChangeWithTheCurrentOneAndEndOtherSessions) {
  std::string csrf2;
  const std::string second = store_->start_session(clinician_, 3600, csrf2);
  EXPECT_EQ(send("POST", "/account", clinician_token_, {{"csrf", clinician_csrf_}, {"current", "not my password"}, {"password", "a brand new password"}}).status, 403);
  EXPECT_TRUE(store_->login("clinician", "the clinician's password"));
  EXPECT_EQ(send("POST", "/account", clinician_token_, {{"csrf", clinician_csrf_}, {"current", "the clinician's password"}, {"password", "short"}}).status, 400);
  EXPECT_EQ(send("POST", "/account", clinician_token_, {{"csrf", clinician_csrf_}, {"current", "the clinician's password"}, {"password", "a brand new password"}}).status, 200);
  EXPECT_TRUE(store_->login("clinician", "a brand new password"));
  EXPECT_FALSE(store_->login("clinician", "the clinician's password"));
  EXPECT_EQ(send("GET", "/", clinician_token_).status, 200);  // the session that asked stays
  EXPECT_EQ(send("GET", "/", second).status, 303);            // the other one ended
  // An administrator sets a forgotten password; a clinician cannot.
  EXPECT_EQ(send("POST", "/users/password", clinician_token_, {{"csrf", clinician_csrf_}, {"user", "admin"}, {"password", "taken over at last"}}).status, 403);
  EXPECT_EQ(admin_post("/users/password", {{"user", "clinician"}, {"password", "set by the admin"}}).status, 200);
  EXPECT_TRUE(store_->login("clinician", "set by the admin"));
  EXPECT_EQ(send("GET", "/", clinician_token_).status, 303);
  EXPECT_EQ(admin_post("/users/password", {{"user", "nobody"}, {"password", "set by the admin"}}).status, 404);
}

TEST_F(AppTest, TextIsEscapedInEveryPageAndSqlStaysText) {
  const std::string xss = "<script>alert('x')</script>";
  const std::string sql = "'); DROP TABLE visits; --";
  const auto id = patient("P-X", xss + sql);
  auto res = admin_post("/patients/" + std::to_string(id) + "/visits", visit_form(xss + sql), photos(8, xss));
  ASSERT_EQ(res.status, 303) << res.body;
  const std::string visit = res.get_header_value("Location");
  for (const std::string& path : {std::string("/"), "/patients/" + std::to_string(id), visit, std::string("/audit")}) {
    const auto page = send("GET", path, admin_token_);
    ASSERT_EQ(page.status, 200) << path;
    EXPECT_EQ(page.body.find("<script>alert"), std::string::npos) << path;
    EXPECT_NE(page.get_header_value("Content-Security-Policy").find("script-src 'self'"), std::string::npos);
  }
  EXPECT_NE(send("GET", visit, admin_token_).body.find("&lt;script&gt;alert(&#39;x&#39;)"), std::string::npos);
  EXPECT_EQ(store_->patient(id)->name, xss + sql);
  EXPECT_EQ(store_->visits(id).size(), 1u);  // the table is still there
  // Fields that are not free text refuse what is not theirs.
  EXPECT_EQ(admin_post("/patients", {{"clinic_id", sql}}).status, 400);
  auto form = visit_form();
  form.find("side")->second = sql;
  EXPECT_EQ(admin_post("/patients/" + std::to_string(id) + "/visits", form, photos(8)).status, 400);
  form = visit_form();
  form.find("date")->second = "2026-02-30";
  EXPECT_EQ(admin_post("/patients/" + std::to_string(id) + "/visits", form, photos(8)).status, 400);
  EXPECT_EQ(admin_post("/patients", {{"clinic_id", "P-Y"}, {"name", std::string("a\0b", 3)}}).status, 400);
  EXPECT_EQ(admin_post("/patients", {{"clinic_id", "P-Y"}, {"name", "\xC0\xAF"}}).status, 400);  // overlong '/'
  EXPECT_EQ(admin_post("/patients", {{"clinic_id", "P-Y"}, {"name", "Zoë Ünal"}}).status, 303);
}

TEST_F(AppTest, UploadsAreStoredUnderTheServersNamesWhateverTheClientSays) {
  const auto id = patient();
  auto files = photos(8);
  files[0].filename = "../../../../etc/passwd";
  files[1].filename = std::string("a\0b.png", 7);
  files[2].filename = "/tmp/absolute.png";
  const auto res = admin_post("/patients/" + std::to_string(id) + "/visits", visit_form(), files);
  ASSERT_EQ(res.status, 303) << res.body;
  int stored = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir_)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (name.starts_with("handsplatter.db")) continue;
    EXPECT_EQ(entry.path().parent_path(), uploads_folder(dir_));
    EXPECT_EQ(name.size(), 64u + 4u) << name;  // <sha256>.png
    ++stored;
  }
  EXPECT_EQ(stored, 8);
  EXPECT_FALSE(fs::exists("/tmp/absolute.png"));
  const auto uploads = store_->uploads(store_->visits(id)[0].id);
  EXPECT_EQ(uploads[0].client_name, "../../../../etc/passwd");  // kept as text only
  EXPECT_EQ(uploads[1].client_name, "(a name that is not text)");
}

TEST_F(AppTest, UploadsAreCheckedByContentSizeAndPixels) {
  const auto id = patient();
  const std::string path = "/patients/" + std::to_string(id) + "/visits";
  auto expect_refused = [&](std::vector<httplib::MultipartFormData> files, int status, const std::string& words) {
    const auto res = admin_post(path, visit_form(), files);
    EXPECT_EQ(res.status, status) << res.body;
    EXPECT_NE(res.body.find(words), std::string::npos) << res.body;
  };
  auto files = photos(8);
  files[3].content = png_bomb();
  expect_refused(files, 400, "megapixels");
  files = photos(8);
  files[4].content = "#!/bin/sh\nrm -rf /\n";
  files[4].filename = "photo.jpg";
  expect_refused(files, 400, "not a photo or video");
  files = photos(8);
  files[5].content = std::string("\0\0\0\x18" "ftypheic", 12) + std::string(100, '\0');
  expect_refused(files, 400, "HEIC");
  files = photos(8);
  files[6].content = png(6, 1200, 900) + std::string(200'000, 'x');
  expect_refused(files, 400, "MB");
  files = photos(8);
  files[7].content = files[7].content.substr(0, files[7].content.size() / 2);  // cut short
  expect_refused(files, 400, "upload");
  expect_refused(photos(21), 413, "more than the 20");
  expect_refused(photos(5), 400, "at least 8");
  expect_refused({}, 400, "choose the photos");
  EXPECT_TRUE(store_->visits(id).empty());
  // Nothing refused was kept... but files of a refused visit that passed may lie unreferenced
  // until the next start tidies them.
  tidy_data_folder(*store_, dir_);
  EXPECT_TRUE(fs::is_empty(uploads_folder(dir_)));
}

TEST_F(AppTest, MalformedPathsAndIdsAreNotFound) {
  for (const char* path : {"/patients/abc", "/patients/99999999999999999999", "/patients/-1", "/visits/", "/visits/7",
                           "/patients/1/../../etc", "/visits/1/report", "/%00"}) {
    const auto res = send("GET", path, admin_token_);
    EXPECT_EQ(res.status, 404) << path;
  }
  // A path that is not UTF-8 in a JSON answer (the fuzzer's first find: the JSON writer threw).
  const auto res = send("GET", "/visits/t\x8b\x97y/status", admin_token_);
  EXPECT_EQ(res.status, 404);
  EXPECT_NE(res.body.find("no such record"), std::string::npos) << res.body;
  EXPECT_EQ(send("DELETE", "/patients", admin_token_).status, 404);
  EXPECT_EQ(send("GET", "/study.csv", admin_token_).status, 400);
  EXPECT_EQ(send("GET", "/study.csv", admin_token_, {{"visit", "1 OR 1=1"}}).status, 400);
}

TEST(Trend, TheChangeVerdictAgainstBothIntervals) {
  // SDs 2.55 and 5.10 deg (intervals +-5 and +-10): the change's 95% half-width is
  // 1.96 x sqrt(2.55^2 + 5.10^2) = 11.18 deg.
  VisitAngles a{{}, {{"index", "PIP", 40.0, 35.0, 45.0, "ok", ""}, {"index", "MCP", 10.0, 5.0, 15.0, "ok", ""}}};
  VisitAngles b{{}, {{"index", "PIP", 55.0, 45.0, 65.0, "ok", ""}, {"index", "MCP", 20.0, 10.0, 30.0, "ok", ""}}};
  const auto changes = change_between(a, b);
  ASSERT_EQ(changes.size(), 14u);
  for (const JointChange& c : changes) {
    if (c.finger == "index" && c.joint == "PIP") {
      EXPECT_NEAR(*c.uncertainty_deg, 11.18, 0.01);
      EXPECT_EQ(c.verdict, "changed");  // 15 > 11.18
    } else if (c.finger == "index" && c.joint == "MCP") {
      EXPECT_EQ(c.verdict, "within uncertainty");  // 10 < 11.18
    } else {
      EXPECT_EQ(c.verdict, "not measured at both visits");
    }
  }
}

TEST(Trend, TheSvgEscapesAndTheCsvReadsBackAsAnAngleTable) {
  Visit v1;
  v1.id = 4;
  v1.date = "2026-01-05";
  v1.side = "right";
  v1.pose = "composite fist";
  Visit v2 = v1;
  v2.id = 9;
  v2.date = "2026-02-05";
  const VisitAngles a{v1, {{"ring", "DIP", 30.5, 20.0, 41.0, "ok", ""}, {"ring", "PIP", std::nullopt, 10.0, 60.0, "wide", "too wide"}}};
  const VisitAngles b{v2, {{"ring", "DIP", 50.25, 45.0, 55.5, "ok", ""}}};
  const std::string svg = trend_svg({a, b});
  EXPECT_NE(svg.find("ring DIP"), std::string::npos);
  EXPECT_EQ(std::count(svg.begin(), svg.end(), '<') - std::count(svg.begin(), svg.end(), '>'), 0);
  const Patient p{1, "P,\"7\"", "", ""};
  std::istringstream csv(angles_csv({{p, a}, {p, b}}, true));
  const stats::AngleTable table = stats::read_angle_table(csv, "study.csv");
  ASSERT_EQ(table.rows.size(), 3u);
  EXPECT_TRUE(table.has_hand);
  EXPECT_EQ(table.rows[0].key.subject, "P,\"7\"_2026-01-05");
  EXPECT_EQ(table.rows[0].key.hand, "right");
  EXPECT_EQ(table.rows[0].angle_deg, 30.5);
  EXPECT_EQ(table.rows[0].ci95_high, 41.0);
  EXPECT_FALSE(table.rows[1].angle_deg);
  EXPECT_EQ(table.rows[2].key.subject, "P,\"7\"_2026-02-05");
  EXPECT_EQ(table.rows[2].angle_deg, 50.25);
}

}  // namespace
}  // namespace hs::server
