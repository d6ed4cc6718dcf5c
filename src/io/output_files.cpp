#include "src/io/output_files.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <system_error>
#include <vector>

#include "src/common/error.hpp"
#include "src/common/text.hpp"

extern char** environ;

namespace cosim::app {

namespace fs = std::filesystem;

namespace {

Error file_error(const fs::path& path, const std::string& message) {
  ErrorContext context;
  context.file = path.string();
  return Error(context, message);
}

Error setting_error(const std::string& what, const std::string& message) {
  ErrorContext context;
  context.key = what;
  return Error(context, message);
}

std::string environment(const char* name) {
  const char* value = std::getenv(name);
  return value ? value : "";
}

// The running executable's directory (Linux: /proc/self/exe), "" if unknown.
fs::path executable_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : exe.parent_path();
}

// `name` looked up on PATH, as execvp would ("" if absent).
std::string on_path(const std::string& name) {
  for (const std::string& dir : split(environment("PATH"), ':')) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

std::vector<std::string> interpreters() {
  if (const std::string chosen = environment("COSIM_PYTHON"); !chosen.empty()) return {chosen};
  std::vector<std::string> list;
  for (const std::string& p : {on_path("python3"), std::string("/usr/bin/python3")}) {
    std::error_code ec;
    const bool duplicate = !list.empty() && fs::equivalent(list.front(), p, ec);
    if (!p.empty() && ::access(p.c_str(), X_OK) == 0 && !duplicate) list.push_back(p);
  }
  return list;
}

// Runs python -m cosim_plots.<module> <argument> with PYTHONPATH led by `root`; the
// exit status, or nullopt when it could not start.
std::optional<int> run_module(const std::string& python, const fs::path& root, const std::string& module,
                              const fs::path& argument) {
  const std::string python_path = environment("PYTHONPATH");
  const std::string env_entry = "PYTHONPATH=" + root.string() + (python_path.empty() ? "" : ":" + python_path);
  std::vector<char*> env;
  for (char** e = environ; *e; ++e)
    if (std::strncmp(*e, "PYTHONPATH=", 11) != 0) env.push_back(*e);
  env.push_back(const_cast<char*>(env_entry.c_str()));
  env.push_back(nullptr);
  const std::string qualified = "cosim_plots." + module, arg = argument.string();
  std::vector<char*> argv = {const_cast<char*>(python.c_str()), const_cast<char*>("-m"),
                             const_cast<char*>(qualified.c_str()), const_cast<char*>(arg.c_str()), nullptr};
  std::fflush(stdout);
  std::fflush(stderr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  pid_t pid = 0;
  const int err = posix_spawn(&pid, python.c_str(), &actions, nullptr, argv.data(), env.data());
  posix_spawn_file_actions_destroy(&actions);
  if (err != 0) return std::nullopt;
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw Error({}, std::string("waiting for the plots: ") + std::strerror(errno));
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

}  // namespace

fs::path prepare_out_dir(const std::string& dir, const std::string& what) {
  if (dir.empty()) throw setting_error(what, "empty directory name");
  const fs::path path(dir);
  std::error_code ec;
  if (fs::exists(path, ec) && !fs::is_directory(path, ec))
    throw setting_error(what, "'" + dir + "' exists and is not a directory");
  fs::create_directories(path, ec);
  if (ec) throw setting_error(what, "cannot create directory '" + dir + "': " + ec.message());
  if (::access(path.c_str(), W_OK | X_OK) != 0)
    throw setting_error(what, "directory '" + dir + "' is not writable: " + std::strerror(errno));
  return path;
}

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
    throw file_error(path, "cannot " + what + ": " + (err ? std::strerror(err) : "I/O error"));
  };
  errno = 0;
  std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
  if (!f) fail("create");
  f << content;
  f.close();
  if (!f) fail("write");
  if (std::rename(tmp.c_str(), path.c_str()) != 0) fail("rename into place");
}

fs::path plots_package_root() {
  std::vector<fs::path> candidates;
  if (const std::string env = environment("COSIM_PLOTS_PATH"); !env.empty()) candidates.emplace_back(env);
  if (const fs::path exe = executable_dir(); !exe.empty()) {
    candidates.push_back(exe / "share" / "cosim" / "python");
    candidates.push_back(exe.parent_path() / "share" / "cosim" / "python");
  }
  for (const fs::path& root : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(root / "cosim_plots" / "__init__.py", ec)) return root;
  }
  return {};
}

std::string run_plots(const std::string& module, const fs::path& argument) {
  const fs::path root = plots_package_root();
  if (root.empty())
    return "the plots package (cosim_plots) was not found: set COSIM_PLOTS_PATH to the directory that holds it";
  const std::vector<std::string> pythons = interpreters();
  if (pythons.empty()) return "no python3 found (set COSIM_PYTHON)";
  std::string missing;
  for (const std::string& python : pythons) {
    const std::optional<int> status = run_module(python, root, module, argument);
    if (!status) {
      missing += (missing.empty() ? "" : ", ") + python + " (cannot start)";
      continue;
    }
    if (*status == 0) return {};
    if (*status == 3) {  // the module's "numpy, h5py or matplotlib not installed"
      missing += (missing.empty() ? "" : ", ") + python;
      continue;
    }
    throw Error({}, "plots cosim_plots." + module + " failed (exit code " + std::to_string(*status) + ") on " +
                        argument.string() + "; the data files are complete");
  }
  return "numpy/h5py/matplotlib not available to " + missing;
}

}  // namespace cosim::app
