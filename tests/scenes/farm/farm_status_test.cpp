// SPDX-License-Identifier: MIT
// Farm status (scenes/farm/farm_status.h): chunk states from frames on disk and Slurm's
// records, the latest submission deciding, and the text and JSON reports.
#include "scenes/farm/farm_status.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "farm_test_util.h"

namespace xanim::scenes::farm {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

// frames 0-23 in chunks of 8:  [0-7] [8-15] [16-23]
struct Shot {
  TempDir dir;
  FarmState state;

  Shot() {
    test::write_script(dir.path() / "xanim", "#!/bin/sh\n");
    test::write_file(dir.path() / "s.json", "{}");
    FarmRequest r;
    r.xanim = dir.path() / "xanim";
    r.input = dir.path() / "s.json";
    r.out = (dir.path() / "out" / "f.####.exr").string();
    r.frames = {0, 23};
    r.chunk_size = 8;
    auto plan = plan_farm(r);
    EXPECT_TRUE(plan) << plan.error().message;
    state.plan = *plan;
  }

  // Frame checks: `complete` frames complete, `damaged` incomplete, the rest missing.
  std::vector<FrameCheck> frames(const std::vector<long>& complete,
                                 const std::vector<long>& damaged = {}) const {
    std::vector<FrameCheck> checks;
    for (long f = 0; f <= 23; ++f) {
      FrameCheck c{f, state.plan.frame_path(f), FrameState::missing, ""};
      if (std::find(complete.begin(), complete.end(), f) != complete.end()) {
        c.state = FrameState::complete;
      }
      if (std::find(damaged.begin(), damaged.end(), f) != damaged.end()) {
        c.state = FrameState::incomplete;
        c.problem = "truncated";
      }
      checks.push_back(c);
    }
    return checks;
  }
};

// A frame as a task of a job without identity attributes would write it: xanim:frame only.
void write_frame(const std::string& path, int width, int height, int frame) {
  test::write_test_exr(path, width, height, frame, {{"xanim:frame", frame}});
}

std::vector<long> range(long first, long last) {
  std::vector<long> v;
  for (long f = first; f <= last; ++f) v.push_back(f);
  return v;
}

std::vector<ChunkState> states(const FarmStatus& s) {
  std::vector<ChunkState> out;
  for (const ChunkStatus& c : s.chunks) out.push_back(c.state);
  return out;
}

TEST(FarmStatus, NothingSubmittedNothingOnDisk) {
  Shot shot;
  const FarmStatus s = summarize_farm(shot.state, shot.frames({}), {});
  EXPECT_EQ(states(s), (std::vector<ChunkState>(3, ChunkState::missing)));
  EXPECT_EQ(s.frames_complete, 0);
  EXPECT_EQ(s.to_resubmit(), (std::vector<Chunk>{{0, 0, 7}, {1, 8, 15}, {2, 16, 23}}));
  EXPECT_FALSE(s.all_done());
  EXPECT_EQ(s.chunks[0].missing_frames, range(0, 7));
}

TEST(FarmStatus, FramesOnDiskDecideDoneWhateverSlurmSays) {
  Shot shot;
  shot.state.submissions = {{"12", {0, 1, 2}, "13", ""}};
  // Task 8 was killed after writing its last frame: the chunk is done all the same.
  const std::vector<TaskRecord> records = {{"12", 0, "COMPLETED", "0:0", "", "sacct"},
                                           {"12", 1, "FAILED", "0:9", "", "sacct"},
                                           {"12", 2, "COMPLETED", "0:0", "", "sacct"},
                                           {"13", -1, "COMPLETED", "0:0", "", "sacct"}};
  const FarmStatus s = summarize_farm(shot.state, shot.frames(range(0, 23)), records);
  EXPECT_TRUE(s.all_done());
  EXPECT_EQ(s.frames_complete, 24);
  EXPECT_TRUE(s.to_resubmit().empty());
  ASSERT_TRUE(s.assembly);
  EXPECT_EQ(s.assembly->state, "COMPLETED");
}

TEST(FarmStatus, EveryStateOfAChunk) {
  Shot shot;
  shot.state.submissions = {{"12", {0, 1, 2}, "13", ""}};
  //  0-7   frames 0-2 on disk, task FAILED (killed mid-chunk)          -> failed
  //  8-15  task RUNNING                                                -> running
  //  16-23 task PENDING                                                -> pending
  const std::vector<TaskRecord> records = {{"12", 0, "FAILED", "0:9", "", "sacct"},
                                           {"12", 1, "RUNNING", "", "", "squeue"},
                                           {"12", 2, "PENDING", "", "JobArrayTaskLimit", "squeue"}};
  const FarmStatus s = summarize_farm(shot.state, shot.frames(range(0, 2)), records);
  EXPECT_EQ(states(s), (std::vector<ChunkState>{ChunkState::failed, ChunkState::running,
                                                ChunkState::pending}));
  EXPECT_EQ(s.chunks[0].frames_complete, 3);
  EXPECT_EQ(s.chunks[0].missing_frames, range(3, 7));
  EXPECT_EQ(s.to_resubmit(), (std::vector<Chunk>{{0, 0, 7}}));
  EXPECT_EQ(s.live_tasks(), (std::vector<TaskRecord>{records[1], records[2]}));
  EXPECT_EQ(s.assembly_job, "13");
  EXPECT_FALSE(s.assembly);  // Slurm gave no record of it
}

TEST(FarmStatus, CompletedTaskWithMissingOrDamagedFramesFailed) {
  Shot shot;
  shot.state.submissions = {{"12", {0, 1, 2}, "", ""}};
  const std::vector<TaskRecord> records = {{"12", 0, "COMPLETED", "0:0", "", "sacct"},
                                           {"12", 1, "COMPLETED", "0:0", "", "sacct"},
                                           {"12", 2, "COMPLETED", "0:0", "", "sacct"}};
  std::vector<long> complete = range(0, 23);
  complete.erase(std::find(complete.begin(), complete.end(), 5));   // deleted since
  complete.erase(std::find(complete.begin(), complete.end(), 20));  // damaged since
  const FarmStatus s = summarize_farm(shot.state, shot.frames(complete, {20}), records);
  EXPECT_EQ(states(s),
            (std::vector<ChunkState>{ChunkState::failed, ChunkState::done, ChunkState::failed}));
  EXPECT_EQ(s.chunks[0].missing_frames, (std::vector<long>{5}));
  ASSERT_EQ(s.chunks[2].damaged.size(), 1u);
  EXPECT_EQ(s.chunks[2].damaged[0].frame, 20);
  ASSERT_EQ(s.damaged_files().size(), 1u);
  EXPECT_EQ(s.damaged_files()[0].path, shot.state.plan.frame_path(20));
  EXPECT_EQ(s.frames_complete, 22);
}

TEST(FarmStatus, TheLatestSubmissionOfAChunkDecides) {
  Shot shot;
  // Chunk 1 (8-15) failed in job 12 and was resubmitted as job 15; chunk 2 (16-23) was
  // resubmitted as job 17, of which Slurm knows nothing (forgotten, or a different cluster).
  shot.state.submissions = {
      {"12", {0, 1, 2}, "13", ""}, {"15", {1}, "13", ""}, {"17", {2}, "13", ""}};
  const std::vector<TaskRecord> records = {{"12", 0, "COMPLETED", "0:0", "", "sacct"},
                                           {"12", 1, "FAILED", "0:9", "", "sacct"},
                                           {"12", 2, "FAILED", "1:0", "", "sacct"},
                                           {"15", 1, "PENDING", "", "", "squeue"}};
  const FarmStatus s = summarize_farm(shot.state, shot.frames(range(0, 7)), records);
  EXPECT_EQ(states(s),
            (std::vector<ChunkState>{ChunkState::done, ChunkState::pending, ChunkState::missing}));
  EXPECT_EQ(s.chunks[1].task->job_id, "15");
  EXPECT_FALSE(s.chunks[2].task);
}

TEST(FarmStatus, Text) {
  Shot shot;
  shot.state.submissions = {{"12", {0, 1, 2}, "13", ""}};
  const std::vector<TaskRecord> records = {
      {"12", 0, "FAILED", "0:9", "", "sacct"},
      {"12", 1, "COMPLETED", "0:0", "", "sacct"},
      {"12", 2, "RUNNING", "", "", "squeue"},
      {"13", -1, "PENDING", "0:0", "DependencyNeverSatisfied", "squeue"}};
  std::vector<long> complete = range(0, 2);
  for (long f : range(8, 15)) complete.push_back(f);
  const FarmStatus s = summarize_farm(shot.state, shot.frames(complete), records);
  EXPECT_EQ(status_text(s),
            "frames 0-23 in 3 chunks of 8: 1 done, 1 running, 0 pending, 1 failed, 0 missing "
            "(11 of 24 frames complete)\n"
            "  0-7           failed    12_0 FAILED exit 0:9; 3 of 8 frames; missing 3-7\n"
            "  16-23         running   12_2 RUNNING; 0 of 8 frames\n"
            "assembly job 13: PENDING (DependencyNeverSatisfied)\n"
            "to render again: 1 chunk starting at 0\n");
  EXPECT_NE(status_text(s, true).find("  8-15          done      12_1 COMPLETED\n"),
            std::string::npos)
      << status_text(s, true);
}

TEST(FarmStatus, Json) {
  Shot shot;
  shot.state.submissions = {{"12", {0, 1, 2}, "13", ""}};
  const std::vector<TaskRecord> records = {{"12", 0, "FAILED", "0:9", "", "sacct"}};
  const FarmStatus s = summarize_farm(shot.state, shot.frames(range(8, 23), {3}), records);
  const auto j = nlohmann::json::parse(status_json(s));
  EXPECT_EQ(j["frames"]["first"], 0);
  EXPECT_EQ(j["frames"]["last"], 23);
  EXPECT_EQ(j["chunk_size"], 8);
  EXPECT_EQ(j["frames_complete"], 16);
  EXPECT_EQ(j["frames_total"], 24);
  EXPECT_EQ(j["counts"]["done"], 2);
  EXPECT_EQ(j["counts"]["failed"], 1);
  ASSERT_EQ(j["chunks"].size(), 3u);
  EXPECT_EQ(j["chunks"][0]["state"], "failed");
  EXPECT_EQ(j["chunks"][0]["missing_frames"].size(), 7u);
  EXPECT_EQ(j["chunks"][0]["damaged"][0]["frame"], 3);
  EXPECT_EQ(j["chunks"][0]["damaged"][0]["state"], "incomplete");
  EXPECT_EQ(j["chunks"][2]["index"], 2);
  EXPECT_EQ(j["chunks"][0]["task"]["exit_code"], "0:9");
  EXPECT_TRUE(j["chunks"][1]["task"].is_null());
  EXPECT_EQ(j["assembly"]["job_id"], "13");
  EXPECT_EQ(j["assembly"]["state"], "");
  EXPECT_EQ(j["resubmit"], nlohmann::json::array({0}));
}

TEST(FarmStatus, FromDiskWhenSlurmCannotBeAsked) {
  Shot shot;
  fs::create_directories(shot.state.plan.out_dir);
  for (long f = 0; f <= 7; ++f) test::write_test_exr(shot.state.plan.frame_path(f), 16, 8, 0);
  test::write_test_exr(shot.state.plan.frame_path(8), 16, 8, 0);
  fs::resize_file(shot.state.plan.frame_path(8), 40);  // cut short
  shot.state.submissions = {{"12", {0, 1, 2}, "13", ""}};

  const FarmStatus disk_only = farm_status(shot.state, nullptr);
  EXPECT_EQ(states(disk_only),
            (std::vector<ChunkState>{ChunkState::done, ChunkState::missing, ChunkState::missing}));
  EXPECT_EQ(disk_only.chunks[1].damaged.size(), 1u);
  EXPECT_EQ(disk_only.slurm_problem, "");

  SlurmTools tools;
  tools.squeue = (shot.dir.path() / "no-squeue").string();
  const FarmStatus s = farm_status(shot.state, &tools);
  EXPECT_EQ(states(s), states(disk_only));
  EXPECT_NE(s.slurm_problem.find("no-squeue: command not found"), std::string::npos)
      << s.slurm_problem;
  EXPECT_NE(status_text(s).find("the states come from the frames only"), std::string::npos);
  // Unknown states: a resubmission could render running chunks twice, so it is refused.
  auto again = resubmit_failed(shot.state, s, tools);
  ASSERT_FALSE(again);
  EXPECT_NE(again.error().message.find("nothing is resubmitted"), std::string::npos);
  EXPECT_EQ(again.error().kind, ErrorKind::external);
}

TEST(FarmStatus, NothingToResubmit) {
  Shot shot;
  shot.state.submissions = {{"12", {0, 1, 2}, "13", ""}};
  const std::vector<TaskRecord> records = {{"12", 0, "RUNNING", "", "", "squeue"},
                                           {"12", 1, "PENDING", "", "", "squeue"}};
  const FarmStatus s = summarize_farm(shot.state, shot.frames(range(16, 23)), records);
  auto again = resubmit_failed(shot.state, s, SlurmTools{});
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().message, "nothing to resubmit: every chunk is done, pending or running");
}

