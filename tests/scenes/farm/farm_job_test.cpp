// SPDX-License-Identifier: MIT
// Farm jobs (scenes/farm/farm_job.h): checking and resolving a request, the batch scripts —
// run here with bash as a Slurm task would run them, with a fake xanim that records its argv —
// and farm.json.
#include "scenes/farm/farm_job.h"

#include <functional>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "farm_test_util.h"
#include "scenes/farm/process.h"
#include "scenes/farm/shell.h"

namespace xanim::scenes::farm {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

// A folder with a fake xanim (records its arguments NUL-separated in $XANIM_FAKE_OUT) and a
// scene file, both under awkward names, as users' paths can be.
struct Fixture {
  TempDir dir;
  fs::path root = dir.path() / "shot 'A' \"b\" $x `y`";
  fs::path xanim = root / "bin dir" / "xanim";
  fs::path scene = root / "scenes" / "it's.json";

  Fixture() {
    fs::create_directories(xanim.parent_path());
    fs::create_directories(scene.parent_path());
    test::write_script(xanim, "#!/bin/bash\nprintf '%s\\0' \"$@\" > \"$XANIM_FAKE_OUT\"\n");
    test::write_file(scene, "{}");
  }

  FarmRequest request() const {
    FarmRequest r;
    r.xanim = xanim;
    r.input = scene;
    r.render_args = {"--size", "160x90", "--spp", "1", "--framing", "0-47"};
    r.out = (root / "out dir" / "frame.####.exr").string();
    r.frames = {0, 47};
    r.chunk_size = 8;
    r.working_dir = root;
    return r;
  }

