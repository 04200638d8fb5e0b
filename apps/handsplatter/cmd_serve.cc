// `handsplatter serve`: the clinic's web application (src/handsplatter/server): patients,
// visits, uploads measured in the background, progress over time. Also its two chores:
// `--add-user NAME` (the first account, from the command line) and `--backup DIR`.
#include <termios.h>
#include <unistd.h>

#include <iostream>
#include <string>
#include <thread>

#include "commands.h"
#include "handsplatter/core/error.h"
#include "handsplatter/core/log.h"
#include "handsplatter/server/credentials.h"
#include "handsplatter/server/data_folder.h"
#include "handsplatter/server/serve.h"
#include "handsplatter/server/uploads.h"

namespace hs::cli {

namespace {

struct ServeArgs {
  std::filesystem::path data = "handsplatter-data";
  std::string listen = "127.0.0.1:8080";
  std::filesystem::path tls_cert, tls_key;
  int workers = std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / 4);
  std::string add_user;
  bool admin = false;
  std::filesystem::path backup;
  std::int64_t max_file_mb = server::UploadLimits{}.max_file_bytes >> 20;
  std::int64_t max_video_mb = server::UploadLimits{}.max_video_bytes >> 20;
  int max_files = server::UploadLimits{}.max_files;
  int http_threads = server::ServeOptions{}.http_threads;
};

// A password from standard input: asked for twice, unechoed, on a terminal; one line otherwise
// (a script's pipe).
std::string read_password() {
  if (!isatty(STDIN_FILENO)) {
    std::string line;
    std::getline(std::cin, line);
    return line;
  }
  termios old{};
  tcgetattr(STDIN_FILENO, &old);
  termios quiet = old;
  quiet.c_lflag &= ~static_cast<tcflag_t>(ECHO);
  tcsetattr(STDIN_FILENO, TCSANOW, &quiet);
  std::string first, second;
  std::cerr << "password: " << std::flush;
  std::getline(std::cin, first);
  std::cerr << "\nagain: " << std::flush;
  std::getline(std::cin, second);
  std::cerr << "\n";
  tcsetattr(STDIN_FILENO, TCSANOW, &old);
  if (first != second) throw UsageError("the two passwords differ", "--add-user");
  return first;
}

void run_serve(const ServeArgs& a) {
  if (!a.backup.empty()) {
    server::backup_data_folder(a.data, a.backup);
    log_info("backup of " + a.data.string() + " in " + a.backup.string());
    return;
  }
  if (!a.add_user.empty()) {
    std::filesystem::create_directories(a.data);
    server::Store store(a.data);
    const bool first = store.user_count() == 0;
    const std::string password = read_password();
    if (!server::acceptable_password(password)) throw UsageError("a password needs 10 to 1024 characters", "--add-user");
    store.add_user(a.add_user, password, a.admin || first);
    store.audit("(command line)", "create", "user " + a.add_user, a.admin || first ? "administrator" : "clinician");
    log_info("added " + a.add_user + (a.admin || first ? " (administrator)" : ""));
    return;
  }
  server::ServeOptions o;
  server::parse_listen(a.listen, o.host, o.port);
  if (a.tls_cert.empty() != a.tls_key.empty()) throw UsageError("give both --tls-cert and --tls-key, or neither", "--tls-cert");
  if (!a.tls_cert.empty()) {
    o.tls_cert = a.tls_cert;
    o.tls_key = a.tls_key;
  }
  const bool loopback = o.host == "127.0.0.1" || o.host == "::1" || o.host == "localhost";
  if (!loopback && !o.tls_cert) {
    log_warning("serve: listening on " + a.listen + " without TLS: passwords and patients' data cross the network "
                "readable by anyone on it. Give --tls-cert and --tls-key, or put a TLS reverse proxy in front "
                "(docs/SECURITY.md)");
  }
  if (a.workers < 1) throw UsageError("at least one worker", "--workers");
  o.workers = a.workers;
  if (a.http_threads < 1) throw UsageError("at least one thread", "--http-threads");
  o.http_threads = a.http_threads;
  if (a.max_file_mb < 1 || a.max_video_mb < 1 || a.max_files < 1) throw UsageError("upload limits must be positive", "--max-file-mb");
  o.app.uploads.max_file_bytes = a.max_file_mb << 20;
  o.app.uploads.max_video_bytes = a.max_video_mb << 20;
  o.app.uploads.max_files = a.max_files;
  o.measure_binary = std::filesystem::read_symlink("/proc/self/exe");
  o.app.data_dir = std::filesystem::absolute(a.data);
  {
    std::filesystem::create_directories(a.data);
    server::Store store(a.data);
    if (store.user_count() == 0) {
      throw UsageError("no user can sign in yet: add the first (an administrator) with `handsplatter serve --data " +
                           a.data.string() + " --add-user NAME`",
                       "--add-user");
    }
  }
  server::serve(o);
}

}  // namespace

void register_serve(CLI::App& app) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* cmd = app.add_subcommand(
      "serve",
      "The clinic's web application on this computer: patients, visits, photos or a video uploaded from any browser "
      "(a phone's too) and measured in the background, each joint's progress over the visits. Data stay in --data.");
  cmd->add_option("--data", args->data, "The data folder: database, uploads, measurements")->capture_default_str();
  cmd->add_option("--listen", args->listen,
                  "HOST:PORT to listen on; 0.0.0.0:PORT for the clinic's network (then give --tls-cert and --tls-key)")
      ->capture_default_str();
  cmd->add_option("--tls-cert", args->tls_cert, "PEM certificate (chain) for HTTPS")->check(CLI::ExistingFile);
  cmd->add_option("--tls-key", args->tls_key, "PEM private key for HTTPS")->check(CLI::ExistingFile);
  cmd->add_option("--workers", args->workers, "Measurements run at once (default: a quarter of the cores, at least 1)")
      ->capture_default_str();
  cmd->add_option("--http-threads", args->http_threads,
                  "Connections answered at once (each browser keeps one open while it browses)")
      ->capture_default_str();
  cmd->add_option("--max-file-mb", args->max_file_mb, "Largest photo accepted, MB")->capture_default_str();
  cmd->add_option("--max-video-mb", args->max_video_mb, "Largest video accepted, MB")->capture_default_str();
  cmd->add_option("--max-files", args->max_files, "Most files a visit takes")->capture_default_str();
  cmd->add_option("--add-user", args->add_user,
                  "Add an account and exit (the password is read from standard input); the first account is an "
                  "administrator");
  cmd->add_flag("--admin", args->admin, "With --add-user: an administrator (manages accounts, reads the audit log)");
  cmd->add_option("--backup", args->backup,
                  "Copy the data folder, consistently, into this new folder while the server runs, and exit");
  cmd->callback([args] { run_serve(*args); });
}

}  // namespace hs::cli
