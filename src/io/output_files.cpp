#include "src/io/output_files.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <system_error>
#include <vector>

#include "fe/error.hpp"

extern char** environ;

namespace cosim::app {

namespace fs = std::filesystem;
using fe::InvalidParameter;

fs::path prepare_out_dir(const std::string& dir, const std::string& flag) {
  if (dir.empty()) throw InvalidParameter(flag, "empty directory name");
  const fs::path path(dir);
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_directory(path, ec))
    throw InvalidParameter(flag, "'" + dir + "' exists and is not a directory");
  fs::create_directories(path, ec);
  if (ec) throw InvalidParameter(flag, "cannot create directory '" + dir + "': " + ec.message());
  if (::access(path.c_str(), W_OK | X_OK) != 0)
    throw InvalidParameter(flag, "directory '" + dir + "' is not writable: " + std::strerror(errno));
  return path;
}

// Writes `content` to a temporary file beside `path` and renames it into place, so a
// reader never sees a half-written file and a failure leaves nothing behind.
void write_file_atomically(const fs::path& path, const std::string& content) {
  std::string tmp_name = ".";  // built stepwise: GCC 12 warns falsely (-Wrestrict) on a + chain
  tmp_name += path.filename().string();
  tmp_name += ".tmp.";
  tmp_name += std::to_string(::getpid());
  const fs::path tmp = path.parent_path() / tmp_name;
  auto fail = [&](const std::string& what) {
    const int err = errno;
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw InvalidParameter("--out", "cannot " + what + " '" + path.string() + "': " +
                                        (err ? std::strerror(err) : "I/O error"));
  };
  errno = 0;
  std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
  if (!f) fail("create");
  f << content;
  f.close();
  if (!f) fail("write");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename into");
}

// Runs /usr/bin/python3 tools/plot_timestep_study.py DIR with its stdout sent to our
// stderr (stdout may carry JSON). Returns an empty string on success, else why the
// plots were skipped; throws when the script itself fails.
std::string run_plot_script(const std::string& script_name, const fs::path& dir) {
  const char* python = "/usr/bin/python3";
  const fs::path script = fs::path(COSIM_SOURCE_DIR) / "tools" / script_name;
  if (::access(python, X_OK) != 0) return std::string(python) + " not found";
  std::error_code ec;
  if (!fs::is_regular_file(script, ec)) return "plot script " + script.string() + " not found";

  std::fflush(stdout);
  std::fflush(stderr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  const std::string script_s = script.string(), dir_s = dir.string();
  std::vector<char*> argv = {const_cast<char*>(python), const_cast<char*>(script_s.c_str()),
                             const_cast<char*>(dir_s.c_str()), nullptr};
  pid_t pid = 0;
  const int err = posix_spawn(&pid, python, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) return std::string("cannot start ") + python + ": " + std::strerror(err);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw fe::Error(std::string("waiting for the plot script: ") + std::strerror(errno));
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return {};
  // Exit code 3 is the script's "numpy/matplotlib not installed".
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3) return "numpy/matplotlib not available to " + std::string(python);
  throw fe::Error("plot script " + script.string() + " failed (" +
                  (WIFEXITED(status) ? "exit code " + std::to_string(WEXITSTATUS(status))
                                     : "signal " + std::to_string(WTERMSIG(status))) +
                  "); the CSV files in " + dir.string() + " are complete");
}

}  // namespace cosim::app
