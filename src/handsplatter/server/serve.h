// `handsplatter serve`: the database, the measurement queue and the web application behind one
// HTTP(S) server (cpp-httplib's, its thread pool answering the pages while the workers measure),
// until SIGINT or SIGTERM. A measurement in progress then goes back to the queue; a server
// killed outright (kill -9, a power cut) is recovered by the next start the same way
// (server/queue.h, server/data_folder.h).
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "handsplatter/server/app.h"

namespace hs::server {

struct ServeOptions {
  std::string host = "127.0.0.1";
  int port = 8080;
  std::optional<std::filesystem::path> tls_cert, tls_key;  // both or neither
  int workers = 1;
  int http_threads = 64;  // a connection a thread: each browser keeps one open while it browses
  std::filesystem::path measure_binary;
  AppOptions app;
};

// "HOST:PORT" (an IPv6 host in brackets); hs::UsageError naming --listen otherwise.
void parse_listen(const std::string& text, std::string& host, int& port);

// Serves until a SIGINT or SIGTERM; `ready(port)` is called once the socket listens (the port
// chosen when `port` is 0). hs::Error when the socket cannot be bound, TLS cannot start or
// another server has the data folder (a lock, dropped by the kernel however the holder ends).
void serve(const ServeOptions& options, const std::function<void(int port)>& ready = {});

}  // namespace hs::server
