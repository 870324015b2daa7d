// SPDX-License-Identifier: MIT
// A shot rendered through the real Slurm with the farm's own scripts and the real `xanim
// render`, on a private cluster of two one-CPU virtual nodes (slurm_cluster.h):
//
//   local:  xanim render sequencer/scene.json --frames 0-47 --preview … --contact-sheet …
//   farm:   6 chunks of 8 frames, one array task each, on n1/n2
//             chunk  8-15  SIGKILL to its xanim once frame 8 is written  -> FAILED 0:9
//             chunk 24-31  scancel (task 3) once frame 24 is written     -> CANCELLED
//           the assembly job (afterok) waits: DependencyNeverSatisfied
//           resubmit the failed chunks; the waiting assembly is pointed at them and runs once
//
// Checked: every frame present and byte-identical to the local render (EXRs carry no time
// stamp), no file under a final frame name ever created or written in place (inotify on the
// folder for the whole run: final names only ever appear by rename, and each is a complete EXR
// when it appears), the dead renderer's hidden temporaries gone after the rerun, the assembly
// ran exactly once (`xanim assemble`, counting its runs) and its MP4, GIF, contact sheet and
// timeline.json equal those of the local render.
#include <poll.h>
#include <signal.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "farm_test_util.h"
#include "scenes/farm/farm_status.h"
#include "scenes/farm/shell.h"
#include "slurm_cluster.h"

namespace xanim::scenes::farm {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using test::SlurmCluster;
using test::wait_until;

constexpr FrameRange kShot{0, 47};
constexpr long kChunk = 8;
// 160x90 at 16 spp: about 50 ms a frame on one thread here, so a chunk takes long enough
// (~0.4 s) to be killed in the middle of a frame reliably.
// No --framing: the camera frames the scene's shot whatever frames a task renders.
const std::vector<std::string> kRenderArgs = {"--size", "160x90", "--spp", "16", "--quiet"};

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

std::string scene_path() {
  return std::string(XANIM_SOURCE_DIR) + "/scenes/bundled/sequencer/scene.json";
}

// Watches a folder with inotify. A final frame name may only appear by rename (IN_MOVED_TO),
// and must then be a complete EXR; creating or writing one in place is a violation.
class FolderWatch {
 public:
  FolderWatch(const fs::path& dir, std::function<bool(const std::string&)> is_final)
      : dir_(dir), is_final_(std::move(is_final)) {
    fd_ = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
    if (fd_ >= 0) {
      ::inotify_add_watch(fd_, dir.c_str(), IN_CREATE | IN_MODIFY | IN_CLOSE_WRITE | IN_MOVED_TO);
    }
    thread_ = std::thread([this] { run(); });
  }
  ~FolderWatch() { finish(); }

  void finish() {
    if (!thread_.joinable()) return;
    stop_ = true;
    thread_.join();
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return fd_ >= 0; }
  std::vector<std::string> violations() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return violations_;
  }
  long renamed_into_place() const { return renamed_; }
  long temporaries_created() const { return temporaries_; }

 private:
  void run() {
    alignas(inotify_event) char buffer[1 << 16];
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      const ssize_t n = ::read(fd_, buffer, sizeof buffer);
      for (ssize_t at = 0; at < n;) {
        const auto* e = reinterpret_cast<const inotify_event*>(buffer + at);
        at += static_cast<ssize_t>(sizeof(inotify_event) + e->len);
        const std::string name = e->len ? e->name : "";
        // render/image_io.h: ".<stem>.tmp-<pid>-<n>.exr"
        if (name.rfind(".frame.", 0) == 0 && name.find(".tmp-") != std::string::npos &&
            (e->mask & IN_CREATE)) {
          ++temporaries_;
        }
        if (!is_final_(name)) continue;
        if (e->mask & IN_MOVED_TO) {
          ++renamed_;
          const FrameCheck c = check_frame(0, (dir_ / name).string(), ExrCheck::full);
          if (c.state != FrameState::complete)
            add(name + " appeared " + to_string(c.state) + ": " + c.problem);
        } else {
          add(name + ": " +
              ((e->mask & IN_CREATE)   ? "created"
               : (e->mask & IN_MODIFY) ? "written"
                                       : "closed") +
              " under its final name");
        }
      }
    }
  }
  void add(const std::string& v) {
    std::lock_guard<std::mutex> lock(mutex_);
    violations_.push_back(v);
  }

  fs::path dir_;
  std::function<bool(const std::string&)> is_final_;
  int fd_ = -1;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<long> renamed_{0}, temporaries_{0};
  mutable std::mutex mutex_;
  std::vector<std::string> violations_;
};

