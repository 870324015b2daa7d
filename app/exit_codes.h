// SPDX-License-Identifier: MIT
// The exit status of every `xanim` subcommand (documented in the README).
#pragma once

namespace xanim::app {

enum ExitCode : int {
  kExitOk = 0,
  kExitFailed = 1,       // a frame failed to render or write (the message names the frame)
  kExitUsage = 2,        // bad command line: unknown flag, bad value, impossible combination
  kExitInput = 3,        // the input cannot be used: unreadable or invalid file, unknown set
  kExitOutput = 4,       // an output file or folder cannot be created or written
  kExitInterrupted = 5,  // SIGINT/SIGTERM: stopped between frames, finished frames kept
};

}  // namespace xanim::app
