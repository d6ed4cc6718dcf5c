#pragma once
// Output-file helpers shared by the commands: the output directory check, writes that
// never leave a half-written file, and the Python plot scripts of tools/.
#include <filesystem>
#include <string>

namespace cosim::app {

// Creates DIR (and parents) if missing and checks that it is a writable directory;
// errors name `flag` (e.g. "--out").
std::filesystem::path prepare_out_dir(const std::string& dir, const std::string& flag = "--out");

// Writes `content` to a temporary file beside `path` and renames it into place, so a
// reader never sees a half-written file and a failure leaves nothing behind.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

// Runs /usr/bin/python3 tools/<script> DIR with its stdout sent to our stderr (stdout
// may carry JSON). Returns an empty string on success, else why the plots were
// skipped (python or numpy/matplotlib missing: the script exits 3); throws when the
// script itself fails.
std::string run_plot_script(const std::string& script, const std::filesystem::path& dir);

}  // namespace cosim::app