// The pid of the xanim process rendering `frames` ("8-15") of `pattern`, found in /proc.
std::optional<pid_t> renderer_pid(const std::string& xanim, const std::string& pattern,
                                  const std::string& frames) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string cmdline = test::read_file(entry.path() / "cmdline");
    if (cmdline.rfind(xanim + std::string(1, '\0'), 0) == 0 &&
        cmdline.find(std::string(1, '\0') + pattern + '\0') != std::string::npos &&
        cmdline.find(std::string("\0--frames\0", 10) + frames + '\0') != std::string::npos) {
      return static_cast<pid_t>(std::stol(name));
    }
  }
  return std::nullopt;
}

// The assembly job of this test: the farm's own assemble.sbatch (`xanim assemble`), which
// first appends a line to runs.txt, so the test can count its runs.
std::string counting_assembly(const FarmPlan& plan, const fs::path& runs) {
  std::string script = assemble_script(plan);
  const std::size_t exec = script.rfind("exec ");
  return script.substr(0, exec) + "echo \"ran as $SLURM_JOB_ID\" >> " + shell_quote(runs.string()) +
         "\n" + script.substr(exec);
}

// The shot's outputs the assembly writes beside the frames.
std::vector<std::string> shot_outputs(const fs::path& out_dir) {
  return {"--preview",       (out_dir / "shot.mp4").string(),
          "--preview",       (out_dir / "shot.gif").string(),
          "--contact-sheet", (out_dir / "sheet.png").string()};
}

FarmPlan make_plan(const fs::path& out_dir, std::vector<std::string> assemble_args = {}) {
  FarmRequest r;
  r.assemble_args = std::move(assemble_args);
  r.xanim = XANIM_BINARY;
  r.input = scene_path();
  r.render_args = kRenderArgs;
  r.out = (out_dir / "frame.####.exr").string();
  r.frames = kShot;
  r.chunk_size = kChunk;
  r.partition = "farm";
  r.cpus_per_task = 1;
  auto plan = plan_farm(r);
  EXPECT_TRUE(plan) << plan.error().message;
  return plan ? *plan : FarmPlan{};
}

bool wait_gone(const SlurmCluster& cluster, const std::string& job, double timeout_s) {
  return wait_until(
      [&] {
        auto q = cluster.run({"squeue", "-h", "-j", job, "-o", "%i"});
        return q && (q->out.empty() || !q->succeeded());
      },
      timeout_s, 0.05);
}

std::vector<std::string> hidden_files(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name[0] == '.') names.push_back(name);
  }
  return names;
}

std::string boxes_path() {
  return std::string(XANIM_SOURCE_DIR) + "/scenes/bundled/default/boxes.x";
}

// ffprobe's count of the frames in a movie.
std::string probe_frames(const fs::path& movie) {
  auto r = run_process(
      {"ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
       "stream=nb_read_frames", "-of", "default=nw=1:nk=1", movie.string()},
      {60, {}});
  return r ? r->out + r->err : r.error().message;
}

