// SPDX-License-Identifier: MIT
// A program run as a user runs it, for the suites that test the `xanim` binary: its exit code,
// stdout and stderr.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <sys/types.h>

namespace xanim::test_support {

struct CliRun {
  int code = -1;  // the exit status; 128 + N when killed by signal N; -1 when it did not start
  std::string out, err;
};

// Variables set (or replaced) on top of this process's environment for a program run.
using Environment = std::vector<std::pair<std::string, std::string>>;

// Runs `program` with `args` (stdin from /dev/null, stdout and stderr captured through files in
// the temporary folder) and waits for it. A program that cannot be started fails the calling
// test (ADD_FAILURE) and returns code -1.
CliRun run_program(const std::string& program, const std::vector<std::string>& args,
                   const Environment& env = {});

// The two halves, for tests that act on the process while it runs (signals): starts `program`
// with stdout and stderr to the given files and returns its pid (-1, and a test failure, when
// it cannot start); wait_for returns what CliRun::code holds.
pid_t spawn_program(const std::string& program, const std::vector<std::string>& args,
                    const std::filesystem::path& out, const std::filesystem::path& err,
                    const Environment& env = {});
int wait_for(pid_t pid);

}  // namespace xanim::test_support