// A frame of another job (the record says what the shot's frames carry) is not done: its chunk
// failed, the status names the difference, and a resubmission moves it aside, keeping it.
TEST(FarmStatus, AnotherJobsFrameIsNotDone) {
  Shot shot;
  shot.state.plan.request.frame_identity = render::ExrIdentity{16, 8, {}};
  fs::create_directories(shot.state.plan.out_dir);
  for (long f = 0; f <= 23; ++f) {
    write_frame(shot.state.plan.frame_path(f), f == 5 ? 32 : 16, 8, static_cast<int>(f));
  }
  shot.state.submissions = {{"12", {0, 1, 2}, "13", ""}};
  const std::vector<TaskRecord> records = {{"12", 0, "COMPLETED", "0:0", "", "sacct"},
                                           {"12", 1, "COMPLETED", "0:0", "", "sacct"},
                                           {"12", 2, "COMPLETED", "0:0", "", "sacct"}};
  const std::vector<FrameCheck> checks = check_frames(shot.state.plan);
  EXPECT_EQ(checks[5].state, FrameState::other_job);
  EXPECT_EQ(checks[5].problem, "it is 32x8, this job's frames are 16x8");
  const FarmStatus s = summarize_farm(shot.state, checks, records);
  EXPECT_EQ(states(s),
            (std::vector<ChunkState>{ChunkState::failed, ChunkState::done, ChunkState::done}));
  EXPECT_NE(status_text(s).find("another job's frame " + shot.state.plan.frame_path(5) +
                                ": it is 32x8, this job's frames are 16x8"),
            std::string::npos)
      << status_text(s);
  EXPECT_EQ(nlohmann::json::parse(status_json(s))["chunks"][0]["damaged"][0]["state"],
            "another job's");
  EXPECT_EQ(s.damaged_files().size(), 1u);
}

