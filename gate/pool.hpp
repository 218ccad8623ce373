// A pool of worker processes (gate/worker.hpp) that judge scenes in parallel, so that a target
// which aborts, corrupts memory, loses its device or hangs costs one scene its status and never
// the run: a worker that dies mid-scene gives that scene Crash (with its exit status or signal
// and the tail of its standard error), one that outlives the time limit is killed and gives
// Timeout; the pool then starts a fresh worker for the scenes still queued.
//
// Workers are started with posix_spawn (a fresh program image: no driver state is inherited)
// in a process group of their own, so a Ctrl-C at the terminal reaches the gate alone, which
// stops them itself (stop()).
#pragma once

#include <sys/types.h>

#include <chrono>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "reports/results.hpp"

namespace rasterproof::gate {

struct Job {
  std::size_t id = 0;
  std::string name, path;
  nlohmann::json request;  // further keys of the request (gate/worker.hpp), e.g. a generated case's
  double timeout_s = 0;    // this job's time limit; 0: the pool's
};

struct Finished {
  std::size_t id = 0;
  reports::CaseResult result;
  nlohmann::json reply;  // the worker's whole reply (a reduction's scene and figures); null on a crash or timeout
};

class WorkerPool {
 public:
  // A worker whose resident memory exceeds this after a job is replaced by a fresh one: a driver
  // may keep what every scene compiled (zink on lavapipe grew by 9 MB a second in a campaign,
  // docs/targets.md), and a campaign runs for hours. RASTERPROOF_WORKER_MEMORY_MB sets another
  // limit (docs/gate.md).
  static constexpr std::size_t kWorkerMemoryLimitBytes = std::size_t(2) << 30;

  // `argv`: the worker's full command line (program first). `timeout_s`: limit per scene;
  // `start_timeout_s`: limit for a worker to say hello (building a Vulkan device takes a while).
  // `env`: NAME=VALUE settings added to (or replacing in) this process's environment for the
  // workers, e.g. a driver's switches (LP_NUM_THREADS=0).
  WorkerPool(std::vector<std::string> argv, int jobs, double timeout_s, double start_timeout_s = 120,
             std::vector<std::string> env = {});
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Starts the workers and waits for each to say hello. False with the reason when one cannot
  // (the target or profile cannot be made: the worker's own message).
  bool start(std::string& error);
  const nlohmann::json& hello() const { return hello_; }

  void submit(Job job) { queue_.push_back(std::move(job)); }
  // Runs until one job is finished and returns it; nullopt when no job is queued or running,
  // or when interrupted (interrupted() then says so).
  std::optional<Finished> next();
  bool interrupted() const { return interrupted_; }
  // Ends every worker at the end of a run: closes its input and waits up to `grace_s` for it to
  // exit (so that its own checks at exit, such as LeakSanitizer's, run), then kills what is
  // left. Returns one line for each worker that did not exit with status 0.
  std::vector<std::string> finish(double grace_s = 10);
  // Kills every worker (SIGKILL to its process group) and reaps it.
  void stop();

 private:
  struct Worker {
    pid_t pid = -1;
    int in = -1, out = -1, err = -1;
    std::string out_buf, err_tail;
    std::optional<Job> job;
    std::chrono::steady_clock::time_point deadline;
    bool said_hello = false;
  };
  bool spawn(Worker& w);
  void dispatch();
  bool read_out(Worker& w);
  void take_lines(Worker& w);
  void read_err(Worker& w);
  bool reaped(Worker& w);
  void worker_died(Worker& w, const std::string& why_if_busy, reports::Status status);
  void close_worker(Worker& w);
  bool over_memory_limit(const Worker& w) const;
  int poll_timeout_ms() const;
  double job_timeout(const Job& j) const { return j.timeout_s > 0 ? j.timeout_s : timeout_s_; }

  std::vector<std::string> argv_, env_;
  double timeout_s_, start_timeout_s_;
  std::size_t memory_limit_bytes_ = kWorkerMemoryLimitBytes;
  std::vector<Worker> workers_;
  std::deque<Job> queue_;
  std::deque<Finished> done_;
  nlohmann::json hello_;
  std::string start_error_;
  bool interrupted_ = false;
};

// Installs SIGINT and SIGTERM handlers that make WorkerPool::next() return (interrupted), and
// ignores SIGPIPE (a worker that dies while the gate writes to it). A second signal ends the
// process at once (status 130), for a render in this process that does not return (check on an
// OpenGL driver busy for minutes); the workers see their input close.
void install_stop_handlers();
bool stop_requested();

}  // namespace rasterproof::gate
