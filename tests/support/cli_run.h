// SPDX-License-Identifier: MIT
// A program run as a user runs it, for the suites that test the `xanim` binary: its exit code,
// stdout and stderr; and a shell command's output, for the tools users read our files with
// (ffprobe, iinfo, oiiotool, bash).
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

// Runs `command` through /bin/sh and returns what it writes on stdout, byte for byte (end the
// command with " 2>&1" for stderr too). `status`, when given, gets its exit status: -1 when the
// shell cannot be started or is killed by a signal.
std::string shell_output(const std::string& command, int* status = nullptr);

}  // namespace xanim::test_support