// Frames written without xanim attributes are another job's for a record that has an identity,
// and whole for one without (version 1 records: frames are judged whole or not).
TEST(FarmStatus, FramesOfNoJobAreOnlyWholeForARecordWithoutIdentity) {
  Shot shot;
  fs::create_directories(shot.state.plan.out_dir);
  test::write_test_exr(shot.state.plan.frame_path(0), 16, 8, 0);
  EXPECT_EQ(check_frames(shot.state.plan)[0].state, FrameState::complete);
  shot.state.plan.request.frame_identity = render::ExrIdentity{16, 8, {}};
  const FrameCheck c = check_frames(shot.state.plan)[0];
  EXPECT_EQ(c.state, FrameState::other_job);
  EXPECT_EQ(c.problem, "it has no xanim:frame, this job's is 0");
}

// A version 1 record's tasks were numbered by first frame: Slurm's records are found by them.
TEST(FarmStatus, VersionOneRecordsFindTasksByFirstFrame) {
  Shot shot;
  shot.state.task_ids = TaskIds::first_frame;
  shot.state.submissions = {{"12", {0, 1, 2}, "13", ""}};
  const std::vector<TaskRecord> records = {{"12", 0, "COMPLETED", "0:0", "", "sacct"},
                                           {"12", 8, "RUNNING", "", "", "squeue"},
                                           {"12", 16, "FAILED", "1:0", "", "sacct"}};
  const FarmStatus s = summarize_farm(shot.state, shot.frames(range(0, 7)), records);
  EXPECT_EQ(states(s),
            (std::vector<ChunkState>{ChunkState::done, ChunkState::running, ChunkState::failed}));
  ASSERT_TRUE(s.chunks[1].task);
  EXPECT_EQ(s.chunks[1].task->task_id, 8);
}

