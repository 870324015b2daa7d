// SPDX-License-Identifier: MIT
// The one way the CLI reports an error (app/error_report.h): "xanim VERB: " and the error with
// its place as compilers print it, on stderr, and the exit status of its kind (app/exit_codes.h)
// — every kind, every shape of place. Warnings and notes keep their own prefixes.
#include "app/error_report.h"

#include <string>

#include <gtest/gtest.h>

#include "app/exit_codes.h"

namespace xanim::app {
namespace {

TEST(ErrorReport, EveryKindHasItsExitStatus) {
  const std::pair<ErrorKind, int> expected[] = {
      {ErrorKind::input, kExitInput},           {ErrorKind::usage, kExitUsage},
      {ErrorKind::output, kExitOutput},         {ErrorKind::runtime, kExitFailed},
      {ErrorKind::cancelled, kExitInterrupted}, {ErrorKind::external, kExitSubmission}};
  for (const auto& [kind, code] : expected) {
    testing::internal::CaptureStderr();
    EXPECT_EQ(report_error("render", Error("it failed", kind)), code) << to_string(kind);
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "xanim render: it failed\n");
  }
  // The documented numbers (README: "Exit codes (all commands)").
  EXPECT_EQ(kExitOk, 0);
  EXPECT_EQ(kExitFailed, 1);
  EXPECT_EQ(kExitUsage, 2);
  EXPECT_EQ(kExitInput, 3);
  EXPECT_EQ(kExitOutput, 4);
  EXPECT_EQ(kExitInterrupted, 5);
  EXPECT_EQ(kExitSubmission, 6);
}

TEST(ErrorReport, ThePlaceComesFirstWithWhatIsKnownOfIt) {
  const Error bare("expected a number");
  EXPECT_EQ(error_line("render", bare), "xanim render: expected a number");
  EXPECT_EQ(error_line("render", Error("expected a number", FileLocation{"s.json", 12, 5})),
            "xanim render: s.json:12:5: expected a number");
  EXPECT_EQ(error_line("render", Error("expected a number", FileLocation{"s.json", 12, 0})),
            "xanim render: s.json:12: expected a number");
  EXPECT_EQ(error_line("farm slurm", Error("not valid JSON", FileLocation{"out/farm/farm.json"})),
            "xanim farm slurm: out/farm/farm.json: not valid JSON");
  // A column without a line says nothing: the file alone.
  EXPECT_EQ(error_line("info", Error("bad", FileLocation{"m.x", 0, 7})), "xanim info: m.x: bad");
  // A line in no file (an in-memory text) still says where.
  EXPECT_EQ(error_line("check", Error("bad", FileLocation{"", 3, 2})), "xanim check: 3:2: bad");
  // Before any verb (an unknown command): "xanim: ".
  EXPECT_EQ(error_line("", Error("unknown command 'rendr'", ErrorKind::usage)),
            "xanim: unknown command 'rendr'");
  // The kind is not part of the text; the message is printed as it is (several lines too).
  EXPECT_EQ(error_line("assemble", Error("2 of 3 frames:\n  frame 1\n  frame 2", FileLocation{"o"},
                                         ErrorKind::input)),
            "xanim assemble: o: 2 of 3 frames:\n  frame 1\n  frame 2");

  testing::internal::CaptureStderr();
  EXPECT_EQ(report_error("check", Error("size is 160x90", FileLocation{"refs/check.json", 13, 13},
                                        ErrorKind::usage)),
            kExitUsage);
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "xanim check: refs/check.json:13:13: size is 160x90\n");
}

TEST(ErrorReport, WarningsAndNotesAreNotErrors) {
  testing::internal::CaptureStderr();
  print_warning("", "a texture was not found");
  print_warning("merge", "the clip binds nothing");
  print_note("", "the bind pose lies on its side");
  print_note("farm slurm", "the array tasks were not checked");
  EXPECT_EQ(testing::internal::GetCapturedStderr(),
            "warning: a texture was not found\n"
            "xanim merge: warning: the clip binds nothing\n"
            "note: the bind pose lies on its side\n"
            "xanim farm slurm: note: the array tasks were not checked\n");
}

}  // namespace
}  // namespace xanim::app
