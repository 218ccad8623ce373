#include "gate/pool.hpp"

#include "scene/utf8.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "gate/fd_io.hpp"
#include "targets/spawn_attributes.hpp"

extern char** environ;

namespace rasterproof::gate {

namespace {

using Clock = std::chrono::steady_clock;
volatile sig_atomic_t g_stop = 0;
// The first SIGINT / SIGTERM asks the run to stop where it can keep what it has; a second one,
// while a render or a judge that cannot be interrupted still runs (a driver busy for minutes),
// ends the process at once with status 130, and the exec target's programs with it.
void on_stop(int) {
  if (g_stop) {
    targets::kill_child_groups();  // an exec target's program this process waits for
    _exit(130);
  }
  g_stop = 1;
}

constexpr std::size_t kErrTail = 4096;

Clock::duration seconds(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}  // bytes of a worker's stderr kept for a crash report

std::string describe_exit(int status) {
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    const char* name = sigabbrev_np(sig);
    return std::string("worker killed by signal SIG") + (name ? name : std::to_string(sig).c_str());
  }
  if (WIFEXITED(status)) return "worker exited with status " + std::to_string(WEXITSTATUS(status));
  return "worker ended";
}

}  // namespace

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  signal(SIGPIPE, SIG_IGN);
}

bool stop_requested() { return g_stop != 0; }

WorkerPool::WorkerPool(std::vector<std::string> argv, int jobs, double timeout_s, double start_timeout_s,
                       std::vector<std::string> env)
    : argv_(std::move(argv)),
      timeout_s_(timeout_s),
      start_timeout_s_(start_timeout_s),
      workers_(std::size_t(std::max(1, jobs))) {
  if (const char* mb = std::getenv("RASTERPROOF_WORKER_MEMORY_MB"); mb && std::atof(mb) > 0)
    memory_limit_bytes_ = std::size_t(std::atof(mb) * (1 << 20));
  // The workers' environment: this process's, with the given settings replacing any of the same name.
  std::vector<std::string> names;
  for (const std::string& e : env) names.push_back(e.substr(0, e.find('=') + 1));
  for (char** p = environ; *p; ++p) {
    const std::string e(*p);
    const bool replaced =
        std::any_of(names.begin(), names.end(), [&](const std::string& n) { return e.rfind(n, 0) == 0; });
    if (!replaced) env_.push_back(e);
  }
  for (const std::string& e : env) env_.push_back(e);
}

WorkerPool::~WorkerPool() { stop(); }

bool WorkerPool::spawn(Worker& w) {
  int in[2], out[2], err[2];
  if (pipe2(in, O_CLOEXEC) != 0) return false;
  if (pipe2(out, O_CLOEXEC) != 0) {
    ::close(in[0]);
    ::close(in[1]);
    return false;
  }
  if (pipe2(err, O_CLOEXEC) != 0) {
    for (int fd : {in[0], in[1], out[0], out[1]}) ::close(fd);
    return false;
  }
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in[0], 0);
  posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, err[1], 2);
  posix_spawn_file_actions_adddup2(&fa, out[1], 3);
  posix_spawnattr_t attr;
  targets::init_child_spawn_attributes(attr);
  std::vector<char*> args;
  for (std::string& a : argv_) args.push_back(a.data());
  args.push_back(nullptr);
  std::vector<char*> envp;
  for (std::string& e : env_) envp.push_back(e.data());
  envp.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &fa, &attr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  posix_spawnattr_destroy(&attr);
  for (int fd : {in[0], out[1], err[1]}) ::close(fd);
  if (rc != 0) {
    for (int fd : {in[1], out[0], err[0]}) ::close(fd);
    start_error_ = "cannot start a worker (" + argv_[0] + "): " + std::strerror(rc);
    return false;
  }
  w = Worker{};
  w.pid = pid;
  w.in = in[1];
  w.out = out[0];
  w.err = err[0];
  fcntl(w.out, F_SETFL, O_NONBLOCK);
  fcntl(w.err, F_SETFL, O_NONBLOCK);
  w.deadline = Clock::now() + seconds(start_timeout_s_);
  return true;
}

