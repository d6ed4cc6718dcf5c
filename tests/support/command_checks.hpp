#pragma once
// GoogleTest checks shared by the end-to-end command tests (tests/cli/test_*.cpp).
#include <gtest/gtest.h>

#include <string>

#include "tests/support/run_command.hpp"

namespace cosim::test {

// A failed run as every command reports it: non-zero exit, nothing on stdout, one line
// on stderr that contains `name` (the flag, key or file at fault).
inline void expect_one_line_error(const CommandResult& r, const std::string& name) {
  EXPECT_NE(r.exit_code, 0) << describe(r);
  EXPECT_TRUE(r.out.empty()) << describe(r);
  ASSERT_FALSE(r.err.empty()) << describe(r);
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "more than one line: " << describe(r);
  EXPECT_NE(r.err.find(name), std::string::npos) << "stderr does not name " << name << ": " << describe(r);
}

}  // namespace cosim::test
