// `cosim sweep` end to end on the block drop (0.01-0.02 s cases): the table in case
// order, the same answer with one or two workers, each case equal to its own
// `cosim run`, a failed case reported (exit 1, files kept), and a bad grid value
// refused before anything is written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "src/run/mpi_ranks.hpp"
#include "tests/support/command_checks.hpp"
#include "tests/support/run_command.hpp"

namespace cosim::app {
namespace {

namespace fs = std::filesystem;
using test::run_cosim;

const std::string scene = std::string(COSIM_SOURCE_DIR) + "/scenes/block_drop.yaml";

std::vector<std::vector<std::string>> read_csv(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t c = 0; c < header.size(); ++c)
    if (header[c] == name) return c;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(CmdSweep, CasesInOrderTheSameWithOneOrTwoWorkersAndEqualToTheirOwnRuns) {
  test::TempDir dir("cosim-sweep");
  std::vector<std::vector<std::vector<std::string>>> tables;
  for (const char* jobs : {"1", "2"}) {
    const fs::path out = dir.path() / (std::string("jobs") + jobs);
    const test::CommandResult r =
        run_cosim({"sweep", scene, "--grid", "fe_bodies[box].damping.alpha=[100,300]", "--grid",
                   "simulation.end_time_s=0.01,0.02", "--out", out.string(), "--jobs", jobs, "--json"});
    ASSERT_EQ(r.exit_code, 0) << test::describe(r);
    EXPECT_NE(r.out.find("\"completed\": 4"), std::string::npos) << r.out;
    for (const char* c : {"case_0000", "case_0001", "case_0002", "case_0003"})
      EXPECT_TRUE(fs::exists(out / c / "block_drop.h5")) << c;
    tables.push_back(read_csv(out / "sweep.csv"));
  }
  const auto& t = tables[0];
  ASSERT_EQ(t.size(), 5u);
  const std::size_t alpha = column(t[0], "fe_bodies[box].damping.alpha"), end = column(t[0], "simulation.end_time_s");
  const std::size_t steps = column(t[0], "steps"), energy = column(t[0], "energy_error");
  EXPECT_EQ(t[1][alpha], "100");
  EXPECT_EQ(t[1][end], "0.01");
  EXPECT_EQ(t[2][end], "0.02");
  EXPECT_EQ(t[3][alpha], "300");
  for (std::size_t row = 1; row < t.size(); ++row) {
    EXPECT_EQ(t[row][column(t[0], "status")], "completed");
    // The same numbers with two workers (the runs are deterministic; only wall times differ).
    EXPECT_EQ(tables[1][row][steps], t[row][steps]);
    EXPECT_EQ(tables[1][row][energy], t[row][energy]);
  }
  // Case 3 equals its own run.
  const test::CommandResult own =
      run_cosim({"run", scene, "--set", "output.plots=false", "--set", "fe_bodies[box].damping.alpha=300", "--set",
                 "simulation.end_time_s=0.02", "--out", (dir.path() / "own").string(), "--json", "--quiet"});
  ASSERT_EQ(own.exit_code, 0) << test::describe(own);
  EXPECT_NE(own.out.find("\"steps\": " + t[4][steps] + ","), std::string::npos) << own.out;
  EXPECT_NE(own.out.find("\"energy_error\": " + t[4][energy] + ","), std::string::npos) << own.out;
}

TEST(CmdSweep, AFailedCaseIsReportedAndTheOthersKept) {
  test::TempDir dir("cosim-sweep");
  const fs::path out = dir.path() / "out";
  // Mass scaling to a 10 ms step adds far more than 5% mass: the added-mass guard (exit 3).
  const test::CommandResult r = run_cosim({"sweep", scene, "--set", "simulation.end_time_s=0.01", "--grid",
                                           "simulation.mass_scaling_target_dt_s=[0,1e-2]", "--out", out.string()});
  EXPECT_EQ(r.exit_code, 1) << test::describe(r);
  EXPECT_NE(r.err.find("1 of 2 cases failed"), std::string::npos) << r.err;
  const auto t = read_csv(out / "sweep.csv");
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[1][column(t[0], "status")], "completed");
  EXPECT_EQ(t[2][column(t[0], "status")], "failed");
  EXPECT_EQ(t[2][column(t[0], "exit_code")], "3");
  std::ifstream json(out / "sweep.json");
  const std::string text((std::istreambuf_iterator<char>(json)), {});
  EXPECT_NE(text.find("added"), std::string::npos) << "the failed case's error line";
}

TEST(CmdSweep, ABadGridValueIsRefusedBeforeAnythingIsWritten) {
  test::TempDir dir("cosim-sweep");
  const fs::path out = dir.path() / "out";
  test::expect_one_line_error(
      run_cosim({"sweep", scene, "--grid", "fe_bodies[box].damping.alpha=[100,-5]", "--out", out.string()}), "alpha");
  EXPECT_FALSE(fs::exists(out));
  test::expect_one_line_error(run_cosim({"sweep", scene, "--grid", "no.such_key=[1]", "--out", out.string()}), "no");
  test::expect_one_line_error(run_cosim({"sweep", scene, "--grid", "a=[1,", "--out", out.string()}), "--grid a=[1,");
  test::expect_one_line_error(
      run_cosim({"sweep", scene, "--grid", "simulation.end_time_s=[0.01]", "--jobs", "0", "--out", out.string()}),
      "--jobs");
  EXPECT_FALSE(fs::exists(out));
}

// Under mpirun (OpenMPI from Debian), rank 0 runs the sweep and ranks 1 and 2 run its
// cases: the same table as local workers, every column but the wall time. Skipped
// where this build has no MPI or no OpenMPI mpirun is on PATH.
TEST(CmdSweep, UnderMpirunTheRanksGiveTheSameTableAsLocalWorkers) {
  if (!mpi::available()) GTEST_SKIP() << "built without MPI";
  // tools/sanitize.sh: OpenMPI keeps allocations from MPI_Init past MPI_Finalize,
  // which LeakSanitizer would report in every rank (the library's, not ours).
  if (std::getenv("COSIM_SANITIZER_RUN")) GTEST_SKIP() << "an MPI launch under the sanitizers reports OpenMPI's leaks";
  if (test::run_shell("mpirun --version 2>&1 | grep -q 'Open MPI'").exit_code != 0)
    GTEST_SKIP() << "no OpenMPI mpirun on PATH";
  test::TempDir dir("cosim-sweep-mpi");
  const std::vector<std::string> grid{
      "sweep",  scene, "--grid", "fe_bodies[box].damping.alpha=[100,300]", "--grid", "simulation.end_time_s=0.01,0.02",
      "--json"};
  std::vector<std::string> local = grid;
  local.insert(local.end(), {"--jobs", "2", "--out", (dir.path() / "local").string()});
  const test::CommandResult a = run_cosim(local);
  ASSERT_EQ(a.exit_code, 0) << test::describe(a);
  std::vector<std::string> ranks{"mpirun", "--allow-run-as-root", "--oversubscribe", "-n", "3", COSIM_BINARY};
  ranks.insert(ranks.end(), grid.begin(), grid.end());
  ranks.insert(ranks.end(), {"--out", (dir.path() / "ranks").string()});
  const test::CommandResult b = test::run_command(ranks);
  ASSERT_EQ(b.exit_code, 0) << test::describe(b);
  const auto t = read_csv(dir.path() / "local" / "sweep.csv"), u = read_csv(dir.path() / "ranks" / "sweep.csv");
  ASSERT_EQ(t.size(), 5u);
  ASSERT_EQ(u.size(), t.size());
  const std::size_t wall = column(t[0], "wall_s"), out = column(t[0], "out"), file = column(t[0], "file");
  for (std::size_t r = 0; r < t.size(); ++r) {
    ASSERT_EQ(u[r].size(), t[r].size());
    for (std::size_t c = 0; c < t[r].size(); ++c)
      if (c != wall && c != out && c != file) EXPECT_EQ(u[r][c], t[r][c]) << "row " << r << ", " << t[0][c];
  }
}

}  // namespace
}  // namespace cosim::app
