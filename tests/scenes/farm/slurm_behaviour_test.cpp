// SPDX-License-Identifier: MIT
// How the real Slurm (22.05, Debian 12) behaves in what the farm relies on, measured on a
// private cluster of two virtual nodes with one CPU each (slurm_cluster.h): array task ids
// and environment, the %K throttle, what cancelled and killed tasks become, afterok after a
// failure, and how an assembly job is released after a resubmission. The findings are the
// comments of scenes/farm/slurm.h; if one of these tests fails, that header (and the farm's
// logic) no longer matches Slurm.
#include <algorithm>
#include <chrono>
#include <fstream>
#include <map>
#include <set>
#include <thread>

#include <gtest/gtest.h>
#include <signal.h>

#include "farm_test_util.h"
#include "scenes/farm/farm_job.h"
#include "scenes/farm/shell.h"
#include "scenes/farm/slurm.h"
#include "slurm_cluster.h"

namespace xanim::scenes::farm {
namespace {

namespace fs = std::filesystem;
using test::SlurmCluster;
using test::SlurmClusterOptions;
using test::wait_until;

// Records of one job, by task id (-1 for a plain job), from the real query_jobs.
std::map<long, TaskRecord> records_of(const SlurmCluster& cluster, const std::string& job) {
  std::map<long, TaskRecord> out;
  auto records = query_jobs({job}, cluster.tools());
  EXPECT_TRUE(records) << records.error().message;
  if (records) {
    for (const TaskRecord& r : *records) {
      if (r.job_id == job) out[r.task_id] = r;
    }
  }
  return out;
}

// Waits until squeue no longer lists `job` (an array: none of its tasks).
bool wait_gone(const SlurmCluster& cluster, const std::string& job, double timeout_s = 60) {
  return wait_until(
      [&] {
        auto q = cluster.run({"squeue", "-h", "-j", job, "-o", "%i"});
        return q && (q->out.empty() || !q->succeeded());
      },
      timeout_s, 0.1);
}

// sacct answers a few seconds after a job ends: waits until it has `count` records of `job`
// in a final state.
bool wait_accounted(const SlurmCluster& cluster, const std::string& job, std::size_t count) {
  return wait_until(
      [&] {
        auto q = cluster.run({"sacct", "-X", "-n", "-P", "-j", job, "-o", "JobID,State,ExitCode"});
        if (!q || !q->succeeded()) return false;
        auto records = parse_sacct(q->out);
        if (!records || records->size() != count) return false;
        return std::all_of(records->begin(), records->end(), [](const TaskRecord& r) {
          const TaskPhase p = phase_of(r.state);
          return p == TaskPhase::succeeded || p == TaskPhase::failed;
        });
      },
      30, 0.2);
}

std::string submit(const SlurmCluster& cluster, const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  auto r = cluster.run(argv);
  EXPECT_TRUE(r && r->succeeded()) << (r ? describe_failure(*r) : r.error().message);
  if (!r || !r->succeeded()) return "";
  auto id = parse_sbatch_job_id(r->out);
  EXPECT_TRUE(id) << id.error().message;
  return id ? *id : "";
}

std::map<std::string, std::string> read_env_file(const fs::path& file) {
  std::map<std::string, std::string> env;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) {
    const std::size_t eq = line.find('=');
    if (eq != std::string::npos) env[line.substr(0, eq)] = line.substr(eq + 1);
  }
  return env;
}

class SlurmBehaviour : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (auto reason = SlurmCluster::unavailable({})) {
      suite_skip_reason = new std::string(*reason);
      return;
    }
    auto started = SlurmCluster::start({});
    if (!started) {
      suite_start_error = new std::string(started.error().message);
      return;
    }
    suite_cluster = started->release();
    std::printf("private Slurm cluster (2 nodes, accounting) up in %.2f s\n",
                suite_cluster->startup_s());
  }
  static void TearDownTestSuite() {
    if (suite_cluster) {
      auto stopped = suite_cluster->stop();
      std::printf("stopped in %.2f s\n", suite_cluster->stop_s());
      EXPECT_TRUE(stopped) << stopped.error().message;
      delete suite_cluster;
      suite_cluster = nullptr;
    }
  }
  void SetUp() override {
    if (suite_skip_reason) GTEST_SKIP() << *suite_skip_reason;
    ASSERT_TRUE(suite_cluster) << "the cluster did not start: " << *suite_start_error;
    RecordProperty("slurm_startup_s", std::to_string(suite_cluster->startup_s()));
  }
  const SlurmCluster& cluster() const { return *suite_cluster; }

  static SlurmCluster* suite_cluster;
  static std::string* suite_skip_reason;
  static std::string* suite_start_error;
  test::TempDir work_;
};
SlurmCluster* SlurmBehaviour::suite_cluster = nullptr;
std::string* SlurmBehaviour::suite_skip_reason = nullptr;
std::string* SlurmBehaviour::suite_start_error = nullptr;

