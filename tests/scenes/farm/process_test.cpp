// SPDX-License-Identifier: MIT
// Running tools (scenes/farm/process.h): errors when a program cannot start, exit codes and
// signals, both streams captured, no hang on a timeout or on a grandchild holding our pipes.
#include "scenes/farm/process.h"

#include <chrono>
#include <atomic>
#include <csignal>
#include <thread>

#include <gtest/gtest.h>

#include "farm_test_util.h"

namespace xanim::scenes::farm {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

TEST(RunProcess, MissingProgramIsAnErrorNamingIt) {
  auto result = run_process({"xanim-no-such-program-42"});
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().message, "xanim-no-such-program-42: command not found");
  auto by_path = run_process({"/nonexistent/sbatch"});
  ASSERT_FALSE(by_path);
  EXPECT_EQ(by_path.error().message, "/nonexistent/sbatch: command not found");
}

TEST(RunProcess, NonExecutableFileIsAnError) {
  test::TempDir dir;
  test::write_file(dir.path() / "tool", "#!/bin/sh\necho hi\n");  // not executable
  auto result = run_process({(dir.path() / "tool").string()});
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().message, (dir.path() / "tool").string() + ": cannot run: Permission denied");
}

TEST(RunProcess, CapturesBothStreamsAndTheExitCode) {
  auto result = run_process({"sh", "-c", "echo out; echo err >&2; exit 3"});
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_EQ(result->out, "out\n");
  EXPECT_EQ(result->err, "err\n");
  EXPECT_EQ(result->exit_code, 3);
  EXPECT_EQ(result->signal, 0);
  EXPECT_FALSE(result->succeeded());
  EXPECT_EQ(describe_failure(*result), "exit code 3: err");
}

TEST(RunProcess, ArgumentsArePassedWithoutAShell) {
  auto result = run_process({"printf", "[%s]", "a b", "$HOME", "", "it's"});
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_TRUE(result->succeeded());
  EXPECT_EQ(result->out, "[a b][$HOME][][it's]");
}

TEST(RunProcess, ReportsTheSignalThatEndedIt) {
  auto result = run_process({"sh", "-c", "kill -9 $$"});
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_EQ(result->signal, SIGKILL);
  EXPECT_EQ(result->exit_code, -1);
  EXPECT_EQ(describe_failure(*result), "killed by signal 9");
}

TEST(RunProcess, LargeOutputOnBothStreamsDoesNotDeadlock) {
  // 4 MB on each stream, far beyond a pipe's 64 KB buffer.
  auto result =
      run_process({"sh", "-c", "head -c 4194304 /dev/zero; head -c 4194304 /dev/zero >&2"});
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_TRUE(result->succeeded());
  EXPECT_EQ(result->out.size(), 4194304u);
  EXPECT_EQ(result->err.size(), 4194304u);
}

TEST(RunProcess, TimeoutKillsTheProcessGroup) {
  ProcessOptions options;
  options.timeout_s = 0.3;
  const auto t0 = Clock::now();
  // The child's own child (sleep) is in its process group and must die too.
  auto result = run_process({"sh", "-c", "sleep 30; echo late"}, options);
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_TRUE(result->timed_out);
  EXPECT_FALSE(result->succeeded());
  EXPECT_LT(seconds_since(t0), 5.0);
  EXPECT_EQ(result->out, "");
  EXPECT_EQ(describe_failure(*result, options), "timed out after 0.3 s");
}

TEST(RunProcess, DoesNotWaitForAGrandchildHoldingThePipes) {
  ProcessOptions options;
  options.timeout_s = 20;
  const auto t0 = Clock::now();
  // A daemon-like child: it leaves a background process with our stdout, as a tool that
  // starts a daemon would.
  auto result = run_process({"sh", "-c", "setsid sleep 3 & echo started"}, options);
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_TRUE(result->succeeded());
  EXPECT_EQ(result->out, "started\n");
  EXPECT_LT(seconds_since(t0), 2.5);
}

TEST(RunProcess, EnvironmentOverrides) {
  ProcessOptions options;
  options.env = {{"XANIM_FARM_TEST", "a b"}, {"HOME", "/nowhere"}};
  auto result = run_process({"sh", "-c", "printf '%s|%s' \"$XANIM_FARM_TEST\" \"$HOME\""}, options);
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_EQ(result->out, "a b|/nowhere");
}

TEST(RunProcess, StopFlagSendsTermOnceAndWaitsForTheProcess) {
  std::atomic<bool> stop{false};
  ProcessOptions options;
  options.timeout_s = 20;
  options.stop = &stop;
  std::thread later([&stop] {
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    stop.store(true);
  });
  const auto t0 = Clock::now();
  auto result = run_process({"bash", "-c", "trap 'echo term; exit 7' TERM; sleep 10 & wait"},
                            options);
  later.join();
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_TRUE(result->stopped);
  EXPECT_FALSE(result->timed_out);
  EXPECT_EQ(result->exit_code, 7);
  EXPECT_EQ(result->out, "term\n");
  EXPECT_LT(seconds_since(t0), 5.0);
}

}  // namespace
}  // namespace xanim::scenes::farm
