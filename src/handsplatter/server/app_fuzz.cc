// libFuzzer over every route of the web application (server/app.h), signed in or not, with or
// without the CSRF token, with form fields and an uploaded file made of the input. The request
// arrives as the HTTP library hands it over; its parsing (request line, headers, multipart) is
// the library's. A crash, a sanitizer report or a 500 (an answer the handlers did not decide)
// is a finding.
//
// Input: one flags byte (bits 0-1 the method GET POST HEAD PUT, bit 2 the session's cookie,
// bit 3 its CSRF token, bit 4 the last field as an uploaded file), then NUL-separated parts:
// the path, then field names and values in turn.
#include <unistd.h>

#include <httplib.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "handsplatter/server/app.h"

namespace {

struct World {
  std::filesystem::path dir;
  std::unique_ptr<hs::server::Store> store;
  std::unique_ptr<hs::server::App> app;
  std::string token, csrf;
};

World& world() {
  static World* w = [] {
    auto* made = new World;
    made->dir = std::filesystem::temp_directory_path() / ("hs_fuzz_app_" + std::to_string(getpid()));
    std::filesystem::remove_all(made->dir);
    std::filesystem::create_directories(made->dir);
    made->store = std::make_unique<hs::server::Store>(made->dir);
    const auto admin = made->store->add_user("admin", "the fuzzer's password", true);
    made->token = made->store->start_session(admin, 3600, made->csrf);
    const auto patient = made->store->add_patient("P-1", "a patient");
    const auto visit = made->store->add_visit({patient, "2026-01-01", "left", "rest", "note"}, {});
    made->store->claim_next();
    made->store->finish(visit, {{"index", "PIP", 40.0, 35.0, 45.0, "ok", ""}});
    hs::server::AppOptions options;
    options.data_dir = made->dir;
    options.uploads.max_file_bytes = 1 << 20;
    options.uploads.max_files = 10;
    // Every sign-in refused before its password is hashed: argon2id's tenth of a second per try
    // would leave no time for the routes.
    options.login_failures = 0;
    made->app = std::make_unique<hs::server::App>(*made->store, nullptr, options);
    return made;
  }();
  return *w;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 2) return 0;
  World& w = world();
  const std::uint8_t flags = data[0];
  std::vector<std::string> parts(1);
  for (std::size_t i = 1; i < size; ++i) {
    if (data[i] == 0) {
      parts.emplace_back();
    } else {
      parts.back() += static_cast<char>(data[i]);
    }
  }
  httplib::Request request;
  static const char* const kMethods[] = {"GET", "POST", "HEAD", "PUT"};
  request.method = kMethods[flags & 3];
  request.path = parts[0].starts_with("/") ? parts[0] : "/" + parts[0];
  request.remote_addr = "127.0.0.1";
  request.headers.emplace("Host", "localhost");
  if (flags & 4) request.headers.emplace("Cookie", "hs_session=" + w.token);
  if (flags & 8) request.params.emplace("csrf", w.csrf);
  std::size_t fields = parts.size() - 1;
  const bool upload = (flags & 16) != 0 && fields >= 2;
  if (upload) fields -= 2;
  for (std::size_t i = 1; i + 1 <= fields; i += 2) request.params.emplace(parts[i], parts[i + 1]);
  if (upload) {
    request.files.emplace("photos", httplib::MultipartFormData{"photos", parts.back(), parts[parts.size() - 2], "image/png"});
  }
  httplib::Response response;
  w.app->handle(request, response);
  if (response.status < 200 || response.status >= 500) std::abort();
  return 0;
}
