// SPDX-License-Identifier: MIT
// The exit status of every `xanim` subcommand (documented in the README).
#pragma once

#include "base/expected.h"

namespace xanim::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;  // a frame failed to render or write (the message names it)
inline constexpr int kExitUsage =
    2;  // bad command line: unknown flag, bad value, impossible combination
inline constexpr int kExitInput =
    3;  // the input cannot be used: unreadable or invalid file, unknown set
inline constexpr int kExitOutput = 4;       // an output file or folder cannot be created or written
inline constexpr int kExitInterrupted = 5;  // SIGINT/SIGTERM: stopped between frames, frames kept
// The batch system refused the submission or could not be asked (sbatch or scontrol failed or is
// missing): nothing was submitted, or — the message says so — only the render array.
inline constexpr int kExitSubmission = 6;

// The exit status for a failure of this cause (the only place that maps ErrorKind to codes).
constexpr int exit_for(ErrorKind kind) {
  switch (kind) {
    case ErrorKind::usage:
      return kExitUsage;
    case ErrorKind::input:
      return kExitInput;
    case ErrorKind::output:
      return kExitOutput;
    case ErrorKind::runtime:
      return kExitFailed;
    case ErrorKind::cancelled:
      return kExitInterrupted;
    case ErrorKind::external:
      return kExitSubmission;
  }
  return kExitFailed;
}

}  // namespace xanim::app
