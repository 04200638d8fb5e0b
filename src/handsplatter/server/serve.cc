#include "handsplatter/server/serve.h"

#include <httplib.h>
#include <pthread.h>
#include <signal.h>

#include <thread>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/log.h"
#include "handsplatter/server/data_folder.h"
#include "handsplatter/server/queue.h"

namespace hs::server {

void parse_listen(const std::string& text, std::string& host, int& port) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size()) {
    throw UsageError("expected HOST:PORT, e.g. 127.0.0.1:8080 or 0.0.0.0:8080", "--listen " + text);
  }
  host = text.substr(0, colon);
  if (host.size() > 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  const std::string digits = text.substr(colon + 1);
  if (digits.size() > 5 || digits.find_first_not_of("0123456789") != std::string::npos || std::stoi(digits) > 65535) {
    throw UsageError("the port must be a number from 0 to 65535", "--listen " + text);
  }
  port = std::stoi(digits);
}

void serve(const ServeOptions& options, const std::function<void(int port)>& ready) {
  const std::filesystem::path& data = options.app.data_dir;
  std::filesystem::create_directories(uploads_folder(data));
  // One server a data folder: a second one's start would put the first's running measurements
  // back in the queue.
  const FileLock lock(data / "serve.lock", "another `handsplatter serve` is using this data folder");
  Store store(data);
  const int tidied = tidy_data_folder(store, data);
  if (tidied > 0) log_info("serve: removed " + std::to_string(tidied) + " files an interrupted server left half written");

  std::unique_ptr<httplib::Server> http;
  if (options.tls_cert) {
    auto tls = std::make_unique<httplib::SSLServer>(options.tls_cert->c_str(), options.tls_key->c_str());
    if (!tls->is_valid()) throw Error("cannot start TLS with this certificate and key", options.tls_cert->string());
    http = std::move(tls);
  } else {
    http = std::make_unique<httplib::Server>();
  }
  MeasureQueue queue(store, QueueOptions{data, options.measure_binary, options.workers, {}});
  AppOptions app_options = options.app;
  app_options.secure_cookies = options.tls_cert.has_value();
  App app(store, &queue, app_options);

  const int threads = options.http_threads;
  http->new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
  const auto limits = options.app.uploads;
  // The whole request, as received and as unpacked (a gzip-encoded body is refused once its
  // inflated size passes this, so a small "zip bomb" cannot fill the memory).
  http->set_payload_max_length(static_cast<std::size_t>(limits.max_request_bytes()));
  http->set_read_timeout(60, 0);
  http->set_write_timeout(60, 0);
  const auto handler = [&app](const httplib::Request& req, httplib::Response& res) { app.handle(req, res); };
  http->Get(".*", handler);
  http->Post(".*", handler);
  http->set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string why = res.status == 413 ? "the upload is larger than the server accepts"
                            : res.status == 404 ? "no such page"
                                                : "the request was not understood";
    res.set_content("{\"error\":\"" + why + "\"}", "application/json");
  });
  http->set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    res.status = 500;
    res.set_content("{\"error\":\"the server could not answer\"}", "application/json");
  });

  const int port = options.port == 0 ? http->bind_to_any_port(options.host.c_str())
                                     : (http->bind_to_port(options.host.c_str(), options.port) ? options.port : -1);
  if (port < 0) {
    throw Error("cannot listen (is another server on the port, or the address not this machine's?)",
                options.host + ":" + std::to_string(options.port));
  }

  // SIGINT and SIGTERM are taken by one thread that stops the server; every other thread
  // (httplib's pool, the workers) has them blocked.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::thread watcher([&] {
    int signal = 0;
    sigwait(&stop_signals, &signal);
    if (signal == SIGINT || signal == SIGTERM) {
      log_info("serve: stopping");
      http->stop();
    }
  });
  queue.start();
  log_info("serve: listening on " + std::string(options.tls_cert ? "https" : "http") + "://" + options.host + ":" +
           std::to_string(port) + "/ (data in " + data.string() + ", " + std::to_string(queue.workers()) +
           " measurement worker" + (queue.workers() == 1 ? "" : "s") + ")");
  if (ready) ready(port);
  const bool listened = http->listen_after_bind();
  queue.stop();
  // The watcher waits for a signal that may never come when the server stopped by itself.
  pthread_kill(watcher.native_handle(), SIGTERM);
  watcher.join();
  pthread_sigmask(SIG_UNBLOCK, &stop_signals, nullptr);
  if (!listened) throw Error("the server stopped listening", options.host + ":" + std::to_string(port));
}

}  // namespace hs::server