bool WorkerPool::start(std::string& error) {
  for (Worker& w : workers_)
    if (!spawn(w)) {
      error = start_error_;
      return false;
    }
  // Every worker says hello (or why it cannot) before any scene is sent.
  while (true) {
    bool waiting = false;
    for (Worker& w : workers_) {
      if (w.pid < 0) {
        error = start_error_.empty() ? "a worker ended before it was ready" : start_error_;
        return false;
      }
      waiting = waiting || !w.said_hello;
    }
    if (!waiting) return true;
    if (stop_requested()) {
      interrupted_ = true;
      error = "interrupted";
      return false;
    }
    std::vector<pollfd> fds;
    for (Worker& w : workers_)
      if (!w.said_hello) fds.push_back({w.out, POLLIN, 0}), fds.push_back({w.err, POLLIN, 0});
    ::poll(fds.data(), fds.size(), poll_timeout_ms());
    for (Worker& w : workers_) {
      if (w.said_hello) continue;
      read_err(w);
      if (!read_out(w) && !w.said_hello) {
        error = start_error_.empty() ? describe_exit(0) : start_error_;
        if (!w.err_tail.empty()) error += "; its stderr: " + valid_utf8(w.err_tail);
        return false;
      }
      if (!w.said_hello && Clock::now() > w.deadline) {
        error = "a worker did not start within " + std::to_string(int(start_timeout_s_)) + " s";
        return false;
      }
    }
  }
}

// Takes the complete lines a worker has sent: its hello, or its current job's result.
void WorkerPool::take_lines(Worker& w) {
  for (std::size_t nl; (nl = w.out_buf.find('\n')) != std::string::npos;) {
    const std::string line = w.out_buf.substr(0, nl);
    w.out_buf.erase(0, nl + 1);
    const nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded()) continue;
    if (j.contains("hello")) {
      if (j["hello"].get<bool>()) {
        w.said_hello = true;
        if (hello_.is_null()) hello_ = j;
        // A scene sent before the hello has its time limit from now on.
        if (w.job) w.deadline = Clock::now() + seconds(job_timeout(*w.job));
      } else {
        start_error_ = j.value("error", "the worker could not start");
      }
      continue;
    }
    if (!w.job || j.value("id", std::size_t(-1)) != w.job->id) continue;
    // A batch's reply holds "results" (the campaign reads them from the reply), any other "result".
    Finished f{w.job->id, j.contains("result") ? reports::case_from_json(j["result"]) : reports::CaseResult{}, j};
    done_.push_back(std::move(f));
    w.job.reset();
  }
}