// Nothing recorded as submitted: the chunks look missing, but they may have been submitted by
// hand, so a resubmission is refused rather than rendering them twice.
TEST(FarmStatus, NoRecordedSubmissionIsNotResubmitted) {
  Shot shot;
  const FarmStatus s = summarize_farm(shot.state, shot.frames({}), {});
  auto again = resubmit_failed(shot.state, s, SlurmTools{});
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().kind, ErrorKind::usage);
  EXPECT_NE(again.error().message.find("farm.json records no submission"), std::string::npos);
}

TEST(FarmStatus, StateNames) {
  EXPECT_STREQ(to_string(ChunkState::done), "done");
  EXPECT_STREQ(to_string(ChunkState::running), "running");
  EXPECT_STREQ(to_string(ChunkState::pending), "pending");
  EXPECT_STREQ(to_string(ChunkState::failed), "failed");
  EXPECT_STREQ(to_string(ChunkState::missing), "missing");
}

std::filesystem::path dir_of(const std::string& path) {
  return std::filesystem::path(path).parent_path();
}

// An assembly reads every frame: all 24 must be whole frames of this job. Frames 0-22 are
// written, frame 23 is missing, then 21 is cut short and 0-20 too ("... and N more").
TEST(FarmStatus, AnAssemblyNeedsEveryFrameWhole) {
  Shot shot;
  fs::create_directories(dir_of(shot.state.plan.frame_path(0)));
  for (long f = 0; f <= 22; ++f)
    write_frame(shot.state.plan.frame_path(f), 4, 4, static_cast<int>(f));
  auto one = check_assembly(shot.state, "OUT");
  ASSERT_FALSE(one);
  EXPECT_EQ(one.error().kind, ErrorKind::input);
  EXPECT_EQ(one.error().message, "1 of 24 frames are not complete EXRs of this job:\n  frame 23 (" +
                                     shot.state.plan.frame_path(23) +
                                     "): missing\nrender them first (xanim farm status OUT "
                                     "--resubmit)");
  for (long f = 0; f <= 21; ++f) test::write_file(shot.state.plan.frame_path(f), "cut");
  auto many = check_assembly(shot.state, "OUT");
  ASSERT_FALSE(many);
  const std::string& m = many.error().message;
  EXPECT_EQ(m.rfind("23 of 24 frames are not complete EXRs of this job:\n  frame 0 (", 0), 0u) << m;
  EXPECT_EQ(std::count(m.begin(), m.end(), '\n'), 22);  // 20 frames, the rest counted, the hint
  EXPECT_NE(m.find("\n  ... and 3 more\nrender them first"), std::string::npos) << m;

  for (long f = 0; f <= 23; ++f)
    write_frame(shot.state.plan.frame_path(f), 4, 4, static_cast<int>(f));
  EXPECT_TRUE(check_assembly(shot.state, "OUT"));
}

}  // namespace
}  // namespace xanim::scenes::farm
