// SPDX-License-Identifier: MIT
// The exit status of every `xanim` subcommand (documented in the README).
#pragma once

#include "base/expected.h"

namespace xanim::app {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailed = 1,       // a frame failed to render or write (the message names the frame)
  kExitUsage = 2,        // bad command line: unknown flag, bad value, impossible combination
  kExitInput = 3,        // the input cannot be used: unreadable or invalid file, unknown set
  kExitOutput = 4,       // an output file or folder cannot be created or written
  kExitInterrupted = 5,  // SIGINT/SIGTERM: stopped between frames, finished frames kept
};

// The exit status for a failure of this cause (the only place that maps ErrorKind to codes).
constexpr int ExitFor(ErrorKind kind) {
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
  }
  return kExitFailed;
}

}  // namespace xanim::app