// Reads what a worker wrote on its result pipe; false when it has gone (the pipe closed).
bool WorkerPool::read_out(Worker& w) {
  char buf[65536];
  bool open = true;
  while (true) {
    const ssize_t n = ::read(w.out, buf, sizeof buf);
    if (n > 0) {
      w.out_buf.append(buf, std::size_t(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    open = n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK);
    break;
  }
  take_lines(w);
  if (open) return true;
  // EOF or error: the worker has gone, after what it completed.
  int status = 0;
  if (w.pid > 0) ::waitpid(w.pid, &status, 0);
  w.pid = -1;
  const std::string why = describe_exit(status);
  if (!w.said_hello && start_error_.empty()) start_error_ = why;
  worker_died(w, why, reports::Status::crash);
  return false;
}

// A worker that has exited although its result pipe is still open (a process it started holds
// it): its scene finishes as a Crash. True when it had exited.
bool WorkerPool::reaped(Worker& w) {
  int status = 0;
  if (::waitpid(w.pid, &status, WNOHANG) != w.pid) return false;
  w.pid = -1;
  char buf[65536];
  for (ssize_t n; (n = ::read(w.out, buf, sizeof buf)) > 0;) w.out_buf.append(buf, std::size_t(n));
  take_lines(w);  // results it sent before it ended
  worker_died(w, describe_exit(status), reports::Status::crash);
  return true;
}

void WorkerPool::read_err(Worker& w) {
  if (w.err < 0) return;
  char buf[8192];
  while (true) {
    const ssize_t n = ::read(w.err, buf, sizeof buf);
    if (n > 0) {
      w.err_tail.append(buf, std::size_t(n));
      if (w.err_tail.size() > kErrTail) w.err_tail.erase(0, w.err_tail.size() - kErrTail);
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n == 0) {
      ::close(w.err);
      w.err = -1;
    }
    return;
  }
}

// A worker has ended (or been killed): its scene, if any, finishes with `status`.
void WorkerPool::worker_died(Worker& w, const std::string& why, reports::Status status) {
  read_err(w);
  if (w.job) {
    reports::CaseResult c;
    c.name = w.job->name;
    c.path = w.job->path;
    c.status = status;
    c.attempts = 1;
    c.message = why;
    c.stderr_tail = valid_utf8(w.err_tail);
    if (status == reports::Status::timeout) c.seconds = timeout_s_;
    done_.push_back({w.job->id, std::move(c), nullptr});
    w.job.reset();
  }
  close_worker(w);
}

void WorkerPool::close_worker(Worker& w) {
  for (int* fd : {&w.in, &w.out, &w.err})
    if (*fd >= 0) {
      ::close(*fd);
      *fd = -1;
    }
  if (w.pid > 0) {
    ::kill(-w.pid, SIGKILL);
    ::kill(w.pid, SIGKILL);
    int status = 0;
    ::waitpid(w.pid, &status, 0);
    w.pid = -1;
  }
  w.out_buf.clear();
  w.err_tail.clear();
  w.said_hello = false;
}

// The worker's resident set (/proc/PID/statm, its second field in pages) above the memory limit;
// false when it cannot be read.
bool WorkerPool::over_memory_limit(const Worker& w) const {
  std::ifstream statm("/proc/" + std::to_string(w.pid) + "/statm");
  std::size_t pages = 0, resident = 0;
  if (!(statm >> pages >> resident)) return false;
  return resident * std::size_t(::sysconf(_SC_PAGESIZE)) > memory_limit_bytes_;
}

// Sends queued jobs to idle workers, starting a fresh worker in place of a dead one.
void WorkerPool::dispatch() {
  for (Worker& w : workers_) {
    if (queue_.empty()) return;
    if (w.job) continue;
    if (w.pid < 0 && !spawn(w)) continue;
    Job job = std::move(queue_.front());
    queue_.pop_front();
    nlohmann::json req = job.request.is_object() ? job.request : nlohmann::json::object();
    req["id"] = job.id;
    req["name"] = job.name;
    req["path"] = job.path;
    // Until its hello a fresh worker has the start-up limit; the scene's own starts at the hello.
    w.deadline = Clock::now() + seconds(w.said_hello ? job_timeout(job) : start_timeout_s_);
    w.job = std::move(job);
    if (!write_all(w.in, req.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n")) {
      int status = 0;
      ::waitpid(w.pid, &status, 0);
      w.pid = -1;
      worker_died(w, describe_exit(status), reports::Status::crash);
    }
  }
}

int WorkerPool::poll_timeout_ms() const {
  auto nearest = Clock::time_point::max();
  for (const Worker& w : workers_)
    if (w.pid > 0 && (w.job || !w.said_hello)) nearest = std::min(nearest, w.deadline);
  if (nearest == Clock::time_point::max()) return 1000;
  const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(nearest - Clock::now()).count();
  return int(std::clamp<long long>(ms + 1, 0, 1000));
}

std::optional<Finished> WorkerPool::next() {
  while (true) {
    if (!done_.empty()) {
      Finished f = std::move(done_.front());
      done_.pop_front();
      return f;
    }
    if (stop_requested()) {
      interrupted_ = true;
      return std::nullopt;
    }
    dispatch();
    if (!done_.empty()) continue;
    const bool busy = std::any_of(workers_.begin(), workers_.end(), [](const Worker& w) { return bool(w.job); });
    if (!busy && queue_.empty()) return std::nullopt;
    std::vector<pollfd> fds;
    for (Worker& w : workers_) {
      if (w.pid < 0) continue;
      fds.push_back({w.out, POLLIN, 0});
      if (w.err >= 0) fds.push_back({w.err, POLLIN, 0});
    }
    ::poll(fds.data(), fds.size(), poll_timeout_ms());
    for (Worker& w : workers_) {
      if (w.pid < 0) continue;
      read_err(w);
      const bool had_job = bool(w.job);
      if (!read_out(w)) continue;
      if (reaped(w)) continue;
      // A job just finished: a worker grown past the limit is replaced (dispatch starts a fresh one).
      if (had_job && !w.job && over_memory_limit(w)) {
        close_worker(w);
        continue;
      }
      if (w.job && Clock::now() > w.deadline) {
        const double limit = job_timeout(*w.job);
        worker_died(w,
                    "no result within " + std::to_string(limit).substr(0, std::to_string(limit).find('.') + 2) +
                        " s: the worker was killed",
                    reports::Status::timeout);
      }
    }
  }
}

std::vector<std::string> WorkerPool::finish(double grace_s) {
  std::vector<std::string> problems;
  for (Worker& w : workers_)
    if (w.in >= 0) {
      ::close(w.in);
      w.in = -1;
    }
  const auto deadline = Clock::now() + seconds(grace_s);
  for (Worker& w : workers_) {
    while (w.pid > 0) {
      int status = 0;
      if (::waitpid(w.pid, &status, WNOHANG) == w.pid) {
        w.pid = -1;
        read_err(w);
        if (!(WIFEXITED(status) && WEXITSTATUS(status) == 0))
          problems.push_back(describe_exit(status) + " at the end of the run" +
                             (w.err_tail.empty() ? "" : "; its stderr: " + valid_utf8(w.err_tail)));
        break;
      }
      if (Clock::now() > deadline) {
        problems.push_back("a worker did not exit within " + std::to_string(int(grace_s)) +
                           " s of the end of the run: killed");
        break;
      }
      read_err(w);
      pollfd p{w.err, POLLIN, 0};
      ::poll(&p, w.err >= 0 ? 1 : 0, 20);
    }
    close_worker(w);
  }
  return problems;
}

void WorkerPool::stop() {
  for (Worker& w : workers_) close_worker(w);
}

}  // namespace rasterproof::gate