// One cluster for the suite: starting one with accounting takes ~5 s, stopping it ~5 s.
class FarmOnSlurm : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (SlurmCluster::unavailable({})) return;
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
    if (!suite_cluster) return;
    auto stopped = suite_cluster->stop();
    EXPECT_TRUE(stopped) << stopped.error().message;
    std::printf("stopped in %.2f s\n", suite_cluster->stop_s());
    delete suite_cluster;
    suite_cluster = nullptr;
  }
  void SetUp() override {
    if (auto reason = SlurmCluster::unavailable({})) GTEST_SKIP() << *reason;
    ASSERT_TRUE(suite_cluster) << "the cluster did not start: " << *suite_start_error;
  }
  void TearDown() override {
    if (suite_cluster && HasFailure()) std::printf("%s\n", suite_cluster->log_tail().c_str());
  }

  static SlurmCluster* suite_cluster;
  static std::string* suite_start_error;
  test::TempDir work_;
};
SlurmCluster* FarmOnSlurm::suite_cluster = nullptr;
std::string* FarmOnSlurm::suite_start_error = nullptr;

TEST_F(FarmOnSlurm, KilledChunksResubmittedGiveTheLocalRenderByteForByte) {
  const SlurmTools tools = suite_cluster->tools();

  // The local render of the same frames, for the bytes and the time.
  const fs::path local = work_.path() / "local";
  std::vector<std::string> local_argv = {XANIM_BINARY, "render", scene_path()};
  local_argv.insert(local_argv.end(), kRenderArgs.begin(), kRenderArgs.end());
  local_argv.insert(local_argv.end(), {"--frames", "0-47", "--threads", "2", "--out",
                                       (local / "frame.####.exr").string()});
  for (const std::string& arg : shot_outputs(local)) local_argv.push_back(arg);
  const auto local_t0 = Clock::now();
  auto rendered = run_process(local_argv, {120, {}});
  const double local_s = seconds_since(local_t0);
  ASSERT_TRUE(rendered && rendered->succeeded())
      << (rendered ? describe_failure(*rendered) : rendered.error().message);

  // The farm run, into a folder whose name exercises every quoting path.
  const fs::path out = work_.path() / "shot 'A' \"b\" $x";
  const FarmPlan plan = make_plan(out, shot_outputs(out));
  auto written = write_farm_files(plan);
  ASSERT_TRUE(written) << written.error().message;
  FarmState state = *written;
  const fs::path runs = plan.farm_dir / "assembly-runs.txt";
  test::write_script(plan.assemble_script_path(), counting_assembly(plan, runs));

  const auto is_final = [](const std::string& name) {
    return name.size() == std::string("frame.0000.exr").size() && name.rfind("frame.", 0) == 0 &&
           name.substr(name.size() - 4) == ".exr";
  };
  FolderWatch watch(out, is_final);
  ASSERT_TRUE(watch.ok());

  const auto farm_t0 = Clock::now();
  auto submitted = submit_farm(state, tools);
  ASSERT_TRUE(submitted) << submitted.error().message;
  const std::string job = submitted->render_job;
  const std::string assembly = submitted->assemble_job;

  // Kill chunk 8-15 (SIGKILL to its renderer) and cancel chunk 24-31 (scancel), each right
  // after its first frame appeared: the next frame is being rendered then.
  bool killed = false, cancelled = false;
  std::string kill_note;
  const bool kills_done = wait_until(
      [&] {
        if (!killed && fs::exists(plan.frame_path(8))) {
          if (auto pid = renderer_pid(XANIM_BINARY, plan.request.out, "8-15")) {
            ::kill(*pid, SIGKILL);
            killed = true;
            kill_note += "SIGKILL pid " + std::to_string(*pid) + " after " +
                         std::to_string(seconds_since(farm_t0)) + " s; ";
          }
        }
        if (!cancelled && fs::exists(plan.frame_path(24))) {
          auto r = suite_cluster->run({"scancel", job + "_3"});  // chunk 3: frames 24-31
          cancelled = r && r->succeeded();
          kill_note +=
              "scancel " + job + "_3 after " + std::to_string(seconds_since(farm_t0)) + " s; ";
        }
        return killed && cancelled;
      },
      90, 0.002);
  ASSERT_TRUE(kills_done) << "the chunks to kill never started: " << kill_note;
  ASSERT_TRUE(wait_gone(*suite_cluster, job, 90)) << "the render array did not finish";
  const double first_pass_s = seconds_since(farm_t0);

  FarmStatus status;
  ASSERT_TRUE(wait_until(
      [&] {
        status = farm_status(state, &tools);
        // sacct learns of each task a second or so after squeue forgets it.
        const bool all_accounted =
            std::all_of(status.chunks.begin(), status.chunks.end(),
                        [](const ChunkStatus& c) { return c.task && c.task->source == "sacct"; });
        return all_accounted && status.assembly &&
               status.assembly->reason == "DependencyNeverSatisfied";
      },
      30, 0.2))
      << status_text(status, true);
  std::printf("after the kills (%s):\n%s", kill_note.c_str(), status_text(status, true).c_str());
  const std::vector<std::string> temporaries_left = hidden_files(out);
  ASSERT_EQ(status.to_resubmit(), (std::vector<Chunk>{{1, 8, 15}, {3, 24, 31}}))
      << "a kill came after its chunk had finished: " << kill_note << "\n"
      << status_text(status, true);
  ASSERT_TRUE(status.chunks[1].task && status.chunks[3].task);
  EXPECT_EQ(status.chunks[1].task->state, "FAILED");
  EXPECT_EQ(status.chunks[1].task->exit_code, "0:9");
  EXPECT_EQ(status.chunks[3].task->state, "CANCELLED");
  EXPECT_GE(status.chunks[1].frames_complete, 1);
  EXPECT_LT(status.chunks[1].frames_complete, 8);
  EXPECT_GE(status.chunks[3].frames_complete, 1);
  EXPECT_LT(status.chunks[3].frames_complete, 8);
  for (int c : {0, 2, 4, 5}) {
    EXPECT_EQ(status.chunks[c].state, ChunkState::done) << c;
    ASSERT_TRUE(status.chunks[c].task) << c;
    EXPECT_EQ(status.chunks[c].task->state, "COMPLETED") << c;
  }
  EXPECT_FALSE(fs::exists(runs)) << "the assembly ran although chunks had failed";

  auto again = resubmit_failed(state, status, tools);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->chunks, (std::vector<long>{1, 3}));
  EXPECT_EQ(again->assemble_job, assembly) << "the waiting assembly job was not reused";
  ASSERT_TRUE(wait_gone(*suite_cluster, assembly, 90)) << "the assembly job did not run";
  const double farm_s = seconds_since(farm_t0);
  watch.finish();

  status = farm_status(state, &tools);
  std::printf("after the resubmission:\n%s", status_text(status, true).c_str());
  EXPECT_TRUE(status.all_done()) << status_text(status, true);
  // sacct learns of each job a few seconds after it ended, one job at a time.
  const auto accounted = [](const std::optional<TaskRecord>& r) {
    return r && r->source == "sacct" && r->state == "COMPLETED";
  };
  ASSERT_TRUE(wait_until(
      [&] {
        status = farm_status(state, &tools);
        return accounted(status.assembly) && accounted(status.chunks[1].task) &&
               accounted(status.chunks[3].task);
      },
      30, 0.2))
      << status_text(status, true);
  EXPECT_EQ(status.chunks[1].task->job_id, again->render_job);
  EXPECT_EQ(status.chunks[3].task->job_id, again->render_job);

  // Exactly one assembly run, and every frame equal to the local render's, byte for byte.
  const std::string run_log = test::read_file(runs);
  EXPECT_EQ(std::count(run_log.begin(), run_log.end(), '\n'), 1) << run_log;
  for (long f = kShot.first; f <= kShot.last; ++f) {
    char name[32];
    std::snprintf(name, sizeof name, "frame.%04ld.exr", f);
    const std::string farm_bytes = test::read_file(out / name);
    ASSERT_FALSE(farm_bytes.empty()) << name;
    EXPECT_TRUE(farm_bytes == test::read_file(local / name)) << name << " differs";
  }
  // The assembly's outputs equal those of the local run, byte for byte: the movies are encoded
  // from the frames as their EXRs hold them in both, the sheet and the timeline from the files.
  for (const char* shot_file : {"shot.mp4", "shot.gif", "sheet.png", "timeline.json"}) {
    const std::string farm_bytes = test::read_file(out / shot_file);
    ASSERT_FALSE(farm_bytes.empty()) << shot_file << " was not assembled";
    EXPECT_TRUE(farm_bytes == test::read_file(local / shot_file)) << shot_file << " differs";
  }
  EXPECT_TRUE(watch.violations().empty()) << watch.violations().front();
  EXPECT_GE(watch.renamed_into_place(), 48);
  EXPECT_GE(watch.temporaries_created(), 48) << "the watch saw no temporaries: it saw nothing";
  const std::vector<std::string> hidden = hidden_files(out);
  EXPECT_TRUE(hidden.empty()) << "left behind: " << hidden.front();

  std::string left;
  for (const std::string& t : temporaries_left) left += " " + t;
  std::printf(
      "local render of 48 frames (2 threads): %.2f s\n"
      "farm: first pass %.2f s, with resubmission and assembly %.2f s "
      "(6 chunks of 8 on 2 one-CPU nodes)\n"
      "hidden files after the kills:%s\n"
      "frames renamed into place: %ld, temporaries created: %ld\n",
      local_s, first_pass_s, farm_s, left.empty() ? " none" : left.c_str(),
      watch.renamed_into_place(), watch.temporaries_created());
  RecordProperty("local_render_s", std::to_string(local_s));
  RecordProperty("farm_with_resubmission_s", std::to_string(farm_s));
}

