// SPDX-License-Identifier: MIT
// Slurm helpers (scenes/farm/slurm.h): the parsers, on output captured from the real Slurm
// 22.05 (the lines below were printed by the cluster of slurm_behaviour_test.cpp), and
// submission and resubmission driven through fake sbatch/squeue/scontrol programs that record
// how they were called. The real programs are exercised in slurm_behaviour_test.cpp and
// farm_slurm_test.cpp.
#include "scenes/farm/slurm.h"

#include <gtest/gtest.h>

#include "farm_test_util.h"

namespace xanim::scenes::farm {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

TEST(ParseSbatch, JobIdWithOrWithoutCluster) {
  EXPECT_EQ(*parse_sbatch_job_id("1234\n"), "1234");
  EXPECT_EQ(*parse_sbatch_job_id("1234;farm\n"), "1234");
  for (const char* bad : {"", "\n", "Submitted batch job 12\n", "12\n13\n", "x;farm\n"}) {
    auto id = parse_sbatch_job_id(bad);
    ASSERT_FALSE(id) << bad;
    EXPECT_EQ(id.error().message.rfind("no job id in sbatch's output", 0), 0u);
  }
}

TEST(ParseSqueue, OneRecordPerTask) {
  // squeue -h -r -j 29,5 -o '%i|%T|%r'
  auto records = parse_squeue(
      "29_16|PENDING|Resources\n29_0|RUNNING|None\n5|PENDING|DependencyNeverSatisfied\n");
  ASSERT_TRUE(records) << records.error().message;
  EXPECT_EQ(*records, (std::vector<TaskRecord>{
                          {"29", 16, "PENDING", "", "Resources", "squeue"},
                          {"29", 0, "RUNNING", "", "", "squeue"},
                          {"5", -1, "PENDING", "", "DependencyNeverSatisfied", "squeue"}}));
  EXPECT_TRUE(parse_squeue("")->empty());
  EXPECT_FALSE(parse_squeue("29_16 PENDING\n"));
  EXPECT_FALSE(parse_squeue("x_1|PENDING|None\n"));
  EXPECT_EQ(parse_squeue("a|b\n").error().message, "unexpected squeue output line \"a|b\"");
}

TEST(ParseSacct, FinishedAndPendingTasks) {
  // sacct -X -n -P -j 4,21,5 -o JobID,State,ExitCode,Reason
  auto records = parse_sacct(
      "4_0|CANCELLED by 0|0:0|None\n"
      "4_8|FAILED|0:9|None\n"
      "4_16|COMPLETED|0:0|None\n"
      "21_[16,24,32,40%1]|PENDING|0:0|JobArrayTaskLimit\n"
      "5|PENDING|0:0|DependencyNeverSatisfied\n");
  ASSERT_TRUE(records) << records.error().message;
  ASSERT_EQ(records->size(), 8u);
  EXPECT_EQ((*records)[0], (TaskRecord{"4", 0, "CANCELLED", "0:0", "", "sacct"}));
  EXPECT_EQ((*records)[1], (TaskRecord{"4", 8, "FAILED", "0:9", "", "sacct"}));
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ((*records)[3 + i],
              (TaskRecord{"21", 16 + 8 * i, "PENDING", "0:0", "JobArrayTaskLimit", "sacct"}));
  }
  EXPECT_EQ((*records)[7],
            (TaskRecord{"5", -1, "PENDING", "0:0", "DependencyNeverSatisfied", "sacct"}));
}

TEST(ParseSacct, RangesStepsAndJobSteps) {
  auto records = parse_sacct("7_[1-3,8]|PENDING|0:0\n9_[16-40:8%2]|PENDING|0:0\n7_2.batch|X|0:0\n");
  ASSERT_TRUE(records) << records.error().message;
  std::vector<long> ids;
  for (const TaskRecord& r : *records) ids.push_back(r.task_id);
  EXPECT_EQ(ids, (std::vector<long>{1, 2, 3, 8, 16, 24, 32, 40}));
  EXPECT_FALSE(parse_sacct("7_[3-1]|PENDING|0:0\n"));
  EXPECT_FALSE(parse_sacct("7_[1|PENDING|0:0\n"));
  EXPECT_FALSE(parse_sacct("7|PENDING\n"));
}

