// The routes as the HTTP server's thread pool calls them: many requests at once on one App and
// one Store (sign-ins with the rate limiter's shared map, patients added and read, visits
// uploaded and listed, progress asked for), in the ThreadSanitizer tree too. Every answer must
// be the one a lone request gets, and every record must be there once.
#include <gtest/gtest.h>
#include <httplib.h>
#include <unistd.h>

#include <atomic>
#include <opencv2/imgcodecs.hpp>
#include <thread>

#include "handsplatter/server/app.h"

namespace hs::server {
namespace {

namespace fs = std::filesystem;

TEST(Concurrency, ManyRequestsAtOnceKeepEveryRecord) {
  const fs::path dir = fs::temp_directory_path() / ("hs_server_concurrency_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  Store store(dir);
  AppOptions options;
  options.data_dir = dir;
  App app(store, nullptr, options);
  const auto user = store.add_user("ann", "a long enough password", true);
  std::string csrf;
  const std::string token = store.start_session(user, 3600, csrf);
  std::vector<std::string> photos;
  for (int i = 0; i < 8; ++i) {
    std::vector<unsigned char> bytes;
    cv::imencode(".png", cv::Mat(24, 32, CV_8UC3, cv::Scalar(i * 30, 100, 200 - i * 20)), bytes);
    photos.emplace_back(bytes.begin(), bytes.end());
  }
  auto send = [&](const std::string& method, const std::string& path, std::multimap<std::string, std::string> params,
                  bool with_photos = false) {
    httplib::Request r;
    r.method = method;
    r.path = path;
    r.remote_addr = "10.0.0." + std::to_string(path.size() % 7);
    r.headers.emplace("Cookie", "hs_session=" + token);
    params.emplace("csrf", csrf);
    for (const auto& [k, v] : params) r.params.emplace(k, v);
    if (with_photos) {
      for (std::size_t i = 0; i < photos.size(); ++i) {
        r.files.emplace("photos", httplib::MultipartFormData{"photos", photos[i], "p" + std::to_string(i) + ".png", "image/png"});
      }
    }
    httplib::Response res;
    app.handle(r, res);
    return res.status;
  };
  constexpr int kThreads = 6, kEach = 8;
  std::atomic<int> wrong{0}, refused{0}, limited{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      for (int i = 0; i < kEach; ++i) {
        const std::string id = "T" + std::to_string(t) + "-" + std::to_string(i);
        if (send("POST", "/patients", {{"clinic_id", id}}) != 303) ++wrong;
        if (send("GET", "/", {}) != 200) ++wrong;
        const int login = send("POST", "/login", {{"user", "nobody" + id}, {"password", "a wrong password"}});
        if (login == 401) ++refused;
        else if (login == 429) ++limited;
        else ++wrong;
      }
      if (send("POST", "/patients/1/visits", {{"date", "2026-01-0" + std::to_string(t + 1)}, {"side", "left"}, {"pose", "rest"}},
               true) != 303) {
        ++wrong;
      }
      if (send("GET", "/patients/1", {}) != 200) ++wrong;
    });
  }
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(wrong.load(), 0);
  // All from one address: exactly the rate limit's five are tried, however they interleave.
  EXPECT_EQ(refused.load(), options.login_failures);
  EXPECT_EQ(limited.load(), kThreads * kEach - options.login_failures);
  EXPECT_EQ(store.patient_summaries().size(), static_cast<std::size_t>(kThreads * kEach));
  EXPECT_EQ(store.visits(1).size(), static_cast<std::size_t>(kThreads));
  // The same eight photos in every visit: stored once.
  int stored = 0;
  for (const auto& entry : fs::directory_iterator(uploads_folder(dir))) stored += entry.is_regular_file();
  EXPECT_EQ(stored, 8);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace hs::server
