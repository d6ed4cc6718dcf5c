// The executor of independent runs (src/run/executor.hpp), driven with /bin/sh jobs:
// results in job order whatever order the workers finish in, exit codes and output
// captured whole (more than a pipe's buffer), a stop that terminates the running job
// and starts no other, and a bad worker count refused.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <vector>

#include "src/common/error.hpp"
#include "src/run/executor.hpp"

namespace cosim::app {
namespace {

Job shell(const std::string& script) { return Job{{"-c", script}}; }

TEST(ProcessExecutor, ResultsComeInJobOrderWithTheirExitCodesAndOutput) {
  // The first job finishes last: its result still comes first.
  const std::vector<Job> jobs{shell("sleep 0.3; echo first; echo oops >&2; exit 3"), shell("echo second"),
                              shell("printf 'x%.0s' $(seq 1 200000)"), shell("exit 7")};
  for (int workers : {1, 2, 4}) {
    std::vector<std::size_t> finished;
    const std::vector<JobResult> r =
        ProcessExecutor(workers, "/bin/sh").run(jobs, [&](std::size_t i, const JobResult&) { finished.push_back(i); });
    ASSERT_EQ(r.size(), 4u);
    EXPECT_TRUE(r[0].started);
    EXPECT_EQ(r[0].exit_code, 3);
    EXPECT_EQ(r[0].out, "first\n");
    EXPECT_EQ(r[0].err, "oops\n");
    EXPECT_EQ(r[1].out, "second\n");
    EXPECT_EQ(r[1].exit_code, 0);
    EXPECT_EQ(r[2].out, std::string(200000, 'x')) << "output larger than a pipe's buffer is read whole";
    EXPECT_EQ(r[3].exit_code, 7);
    EXPECT_EQ(finished.size(), 4u);
    if (workers > 1) EXPECT_NE(finished.front(), 0u) << "the slow first job ends after a quick one";
  }
}

TEST(ProcessExecutor, AStopTerminatesTheRunningJobAndStartsNoOther) {
  std::atomic<int> stop{0};
  std::thread signaller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop = 15;
  });
  const std::vector<JobResult> r =
      ProcessExecutor(1, "/bin/sh").run({shell("exec sleep 30"), shell("echo never")}, {}, &stop);
  signaller.join();
  EXPECT_TRUE(r[0].started);
  EXPECT_EQ(r[0].exit_code, 128 + 15) << "SIGTERM";
  EXPECT_FALSE(r[1].started);
  EXPECT_EQ(r[1].exit_code, -1);
  EXPECT_TRUE(r[1].out.empty());
}

TEST(ProcessExecutor, RefusesNoWorkersAndAMissingBinary) {
  EXPECT_THROW(ProcessExecutor(0, "/bin/sh"), Error);
  EXPECT_THROW(ProcessExecutor(1, "/no/such/binary").run({shell("true")}), Error);
}

}  // namespace
}  // namespace cosim::app
