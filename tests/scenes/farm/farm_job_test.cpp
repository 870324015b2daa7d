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

namespace xanim::farm {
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
  EXPECT_EQ(plan.farm_dir(), f.root / "out dir" / "farm");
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
  EXPECT_EQ(render_script(plan),
            "#!/bin/bash\n"
            "# xanim farm: frames 0-47 of /shots/a.json in 6 chunks of 8 frames, one Slurm array "
            "task\n"
            "# per chunk; a task's id (SLURM_ARRAY_TASK_ID) is the first frame of its chunk.\n"
            "# Render some chunks again: sbatch --array=<first frames> "
            "/shots/out/farm/render.sbatch\n"
            "#SBATCH --job-name=\"xanim-a\"\n"
            "#SBATCH --array=0-40:8%2\n"
            "#SBATCH --partition=\"render\"\n"
            "#SBATCH --cpus-per-task=4\n"
            "#SBATCH --chdir=\"/shots\"\n"
            "#SBATCH --output=\"/shots/out/farm/logs/render-%A_%a.log\"\n"
            "set -eu\n"
            "first=${SLURM_ARRAY_TASK_ID:?'not an array task: submit this script with sbatch "
            "--array'}\n"
            "if ((first < 0 || first > 47 || (first - 0) % 8 != 0)); then\n"
            "  echo \"xanim farm: task id $first is not the first frame of a chunk of frames "
            "0-47 in chunks of 8\" >&2\n"
            "  exit 2\n"
            "fi\n"
            "last=$((first + 8 - 1))\n"
            "if ((last > 47)); then last=47; fi\n"
            "exec /opt/xanim/bin/xanim render /shots/a.json --size 160x90 --out "
            "'/shots/out/a.####.exr' --frames \"$first-$last\" --threads "
            "\"${SLURM_CPUS_PER_TASK:-1}\" --skip-existing\n");
}

// frames 3-20, chunk 8: tasks 3, 11, 19 render 3-10, 11-18, 19-20 (clamped).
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
        {{"SLURM_ARRAY_TASK_ID", std::to_string(c.first)}, {"SLURM_CPUS_PER_TASK", "3"}});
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
      run_script(render_script(plan), record, {{"SLURM_ARRAY_TASK_ID", "8"}});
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
      run_script(render_script(plan), record, {{"SLURM_ARRAY_TASK_ID", "40"}});
  ASSERT_TRUE(result.succeeded()) << describe_failure(result);
  const std::vector<std::string> argv = split_nul(test::read_file(record));
  ASSERT_GE(argv.size(), 4u);
  EXPECT_EQ(std::vector<std::string>(argv.end() - 4, argv.end()),
            (std::vector<std::string>{"40-47", "--threads", "1", "--skip-existing"}));
}

TEST(RenderScript, RefusesTaskIdsThatAreNotFirstFramesOfChunks) {
  Fixture f;
  const FarmPlan plan = f.plan();  // frames 0-47, chunk 8
  const fs::path record = f.dir.path() / "argv";
  for (const std::string& id : std::vector<std::string>{"3", "-8", "48", "56", "7"}) {
    std::filesystem::remove(record);
    const ProcessResult result =
        run_script(render_script(plan), record, {{"SLURM_ARRAY_TASK_ID", id}});
    EXPECT_EQ(result.exit_code, 2) << id;
    EXPECT_NE(result.err.find("task id " + id + " is not the first frame of a chunk"),
              std::string::npos)
        << result.err;
    EXPECT_FALSE(fs::exists(record)) << "xanim ran for task id " << id;
  }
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
  const FarmPlan plan = f.plan();
  auto state = write_farm_files(plan);
  ASSERT_TRUE(state) << state.error().message;
  EXPECT_TRUE(state->submissions.empty());
  EXPECT_EQ(test::read_file(plan.render_script_path()), render_script(plan));
  EXPECT_EQ(test::read_file(plan.assemble_script_path()), assemble_script(plan));
  EXPECT_TRUE(fs::is_directory(plan.logs_dir()));
  const fs::perms p = fs::status(plan.render_script_path()).permissions();
  EXPECT_NE(p & fs::perms::owner_exec, fs::perms::none);

  state->submissions.push_back({"12", {0, 8, 16, 24, 32, 40}, "13", "2026-12-17T16:05:11Z"});
  ASSERT_TRUE(save_manifest(*state));
  auto loaded = load_farm(plan.out_dir);
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->submissions, state->submissions);
  EXPECT_EQ(loaded->plan.request.render_args, plan.request.render_args);
  EXPECT_EQ(loaded->plan.request.out, plan.request.out);
  EXPECT_EQ(loaded->plan.chunks, plan.chunks);
  const auto json = nlohmann::json::parse(test::read_file(plan.manifest_path()));
  EXPECT_EQ(json["format"], "xanim-farm");
  EXPECT_EQ(json["version"], 1);
  EXPECT_EQ(json["request"]["chunk_size"], 8);

  // The same request again keeps the record; another one is refused.
  auto again = write_farm_files(plan);
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_EQ(again->submissions, state->submissions);
  FarmRequest other = f.request();
  other.chunk_size = 4;
  auto refused = write_farm_files(f.plan(other));
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().where.file, plan.manifest_path().string());
  EXPECT_NE(refused.error().message.find("holds another farm job"), std::string::npos);
  EXPECT_EQ(load_farm(plan.out_dir)->submissions, state->submissions);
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
                ": cannot read the farm job record (was the shot submitted with xanim farm?)");
  EXPECT_EQ(message("{"), name + ": not valid JSON");
  EXPECT_EQ(message("{\"format\": \"other\"}"),
            name + ": not an xanim farm record (format must be \"xanim-farm\")");
  EXPECT_EQ(message("{\"format\": \"xanim-farm\", \"version\": 2}"),
            name + ": version 2 is not supported (this xanim reads version 1)");
  EXPECT_EQ(message("{\"format\": \"xanim-farm\", \"version\": 1}"), name + ": request is missing");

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
  EXPECT_EQ(with([](nlohmann::json& j) { j["request"]["frames"]["last"] = "x"; }),
            name + ": request.frames.last has the wrong type");
  EXPECT_EQ(with([](nlohmann::json& j) { j["request"]["chunk_size"] = 0; }),
            name + ": request: chunk size 0: must be at least 1 frame");
  EXPECT_EQ(
      with([](nlohmann::json& j) {
        j["submissions"] = {
            {{"render_job", "1"}, {"chunks", {0, 3}}, {"assemble_job", ""}, {"submitted_utc", ""}}};
      }),
      name + ": submissions[0].chunks: 3 is not the first frame of a chunk");
  EXPECT_EQ(with([](nlohmann::json& j) {
              j["submissions"] = {{{"render_job", "1"}}};
            }),
            name + ": submissions[0].chunks is missing");
}

}  // namespace
}  // namespace xanim::farm