TEST(ParseScontrol, ArrayTasksPendingRangesAndPlainJobs) {
  // scontrol -o show job 17 (trimmed to the fields that matter; the real lines carry ~60)
  auto records = parse_scontrol(
      "JobId=17 ArrayJobId=17 ArrayTaskId=8,16-24%1 ArrayTaskThrottle=1 JobName=env.sh "
      "JobState=PENDING Reason=JobArrayTaskLimit Dependency=(null) ExitCode=0:0 "
      "Command=/tmp/a=b.sh\n"
      "JobId=18 ArrayJobId=17 ArrayTaskId=0 JobState=FAILED Reason=JobLaunchFailure "
      "ExitCode=0:9\n"
      "JobId=5 JobName=wrap JobState=PENDING Reason=DependencyNeverSatisfied "
      "Dependency=afterok:4_*(failed) ExitCode=0:0\n");
  ASSERT_TRUE(records) << records.error().message;
  EXPECT_EQ(*records, (std::vector<TaskRecord>{
                          {"17", 8, "PENDING", "0:0", "JobArrayTaskLimit", "scontrol"},
                          {"17", 16, "PENDING", "0:0", "JobArrayTaskLimit", "scontrol"},
                          {"17", 17, "PENDING", "0:0", "JobArrayTaskLimit", "scontrol"},
                          {"17", 18, "PENDING", "0:0", "JobArrayTaskLimit", "scontrol"},
                          {"17", 19, "PENDING", "0:0", "JobArrayTaskLimit", "scontrol"},
                          {"17", 20, "PENDING", "0:0", "JobArrayTaskLimit", "scontrol"},
                          {"17", 21, "PENDING", "0:0", "JobArrayTaskLimit", "scontrol"},
                          {"17", 22, "PENDING", "0:0", "JobArrayTaskLimit", "scontrol"},
                          {"17", 23, "PENDING", "0:0", "JobArrayTaskLimit", "scontrol"},
                          {"17", 24, "PENDING", "0:0", "JobArrayTaskLimit", "scontrol"},
                          {"17", 0, "FAILED", "0:9", "JobLaunchFailure", "scontrol"},
                          {"5", -1, "PENDING", "0:0", "DependencyNeverSatisfied", "scontrol"}}));
  EXPECT_FALSE(parse_scontrol("JobName=x\n"));
}

TEST(ParseConfig, MaxArraySize) {
  EXPECT_EQ(*parse_max_array_size("MaxArrayTaskLimit = 3\nMaxArraySize            = 1001\n"), 1001);
  EXPECT_FALSE(parse_max_array_size("MaxJobCount = 10000\n"));
  EXPECT_FALSE(parse_max_array_size("MaxArraySize = many\n"));
}

TEST(TaskPhase, SlurmStates) {
  EXPECT_EQ(phase_of("COMPLETED"), TaskPhase::succeeded);
  for (const char* s : {"PENDING", "REQUEUED", "SUSPENDED", "REQUEUE_HOLD"}) {
    EXPECT_EQ(phase_of(s), TaskPhase::waiting) << s;
  }
  for (const char* s : {"RUNNING", "COMPLETING", "CONFIGURING"}) {
    EXPECT_EQ(phase_of(s), TaskPhase::running) << s;
  }
  for (const char* s : {"FAILED", "CANCELLED", "CANCELLED by 0", "TIMEOUT", "NODE_FAIL",
                        "OUT_OF_MEMORY", "PREEMPTED", "BOOT_FAIL", "DEADLINE"}) {
    EXPECT_EQ(phase_of(s), TaskPhase::failed) << s;
  }
}

// --- submission through fake tools ---------------------------------------------------------

// Fake Slurm programs in a folder: each appends its name and arguments to `calls` (one line,
// '|'-separated) and then runs the shell snippet the test gives it.
struct FakeSlurm {
  TempDir dir;
  fs::path calls = dir.path() / "calls";
  fs::path xanim = dir.path() / "xanim";
  fs::path scene = dir.path() / "scene.json";

  FakeSlurm() {
    test::write_script(xanim, "#!/bin/sh\nexit 0\n");
    test::write_file(scene, "{}");
    program("scontrol", "echo 'MaxArraySize = 1001'");
  }

  void program(const std::string& name, const std::string& body) {
    test::write_script(dir.path() / name, "#!/bin/bash\n(IFS='|'; echo \"" + name + "|$*\") >> '" +
                                       calls.string() + "'\n" + body + "\n");
  }

  SlurmTools tools() const {
    SlurmTools t;
    t.sbatch = (dir.path() / "sbatch").string();
    t.squeue = (dir.path() / "squeue").string();
    t.sacct = (dir.path() / "sacct").string();
    t.scontrol = (dir.path() / "scontrol").string();
    t.process.timeout_s = 20;
    return t;
  }