// A shot longer than Slurm's default MaxArraySize (1001) in frames: 3000 frames in 30 chunks of
// 100, submitted with `xanim farm slurm` as a user would, rendered by 30 array tasks and
// assembled into a 3000-frame movie. (Task ids that were first frames, 0..2900, were refused.)
TEST_F(FarmOnSlurm, AShotOfThreeThousandFramesRendersAndAssembles) {
  const SlurmTools tools = suite_cluster->tools();
  const fs::path out = work_.path() / "long";
  const auto t0 = Clock::now();
  // The xanim binary with SLURM_CONF pointing at the cluster, as a user on its login node runs it.
  auto submitted = suite_cluster->run(
      {XANIM_BINARY, "farm", "slurm", boxes_path(), "--frames", "0-2999", "--chunk", "100",
       "--size", "8x8", "--spp", "1", "--quiet", "--partition", "farm", "--out",
       (out / "f.####.exr").string(), "--preview", (out / "shot.mp4").string()},
      120);
  ASSERT_TRUE(submitted && submitted->succeeded())
      << (submitted ? describe_failure(*submitted) : submitted.error().message);
  EXPECT_NE(submitted->out.find("30 chunks of 100 frames, frames 0-2999"), std::string::npos)
      << submitted->out;
  auto state = load_farm(out);
  ASSERT_TRUE(state) << state.error().message;
  ASSERT_EQ(state->submissions.size(), 1u);
  const Submission& s = state->submissions[0];
  ASSERT_TRUE(wait_gone(*suite_cluster, s.assemble_job, 150)) << "the shot was not assembled";
  const double wall_s = seconds_since(t0);

  // Every chunk's task is found under its index, 0..29, once the accounting has them: slurmdbd
  // records a finished task a moment after squeue drops it, longer on a loaded machine.
  FarmStatus status = farm_status(*state, &tools);
  for (int tries = 0; tries < 60; ++tries) {
    if (std::all_of(status.chunks.begin(), status.chunks.end(),
                    [](const ChunkStatus& c) { return c.task.has_value(); })) {
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    status = farm_status(*state, &tools);
  }
  EXPECT_TRUE(status.all_done()) << status_text(status);
  EXPECT_EQ(status.frames_complete, 3000);
  for (const ChunkStatus& c : status.chunks) {
    ASSERT_TRUE(c.task) << frames_argument(c.chunk);
    EXPECT_EQ(c.task->task_id, c.chunk.index);
  }
  EXPECT_EQ(probe_frames(out / "shot.mp4"), "3000\n");
  EXPECT_TRUE(fs::exists(out / "timeline.json"));
  std::printf("3000 frames in 30 tasks, submitted to assembled: %.2f s\n", wall_s);
  RecordProperty("farm_3000_frames_s", std::to_string(wall_s));
}

// What a user's `farm slurm` passes to Slurm, writes for later, and how a refused submission
// ends, on the real Slurm, with the real binary:
//
//   --write-only jobs/   the scripts, submit.sh and farm.json in jobs/; nothing is queued
//   jobs/submit.sh       `xanim farm submit jobs/`: both jobs queued and recorded; scontrol shows
//                        --time, --mem, --account, --qos and --sbatch-arg on both
//   frame 5 replaced by another job's (2 spp): `assemble` refuses it by name; `farm status
//                        --resubmit` renders its chunk again (the other frame kept aside)
//   --partition nosuch   sbatch refuses: exit 6, nothing recorded as submitted
//   a --time that would add a line to the scripts: exit 2, nothing written
TEST_F(FarmOnSlurm, LimitsWriteOnlyAndRefusedSubmissions) {
  const SlurmTools tools = suite_cluster->tools();
  // An account root may charge (without one, Slurm quietly charges the default account).
  for (std::vector<std::string> add : {std::vector<std::string>{"account", "acct1"},
                                       std::vector<std::string>{"user", "root", "account=acct1"}}) {
    add.insert(add.begin(), {"sacctmgr", "-i", "add"});
    auto added = suite_cluster->run(add);
    ASSERT_TRUE(added && added->succeeded())
        << (added ? describe_failure(*added) : added.error().message);
  }
  const fs::path out = work_.path() / "limits";
  const fs::path jobs = work_.path() / "jobs";
  auto farm_args = [&](const fs::path& to) {
    return std::vector<std::string>{XANIM_BINARY, "farm",
                                    "slurm",      boxes_path(),
                                    "--frames",   "0-7",
                                    "--chunk",    "4",
                                    "--size",     "8x8",
                                    "--spp",      "1",
                                    "--quiet",    "--partition",
                                    "farm",       "--time",
                                    "0:10:00",    "--mem",
                                    "1M",         "--account",
                                    "acct1",      "--qos",
                                    "normal",     "--sbatch-arg=--comment=xanim farm test",
                                    "--out",      (to / "f.####.exr").string()};
  };
  std::vector<std::string> args = farm_args(out);
  args.insert(args.end(), {"--write-only", jobs.string()});
  auto written = suite_cluster->run(args, 120);
  ASSERT_TRUE(written && written->succeeded())
      << (written ? describe_failure(*written) : written.error().message);
  EXPECT_NE(written->out.find("farm submit " + jobs.string()), std::string::npos) << written->out;
  EXPECT_NE(written->out.find("sbatch --parsable --dependency=afterok:JOB " +
                              (jobs / "assemble.sbatch").string()),
            std::string::npos)
      << written->out;
  for (const char* name : {"render.sbatch", "assemble.sbatch", "submit.sh", "farm.json"}) {
    EXPECT_TRUE(fs::exists(jobs / name)) << name;
  }
  EXPECT_FALSE(fs::exists(out / "farm"));
  auto queue = suite_cluster->run({"squeue", "-h", "-o", "%i"});
  ASSERT_TRUE(queue && queue->succeeded());
  EXPECT_EQ(queue->out, "") << "--write-only submitted something";

  auto submitted = suite_cluster->run({"/bin/bash", (jobs / "submit.sh").string()}, 120);
  ASSERT_TRUE(submitted && submitted->succeeded())
      << (submitted ? describe_failure(*submitted) : submitted.error().message);
  auto state = load_farm(jobs);
  ASSERT_TRUE(state) << state.error().message;
  ASSERT_EQ(state->submissions.size(), 1u);
  const Submission first = state->submissions[0];
  for (const std::string& job : {first.render_job, first.assemble_job}) {
    auto shown = suite_cluster->run({"scontrol", "-o", "show", "job", job});
    ASSERT_TRUE(shown && shown->succeeded());
    for (const char* field : {"TimeLimit=00:10:00", "Account=acct1", "QOS=normal",
                              "MinMemoryNode=1M", "Comment=xanim farm test"}) {
      EXPECT_NE(shown->out.find(field), std::string::npos) << job << ": " << shown->out;
    }
  }
  ASSERT_TRUE(wait_gone(*suite_cluster, first.assemble_job, 90)) << "not assembled";
  FarmStatus status = farm_status(*state, &tools);
  EXPECT_TRUE(status.all_done()) << status_text(status);

  // Another job's frame under frame 5's name.
  auto other = suite_cluster->run({XANIM_BINARY, "render", boxes_path(), "--frames", "5", "--size",
                                   "8x8", "--spp", "2", "--quiet", "--out",
                                   (work_.path() / "other" / "f.####.exr").string()});
  ASSERT_TRUE(other && other->succeeded());
  fs::copy_file(work_.path() / "other" / "f.0005.exr", out / "f.0005.exr",
                fs::copy_options::overwrite_existing);
  auto assembled = suite_cluster->run({XANIM_BINARY, "assemble", jobs.string()});
  ASSERT_TRUE(assembled);
  EXPECT_EQ(assembled->exit_code, 3) << assembled->err;
  EXPECT_NE(assembled->err.find("frame 5 (" + (out / "f.0005.exr").string() +
                                "): another job's, xanim:spp is 2 there, 1 in this job"),
            std::string::npos)
      << assembled->err;
  auto resubmitted =
      suite_cluster->run({XANIM_BINARY, "farm", "status", jobs.string(), "--resubmit"});
  ASSERT_TRUE(resubmitted && resubmitted->succeeded())
      << (resubmitted ? describe_failure(*resubmitted) : resubmitted.error().message);
  EXPECT_NE(resubmitted->out.find("another job's frame " + (out / "f.0005.exr").string()),
            std::string::npos)
      << resubmitted->out;
  EXPECT_NE(resubmitted->out.find("resubmitted 1 chunks"), std::string::npos) << resubmitted->out;
  state = load_farm(jobs);
  ASSERT_TRUE(state && state->submissions.size() == 2u);
  ASSERT_TRUE(wait_gone(*suite_cluster, state->submissions[1].assemble_job, 90));
  status = farm_status(*state, &tools);
  EXPECT_TRUE(status.all_done()) << status_text(status);
  EXPECT_TRUE(fs::exists(out / "f.0005.exr.other-job"));

  // A partition the cluster does not have: sbatch refuses, and that is the submission's code.
  // The value after `flag` in `a`, replaced.
  auto with = [](std::vector<std::string> a, const std::string& flag, const std::string& value) {
    *(std::find(a.begin(), a.end(), flag) + 1) = value;
    return a;
  };
  auto refused =
      suite_cluster->run(with(farm_args(work_.path() / "refused"), "--partition", "nosuch"), 60);
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->exit_code, 6) << refused->err;
  EXPECT_NE(refused->err.find("sbatch (render chunks) failed: exit code 1: sbatch: error: Batch "
                              "job submission failed: Invalid partition name specified"),
            std::string::npos)
      << refused->err;
  auto refused_state = load_farm(work_.path() / "refused");
  ASSERT_TRUE(refused_state) << refused_state.error().message;
  EXPECT_TRUE(refused_state->submissions.empty());

  // A value that would add a line to the scripts is refused before anything is written.
  auto injected = suite_cluster->run(with(farm_args(work_.path() / "injected"), "--time",
                                          "1:00\n#SBATCH --wrap=touch /tmp/xanim-injected"),
                                     60);
  ASSERT_TRUE(injected);
  EXPECT_EQ(injected->exit_code, 2) << injected->err;
  EXPECT_NE(injected->err.find("is not one of Slurm's forms"), std::string::npos) << injected->err;
  EXPECT_FALSE(fs::exists(work_.path() / "injected"));
}