TEST_F(SlurmBehaviour, NodesAreIdle) {
  auto info = cluster().run({"sinfo", "-h", "-N", "-o", "%N|%P|%T|%c"});
  ASSERT_TRUE(info && info->succeeded());
  EXPECT_EQ(info->out, "n1|farm*|idle|1\nn2|farm*|idle|1\n");
}

// --array=0-40:8%2 on 2 one-CPU nodes: tasks 0, 8, ..., 40, at most 2 at once.
TEST_F(SlurmBehaviour, ArrayTaskIdsEnvironmentAndThrottle) {
  const fs::path out = work_.path();
  test::write_script(out / "task.sh",
                     "#!/bin/bash\n"
                     "env | grep -E '^SLURM' > \"$1/env_$SLURM_ARRAY_TASK_ID\"\n"
                     "date +%s.%N > \"$1/start_$SLURM_ARRAY_TASK_ID\"\n"
                     "sleep 1\n"
                     "date +%s.%N > \"$1/end_$SLURM_ARRAY_TASK_ID\"\n");
  const std::string job =
      submit(cluster(), {"--array=0-40:8%2", "--cpus-per-task=1", "--output=/dev/null",
                         (out / "task.sh").string(), out.string()});
  ASSERT_FALSE(job.empty());
  ASSERT_TRUE(wait_gone(cluster(), job));

  std::vector<std::pair<double, double>> spans;
  std::set<std::string> nodes, job_ids;
  for (long id = 0; id <= 40; id += 8) {
    const auto env = read_env_file(out / ("env_" + std::to_string(id)));
    ASSERT_FALSE(env.empty()) << "task " << id << " did not run";
    EXPECT_EQ(env.at("SLURM_ARRAY_TASK_ID"), std::to_string(id));
    EXPECT_EQ(env.at("SLURM_ARRAY_JOB_ID"), job);
    EXPECT_EQ(env.at("SLURM_ARRAY_TASK_MIN"), "0");
    EXPECT_EQ(env.at("SLURM_ARRAY_TASK_MAX"), "40");
    EXPECT_EQ(env.at("SLURM_ARRAY_TASK_STEP"), "8");
    EXPECT_EQ(env.at("SLURM_ARRAY_TASK_COUNT"), "6");
    EXPECT_EQ(env.at("SLURM_CPUS_PER_TASK"), "1");
    nodes.insert(env.at("SLURMD_NODENAME"));
    job_ids.insert(env.at("SLURM_JOB_ID"));
    spans.push_back({std::stod(test::read_file(out / ("start_" + std::to_string(id)))),
                     std::stod(test::read_file(out / ("end_" + std::to_string(id))))});
  }
  EXPECT_EQ(nodes, (std::set<std::string>{"n1", "n2"}));
  EXPECT_EQ(job_ids.size(), 6u);  // every task has its own job id; one of them is the array's
  EXPECT_EQ(job_ids.count(job), 1u);
  for (const auto& span : spans) {
    // Half a second into each task: how many tasks were running then.
    const double probe_s = span.first + 0.5;
    const long overlapping = std::count_if(spans.begin(), spans.end(), [&](const auto& s) {
      return s.first < probe_s && s.second > probe_s;
    });
    EXPECT_LE(overlapping, 2) << "more than %2 tasks ran at once";
  }
  // Once squeue has forgotten the tasks, sacct may still lack the last one for a second or two.
  ASSERT_TRUE(wait_accounted(cluster(), job, 6));
  auto records = records_of(cluster(), job);
  EXPECT_EQ(records.size(), 6u);
  for (const auto& [id, r] : records) EXPECT_EQ(r.state, "COMPLETED") << id;
}