  FarmState state() const {
    FarmRequest r;
    r.xanim = xanim;
    r.input = scene;
    r.out = (dir.path() / "out" / "f.####.exr").string();
    r.frames = {0, 47};
    r.chunk_size = 8;
    r.max_running = 2;
    auto plan = plan_farm(r);
    EXPECT_TRUE(plan) << plan.error().message;
    auto state = write_farm_files(*plan);
    EXPECT_TRUE(state) << state.error().message;
    return *state;
  }

  std::vector<std::string> call_lines() const {
    std::vector<std::string> lines;
    std::string text = test::read_file(calls);
    for (std::size_t at; (at = text.find('\n')) != std::string::npos; text.erase(0, at + 1)) {
      lines.push_back(text.substr(0, at));
    }
    return lines;
  }
};

TEST(SubmitFarm, MissingSbatchSaysWhatToInstall) {
  FakeSlurm fake;
  FarmState state = fake.state();
  SlurmTools tools = fake.tools();
  tools.sbatch = "xanim-test-no-sbatch";
  auto submitted = submit_farm(state, tools);
  ASSERT_FALSE(submitted);
  EXPECT_EQ(submitted.error().message,
            "xanim-test-no-sbatch: command not found (Slurm's client programs must be installed "
            "and in PATH; on Debian: apt-get install slurm-client)");
  EXPECT_EQ(submitted.error().kind, ErrorKind::external);
  EXPECT_TRUE(state.submissions.empty());
}

TEST(SubmitFarm, FailingSbatchGivesItsMessage) {
  FakeSlurm fake;
  fake.program("sbatch",
               "echo 'sbatch: error: Batch job submission failed: Invalid partition name "
               "specified' >&2; exit 1");
  FarmState state = fake.state();
  auto submitted = submit_farm(state, fake.tools());
  ASSERT_FALSE(submitted);
  EXPECT_EQ(submitted.error().message,
            "sbatch (render chunks) failed: exit code 1: sbatch: error: Batch job submission "
            "failed: Invalid partition name specified");
  EXPECT_EQ(submitted.error().kind, ErrorKind::external);
  EXPECT_TRUE(load_farm(state.plan.out_dir)->submissions.empty());
}

// The decision on the numbers: task ids 0 .. MaxArraySize - 1, so at most MaxArraySize
// chunks; the message names the smallest chunk size that fits.
TEST(CheckArraySize, AtMostMaxArraySizeChunks) {
  FakeSlurm fake;
  FarmState state = fake.state();  // frames 0-47 in 6 chunks of 8
  EXPECT_TRUE(check_array_size(state.plan, 6));
  EXPECT_TRUE(check_array_size(state.plan, 1001));
  auto refused = check_array_size(state.plan, 5);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, ErrorKind::usage);
  EXPECT_EQ(refused.error().message,
            "frames 0-47 in chunks of 8 make 6 array tasks (ids 0-5), but this cluster's "
            "MaxArraySize is 5 (ids 0-4): give --chunk 10 or more (5 tasks), or ask the "
            "administrator to raise MaxArraySize in slurm.conf");
  // 3000 frames one a task at the default 1001: chunks of 3 make 1000 tasks.
  FarmRequest r = state.plan.request;
  r.frames = {0, 2999};
  r.chunk_size = 1;
  auto long_shot = plan_farm(r);
  ASSERT_TRUE(long_shot) << long_shot.error().message;
  EXPECT_NE(check_array_size(*long_shot, 1001)
                .error()
                .message.find("3000 array tasks (ids 0-2999), but this cluster's MaxArraySize is "
                              "1001 (ids 0-1000): give --chunk 3 or more (1000 tasks)"),
            std::string::npos);
  r.chunk_size = 3;
  EXPECT_TRUE(check_array_size(*plan_farm(r), 1001));
}

TEST(SubmitFarm, RefusesMoreChunksThanMaxArraySizeBeforeSubmitting) {
  FakeSlurm fake;
  fake.program("scontrol", "echo 'MaxArraySize            = 5'");
  fake.program("sbatch", "echo 99");
  FarmState state = fake.state();  // 6 chunks
  auto submitted = submit_farm(state, fake.tools());
  ASSERT_FALSE(submitted);
  EXPECT_EQ(submitted.error().kind, ErrorKind::usage);
  EXPECT_NE(submitted.error().message.find("6 array tasks (ids 0-5), but this cluster's "
                                           "MaxArraySize is 5"),
            std::string::npos)
      << submitted.error().message;
  for (const std::string& line : fake.call_lines()) EXPECT_NE(line.rfind("sbatch", 0), 0u);
}