  FarmPlan plan(FarmRequest r) const {
    auto p = plan_farm(std::move(r));
    EXPECT_TRUE(p) << (p ? "" : p.error().message);
    return p ? *p : FarmPlan{};
  }
  FarmPlan plan() const { return plan(request()); }
};

std::string plan_error(FarmRequest r) {
  auto p = plan_farm(std::move(r));
  return p ? "(no error)" : p.error().message;
}

std::vector<std::string> split_nul(const std::string& text) {
  std::vector<std::string> words;
  std::string::size_type begin = 0;
  for (std::string::size_type end; (end = text.find('\0', begin)) != std::string::npos;
       begin = end + 1) {
    words.push_back(text.substr(begin, end - begin));
  }
  return words;
}

// Runs `script` with bash as Slurm would (SLURM_ARRAY_TASK_ID etc. in the environment).
ProcessResult run_script(const std::string& script, const fs::path& record,
                         std::vector<std::pair<std::string, std::string>> env) {
  ProcessOptions options;
  options.timeout_s = 20;
  options.env = std::move(env);
  options.env.push_back({"XANIM_FAKE_OUT", record.string()});
  auto result = run_process({"bash", "-c", script}, options);
  EXPECT_TRUE(result) << result.error().message;
  return result ? *result : ProcessResult{};
}

// --- invalid requests first ----------------------------------------------------------------

TEST(PlanFarm, RejectsAMissingOrNonExecutableXanim) {
  Fixture f;
  FarmRequest r = f.request();
  r.xanim = "";
  EXPECT_EQ(plan_error(r), "no xanim binary given");
  r.xanim = f.root / "nope";
  EXPECT_EQ(plan_error(r),
            "xanim binary " + (f.root / "nope").string() + " is not an executable file");
  r.xanim = f.scene;  // a file, but not executable
  EXPECT_EQ(plan_error(r), "xanim binary " + f.scene.string() + " is not an executable file");
}

TEST(PlanFarm, RejectsAMissingInput) {
  Fixture f;
  FarmRequest r = f.request();
  r.input = "";
  EXPECT_EQ(plan_error(r), "no scene or model file given");
  r.input = "missing.json";
  EXPECT_EQ(plan_error(r), "input " + (f.root / "missing.json").string() + " is not a file");
}

TEST(PlanFarm, RejectsFlagsTheFarmOwns) {
  Fixture f;
  for (const char* flag_name : {"--frames", "--duration", "--threads", "--skip-existing", "--out",
                                "--preview", "--contact-sheet", "--pixel"}) {
    const std::string flag = flag_name;
    for (const std::string& form : {flag, flag + "=1"}) {
      FarmRequest r = f.request();
      r.render_args.push_back(form);
      const std::string error = plan_error(r);
      EXPECT_EQ(error.rfind("render flag " + form + " cannot be given to a farm job: ", 0), 0u)
          << error;
    }
  }
  FarmRequest r = f.request();
  r.render_args.push_back("--framing");  // not --frames
  EXPECT_EQ(plan_error(r), "(no error)");
}

TEST(PlanFarm, RejectsBadOutputPatterns) {
  Fixture f;
  FarmRequest r = f.request();
  r.out = "";
  EXPECT_EQ(plan_error(r), "no output pattern given");
  r.out = "/tmp/frame.####.png";
  EXPECT_EQ(plan_error(r), "--out /tmp/frame.####.png: must end in .exr");
  r.out = "/tmp/still.exr";
  EXPECT_EQ(plan_error(r), "output /tmp/still.exr has no frame number placeholder ('#' or '%04d')");
  r.frames = {5, 5};  // one frame needs no placeholder
  EXPECT_EQ(plan_error(r), "(no error)");
}

TEST(PlanFarm, RejectsBadNumbers) {
  Fixture f;
  FarmRequest r = f.request();
  r.chunk_size = 0;
  EXPECT_EQ(plan_error(r), "chunk size 0: must be at least 1 frame");
  r = f.request();
  r.frames = {10, 2};
  EXPECT_EQ(plan_error(r), "frames 10-2: the range is inverted (empty)");
  r = f.request();
  r.cpus_per_task = 0;
  EXPECT_EQ(plan_error(r), "cpus per task 0: must be >= 1");
  r = f.request();
  r.max_running = -1;
  EXPECT_EQ(plan_error(r), "max running tasks -1: must be >= 0 (0 = no cap)");
}

TEST(PlanFarm, RejectsValuesAnSbatchLineCannotCarry) {
  Fixture f;
  FarmRequest r = f.request();
  r.partition = "a\\b";
  EXPECT_EQ(plan_error(r),
            "partition \"a\\b\" holds a backslash, which an #SBATCH line cannot carry");
  r = f.request();
  r.working_dir = "relative";
  EXPECT_EQ(plan_error(r), "working folder relative is not an absolute path");
}

// --time, --mem, --account and --qos: Slurm's forms only, so a value cannot add a line (or
// anything else) to the scripts.
TEST(PlanFarm, RejectsSlurmLimitsInNoFormSlurmTakes) {
  Fixture f;
  for (const char* time :
       {"90", "1:30", "1:30:00", "2-0", "2-12:00", "2-12:00:00", "UNLIMITED", "infinite"}) {
    FarmRequest r = f.request();
    r.time_limit = time;
    EXPECT_EQ(plan_error(r), "(no error)") << time;
  }
  for (const char* time :
       {"1h", "1:2:3:4", "1::2", "-5", "1:30\n#SBATCH --wrap=x", " 90", "2-", "1.5"}) {
    FarmRequest r = f.request();
    r.time_limit = time;
    EXPECT_EQ(plan_error(r).rfind("time limit \"" + std::string(time) +
                                      "\" is not one of Slurm's forms: minutes, M:S, H:M:S, ",
                                  0),
              0u)
        << time;
  }
  for (const char* mem : {"4G", "500M", "1024", "2t"}) {
    FarmRequest r = f.request();
    r.memory = mem;
    EXPECT_EQ(plan_error(r), "(no error)") << mem;
  }
  for (const char* mem : {"4GB", "G", "4 G", "4G\n"}) {
    FarmRequest r = f.request();
    r.memory = mem;
    EXPECT_EQ(plan_error(r).rfind("memory \"" + std::string(mem) + "\" is not a size", 0), 0u)
        << mem;
  }
  FarmRequest r = f.request();
  r.account = "proj-42.a_b";
  r.qos = "normal";
  EXPECT_EQ(plan_error(r), "(no error)");
  r.account = "a b";
  EXPECT_EQ(plan_error(r), "account \"a b\" must be one word of letters, digits and _ . - + @ :");
  r.account = "";
  r.qos = "high\n#SBATCH --wrap=rm";
  EXPECT_EQ(plan_error(r).rfind("qos \"high\n#SBATCH", 0), 0u);
}

// Free sbatch options: long options only, never one the farm sets (abbreviations included),
// values quoted on their own line and never holding a line break.
TEST(PlanFarm, RejectsSbatchOptionsTheFarmOwnsOrThatCouldAddLines) {
  Fixture f;
  auto error_with = [&](const std::string& arg) {
    FarmRequest r = f.request();
    r.sbatch_args = {arg};
    return plan_error(r);
  };
  for (const char* fine : {"--exclusive", "--constraint=avx2", "--comment=a \"b\" 'c'",
                           "--gres=gpu:1", "--hold", "--mem-per-cpu=2G", "--time-min=10"}) {
    EXPECT_EQ(error_with(fine), "(no error)") << fine;
  }
  EXPECT_EQ(error_with("-C avx2"),
            "sbatch option \"-C avx2\": give one long option, --name or --name=value (e.g. "
            "--constraint=avx2 for -C avx2; see man sbatch)");
  EXPECT_EQ(error_with("--Exclusive").rfind("sbatch option \"--Exclusive\": give one", 0), 0u);
  EXPECT_EQ(error_with("--array=0-3"),
            "sbatch option --array cannot be given to a farm job: the farm makes one array task "
            "per chunk");
  EXPECT_EQ(error_with("--arr=0-3"),
            "sbatch option --arr (short for --array) cannot be given to a farm job: the farm "
            "makes one array task per chunk");
  EXPECT_EQ(error_with("--time=5"),
            "sbatch option --time cannot be given to a farm job: give --time");
  EXPECT_EQ(error_with("--out=/tmp/x").rfind("sbatch option --out (short for --output)", 0), 0u);
  EXPECT_EQ(error_with("--wait").rfind("sbatch option --wait cannot be given", 0), 0u);
  EXPECT_EQ(error_with("--comment=a\n#SBATCH --wrap=rm -rf /"),
            "sbatch option --comment: value \"a\n#SBATCH --wrap=rm -rf /\" holds a line break, "
            "which an #SBATCH line cannot carry");
  EXPECT_EQ(error_with("--comment=a\\b").rfind("sbatch option --comment: value", 0), 0u);
  EXPECT_EQ(error_with("--exclusive\n#SBATCH --wrap=x").rfind("sbatch option \"--exclusive\n", 0),
            0u);
}

// Each limit is one #SBATCH line of both scripts, as sbatch reads it (checked against the real
// sbatch by tests/scenes/farm/farm_slurm_test.cpp).
TEST(PlanFarm, LimitsAndSbatchOptionsGoToBothScripts) {
  Fixture f;
  FarmRequest r = f.request();
  r.time_limit = "1:30:00";
  r.memory = "4G";
  r.account = "proj";
  r.qos = "low";
  r.sbatch_args = {"--exclusive", "--comment=a \"b\" c"};
  const FarmPlan plan = f.plan(r);
  for (const std::string& script : {render_script(plan), assemble_script(plan)}) {
    EXPECT_NE(script.find("#SBATCH --time=\"1:30:00\"\n#SBATCH --mem=\"4G\"\n"
                          "#SBATCH --account=\"proj\"\n#SBATCH --qos=\"low\"\n"
                          "#SBATCH --exclusive\n#SBATCH --comment=\"a \\\"b\\\" c\"\n"),
              std::string::npos)
        << script;
    EXPECT_LT(script.find("#SBATCH --comment"), script.find("set -eu"));
  }
}

// --- resolution -------------------------------------------------------------------------------

TEST(PlanFarm, ResolvesRelativePathsAgainstTheWorkingFolder) {
  Fixture f;
  FarmRequest r = f.request();
  r.xanim = "bin dir/../bin dir/xanim";
  r.input = "scenes/it's.json";
  r.out = "out dir/frame.####.exr";
  const FarmPlan plan = f.plan(r);
  EXPECT_EQ(plan.request.xanim, f.xanim);
  EXPECT_EQ(plan.request.input, f.scene);
  EXPECT_EQ(plan.request.out, (f.root / "out dir" / "frame.####.exr").string());
  EXPECT_EQ(plan.out_dir, f.root / "out dir");
  EXPECT_EQ(plan.farm_dir, f.root / "out dir" / "farm");
  EXPECT_TRUE(plan.farm_dir_is_default());
  EXPECT_EQ(plan.job_folder(), f.root / "out dir");
  EXPECT_EQ(plan.render_script_path(), f.root / "out dir" / "farm" / "render.sbatch");
  EXPECT_EQ(plan.frame_path(7), (f.root / "out dir" / "frame.0007.exr").string());
  EXPECT_EQ(plan.request.job_name, "xanim-frame");
  EXPECT_EQ(plan.chunks.size(), 6u);
}

// --- the render script, as bash runs it in a task -------------------------------------------

TEST(RenderScript, Text) {
  Fixture f;
  FarmRequest r = f.request();
  r.xanim = "/opt/xanim/bin/xanim";
  r.input = "/shots/a.json";
  r.out = "/shots/out/a.####.exr";
  r.working_dir = "/shots";
  r.partition = "render";
  r.cpus_per_task = 4;
  r.max_running = 2;
  r.render_args = {"--size", "160x90"};
  FarmPlan plan;
  plan.request = r;  // by hand: these paths do not exist here
  plan.out_dir = "/shots/out";
  plan.chunks = *make_chunks(r.frames, r.chunk_size);
  plan.request.job_name = "xanim-a";
  plan.farm_dir = "/shots/out/farm";
  EXPECT_EQ(render_script(plan),
            "#!/bin/bash\n"
            "# xanim farm: frames 0-47 of /shots/a.json in 6 chunks of 8 frames, one Slurm array "
            "task\n"
            "# per chunk; a task's id (SLURM_ARRAY_TASK_ID) is its chunk's index, 0-5: chunk i "
            "renders\n"
            "# frames 0 + 8i to 0 + 8i + 7 (the last ends at 47).\n"
            "# Render some chunks again: sbatch --array=<chunk indices> "
            "/shots/out/farm/render.sbatch\n"
            "#SBATCH --job-name=\"xanim-a\"\n"
            "#SBATCH --array=0-5%2\n"
            "#SBATCH --partition=\"render\"\n"
            "#SBATCH --cpus-per-task=4\n"
            "#SBATCH --chdir=\"/shots\"\n"
            "#SBATCH --output=\"/shots/out/farm/logs/render-%A_%a.log\"\n"
            "set -eu\n"
            "chunk=${SLURM_ARRAY_TASK_ID:?'not an array task: submit this script with sbatch "
            "--array'}\n"
            "if ! [[ $chunk =~ ^[0-9]+$ ]] || ((10#$chunk > 5)); then\n"
            "  echo \"xanim farm: task id $chunk is not a chunk index (0-5) of frames 0-47 in "
            "chunks of 8\" >&2\n"
            "  exit 2\n"
            "fi\n"
            "first=$((0 + 10#$chunk * 8))\n"
            "last=$((first + 8 - 1))\n"
            "if ((last > 47)); then last=47; fi\n"
            "exec /opt/xanim/bin/xanim render /shots/a.json --size 160x90 --out "
            "'/shots/out/a.####.exr' --frames \"$first-$last\" --threads "
            "\"${SLURM_CPUS_PER_TASK:-1}\" --skip-existing\n");
}

// frames 3-20, chunk 8: tasks 0, 1, 2 render 3-10, 11-18, 19-20 (clamped).
TEST(RenderScript, EveryTaskRendersItsChunkWithAwkwardPaths) {
  Fixture f;
  FarmRequest r = f.request();
  r.frames = {3, 20};
  r.render_args.push_back("a 'quoted' \"arg\" $HOME");
  const FarmPlan plan = f.plan(r);
  const std::string script = render_script(plan);
  const fs::path record = f.dir.path() / "argv";
  for (const Chunk& c : plan.chunks) {
    const ProcessResult result = run_script(
        script, record,
        {{"SLURM_ARRAY_TASK_ID", std::to_string(c.index)}, {"SLURM_CPUS_PER_TASK", "3"}});
    ASSERT_TRUE(result.succeeded()) << describe_failure(result);
    std::vector<std::string> argv = split_nul(test::read_file(record));
    argv.insert(argv.begin(), f.xanim.string());  // $0 is not recorded
    EXPECT_EQ(argv, chunk_command(plan, c, "3")) << c.first;
  }
  EXPECT_EQ(chunk_command(plan, plan.chunks.back(), "3"),
            (std::vector<std::string>{f.xanim.string(), "render", f.scene.string(), "--size",
                                      "160x90", "--spp", "1", "--framing", "0-47",
                                      "a 'quoted' \"arg\" $HOME", "--out", plan.request.out,
                                      "--frames", "19-20", "--threads", "3", "--skip-existing"}));
}

TEST(RenderScript, OneFrameChunkRendersAToARange) {
  Fixture f;
  FarmRequest r = f.request();
  r.frames = {0, 8};  // chunks 0-7 and 8 (a single frame)
  const FarmPlan plan = f.plan(r);
  const fs::path record = f.dir.path() / "argv";
  const ProcessResult result =
      run_script(render_script(plan), record, {{"SLURM_ARRAY_TASK_ID", "1"}});
  ASSERT_TRUE(result.succeeded()) << describe_failure(result);
  std::vector<std::string> argv = split_nul(test::read_file(record));
  argv.insert(argv.begin(), f.xanim.string());
  EXPECT_EQ(argv, chunk_command(plan, plan.chunks[1], "1"));
  EXPECT_EQ(argv[argv.size() - 4], "8-8");
}

TEST(RenderScript, ThreadsDefaultToOneWithoutCpusPerTask) {
  Fixture f;
  const FarmPlan plan = f.plan();
  const fs::path record = f.dir.path() / "argv";
  const ProcessResult result =
      run_script(render_script(plan), record, {{"SLURM_ARRAY_TASK_ID", "5"}});
  ASSERT_TRUE(result.succeeded()) << describe_failure(result);
  const std::vector<std::string> argv = split_nul(test::read_file(record));
  ASSERT_GE(argv.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(argv.end() - 4, argv.end()),
            (std::vector<std::string>{"40-47", "--threads", "1", "--skip-existing"}));
}

TEST(RenderScript, RefusesTaskIdsThatAreNotChunkIndices) {
  Fixture f;
  const FarmPlan plan = f.plan();  // frames 0-47, chunk 8: chunks 0-5
  const fs::path record = f.dir.path() / "argv";
  for (const std::string& id : std::vector<std::string>{"6", "-1", "8", "48", "x", "1.5", "06"}) {
    std::filesystem::remove(record);
    const ProcessResult result =
        run_script(render_script(plan), record, {{"SLURM_ARRAY_TASK_ID", id}});
    EXPECT_EQ(result.exit_code, 2) << id;
    EXPECT_NE(result.err.find("task id " + id + " is not a chunk index (0-5)"), std::string::npos)
        << result.err;
    EXPECT_FALSE(fs::exists(record)) << "xanim ran for task id " << id;
  }
  // A leading zero is still decimal: 010 is chunk 10 (refused), not 8.
  const ProcessResult octal =
      run_script(render_script(plan), record, {{"SLURM_ARRAY_TASK_ID", "010"}});
  EXPECT_EQ(octal.exit_code, 2);
  const ProcessResult zero_five =
      run_script(render_script(plan), record, {{"SLURM_ARRAY_TASK_ID", "05"}});
  ASSERT_TRUE(zero_five.succeeded()) << describe_failure(zero_five);
  EXPECT_NE(test::read_file(record).find(std::string("40-47\0", 6)), std::string::npos);
}

TEST(RenderScript, FailsOutsideAnArrayTask) {
  Fixture f;
  const fs::path record = f.dir.path() / "argv";
  ProcessOptions options;
  options.env = {{"XANIM_FAKE_OUT", record.string()}};
  auto result = run_process(
      {"env", "-u", "SLURM_ARRAY_TASK_ID", "bash", "-c", render_script(f.plan())}, options);
  ASSERT_TRUE(result) << result.error().message;
  EXPECT_NE(result->exit_code, 0);
  EXPECT_NE(result->err.find("not an array task"), std::string::npos) << result->err;
  EXPECT_FALSE(fs::exists(record));
}

// --write-only DIR: the scripts, logs and record go to DIR, and the assembly and the submit
// script name DIR (where farm.json is), not OUTDIR.
TEST(SubmitScript, RunsFarmSubmitOnTheJobFolder) {
  Fixture f;
  FarmRequest r = f.request();
  r.farm_dir = "jobs 'x'";
  const FarmPlan plan = f.plan(r);
  EXPECT_EQ(plan.farm_dir, f.root / "jobs 'x'");
  EXPECT_FALSE(plan.farm_dir_is_default());
  EXPECT_EQ(plan.job_folder(), f.root / "jobs 'x'");
  EXPECT_EQ(plan.logs_dir(), f.root / "jobs 'x'" / "logs");
  const std::string script = submit_script(plan);
  EXPECT_NE(script.find("#   sbatch --parsable " + shell_quote(plan.render_script_path().string()) +
                        "    -> JOB\n"),
            std::string::npos)
      << script;
  const fs::path record = f.dir.path() / "argv";
  ProcessResult result = run_script(script, record, {});
  ASSERT_TRUE(result.succeeded()) << describe_failure(result);
  EXPECT_EQ(split_nul(test::read_file(record)),
            (std::vector<std::string>{"farm", "submit", plan.farm_dir.string()}));
  result = run_script(assemble_script(plan), record, {});
  ASSERT_TRUE(result.succeeded()) << describe_failure(result);
  EXPECT_EQ(split_nul(test::read_file(record)),
            (std::vector<std::string>{"assemble", plan.farm_dir.string()}));
  EXPECT_EQ(sbatch_commands(plan),
            (std::vector<std::string>{
                "sbatch --parsable " + shell_quote(plan.render_script_path().string()),
                "sbatch --parsable --dependency=afterok:JOB " +
                    shell_quote(plan.assemble_script_path().string())}));
}

TEST(AssembleScript, RunsAssembleOnTheOutputFolder) {
  Fixture f;
  FarmRequest r = f.request();
  r.assemble_args = {"--gif", "a b.gif"};
  const FarmPlan plan = f.plan(r);
  const std::string script = assemble_script(plan);
  EXPECT_NE(script.find("#SBATCH --job-name=\"xanim-frame-assemble\"\n"), std::string::npos);
  EXPECT_EQ(script.find("--array"), std::string::npos);
  const fs::path record = f.dir.path() / "argv";
  const ProcessResult result = run_script(script, record, {});
  ASSERT_TRUE(result.succeeded()) << describe_failure(result);
  EXPECT_EQ(split_nul(test::read_file(record)),
            (std::vector<std::string>{"assemble", plan.out_dir.string(), "--gif", "a b.gif"}));
}

// --- files on disk ------------------------------------------------------------------------------

TEST(FarmFiles, WritesScriptsLogsAndARecordThatReadsBack) {
  Fixture f;
  FarmRequest r = f.request();
  r.time_limit = "10";
  r.sbatch_args = {"--hold"};
  r.frame_identity = render::ExrIdentity{160,
                                         90,
                                         {{"xanim:fps", 30000.0 / 1001.0},
                                          {"xanim:model", f.scene.string(), true},
                                          {"xanim:scene", std::nullopt, true},
                                          {"xanim:set", std::string("Walk")},
                                          {"xanim:spp", 1}}};
  const FarmPlan plan = f.plan(r);
  auto state = write_farm_files(plan);
  ASSERT_TRUE(state) << state.error().message;
  EXPECT_TRUE(state->submissions.empty());
  EXPECT_EQ(test::read_file(plan.render_script_path()), render_script(plan));
  EXPECT_EQ(test::read_file(plan.assemble_script_path()), assemble_script(plan));
  EXPECT_EQ(test::read_file(plan.submit_script_path()), submit_script(plan));
  EXPECT_TRUE(fs::is_directory(plan.logs_dir()));
  for (const fs::path& script :
       {plan.render_script_path(), plan.assemble_script_path(), plan.submit_script_path()}) {
    EXPECT_NE(fs::status(script).permissions() & fs::perms::owner_exec, fs::perms::none) << script;
  }
  // The same request again rewrites the files while nothing was submitted.
  ASSERT_TRUE(write_farm_files(plan));

  state->submissions.push_back({"12", {0, 1, 2, 3, 4, 5}, "13", "2026-12-17T16:05:11Z"});
  ASSERT_TRUE(save_manifest(*state));
  auto loaded = load_farm(plan.out_dir);
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->submissions, state->submissions);
  EXPECT_EQ(loaded->task_ids, TaskIds::chunk_index);
  EXPECT_EQ(loaded->plan.request.render_args, plan.request.render_args);
  EXPECT_EQ(loaded->plan.request.out, plan.request.out);
  EXPECT_EQ(loaded->plan.request.time_limit, "10");
  EXPECT_EQ(loaded->plan.request.sbatch_args, r.sbatch_args);
  EXPECT_EQ(loaded->plan.request.frame_identity, r.frame_identity);  // doubles bit for bit
  EXPECT_EQ(loaded->plan.chunks, plan.chunks);
  EXPECT_EQ(loaded->plan.farm_dir, plan.farm_dir);
  const auto json = nlohmann::json::parse(test::read_file(plan.manifest_path()));
  EXPECT_EQ(json["format"], "xanim-farm");
  EXPECT_EQ(json["version"], 2);
  EXPECT_EQ(json["request"]["chunk_size"], 8);
  EXPECT_EQ(json["submissions"][0]["chunks"], nlohmann::json::array({0, 1, 2, 3, 4, 5}));
  EXPECT_TRUE(json["request"]["frame_identity"]["attributes"][0]["value"].is_number_float());
  EXPECT_TRUE(json["request"]["frame_identity"]["attributes"][4]["value"].is_number_integer());
  EXPECT_TRUE(json["request"]["frame_identity"]["attributes"][2]["value"].is_null());