TEST_F(SlurmBehaviour, CpusPerTaskIsUnsetWithoutDashC) {
  const fs::path file = work_.path() / "env";
  const std::string job =
      submit(cluster(), {"--output=/dev/null", "--wrap", "env > " + shell_quote(file.string())});
  ASSERT_TRUE(wait_gone(cluster(), job));
  const auto env = read_env_file(file);
  ASSERT_FALSE(env.empty());
  EXPECT_EQ(env.count("SLURM_CPUS_PER_TASK"), 0u);  // hence ${SLURM_CPUS_PER_TASK:-1}
  EXPECT_EQ(env.count("SLURM_ARRAY_TASK_ID"), 0u);
}

// Three tasks that would run 60 s: scancel one, SIGKILL another's process, let the third end.
// The afterok job waits forever; pointing it at a resubmission releases it.
//
//   task 0   |==== scancel  -> CANCELLED (sacct "CANCELLED by 0"; scontrol ExitCode 0:15)
//   task 8   |==== kill -9  -> FAILED, ExitCode 0:9
//   task 16  |=|            -> COMPLETED
//   assemble  afterok:J     -> PENDING, DependencyNeverSatisfied ... update -> runs
TEST_F(SlurmBehaviour, CancelledAndKilledTasksAndAfterOk) {
  const fs::path out = work_.path();
  test::write_script(out / "task.sh",
                     "#!/bin/bash\n"
                     "echo $$ > \"$1/pid_$SLURM_ARRAY_TASK_ID\"\n"
                     "if [ \"$SLURM_ARRAY_TASK_ID\" != 16 ] && [ \"$2\" = slow ]; then sleep 60; "
                     "fi\n"
                     "touch \"$1/done_$SLURM_ARRAY_TASK_ID\"\n");
  const std::string job = submit(cluster(), {"--array=0-16:8", "--output=/dev/null",
                                             (out / "task.sh").string(), out.string(), "slow"});
  const std::string assemble =
      submit(cluster(), {"--dependency=afterok:" + job, "--output=/dev/null", "--wrap",
                         "touch " + shell_quote((out / "assembled").string())});
  ASSERT_FALSE(job.empty());
  ASSERT_FALSE(assemble.empty());
  ASSERT_TRUE(
      wait_until([&] { return fs::exists(out / "pid_0") && fs::exists(out / "pid_8"); }, 30));
  auto cancelled = cluster().run({"scancel", job + "_0"});
  ASSERT_TRUE(cancelled && cancelled->succeeded());
  const pid_t pid8 = std::stoi(test::read_file(out / "pid_8"));
  ASSERT_EQ(::kill(pid8, SIGKILL), 0);
  ASSERT_TRUE(wait_gone(cluster(), job));

  auto queued = records_of(cluster(), assemble);
  ASSERT_EQ(queued.count(-1), 1u);
  EXPECT_EQ(queued[-1].state, "PENDING");
  EXPECT_TRUE(wait_until(
      [&] {
        auto r = records_of(cluster(), assemble);
        return r.count(-1) && r[-1].reason == "DependencyNeverSatisfied";
      },
      10))
      << "afterok on an array with a failed task never becomes DependencyNeverSatisfied";

  ASSERT_TRUE(wait_accounted(cluster(), job, 3));
  auto records = records_of(cluster(), job);
  EXPECT_EQ(records[0].state, "CANCELLED");
  EXPECT_EQ(records[8].state, "FAILED");
  EXPECT_EQ(records[8].exit_code, "0:9");
  EXPECT_EQ(records[16].state, "COMPLETED");
  EXPECT_EQ(records[16].exit_code, "0:0");
  auto shown = cluster().run({"scontrol", "-o", "show", "job", job});
  ASSERT_TRUE(shown && shown->succeeded());
  auto by_scontrol = parse_scontrol(shown->out);
  ASSERT_TRUE(by_scontrol);
  for (const TaskRecord& r : *by_scontrol) {
    if (r.task_id == 0) {
      EXPECT_EQ(r.exit_code, "0:15");  // SIGTERM, where sacct says 0:0
    }
    if (r.task_id == 8) {
      EXPECT_EQ(r.exit_code, "0:9");
    }
  }
  EXPECT_FALSE(fs::exists(out / "assembled"));

  // Resubmit the two chunks, point the assembly at them: it runs.
  const std::string again = submit(cluster(), {"--array=0,8", "--output=/dev/null",
                                               (out / "task.sh").string(), out.string(), "fast"});
  auto updated =
      cluster().run({"scontrol", "update", "JobId=" + assemble, "Dependency=afterok:" + again});
  ASSERT_TRUE(updated && updated->succeeded()) << describe_failure(*updated);
  EXPECT_TRUE(wait_until([&] { return fs::exists(out / "assembled"); }, 30));
  EXPECT_TRUE(fs::exists(out / "done_0"));
  EXPECT_TRUE(fs::exists(out / "done_8"));
}

