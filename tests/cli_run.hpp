#pragma once
// Runs the bpmcal executable under test (BPMCAL_BINARY, set by bpmcal_test_suite) the way a user
// does, and returns its exit status with stdout and stderr together: the command-line tests
// assert on both.
#include <catch2/catch.hpp>

#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace bpmcal::test_support {

struct CliRun {
  int status;          // exit status; -1 when it did not exit normally (a signal)
  std::string output;  // stdout and stderr together
};

inline CliRun run_cli(const std::string& args) {
  const std::string cmd = std::string(BPMCAL_BINARY) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  REQUIRE(p);
  std::string out;
  // fread, not fgets: every byte comes back, so a test can see a NUL the command printed.
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int rc = pclose(p);
  return {WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, out};
}

}  // namespace bpmcal::test_support