  // Once submitted, the folder's scripts are never written again; another request is refused.
  const std::string render_before = test::read_file(plan.render_script_path());
  auto again = write_farm_files(plan);
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().kind, ErrorKind::usage);
  EXPECT_NE(again.error().message.find("the shot was submitted already (render job 12)"),
            std::string::npos)
      << again.error().message;
  fs::remove(plan.manifest_path());
  state->submissions.clear();
  ASSERT_TRUE(write_farm_files(plan));
  FarmRequest other = f.request();
  other.chunk_size = 4;
  auto refused = write_farm_files(f.plan(other));
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().where.file, plan.manifest_path().string());
  EXPECT_NE(refused.error().message.find("holds another farm job"), std::string::npos);
  EXPECT_EQ(test::read_file(plan.render_script_path()), render_before);
}

// --write-only DIR: everything in DIR; the record is found from DIR and from its file.
TEST(FarmFiles, AFarmFolderOfItsOwnIsFoundFromIt) {
  Fixture f;
  FarmRequest r = f.request();
  r.farm_dir = f.root / "jobs";
  const FarmPlan plan = f.plan(r);
  ASSERT_TRUE(write_farm_files(plan));
  EXPECT_TRUE(fs::exists(f.root / "jobs" / "farm.json"));
  EXPECT_FALSE(fs::exists(plan.out_dir / "farm"));
  for (const fs::path& given : {f.root / "jobs", f.root / "jobs" / "farm.json"}) {
    EXPECT_EQ(manifest_for(given), f.root / "jobs" / "farm.json") << given;
    auto loaded = load_farm(given);
    ASSERT_TRUE(loaded) << loaded.error().message;
    EXPECT_EQ(loaded->plan.farm_dir, f.root / "jobs");
    EXPECT_EQ(loaded->plan.job_folder(), f.root / "jobs");
  }
  EXPECT_EQ(manifest_for(plan.out_dir), plan.out_dir / "farm" / "farm.json");
}