// Requeueing the failed task in place does not help: the dependency stays unsatisfiable even
// after every task of the array has completed.
TEST_F(SlurmBehaviour, RequeuedTasksDoNotReleaseAnAfterOkDependency) {
  const fs::path out = work_.path();
  test::write_script(out / "task.sh",
                     "#!/bin/bash\n"
                     "if [ \"$SLURM_ARRAY_TASK_ID\" = 1 ] && [ ! -e \"$1/failed_once\" ]; then\n"
                     "  touch \"$1/failed_once\"; exit 3\n"
                     "fi\n");
  const std::string job = submit(
      cluster(), {"--array=0-1", "--output=/dev/null", (out / "task.sh").string(), out.string()});
  const std::string assemble =
      submit(cluster(), {"--dependency=afterok:" + job, "--output=/dev/null", "--wrap", "true"});
  ASSERT_TRUE(wait_gone(cluster(), job));
  auto requeued = cluster().run({"scontrol", "requeue", job + "_1"});
  ASSERT_TRUE(requeued && requeued->succeeded()) << describe_failure(*requeued);
  // A requeued task is held back about two minutes (its begin time); start it now.
  auto now = cluster().run({"scontrol", "update", "JobId=" + job + "_1", "StartTime=now"});
  ASSERT_TRUE(now && now->succeeded()) << describe_failure(*now);
  ASSERT_TRUE(wait_until(
      [&] {
        auto r = records_of(cluster(), job);
        return r.count(1) && r[1].state == "COMPLETED" && r.count(0) && r[0].state == "COMPLETED";
      },
      60, 0.2));
  std::this_thread::sleep_for(std::chrono::seconds(2));  // a scheduler pass or two
  auto waiting = records_of(cluster(), assemble);
  ASSERT_EQ(waiting.count(-1), 1u);
  EXPECT_EQ(waiting[-1].state, "PENDING");
  EXPECT_EQ(waiting[-1].reason, "DependencyNeverSatisfied");
  auto cancel = cluster().run({"scancel", assemble});
  EXPECT_TRUE(cancel && cancel->succeeded());
}

// Task-level dependencies: afterok:J_T waits for that task alone.
TEST_F(SlurmBehaviour, AfterOkOnSingleTasks) {
  const fs::path out = work_.path();
  const std::string job = submit(cluster(), {"--array=0-2", "--output=/dev/null", "--wrap",
                                             "[ $SLURM_ARRAY_TASK_ID != 1 ] || exit 4"});
  const std::string done = (out / "ran").string();
  const std::string waiter =
      submit(cluster(), {"--dependency=afterok:" + job + "_0:" + job + "_2", "--output=/dev/null",
                         "--wrap", "touch " + shell_quote(done)});
  EXPECT_TRUE(wait_until([&] { return fs::exists(done); }, 30))
      << "afterok on tasks 0 and 2 did not run although task 1 alone failed";
  (void)waiter;
}

// sbatch's own parser of #SBATCH lines: double quotes carry spaces and single quotes, \" a
// double quote, %% a percent sign (sbatch_directive_quote, slurm_filename_escape).
TEST_F(SlurmBehaviour, DirectiveQuotingAsSbatchReadsIt) {
  const fs::path dir = work_.path() / "a dir 'with' \"quotes\" 100%";
  fs::create_directories(dir);
  const std::string output =
      *sbatch_directive_quote(slurm_filename_escape(dir.string()) + "/log-%A_%a.txt");
  const std::string chdir = *sbatch_directive_quote(dir.string());
  test::write_script(work_.path() / "quoted.sh", "#!/bin/bash\n#SBATCH --output=" + output +
                                              "\n#SBATCH --chdir=" + chdir +
                                              "\n#SBATCH --job-name=\"a b\"\npwd\n");
  const std::string job = submit(cluster(), {"--array=5", (work_.path() / "quoted.sh").string()});
  ASSERT_TRUE(wait_gone(cluster(), job));
  const fs::path log = dir / ("log-" + job + "_5.txt");
  ASSERT_TRUE(wait_until([&] { return fs::exists(log); }, 10)) << log;
  EXPECT_EQ(test::read_file(log), dir.string() + "\n");
}

