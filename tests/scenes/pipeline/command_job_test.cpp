// SPDX-License-Identifier: MIT
// A verb's request as a job (scenes/pipeline/command_job.h), without a process: which input is
// a scene file, where the frames go when nothing says, the page and --pixel rules, what an
// assembly takes, the kinds of its errors, the chunks' frame range, and what a finished job
// writes after its frames (timeline.json, the contact sheet, the behaviour page). Frames are
// 8x8 at 1 sample.
#include "scenes/pipeline/command_job.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "pipeline_test_util.h"

namespace xanim::scenes::pipeline {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::XFile;
using test::XFrame;

// A box under a root; Slide moves it along +X over 30 ticks (1 s at 30/s).
using test::sliding_box;

// m.x in `dir`; the request renders frames 0-1 at 8x8, 1 spp, into dir/f/m.####.exr.
CommandRequest tiny_request(const TempDir& dir) {
  test::write(dir.path() / "m.x", sliding_box());
  CommandRequest r;
  r.input = dir / "m.x";
  r.flags.width = 8;
  r.flags.height = 8;
  r.flags.spp = 1;
  r.flags.frames = playback::FrameRange{0, 1};
  r.flags.out = dir / "f/m.####.exr";
  return r;
}

TEST(CommandJob, ANameEndingInJsonIsASceneFileAnythingElseAModel) {
  EXPECT_TRUE(file::is_scene_file_name("shots/a.json"));
  EXPECT_TRUE(file::is_scene_file_name(".json"));
  EXPECT_FALSE(file::is_scene_file_name("a.x"));
  EXPECT_FALSE(file::is_scene_file_name("a.JSON"));  // as typed: a model's name
  EXPECT_FALSE(file::is_scene_file_name("json"));

  TempDir dir;
  CommandRequest model = tiny_request(dir);
  auto from_model = resolve_command_job(model);
  ASSERT_TRUE(from_model) << to_string(from_model.error());
  EXPECT_EQ(from_model->scene, nullptr);
  ASSERT_NE(from_model->model_hook, nullptr);
  EXPECT_EQ(from_model->hook, from_model->model_hook.get());
  EXPECT_EQ(from_model->job.hook, from_model->model_hook.get());
  EXPECT_EQ(from_model->job.model, dir.path() / "m.x");

  dir.write("s.json", R"({"model": "m.x", "timeline": {"fps": 12}})");
  CommandRequest scene = tiny_request(dir);
  scene.input = dir / "s.json";
  auto from_scene = resolve_command_job(scene);
  ASSERT_TRUE(from_scene) << to_string(from_scene.error());
  ASSERT_NE(from_scene->scene, nullptr);
  EXPECT_EQ(from_scene->model_hook, nullptr);
  EXPECT_EQ(from_scene->hook, &from_scene->scene->timeline_hook());
  EXPECT_EQ(from_scene->job.timeline.fps, 12.0);
  EXPECT_EQ(from_scene->job.settings.width, 8);  // the flags meet the scene
}

TEST(CommandJob, WithoutAPatternTheFramesGoToOutOrThePagesFolderNamedAfterTheInput) {
  TempDir dir;
  CommandRequest r = tiny_request(dir);
  r.flags.out.reset();
  auto plain = resolve_command_job(r);
  ASSERT_TRUE(plain) << to_string(plain.error());
  EXPECT_EQ(plain->job.output.pattern, "out/m.####.exr");

  r.page = dir / "pg";
  r.frames_in_page = true;  // `xanim page`
  auto page = resolve_command_job(r);
  ASSERT_TRUE(page) << to_string(page.error());
  EXPECT_EQ(page->job.output.pattern, (dir.path() / "pg" / "frames" / "m.####.exr").string());

  // A scene file's "render.out" is a pattern too: the page's default does not replace it.
  dir.write("s.json", R"({"model": "m.x", "render": {"out": "mine/s.####.exr"}})");
  r.input = dir / "s.json";
  auto scene = resolve_command_job(r);
  ASSERT_TRUE(scene) << to_string(scene.error());
  EXPECT_EQ(scene->job.output.pattern, (dir.path() / "mine" / "s.####.exr").string());
}

TEST(CommandJob, APageImpliesPngsAndCannotBeMadeByAPixelTrace) {
  TempDir dir;
  CommandRequest r = tiny_request(dir);
  r.page = dir / "pg";
  auto page = resolve_command_job(r);
  ASSERT_TRUE(page) << to_string(page.error());
  EXPECT_TRUE(page->job.output.png);
  EXPECT_EQ(page->job.output.page_dir, r.page);
  ASSERT_NE(page->page_scene, nullptr);  // prepared before the first frame

  r.trace_pixel = true;
  auto traced = resolve_command_job(r);
  ASSERT_FALSE(traced);
  EXPECT_EQ(traced.error().kind, ErrorKind::usage);
  EXPECT_EQ(to_string(traced.error()), "--pixel writes nothing, so it cannot make a page");
}

TEST(CommandJob, AnAssemblyTakesOnlyWholeFramesOfThisJob) {
  TempDir dir;
  CommandRequest r = tiny_request(dir);
  auto render = resolve_command_job(r);
  ASSERT_TRUE(render);
  EXPECT_FALSE(render->job.output.existing_only);
  r.assemble_only = true;
  auto assembly = resolve_command_job(r);
  ASSERT_TRUE(assembly);
  EXPECT_TRUE(assembly->job.output.existing_only);
  EXPECT_TRUE(assembly->job.output.existing_must_match);
}

TEST(CommandJob, ErrorsCarryTheirKind) {
  TempDir dir;
  // The job's values: a usage error (validate's).
  CommandRequest bad_out = tiny_request(dir);
  bad_out.flags.out = dir / "x.png";
  auto out = resolve_command_job(bad_out);
  ASSERT_FALSE(out);
  EXPECT_EQ(out.error().kind, ErrorKind::usage);
  EXPECT_NE(out.error().message.find("must end in .exr"), std::string::npos) << out.error().message;

  // A flag the scene refuses: a usage error at the scene's field.
  dir.write("tracks.json", R"({"model": "m.x",
  "tracks": [{"track": 0, "set": "Slide"}]})");
  CommandRequest refused = tiny_request(dir);
  refused.input = dir / "tracks.json";
  refused.flags.set = "Slide";
  auto set = resolve_command_job(refused);
  ASSERT_FALSE(set);
  EXPECT_EQ(set.error().kind, ErrorKind::usage);

  // A scene file that cannot be read: an input error naming it.
  CommandRequest missing = tiny_request(dir);
  missing.input = dir / "nope.json";
  auto unread = resolve_command_job(missing);
  ASSERT_FALSE(unread);
  EXPECT_EQ(unread.error().kind, ErrorKind::input);
  EXPECT_NE(to_string(unread.error()).find("nope.json"), std::string::npos);
}

TEST(CommandJob, APagesSetAndOutputsAreCheckedBeforeTheFirstFrame) {
  TempDir dir;
  CommandRequest r = tiny_request(dir);
  r.page = dir / "pg";
  r.page_outputs = {"Box", "Nope"};
  auto outputs = resolve_command_job(r);
  ASSERT_FALSE(outputs);
  EXPECT_EQ(outputs.error().kind, ErrorKind::usage);
  EXPECT_EQ(to_string(outputs.error()),
            "--outputs Nope: " + (dir / "m.x") + " has no output of that name (it has: Root, Box)");
  EXPECT_FALSE(fs::exists(dir.path() / "f"));  // nothing rendered

  r.page_outputs = {"Box"};
  r.flags.set = "Nope";  // a set the model lacks: the model does not fit
  auto set = resolve_command_job(r);
  ASSERT_FALSE(set);
  EXPECT_EQ(set.error().kind, ErrorKind::input);
  EXPECT_NE(set.error().message.find("Slide"), std::string::npos) << set.error().message;
}

TEST(CommandJob, ChunksCoverARangeNotAFrameList) {
  TempDir dir;
  CommandRequest r = tiny_request(dir);
  r.flags.frames.reset();  // the shot: one period of Slide, 30 frames at 30 fps
  auto whole = resolve_command_job(r);
  ASSERT_TRUE(whole);
  auto shot = plan_frame_range(whole->job);
  ASSERT_TRUE(shot) << to_string(shot.error());
  EXPECT_EQ(shot->frames.first, 0);
  EXPECT_EQ(shot->frames.last, 29);

  r.flags.frames = playback::FrameRange{1, 5};
  r.flags.frame_list = std::vector<long>{1, 5};
  auto listed = resolve_command_job(r);
  ASSERT_TRUE(listed);
  auto refused = plan_frame_range(listed->job);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().kind, ErrorKind::usage);
  EXPECT_EQ(refused.error().message,
            "chunks cover a range of frames: give --frames A-B, not a frame list");
}