// A record of an earlier xanim (version 1: task ids were first frames) reads, its chunks by
// index, and says its ids are first frames (status and resubmission follow its scripts).
TEST(FarmFiles, VersionOneRecordsRead) {
  Fixture f;
  const FarmPlan plan = f.plan();
  ASSERT_TRUE(write_farm_files(plan));
  auto j = nlohmann::json::parse(test::read_file(plan.manifest_path()));
  j["version"] = 1;
  for (const char* key : {"time", "mem", "account", "qos", "sbatch_args", "frame_identity"}) {
    j["request"].erase(key);
  }
  j["submissions"] = {
      {{"render_job", "12"},
       {"chunks", {0, 8, 16, 24, 32, 40}},
       {"assemble_job", "13"},
       {"submitted_utc", ""}},
      {{"render_job", "15"}, {"chunks", {8, 24}}, {"assemble_job", "13"}, {"submitted_utc", ""}}};
  test::write_file(plan.manifest_path(), j.dump(2));
  auto loaded = load_farm(plan.out_dir);
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->task_ids, TaskIds::first_frame);
  EXPECT_EQ(loaded->submissions[1].chunks, (std::vector<long>{1, 3}));
  EXPECT_EQ(loaded->task_id(plan.chunks[3]), 24);
  EXPECT_FALSE(loaded->plan.request.frame_identity);
  // Its scripts are never replaced while it has submissions; without them it is.
  EXPECT_FALSE(write_farm_files(plan));
  j["submissions"] = nlohmann::json::array();
  test::write_file(plan.manifest_path(), j.dump(2));
  ASSERT_TRUE(write_farm_files(plan));
  EXPECT_EQ(load_farm(plan.out_dir)->task_ids, TaskIds::chunk_index);
}

