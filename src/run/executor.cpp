#include "src/run/executor.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "src/common/error.hpp"
#include "src/run/mpi_ranks.hpp"

extern char** environ;

namespace cosim::app {

namespace {

struct Worker {
  std::size_t job = 0;
  pid_t pid = -1;
  int out_fd = -1, err_fd = -1;
  JobResult result;
  std::chrono::steady_clock::time_point start;
};

// Reads what is available on `fd` into `text`; closes it and sets it to -1 at EOF.
void drain(int& fd, std::string& text) {
  char buffer[65536];
  while (fd >= 0) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      text.append(buffer, static_cast<std::size_t>(n));
      continue;
    }
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return;
    if (n < 0 && errno == EINTR) continue;
    ::close(fd);
    fd = -1;
  }
}

Worker spawn(const std::string& binary, const Job& job, std::size_t index) {
  int out_pipe[2], err_pipe[2];
  if (::pipe2(out_pipe, O_CLOEXEC) != 0 || ::pipe2(err_pipe, O_CLOEXEC) != 0)
    throw Error({}, std::string("executor: cannot create a pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  std::vector<std::string> argv_text{binary};
  argv_text.insert(argv_text.end(), job.args.begin(), job.args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_text) argv.push_back(a.data());
  argv.push_back(nullptr);
  Worker w;
  w.job = index;
  w.start = std::chrono::steady_clock::now();
  std::vector<char*> env;
  for (char** e = environ; *e; ++e)
    if (!mpi::is_launcher_variable(*e)) env.push_back(*e);
  env.push_back(nullptr);
  const int rc = ::posix_spawn(&w.pid, binary.c_str(), &actions, nullptr, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  ::close(out_pipe[1]);
  ::close(err_pipe[1]);
  if (rc != 0) {
    ::close(out_pipe[0]);
    ::close(err_pipe[0]);
    throw Error({}, "executor: cannot start " + binary + ": " + std::strerror(rc));
  }
  w.out_fd = out_pipe[0];
  w.err_fd = err_pipe[0];
  ::fcntl(w.out_fd, F_SETFL, ::fcntl(w.out_fd, F_GETFL) | O_NONBLOCK);
  ::fcntl(w.err_fd, F_SETFL, ::fcntl(w.err_fd, F_GETFL) | O_NONBLOCK);
  w.result.started = true;
  return w;
}

}  // namespace

ProcessExecutor::ProcessExecutor(int jobs, std::string binary)
    : jobs_(jobs), binary_(binary.empty() ? std::string("/proc/self/exe") : std::move(binary)) {
  if (jobs < 1) {
    ErrorContext where;
    where.key = "jobs";
    throw Error(where, "must be >= 1, got " + std::to_string(jobs));
  }
}

std::vector<JobResult> ProcessExecutor::run(const std::vector<Job>& jobs,
                                            const std::function<void(std::size_t, const JobResult&)>& on_done,
                                            const std::atomic<int>* stop, const std::function<void()>& tick) const {
  // Rank 0 of an MPI launch hands the jobs to the other ranks (which run them here).
  if (mpi::world_size() > 1 && mpi::rank() == 0) return mpi::run_on_ranks(binary_, jobs, on_done, stop);
  std::vector<JobResult> results(jobs.size());
  std::vector<Worker> running;
  std::size_t next = 0;
  bool stopping = false;
  while (next < jobs.size() || !running.empty()) {
    if (tick) tick();
    if (!stopping && stop && stop->load() != 0) {
      stopping = true;
      for (const Worker& w : running) ::kill(w.pid, SIGTERM);
    }
    while (!stopping && next < jobs.size() && running.size() < static_cast<std::size_t>(jobs_)) {
      running.push_back(spawn(binary_, jobs[next], next));
      ++next;
    }
    if (stopping) next = jobs.size();  // the rest stay not started
    // Wait for output from any worker (or 50 ms, to look at `stop` and the exits).
    std::vector<pollfd> fds;
    for (const Worker& w : running)
      for (int fd : {w.out_fd, w.err_fd})
        if (fd >= 0) fds.push_back({fd, POLLIN, 0});
    if (!fds.empty()) ::poll(fds.data(), fds.size(), 50);
    for (std::size_t i = 0; i < running.size();) {
      Worker& w = running[i];
      drain(w.out_fd, w.result.out);
      drain(w.err_fd, w.result.err);
      int status = 0;
      if (w.out_fd < 0 && w.err_fd < 0 && ::waitpid(w.pid, &status, WNOHANG) == w.pid) {
        w.result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
        w.result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w.start).count();
        results[w.job] = std::move(w.result);
        if (on_done) on_done(w.job, results[w.job]);
        running.erase(running.begin() + static_cast<long>(i));
        continue;
      }
      ++i;
    }
    if (fds.empty() && !running.empty()) ::usleep(10000);
  }
  return results;
}

}  // namespace cosim::app