// What sbatch says to the mistakes the library must explain.
TEST_F(SlurmBehaviour, SbatchErrors) {
  auto beyond = cluster().run(
      {"sbatch", "--parsable", "--array=1000-1016:8", "--output=/dev/null", "--wrap", "true"});
  ASSERT_TRUE(beyond);
  EXPECT_EQ(beyond->exit_code, 1);
  EXPECT_NE(beyond->err.find("Invalid job array specification"), std::string::npos) << beyond->err;
  auto config = cluster().run({"scontrol", "show", "config"});
  ASSERT_TRUE(config && config->succeeded());
  EXPECT_EQ(*parse_max_array_size(config->out), 1001);

  auto partition = cluster().run(
      {"sbatch", "--parsable", "--partition=nosuch", "--output=/dev/null", "--wrap", "true"});
  ASSERT_TRUE(partition);
  EXPECT_EQ(partition->exit_code, 1);
  EXPECT_NE(partition->err.find("invalid partition specified: nosuch"), std::string::npos);

  auto unknown = query_jobs({"999999"}, cluster().tools());
  ASSERT_TRUE(unknown) << unknown.error().message;
  EXPECT_TRUE(unknown->empty());
}

// A missing log folder makes the task fail before it runs (JobLaunchFailure): the farm creates
// OUTDIR/farm/logs before submitting.
TEST_F(SlurmBehaviour, MissingOutputFolderFailsTheTask) {
  const std::string job =
      submit(cluster(), {"--output=" + (work_.path() / "no" / "log").string(), "--wrap", "true"});
  ASSERT_TRUE(wait_gone(cluster(), job));
  ASSERT_TRUE(wait_accounted(cluster(), job, 1));
  auto records = records_of(cluster(), job);
  EXPECT_EQ(records[-1].state, "FAILED");
}

// Without slurmdbd, sacct refuses and query_jobs falls back to scontrol, which keeps finished
// jobs for MinJobAge. This cluster also has a small MaxArraySize (20: task ids 0..19).
class SlurmWithoutAccounting : public ::testing::Test {
 protected:
  static SlurmClusterOptions options() {
    SlurmClusterOptions o;
    o.accounting = false;
    o.max_array_size = 20;
    return o;
  }
  static void SetUpTestSuite() {
    if (SlurmCluster::unavailable(options())) return;
    auto started = SlurmCluster::start(options());
    if (!started) {
      suite_start_error = new std::string(started.error().message);
      return;
    }
    suite_cluster = started->release();
    std::printf("private Slurm cluster (2 nodes, no accounting) up in %.2f s\n",
                suite_cluster->startup_s());
  }
  static void TearDownTestSuite() {
    if (!suite_cluster) return;
    const fs::path dir = suite_cluster->dir();
    auto stopped = suite_cluster->stop();
    EXPECT_TRUE(stopped) << stopped.error().message;
    std::printf("stopped in %.2f s\n", suite_cluster->stop_s());
    EXPECT_FALSE(fs::exists(dir));
    delete suite_cluster;
    suite_cluster = nullptr;
  }
  void SetUp() override {
    if (auto reason = SlurmCluster::unavailable(options())) GTEST_SKIP() << *reason;
    ASSERT_TRUE(suite_cluster) << "the cluster did not start: " << *suite_start_error;
    RecordProperty("slurm_startup_s", std::to_string(suite_cluster->startup_s()));
  }
  const SlurmCluster& cluster() const { return *suite_cluster; }

  static SlurmCluster* suite_cluster;
  static std::string* suite_start_error;
  test::TempDir work_;
};
SlurmCluster* SlurmWithoutAccounting::suite_cluster = nullptr;
std::string* SlurmWithoutAccounting::suite_start_error = nullptr;