TEST(CommandJob, AFinishedJobWritesItsTimelineContactSheetAndPage) {
  TempDir dir;
  CommandRequest r = tiny_request(dir);
  r.contact_sheet = dir / "sheet.png";
  r.sheet.tiles = 2;
  r.page = dir / "pg";
  auto command = resolve_command_job(r);
  ASSERT_TRUE(command) << to_string(command.error());
  auto summary = run_render_job(command->job);
  ASSERT_TRUE(summary) << to_string(summary.error());
  auto files = finish_command_job(*command, *summary);
  ASSERT_TRUE(files) << to_string(files.error());
  EXPECT_EQ(files->timeline, dir.path() / "f" / "timeline.json");
  EXPECT_TRUE(fs::is_regular_file(files->timeline));
  EXPECT_EQ(files->contact_sheet, r.contact_sheet);
  EXPECT_TRUE(fs::is_regular_file(r.contact_sheet));
  ASSERT_TRUE(files->page);
  EXPECT_EQ(files->page->index_html, dir.path() / "pg" / "index.html");
  EXPECT_EQ(files->page->frames, 2u);
  EXPECT_EQ(files->page->images, 2u);  // the PNGs beside the EXRs
}

TEST(CommandJob, ACheckKeepsNoTimelineBesideItsFramesAndWhatCannotBeWrittenIsNamed) {
  TempDir dir;
  CommandRequest r = tiny_request(dir);
  r.page = dir / "pg";
  auto command = resolve_command_job(r);
  ASSERT_TRUE(command) << to_string(command.error());
  auto summary = run_render_job(command->job);
  ASSERT_TRUE(summary) << to_string(summary.error());
  // The page's folder became a file after the job checked it.
  fs::remove_all(dir.path() / "pg");
  dir.write("pg", "not a folder");
  auto files = finish_command_job(*command, *summary, /*timeline_file=*/false);
  ASSERT_FALSE(files);
  EXPECT_EQ(files.error().kind, ErrorKind::output);
  EXPECT_EQ(files.error().where.file, r.page);
  EXPECT_EQ(to_string(files.error()),
            r.page + ": page: cannot create the page's folder: Not a directory");
  EXPECT_FALSE(fs::exists(dir.path() / "f" / "timeline.json"));
}

}  // namespace
}  // namespace xanim::scenes::pipeline
