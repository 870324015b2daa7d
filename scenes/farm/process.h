// SPDX-License-Identifier: MIT
//
// Running a batch system's command-line tools (sbatch, squeue, sacct, scontrol) and capturing
// what they print. A tool that hangs (sbatch retries an unreadable slurm.conf for 60 s, a
// controller that does not answer) is killed at the timeout, so no caller can hang on it.
#pragma once

#include <atomic>
#include <string>
#include <utility>
#include <vector>

#include "base/expected.h"

namespace xanim::scenes::farm {

struct ProcessOptions {
  // Wall-clock limit in seconds; the process (and its process group) is killed with SIGKILL
  // when it is reached. 0 = no limit.
  double timeout_s = 60.0;
  // Variables set (or replaced) in the child's environment; the rest is inherited.
  std::vector<std::pair<std::string, std::string>> env;
  // When given and it becomes true (a signal handler's flag), the process group gets SIGTERM
  // once and is waited for as before (the timeout still applies): a renderer finishes its frame
  // and stops. Not owned.
  const std::atomic<bool>* stop = nullptr;
};

struct ProcessResult {
  int exit_code = -1;      // the exit status when the process exited, else -1
  int signal = 0;          // the signal that ended it, else 0
  bool timed_out = false;  // killed at ProcessOptions::timeout_s
  bool stopped = false;    // sent SIGTERM because ProcessOptions::stop became true
  std::string out;         // everything it wrote to stdout
  std::string err;         // everything it wrote to stderr

  bool succeeded() const { return exit_code == 0 && signal == 0 && !timed_out; }
};

// Runs argv[0] (looked up in PATH when it contains no '/') with the arguments argv[1..], no
// shell involved, stdin from /dev/null. An Error when it cannot be started at all (not found,
// not executable; the message names the program); otherwise its result, whatever its exit
// status. argv must not be empty.
Expected<ProcessResult> run_process(const std::vector<std::string>& argv,
                                    const ProcessOptions& options = {});

// "exit code 1", "killed by signal 9", "timed out after 60 s", followed by the last line of
// stderr when there is one: for error messages about a failed tool.
std::string describe_failure(const ProcessResult& result, const ProcessOptions& options = {});

}  // namespace xanim::scenes::farm