// The same shot without interruptions: the farm's time against the local render's.
// `xanim farm slurm --gallery` (scenes/gallery/gallery_farm.h): one array task per file, the
// index job after them; a file that fails is a card, not a failed task, so the index is made.
TEST_F(FarmOnSlurm, AGalleryIsOneArrayTaskPerFileAndAnIndexJob) {
  const fs::path in = work_.path() / "in";
  fs::create_directories(in);
  fs::copy_file(boxes_path(), in / "boxes.x");
  test_support::write_text(in / "broken.x", "xof 0303txt 0032\nFrame {");
  const fs::path out = work_.path() / "gallery";
  auto submitted = suite_cluster->run(
      {XANIM_BINARY, "farm", "slurm", "--gallery", out.string(), in.string(), "--size", "16x9",
       "--spp", "1", "--fps", "10", "--duration", "0.2", "--partition", "farm"},
      120);
  ASSERT_TRUE(submitted && submitted->succeeded())
      << (submitted ? describe_failure(*submitted) : submitted.error().message);
  EXPECT_NE(submitted->out.find("(2 files, one task each)"), std::string::npos) << submitted->out;
  const std::size_t at = submitted->out.find("index job ");
  ASSERT_NE(at, std::string::npos) << submitted->out;
  const std::string index_job =
      submitted->out.substr(at + 10, submitted->out.find(' ', at + 10) - at - 10);
  ASSERT_TRUE(wait_gone(*suite_cluster, index_job, 150)) << "the index job did not finish";
  const std::string summary = test_support::read_bytes(out / "gallery.json");
  for (const char* line : {"\"files\": 2,", "\"ok\": 1,", "\"failed\": 1,", "\"movies\": 1,"}) {
    EXPECT_NE(summary.find(line), std::string::npos) << line << " in\n" << summary;
  }
  EXPECT_NE(summary.find("\"kind\": \"input\""), std::string::npos) << summary;
  EXPECT_TRUE(fs::is_regular_file(out / "index.html"));
  // One log per task and one of the index job, under the farm's folder.
  std::size_t logs = 0;
  for (const auto& e : fs::directory_iterator(out / "farm/logs")) {
    const std::string name = e.path().filename().string();
    logs += name.rfind("gallery-", 0) == 0 || name.rfind("index-" + index_job, 0) == 0;
  }
  EXPECT_EQ(logs, 3u);
  const std::size_t movie = summary.find("\"movie\": \"");
  ASSERT_NE(movie, std::string::npos);
  const std::string path = summary.substr(movie + 10, summary.find('"', movie + 10) - movie - 10);
  EXPECT_EQ(probe_frames(out / path), "2\n");
}