// scontrol show config, as the real one prints it (slurm_behaviour_test reads the real one).
TEST(QueryMaxArraySize, FromScontrolOrWhyNot) {
  FakeSlurm fake;
  fake.program("scontrol",
               "printf 'Configuration data as of 2026-12-23T10:00:00\\nMaxArrayTaskLimit = 3\\n"
               "MaxArraySize            = 1001\\nMaxJobCount = 10000\\n'");
  EXPECT_EQ(*query_max_array_size(fake.tools()), 1001);
  fake.program("scontrol",
               "echo 'slurm_load_ctl_conf error: Unable to contact slurm controller' >&2; exit 1");
  auto unknown = query_max_array_size(fake.tools());
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().kind, ErrorKind::external);
  EXPECT_NE(unknown.error().message.find("Unable to contact slurm controller"), std::string::npos);
  // Unknown: sbatch judges.
  fake.program("sbatch", "echo 5");
  FarmState state = fake.state();
  EXPECT_TRUE(submit_farm(state, fake.tools()));
}

TEST(SubmitFarm, SubmitsTheArrayThenTheAssemblyAfterOk) {
  FakeSlurm fake;
  // The first call prints 101 (the array), the second 102 (the assembly).
  fake.program("sbatch",
               "n=$(grep -c '^sbatch' '" + fake.calls.string() + "'); echo $((100 + n))';farm'");
  FarmState state = fake.state();
  auto submitted = submit_farm(state, fake.tools());
  ASSERT_TRUE(submitted) << submitted.error().message;
  EXPECT_EQ(submitted->render_job, "101");
  EXPECT_EQ(submitted->assemble_job, "102");
  EXPECT_EQ(submitted->chunks, (std::vector<long>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(fake.call_lines(), (std::vector<std::string>{
                                   "scontrol|show|config",
                                   "sbatch|--parsable|" + state.plan.render_script_path().string(),
                                   "sbatch|--parsable|--dependency=afterok:101|" +
                                       state.plan.assemble_script_path().string()}));
  EXPECT_EQ(load_farm(state.plan.out_dir)->submissions, state.submissions);

  auto twice = submit_farm(state, fake.tools());
  ASSERT_FALSE(twice);
  EXPECT_NE(twice.error().message.find("was submitted already (render job 101)"),
            std::string::npos);
}

TEST(SubmitFarm, ArrayRecordedWhenTheAssemblyFails) {
  FakeSlurm fake;
  fake.program("sbatch",
               "if [[ \"$*\" == *assemble* ]]; then echo 'sbatch: error: boom' >&2; exit 1; fi; "
               "echo 7");
  FarmState state = fake.state();
  auto submitted = submit_farm(state, fake.tools());
  ASSERT_FALSE(submitted);
  EXPECT_EQ(submitted.error().message,
            "render job 7 was submitted, the assembly job was not: sbatch (assembly) failed: "
            "exit code 1: sbatch: error: boom");
  EXPECT_EQ(submitted.error().kind, ErrorKind::external);
  const auto recorded = load_farm(state.plan.out_dir)->submissions;
  ASSERT_EQ(recorded.size(), 1u);
  EXPECT_EQ(recorded[0].render_job, "7");
  EXPECT_EQ(recorded[0].assemble_job, "");
}

TEST(ResubmitFarm, PointsAWaitingAssemblyAtTheNewTasksAndTheLiveOnes) {
  FakeSlurm fake;
  fake.program("sbatch", "echo 15");
  fake.program("squeue", "echo PENDING");
  FarmState state = fake.state();
  state.submissions.push_back({"12", {0, 1, 2, 3, 4, 5}, "13", "2026-12-17T16:00:00Z"});
  // Chunks 0 and 1 failed, 2 still runs, the rest are done.
  const std::vector<TaskRecord> live = {{"12", 2, "RUNNING", "", "", "squeue"}};
  // A damaged frame and another job's are moved aside, so nothing of them is lost.
  fs::create_directories(state.plan.out_dir);
  const std::string damaged = state.plan.frame_path(9);
  const std::string other = state.plan.frame_path(3);
  test::write_file(damaged, "not an exr");
  test::write_file(damaged + ".damaged", "an earlier one");
  test::write_file(other, "another job's");
  auto resubmitted =
      resubmit_farm(state, {1, 0}, live,
                    {{9, damaged, FrameState::incomplete, "cut"},
                     {3, other, FrameState::other_job, "xanim:spp is 4 there, 1 here"}},
                    fake.tools());
  ASSERT_TRUE(resubmitted) << resubmitted.error().message;
  EXPECT_EQ(*resubmitted, (Submission{"15", {0, 1}, "13", resubmitted->submitted_utc}));
  EXPECT_EQ(fake.call_lines(),
            (std::vector<std::string>{
                "scontrol|show|config",
                "sbatch|--parsable|--array=0-1%2|" + state.plan.render_script_path().string(),
                "squeue|-h|-j|13|-o|%T", "scontrol|update|JobId=13|Dependency=afterok:12_2:15"}));
  EXPECT_FALSE(fs::exists(damaged));
  EXPECT_EQ(test::read_file(damaged + ".damaged"), "an earlier one");
  EXPECT_EQ(test::read_file(damaged + ".damaged-2"), "not an exr");
  EXPECT_EQ(test::read_file(other + ".other-job"), "another job's");
  EXPECT_EQ(load_farm(state.plan.out_dir)->submissions.size(), 2u);
}

TEST(ResubmitFarm, SubmitsANewAssemblyWhenNoneWaits) {
  FakeSlurm fake;
  fake.program("sbatch", "n=$(grep -c '^sbatch' '" + fake.calls.string() + "'); echo $((20 + n))");
  fake.program("squeue", "echo 'slurm_load_jobs error: Invalid job id specified' >&2; exit 1");
  FarmState state = fake.state();
  state.submissions.push_back({"12", {0, 1, 2, 3, 4, 5}, "13", "2026-12-17T16:00:00Z"});
  auto resubmitted = resubmit_farm(state, {5}, {}, {}, fake.tools());
  ASSERT_TRUE(resubmitted) << resubmitted.error().message;
  EXPECT_EQ(resubmitted->render_job, "21");
  EXPECT_EQ(resubmitted->assemble_job, "22");
  const std::vector<std::string> calls = fake.call_lines();
  ASSERT_EQ(calls.size(), 4u);
  EXPECT_EQ(calls[1], "sbatch|--parsable|--array=5%2|" + state.plan.render_script_path().string());
  EXPECT_EQ(calls[3], "sbatch|--parsable|--dependency=afterok:21|" +
                          state.plan.assemble_script_path().string());
}

// A version 1 record's render.sbatch takes first frames: its chunks go again by first frame.
TEST(ResubmitFarm, VersionOneRecordsResubmitByFirstFrame) {
  FakeSlurm fake;
  fake.program("sbatch", "echo 30");
  fake.program("squeue", "echo PENDING");
  FarmState state = fake.state();
  state.task_ids = TaskIds::first_frame;
  state.submissions.push_back({"12", {0, 1, 2, 3, 4, 5}, "13", "2026-12-17T16:00:00Z"});
  auto resubmitted = resubmit_farm(state, {1, 2, 3, 5}, {}, {}, fake.tools());
  ASSERT_TRUE(resubmitted) << resubmitted.error().message;
  EXPECT_EQ(fake.call_lines()[1],
            "sbatch|--parsable|--array=8-24:8,40%2|" + state.plan.render_script_path().string());
  // And it is not submitted whole: its scripts are written again first.
  FakeSlurm unsubmitted;
  FarmState fresh = unsubmitted.state();
  fresh.task_ids = TaskIds::first_frame;
  auto submitted = submit_farm(fresh, unsubmitted.tools());
  ASSERT_FALSE(submitted);
  EXPECT_NE(submitted.error().message.find("written by an older xanim (version 1"),
            std::string::npos);
}

TEST(ResubmitFarm, RejectsChunksThatDoNotExist) {
  FakeSlurm fake;
  FarmState state = fake.state();
  EXPECT_EQ(resubmit_farm(state, {}, {}, {}, fake.tools()).error().message, "no chunk to resubmit");
  EXPECT_EQ(resubmit_farm(state, {6}, {}, {}, fake.tools()).error().message,
            "chunk 6 does not exist (chunks 0-5)");
  EXPECT_EQ(resubmit_farm(state, {-1, 2}, {}, {}, fake.tools()).error().message,
            "chunk -1 does not exist (chunks 0-5)");
  EXPECT_FALSE(fs::exists(fake.calls));
}

}  // namespace
}  // namespace xanim::scenes::farm
