// SPDX-License-Identifier: MIT
// Slurm helpers (scenes/farm/slurm.h): the parsers, on output captured from the real Slurm
// 22.05 (the lines below were printed by the cluster of slurm_behaviour_test.cpp), and
// submission and resubmission driven through fake sbatch/squeue/scontrol programs that record
// how they were called. The real programs are exercised in slurm_behaviour_test.cpp and
// farm_slurm_test.cpp.
#include "scenes/farm/slurm.h"

#include <gtest/gtest.h>

#include "farm_test_util.h"

namespace xanim::farm {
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
  EXPECT_TRUE(load_farm(state.plan.out_dir)->submissions.empty());
}

TEST(SubmitFarm, RefusesFramesBeyondMaxArraySizeBeforeSubmitting) {
  FakeSlurm fake;
  fake.program("scontrol", "echo 'MaxArraySize            = 40'");
  fake.program("sbatch", "echo 99");
  FarmState state = fake.state();  // chunks start at 0, 8, ..., 40
  auto submitted = submit_farm(state, fake.tools());
  ASSERT_FALSE(submitted);
  EXPECT_EQ(submitted.error().message,
            "frame 40 would be the array task id of its chunk, but this cluster's MaxArraySize "
            "is 40 (task ids must be below it): render frames below 40, or ask the "
            "administrator to raise MaxArraySize in slurm.conf");
  for (const std::string& line : fake.call_lines()) EXPECT_NE(line.rfind("sbatch", 0), 0u);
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
  EXPECT_EQ(submitted->chunk_firsts, (std::vector<long>{0, 8, 16, 24, 32, 40}));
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
  state.submissions.push_back({"12", {0, 8, 16, 24, 32, 40}, "13", "2026-12-17T16:00:00Z"});
  // Chunks 0 and 8 failed, 16 still runs, the rest are done.
  const std::vector<TaskRecord> live = {{"12", 16, "RUNNING", "", "", "squeue"}};
  // A damaged frame is moved aside so that --skip-existing renders it again.
  fs::create_directories(state.plan.out_dir);
  const std::string damaged = state.plan.frame_path(9);
  test::write_file(damaged, "not an exr");
  auto resubmitted = resubmit_farm(state, {8, 0}, live, {damaged}, fake.tools());
  ASSERT_TRUE(resubmitted) << resubmitted.error().message;
  EXPECT_EQ(*resubmitted, (Submission{"15", {0, 8}, "13", resubmitted->submitted_utc}));
  EXPECT_EQ(fake.call_lines(),
            (std::vector<std::string>{
                "scontrol|show|config",
                "sbatch|--parsable|--array=0-8:8%2|" + state.plan.render_script_path().string(),
                "squeue|-h|-j|13|-o|%T", "scontrol|update|JobId=13|Dependency=afterok:12_16:15"}));
  EXPECT_FALSE(fs::exists(damaged));
  EXPECT_EQ(test::read_file(damaged + ".damaged"), "not an exr");
  EXPECT_EQ(load_farm(state.plan.out_dir)->submissions.size(), 2u);
}

TEST(ResubmitFarm, SubmitsANewAssemblyWhenNoneWaits) {
  FakeSlurm fake;
  fake.program("sbatch", "n=$(grep -c '^sbatch' '" + fake.calls.string() + "'); echo $((20 + n))");
  fake.program("squeue", "echo 'slurm_load_jobs error: Invalid job id specified' >&2; exit 1");
  FarmState state = fake.state();
  state.submissions.push_back({"12", {0, 8, 16, 24, 32, 40}, "13", "2026-12-17T16:00:00Z"});
  auto resubmitted = resubmit_farm(state, {40}, {}, {}, fake.tools());
  ASSERT_TRUE(resubmitted) << resubmitted.error().message;
  EXPECT_EQ(resubmitted->render_job, "21");
  EXPECT_EQ(resubmitted->assemble_job, "22");
  const std::vector<std::string> calls = fake.call_lines();
  ASSERT_EQ(calls.size(), 4u);
  EXPECT_EQ(calls[1], "sbatch|--parsable|--array=40%2|" + state.plan.render_script_path().string());
  EXPECT_EQ(calls[3], "sbatch|--parsable|--dependency=afterok:21|" +
                          state.plan.assemble_script_path().string());
}

TEST(ResubmitFarm, RejectsChunksThatDoNotExist) {
  FakeSlurm fake;
  FarmState state = fake.state();
  EXPECT_EQ(resubmit_farm(state, {}, {}, {}, fake.tools()).error().message, "no chunk to resubmit");
  EXPECT_EQ(resubmit_farm(state, {3}, {}, {}, fake.tools()).error().message,
            "frame 3 is not the first frame of a chunk");
  EXPECT_FALSE(fs::exists(fake.calls));
}

}  // namespace
}  // namespace xanim::farm
