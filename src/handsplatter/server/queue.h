// The measurements behind the pages: a fixed number of worker threads take the oldest queued
// visit, run `handsplatter measure` on its uploads in its own workspace (a child process in a
// process group of its own, its output in the visit's measure.log), and store its angles. The
// workspace resumes, so a visit interrupted by a crash or a `kill -9` of the server is simply
// run again: start() kills whatever such a server left running (the process group recorded in
// the visit, checked to be that visit's measurement) and puts those visits back in the queue.
// The files it reads and writes are where server/data_folder.h says.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "handsplatter/server/data_folder.h"
#include "handsplatter/server/store.h"

namespace hs::server {

struct QueueOptions {
  std::filesystem::path data_dir;
  std::filesystem::path measure_binary;  // the handsplatter binary itself
  int workers = 1;
  std::vector<std::string> measure_arguments;  // extra options for every measurement
};

// Where a measurement is, read from its log: the stage it is in and the share of the whole
// done (by how long each stage usually takes).
struct MeasureProgress {
  std::string stage;  // "waiting", "images", "poses", "landmarks", ..., "results"
  int percent = 0;
};
MeasureProgress read_progress(const std::filesystem::path& log);

// The measurement's own last error line ("handsplatter: ...") from its log, or a summary.
std::string failure_reason(const std::filesystem::path& log, int exit_code);

class MeasureQueue {
 public:
  MeasureQueue(Store& store, QueueOptions options);
  ~MeasureQueue();  // stop()
  MeasureQueue(const MeasureQueue&) = delete;
  MeasureQueue& operator=(const MeasureQueue&) = delete;

  // Requeues what a previous server left running, then starts the workers.
  void start();
  // Wakes a worker for a new visit.
  void notify();
  // Stops the workers; running measurements are killed and go back to the queue.
  void stop();
  int workers() const { return options_.workers; }

 private:
  void work();
  void run(const Visit& visit);
  Store& store_;
  QueueOptions options_;
  std::vector<std::thread> threads_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<bool> stopping_{false};
  std::vector<std::int64_t> running_groups_;  // guarded by mutex_
};

}  // namespace hs::server