TEST_F(FarmOnSlurm, CleanRunTime) {
  const SlurmTools tools = suite_cluster->tools();
  const fs::path out = work_.path() / "clean";
  const FarmPlan plan = make_plan(out);
  auto written = write_farm_files(plan);
  ASSERT_TRUE(written) << written.error().message;
  FarmState state = *written;
  const fs::path runs = plan.farm_dir / "assembly-runs.txt";
  test::write_script(plan.assemble_script_path(), counting_assembly(plan, runs));
  const auto t0 = Clock::now();
  auto submitted = submit_farm(state, tools);
  ASSERT_TRUE(submitted) << submitted.error().message;
  ASSERT_TRUE(wait_gone(*suite_cluster, submitted->render_job, 90));
  const double chunks_s = seconds_since(t0);
  ASSERT_TRUE(wait_gone(*suite_cluster, submitted->assemble_job, 60));
  const double assembled_s = seconds_since(t0);
  const FarmStatus status = farm_status(state, &tools);
  EXPECT_TRUE(status.all_done()) << status_text(status, true);
  EXPECT_EQ(test::read_file(runs).size() > 0, true);
  std::printf("clean farm run: chunks %.2f s, assembly done %.2f s\n", chunks_s, assembled_s);
  RecordProperty("farm_clean_s", std::to_string(assembled_s));
}

}  // namespace
}  // namespace xanim::scenes::farm