TEST(FarmFiles, LoadErrorsNameTheFileAndField) {
  TempDir dir;
  const fs::path file = dir.path() / "farm.json";
  auto message = [&](const std::string& text) {
    test::write_file(file, text);
    auto loaded = load_farm(file);
    return loaded ? std::string("(loaded)") : to_string(loaded.error());
  };
  const std::string name = file.string();
  EXPECT_EQ(to_string(load_farm(dir.path() / "none.json").error()),
            (dir.path() / "none.json").string() +
                ": cannot read the farm job record (was the shot submitted with xanim farm? a "
                "folder written with --write-only DIR is found by giving DIR)");
  // Not JSON: at its line and column, as nlohmann counts them (the last byte it read: here where
  // the text ends, and the closing quote of the value that came where a ':' was due).
  EXPECT_EQ(message("{"), name + ":1:2: not valid JSON");
  EXPECT_EQ(message("{\n  \"format\" \"xanim-farm\"\n}"), name + ":2:23: not valid JSON");
  EXPECT_EQ(message("{\"format\": \"other\"}"),
            name + ": not an xanim farm record (format must be \"xanim-farm\")");
  EXPECT_EQ(message("{\"format\": \"xanim-farm\", \"version\": 3}"),
            name + ": version 3 is not supported (this xanim reads versions 1 and 2)");
  EXPECT_EQ(message("{\"format\": \"xanim-farm\", \"version\": 2}"), name + ": request is missing");

  Fixture f;
  auto state = write_farm_files(f.plan());
  ASSERT_TRUE(state);
  auto good = nlohmann::json::parse(test::read_file(f.plan().manifest_path()));
  auto with = [&](const std::function<void(nlohmann::json&)>& edit) {
    nlohmann::json j = good;
    edit(j);
    return message(j.dump());
  };
  EXPECT_EQ(with([](nlohmann::json& j) { j["request"].erase("chunk_size"); }),
            name + ": request.chunk_size is missing");
  EXPECT_EQ(with([](nlohmann::json& j) { j["request"].erase("sbatch_args"); }),
            name + ": request.sbatch_args is missing");
  EXPECT_EQ(with([](nlohmann::json& j) { j["request"]["frames"]["last"] = "x"; }),
            name + ": request.frames.last has the wrong type");
  EXPECT_EQ(with([](nlohmann::json& j) { j["request"]["chunk_size"] = 0; }),
            name + ": request: chunk size 0: must be at least 1 frame");
  // A record edited by hand cannot smuggle a line into the scripts either.
  EXPECT_EQ(with([](nlohmann::json& j) {
              j["request"]["time"] = "5\n#SBATCH --wrap=x";
            }).rfind(name + ": request: time limit", 0),
            0u);
  EXPECT_EQ(with([](nlohmann::json& j) {
              j["request"]["frame_identity"] = {
                  {"width", 1},
                  {"height", 1},
                  {"attributes", {{{"name", "a"}, {"path", false}, {"value", {1}}}}}};
            }),
            name +
                ": request.frame_identity.attributes[0].value must be a string, an int, a "
                "number or null");
  EXPECT_EQ(
      with([](nlohmann::json& j) {
        j["submissions"] = {
            {{"render_job", "1"}, {"chunks", {0, 6}}, {"assemble_job", ""}, {"submitted_utc", ""}}};
      }),
      name + ": submissions[0].chunks: 6 is not a chunk index (0-5)");
  EXPECT_EQ(with([](nlohmann::json& j) {
              j["submissions"] = {{{"render_job", "1"}}};
            }),
            name + ": submissions[0].chunks is missing");
}

// `farm slurm`'s render flags by who takes them: the shot's and the assembly's each with its
// value (the next word, or after '='), every other flag the tasks', in order.
TEST(FarmJob, RenderFlagsAreSortedByWhoTakesThem) {
  const RenderArgs sorted = sort_render_args(
      {"--size", "8x8", "--frames", "0-9", "--preview=a.mp4", "--aovs", "--out", "o/f.####.exr",
       "--contact-sheet", "s.png", "--duration=2", "--tiles", "4", "--spp", "1", "--page"});
  EXPECT_EQ(sorted.task, (std::vector<std::string>{"--size", "8x8", "--aovs", "--spp", "1"}));
  EXPECT_EQ(sorted.shot,
            (std::vector<std::string>{"--frames", "0-9", "--out", "o/f.####.exr", "--duration=2"}));
  // A last flag without its value stays alone (the render flags' parser refuses it first).
  EXPECT_EQ(sorted.assembly, (std::vector<std::string>{"--preview=a.mp4", "--contact-sheet",
                                                       "s.png", "--tiles", "4", "--page"}));
  EXPECT_TRUE(sort_render_args({}).task.empty());
}

}  // namespace
}  // namespace xanim::scenes::farm
