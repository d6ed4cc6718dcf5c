#pragma once
// Output-file helpers shared by the commands and studies: the output directory check,
// writes that never leave a half-written file, and the plots (the Python package
// python/cosim_plots, one module per kind of output).
#include <filesystem>
#include <string>

namespace cosim::app {

// Creates DIR (and parents) if missing and checks that it is a writable directory;
// errors (app::Error) name `what` (the flag or setting the directory came from).
std::filesystem::path prepare_out_dir(const std::string& dir, const std::string& what);

// Writes `content` to a temporary file beside `path` and renames it into place, so a
// reader never sees a half-written file and a failure leaves nothing behind. Errors
// (app::Error) name the file.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

// Runs `python -m cosim_plots.<module> <argument>` with its stdout sent to our stderr
// (stdout may carry JSON). The package is found through $COSIM_PLOTS_PATH (the
// directory holding cosim_plots/), else beside the executable: EXE_DIR/share/cosim/python
// (the build tree) or EXE_DIR/../share/cosim/python (an installed prefix). The
// interpreter is $COSIM_PYTHON, else each of `python3` on PATH and /usr/bin/python3
// (Debian's, which has numpy when the first python3 on PATH does not) until one has the
// plotting packages. Returns "" on success, else why the plots were skipped (no
// package, no interpreter with numpy/h5py/matplotlib: the module exits 3); throws
// app::Error when the module itself fails.
std::string run_plots(const std::string& module, const std::filesystem::path& argument);

// The directory holding cosim_plots/ as run_plots() finds it ("" when not found).
std::filesystem::path plots_package_root();

}  // namespace cosim::app
