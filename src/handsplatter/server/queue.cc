#include "handsplatter/server/queue.h"

#include <signal.h>
#include <spawn.h>
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "handsplatter/core/error.h"
#include "handsplatter/core/file_util.h"
#include "handsplatter/core/log.h"
#include "handsplatter/core/subprocess.h"
#include "handsplatter/report/measure_result.h"

extern char** environ;

namespace hs::server {

namespace {

// A measurement's stages as its log names them, with the share of a typical run each takes
// (the measure benchmark: COLMAP about half, the masks a fifth).
struct StageShare {
  std::string_view name;
  int percent;
};
constexpr std::array<StageShare, 6> kStages{{
    {"images", 3}, {"poses", 50}, {"landmarks", 12}, {"masks", 20}, {"splats", 10}, {"results", 5}}};

// The last lines of a measurement's log (its own progress lines and errors are near the end).
std::vector<std::string> last_lines(const std::filesystem::path& log) {
  std::vector<std::string> lines;
  std::istringstream in(tail_of_file(log, 200));
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

// The command line of a live process; empty for a zombie or when there is none.
std::string command_line(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/cmdline", std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::replace(text.begin(), text.end(), '\0', ' ');
  return text;
}

// What an earlier server left running of this visit is killed, and waited for until it has let
// go of the workspace (its lock goes with its last process).
void kill_leftover(const Visit& visit, const std::filesystem::path& workspace) {
  if (!visit.process_group || *visit.process_group <= 1) return;
  const auto group = static_cast<pid_t>(*visit.process_group);
  if (command_line(group).find(workspace.string()) == std::string::npos) return;  // not ours any more
  log_warning("serve: stopping the measurement of visit " + std::to_string(visit.id) + " that a stopped server left running");
  kill(-group, SIGKILL);
  for (int i = 0; i < 200 && !command_line(group).empty(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

}  // namespace

MeasureProgress read_progress(const std::filesystem::path& log) {
  const std::vector<std::string> lines = last_lines(log);
  MeasureProgress progress{"waiting", 0};
  for (auto line = lines.rbegin(); line != lines.rend(); ++line) {
    if (line->rfind("results in ", 0) == 0) return {"results", 100};
    const std::size_t colon = line->find(':');
    if (colon == std::string::npos) continue;
    const std::string_view name = std::string_view(*line).substr(0, colon);
    int before = 0;
    for (const StageShare& stage : kStages) {
      if (stage.name == name) {
        int within = 0;
        const std::size_t pct = line->find('%');
        if (pct != std::string::npos && pct > colon) {
          within = std::clamp(std::atoi(line->substr(colon + 1, pct - colon - 1).c_str()), 0, 100);
        }
        return {std::string(name), std::min(99, before + stage.percent * within / 100)};
      }
      before += stage.percent;
    }
  }
  return progress;
}

std::string failure_reason(const std::filesystem::path& log, int exit_code) {
  const std::vector<std::string> lines = last_lines(log);
  for (auto line = lines.rbegin(); line != lines.rend(); ++line) {
    if (line->rfind("handsplatter: ", 0) == 0) return line->substr(14);
  }
  return exit_code > 128 ? "the measurement was killed (signal " + std::to_string(exit_code - 128) + ")"
                         : "the measurement failed (exit code " + std::to_string(exit_code) + ")";
}

MeasureQueue::MeasureQueue(Store& store, QueueOptions options) : store_(store), options_(std::move(options)) {
  options_.workers = std::max(1, options_.workers);
}

MeasureQueue::~MeasureQueue() { stop(); }

void MeasureQueue::start() {
  for (const Visit& v : store_.requeue_running()) {
    kill_leftover(v, visit_workspace(options_.data_dir, v.id));
    log_info("serve: visit " + std::to_string(v.id) + " was interrupted; it is queued again");
  }
  stopping_ = false;
  for (int i = 0; i < options_.workers; ++i) threads_.emplace_back([this] { work(); });
}

void MeasureQueue::notify() { wake_.notify_all(); }

void MeasureQueue::stop() {
  if (threads_.empty()) return;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
    for (const std::int64_t group : running_groups_) kill(static_cast<pid_t>(-group), SIGKILL);
  }
  wake_.notify_all();
  for (std::thread& t : threads_) t.join();
  threads_.clear();
  store_.requeue_running();
}

void MeasureQueue::work() {
  while (!stopping_) {
    std::optional<Visit> visit;
    {
      std::lock_guard lock(mutex_);
      if (!stopping_) visit = store_.claim_next();
    }
    if (!visit) {
      std::unique_lock lock(mutex_);
      wake_.wait_for(lock, std::chrono::seconds(2), [this] { return stopping_.load(); });
      continue;
    }
    try {
      run(*visit);
    } catch (const Error& e) {
      store_.fail(visit->id, e.what_part() + (e.where().empty() ? "" : ": " + e.where()));
    }
  }
}

void MeasureQueue::run(const Visit& visit) {
  const std::filesystem::path& data = options_.data_dir;
  const std::optional<Patient> patient = store_.patient(visit.patient_id);
  if (!patient) return;  // deleted meanwhile; the visit went with it
  std::filesystem::path input = visit_inputs(data, visit.id);
  std::filesystem::create_directories(input);
  // Numbered in the order the browser sent them (a phone's roll: the order taken), which the
  // landmark recovery reads as neighbours along the arc; the content names alone would shuffle it.
  int index = 0;
  for (const Upload& u : store_.uploads(visit.id)) {
    char number[16];
    std::snprintf(number, sizeof number, "%03d_", index++);
    const std::filesystem::path link = visit_inputs(data, visit.id) / (number + u.stored_name);
    if (!std::filesystem::exists(link)) std::filesystem::create_hard_link(uploads_folder(data) / u.stored_name, link);
    if (u.kind == "video") input = link;
  }
  const std::filesystem::path workspace = visit_workspace(data, visit.id);
  const std::filesystem::path log = visit_log(data, visit.id);
  std::vector<std::string> argv = {options_.measure_binary.string(), "measure", input.string(), "--out",
                                   workspace.string(), "--subject", patient->clinic_id, "--hand", visit.side};
  argv.insert(argv.end(), options_.measure_arguments.begin(), options_.measure_arguments.end());
  std::vector<char*> argp;
  for (std::string& a : argv) argp.push_back(a.data());
  argp.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  // A group of its own (a Ctrl-C or kill of ours is not its), and none of the signals the
  // server blocks for its own stopping blocked in it.
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK);
  posix_spawnattr_setpgroup(&attributes, 0);
  sigset_t none;
  sigemptyset(&none);
  posix_spawnattr_setsigmask(&attributes, &none);
  pid_t pid = 0;
  int spawned = 0;
  {
    std::lock_guard lock(mutex_);
    if (stopping_) {
      posix_spawn_file_actions_destroy(&actions);
      posix_spawnattr_destroy(&attributes);
      return;
    }
    spawned = posix_spawn(&pid, argp[0], &actions, &attributes, argp.data(), environ);
    if (spawned == 0) running_groups_.push_back(pid);
  }
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  if (spawned != 0) {
    store_.fail(visit.id, "cannot start the measurement (" + options_.measure_binary.string() + ")");
    return;
  }
  store_.set_process_group(visit.id, pid);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  bool stopped = false;
  {
    std::lock_guard lock(mutex_);
    std::erase(running_groups_, static_cast<std::int64_t>(pid));
    stopped = stopping_;
  }
  if (stopped) return;  // stop() puts it back in the queue
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  if (code != 0) {
    store_.fail(visit.id, failure_reason(log, code));
    return;
  }
  const MeasureResult result = read_measure_result(workspace / "result.json");
  std::vector<VisitAngle> angles;
  for (const ResultAngle& a : result.angles) {
    angles.push_back(VisitAngle{a.finger, a.joint, a.angle_deg, a.ci95_low, a.ci95_high, a.qc, a.why});
  }
  store_.finish(visit.id, angles);
}

}  // namespace hs::server
