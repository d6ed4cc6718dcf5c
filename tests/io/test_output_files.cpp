// Output helpers (src/io/output_files.cpp): atomic writes leave nothing half-written,
// the output directory check names its setting, and the plots package is found
// beside the executable with the interpreter fallback of run_plots().
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "src/common/error.hpp"
#include "src/io/output_files.hpp"
#include "tests/support/run_command.hpp"

namespace fs = std::filesystem;
using namespace cosim::app;
using cosim::test::TempDir;

TEST(OutputFiles, AtomicWriteReplacesAndLeavesNoTemporary) {
  TempDir dir("cosim-atomic");
  const fs::path file = dir.path() / "a.txt";
  write_file_atomically(file, "first");
  write_file_atomically(file, "second");
  std::ifstream in(file);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "second");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path())) ++entries;
  EXPECT_EQ(entries, 1);  // no .a.txt.tmp.<pid> left
}

TEST(OutputFiles, AtomicWriteIntoMissingDirectoryNamesTheFile) {
  TempDir dir("cosim-atomic");
  const fs::path file = dir.path() / "missing" / "a.txt";
  try {
    write_file_atomically(file, "x");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.context().file, file.string());
    EXPECT_NE(std::string(e.what()).find("cannot create"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.path() / "missing"));
}

TEST(OutputFiles, OutDirThatIsAFileIsRefusedNamingTheSetting) {
  TempDir dir("cosim-outdir");
  const fs::path file = dir.path() / "f";
  std::ofstream(file) << "x";
  try {
    prepare_out_dir(file.string(), "--out");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.context().key, "--out");
    EXPECT_NE(std::string(e.what()).find("not a directory"), std::string::npos) << e.what();
  }
}

TEST(OutputFiles, PlotsPackageIsFoundBesideTheBuildTree) {
  ::unsetenv("COSIM_PLOTS_PATH");
  const fs::path root = plots_package_root();
  ASSERT_FALSE(root.empty());
  EXPECT_TRUE(fs::is_regular_file(root / "cosim_plots" / "run.py"));
}

// An interpreter without the plotting packages (a stand-in that exits 3, as the
// package does on ImportError) makes run_plots skip with a note naming it.
TEST(OutputFiles, InterpreterWithoutPackagesIsReportedAsSkipped) {
  TempDir dir("cosim-plots");
  const fs::path fake = dir.path() / "python3";
  std::ofstream(fake) << "#!/bin/sh\nexit 3\n";
  fs::permissions(fake, fs::perms::owner_all);
  ::setenv("COSIM_PYTHON", fake.c_str(), 1);
  const std::string note = run_plots("run", dir.path() / "none.h5");
  ::unsetenv("COSIM_PYTHON");
  EXPECT_NE(note.find(fake.string()), std::string::npos) << note;
}

TEST(OutputFiles, FailingPlotModuleIsAnError) {
  TempDir dir("cosim-plots");
  const fs::path fake = dir.path() / "python3";
  std::ofstream(fake) << "#!/bin/sh\nexit 1\n";
  fs::permissions(fake, fs::perms::owner_all);
  ::setenv("COSIM_PYTHON", fake.c_str(), 1);
  EXPECT_THROW(run_plots("run", dir.path() / "none.h5"), Error);
  ::unsetenv("COSIM_PYTHON");
}
