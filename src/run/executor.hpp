#pragma once
// The executor of independent runs (`cosim sweep`, and the candidate evaluations of a
// diagnosis): each job is one invocation of the `cosim` binary with its own
// arguments, run in a worker process, up to `jobs` at a time. Results are indexed by
// job, whatever order the workers finish in, so the answer does not depend on the
// number of workers or their timing (each run is deterministic for its thread count).
//
// A job's stdout and stderr are captured whole; its exit code is its own (a run a
// guard stopped exits 3, a bad input 1): the caller decides what a failure means.
// When `stop` is set (a signal), no new job starts and the running ones get SIGTERM
// (they stop at their next step and close their files, README: Failure modes); the
// jobs not started are reported as not run.
//
// A job's process gets this process's environment less an MPI launcher's variables,
// so that it is a plain run even when this process is an MPI rank.
//
// Linux/POSIX: posix_spawn, pipes and poll; the binary is the running executable
// unless given, spawned through /proc/self/exe: the very image this process runs, even
// when its file is rebuilt or replaced while the jobs run.
#include <atomic>
#include <functional>
#include <string>
#include <vector>

namespace cosim::app {

struct Job {
  std::vector<std::string> args;  // after the program name
};

struct JobResult {
  bool started = false;
  int exit_code = -1;  // the exit status, 128 + N when killed by signal N, -1 when not started
  std::string out, err;
  double wall_s = 0.0;
};

class ProcessExecutor {
 public:
  // `jobs` >= 1 worker processes; `binary` empty = this executable (/proc/self/exe).
  explicit ProcessExecutor(int jobs, std::string binary = "");

  int jobs() const { return jobs_; }
  const std::string& binary() const { return binary_; }

  // Runs every job; `on_done(index, result)` is called as each one ends (in finishing
  // order, from this thread). `stop` (may be null) is polled every 50 ms, and `tick`
  // (may be empty) called as often. Under an MPI launch with more than one rank
  // (src/run/mpi_ranks.hpp) the jobs run on ranks 1..N-1 instead, one per rank at a
  // time, and `jobs` is not used.
  std::vector<JobResult> run(const std::vector<Job>& jobs,
                             const std::function<void(std::size_t, const JobResult&)>& on_done = {},
                             const std::atomic<int>* stop = nullptr, const std::function<void()>& tick = {}) const;

 private:
  int jobs_;
  std::string binary_;
};

}  // namespace cosim::app