TEST_F(SlurmWithoutAccounting, StatesComeFromScontrol) {
  auto sacct = cluster().run({"sacct", "-X", "-n"});
  ASSERT_TRUE(sacct);
  EXPECT_FALSE(sacct->succeeded());
  EXPECT_NE(sacct->err.find("Slurm accounting storage is disabled"), std::string::npos)
      << sacct->err;

  auto r = cluster().run({"sbatch", "--parsable", "--array=0-2", "--output=/dev/null", "--wrap",
                          "[ $SLURM_ARRAY_TASK_ID != 2 ] || exit 7"});
  ASSERT_TRUE(r && r->succeeded());
  const std::string job = *parse_sbatch_job_id(r->out);
  ASSERT_TRUE(wait_gone(cluster(), job));
  auto records = query_jobs({job}, cluster().tools());
  ASSERT_TRUE(records) << records.error().message;
  ASSERT_EQ(records->size(), 3u);
  for (const TaskRecord& t : *records) {
    EXPECT_EQ(t.source, "scontrol");
    EXPECT_EQ(t.state, t.task_id == 2 ? "FAILED" : "COMPLETED") << t.task_id;
    EXPECT_EQ(t.exit_code, t.task_id == 2 ? "7:0" : "0:0") << t.task_id;
  }
}

// MaxArraySize 20 allows task ids 0..19 (Slurm's own answer first). 40 frames in chunks of 1
// are 40 tasks: `xanim farm slurm` refuses them before anything is written or submitted, with
// the numbers and the --chunk that fits, and --dry-run says the same; in chunks of 2 (20 tasks,
// ids 0..19) the array goes in.
TEST_F(SlurmWithoutAccounting, FarmRefusesMoreChunksThanMaxArraySize) {
  auto beyond = cluster().run(
      {"sbatch", "--parsable", "--hold", "--array=0-20", "--output=/dev/null", "--wrap", "true"});
  ASSERT_TRUE(beyond);
  EXPECT_NE(beyond->err.find("Invalid job array specification"), std::string::npos) << beyond->err;
  auto config = cluster().run({"scontrol", "show", "config"});
  ASSERT_TRUE(config && config->succeeded());
  EXPECT_EQ(*parse_max_array_size(config->out), 20);

  const fs::path out = work_.path() / "shot";
  const std::string boxes = std::string(XANIM_SOURCE_DIR) + "/scenes/bundled/default/boxes.x";
  const std::string pattern = (out / "f.####.exr").string();
  const std::vector<std::string> args = {XANIM_BINARY, "farm",   "slurm", boxes,   "--frames",
                                         "0-39",       "--size", "8x8",   "--spp", "1",
                                         "--quiet",    "--out",  pattern};
  for (const bool dry_run : {true, false}) {
    std::vector<std::string> argv = args;
    argv.insert(argv.end(), {"--chunk", "1"});
    if (dry_run) argv.push_back("--dry-run");
    auto refused = cluster().run(argv, 60);
    ASSERT_TRUE(refused) << refused.error().message;
    EXPECT_EQ(refused->exit_code, 2) << dry_run << ": " << refused->err;
    for (const char* part : {"40 array tasks", "MaxArraySize is 20", "--chunk 2"}) {
      EXPECT_NE(refused->err.find(part), std::string::npos) << dry_run << ": " << refused->err;
    }
    EXPECT_FALSE(fs::exists(out)) << "written although refused";
  }
  auto queue = cluster().run({"squeue", "-h", "-o", "%i"});
  ASSERT_TRUE(queue && queue->succeeded());
  EXPECT_EQ(queue->out, "") << "submitted although refused";

  std::vector<std::string> argv = args;
  argv.insert(argv.end(), {"--chunk", "2", "--sbatch-arg=--hold"});
  auto taken = cluster().run(argv, 60);
  ASSERT_TRUE(taken && taken->succeeded())
      << (taken ? describe_failure(*taken) : taken.error().message);
  auto state = load_farm(out);
  ASSERT_TRUE(state) << state.error().message;
  ASSERT_EQ(state->submissions.size(), 1u);
  auto shown = cluster().run({"scontrol", "-o", "show", "job", state->submissions[0].render_job});
  ASSERT_TRUE(shown && shown->succeeded());
  auto tasks = parse_scontrol(shown->out);
  ASSERT_TRUE(tasks) << tasks.error().message;
  ASSERT_EQ(tasks->size(), 20u) << shown->out;
  EXPECT_EQ(tasks->back().task_id, 19);
  for (const std::string& job :
       {state->submissions[0].render_job, state->submissions[0].assemble_job}) {
    auto cancelled = cluster().run({"scancel", job});
    EXPECT_TRUE(cancelled && cancelled->succeeded());
  }
}

}  // namespace
}  // namespace xanim::scenes::farm
