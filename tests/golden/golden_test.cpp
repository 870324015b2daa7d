// SPDX-License-Identifier: MIT
//
// Golden-image tests of the bundled scenes (tests/golden/README.md). Each case renders its
// frames in a child process (this executable with --render-case), so a crash is reported as
// CRASH for that case and the other cases still run; the parent then, per frame:
//   1. checks the EXR is there (else NO OUTPUT, or CRASH when the child died of a signal);
//   2. VERIFY: the centroid of every checked object's id-AOV mask lies within 1 px of the
//      projection (through the EXR's own worldToNDC) of the position predicted by hand in
//      golden_cases.cpp; and the EXR's camera is the scene file's camera;
//   3. compares RGBA with the committed reference (tests/golden/ref/<case>/) with OIIO's
//      default thresholds (FAILED), or writes the reference under XANIM_UPDATE_GOLDEN=1
//      (UPDATED, which fails so nobody forgets to review and commit it).
// Every run writes tests/golden/report.html with PNGs in tests/golden/out/ (git-ignored).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "anim/xfile/loader.h"
#include "render/camera.h"
#include "render/image_compare.h"
#include "scenes/check/report.h"
#include "scenes/file/scene_file.h"
#include "scenes/pipeline/scene_render.h"
#include "tests/golden/golden_cases.h"
#include "tests/golden/golden_image.h"
#include "tests/support/corpus.h"

extern char** environ;

namespace fs = std::filesystem;

namespace xanim::golden {
namespace {

using scenes::check::label;
using scenes::check::Outcome;
using scenes::check::ReportRow;

const fs::path kSource = XANIM_SOURCE_DIR;
const fs::path kGolden = kSource / "tests" / "golden";
const auto kStart = std::chrono::steady_clock::now();
std::string g_self;  // this executable, for the child processes
std::vector<ReportRow> g_rows;

fs::path scene_file(const GoldenCase& c) {
  return kSource / "scenes" / "bundled" / c.scene / "scene.json";
}
fs::path out_dir(const std::string& name) {
  return kGolden / "out" / name;
}
std::string frame_stem(const std::string& name, long frame) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%s.%04ld", name.c_str(), frame);
  return buf;
}
fs::path ref_path(const std::string& name, long frame) {
  return kGolden / "ref" / name / (frame_stem(name, frame) + ".exr");
}
bool update_mode() {
  const char* v = std::getenv("XANIM_UPDATE_GOLDEN");
  return v && std::strcmp(v, "1") == 0;
}
const GoldenCase* find_case(const std::string& name) {
  static const std::vector<GoldenCase> kCases = golden_cases();
  for (const GoldenCase& c : kCases)
    if (c.name == name) return &c;
  return nullptr;
}

// Renders one frame of a case's scene at the golden size (one job per frame: the job renders a
// contiguous range, and frames before it are only advanced, so frame k is the same picture as
// in a full render of the scene).
Expected<void> render_frame(
    const GoldenCase& c, long frame, const fs::path& dir, const std::string& stem_name, int threads,
    render::sampling::Sampler sampler = render::RenderSettings{}.sampler) {
  auto spec = scenes::file::load_scene_file(scene_file(c));
  if (!spec) return unexpected(spec.error());
  auto sr = scenes::pipeline::SceneRender::create(std::move(*spec));
  if (!sr) return unexpected(sr.error());
  scenes::pipeline::RenderJob& job = (*sr)->job();
  job.frames = scenes::playback::FrameRange{frame, frame};
  job.settings.width = kWidth;
  job.settings.height = kHeight;
  job.settings.spp = kSpp;
  job.settings.threads = threads;
  job.settings.sampler = sampler;
  job.settings.aov_depth = job.settings.aov_normal = job.settings.aov_id = true;
  job.shutter.fraction = c.shutter;
  job.shutter.motion_steps = c.motion_steps;
  job.shutter.camera_blur = c.camera_blur;
  job.output.png = false;
  job.output.previews.clear();
  job.output.skip_existing = false;
  job.output.pattern = (dir / (stem_name + ".####.exr")).string();
  auto done = scenes::pipeline::run_render_job(job);
  if (!done) return unexpected(done.error());
  return ok();
}

// The child: renders every frame of the case into `dir`; exit code 0 or 1 (message on stderr).
int render_case_child(const std::string& name, const std::string& dir) {
  const GoldenCase* c = find_case(name);
  if (!c) {
    std::cerr << "no golden case named " << name << "\n";
    return 1;
  }
  for (const FrameCheck& f : c->frames) {
    if (auto rendered = render_frame(*c, f.frame, dir, c->name, 0); !rendered) {
      std::cerr << name << " frame " << f.frame << ": " << rendered.error().message << "\n";
      return 1;
    }
  }
  return 0;
}

struct ChildResult {
  bool spawned = false;
  bool signalled = false;
  int code = 0;  // exit code, or the signal
  std::string log;
};

ChildResult run_child(const std::string& name, const fs::path& dir) {
  ChildResult r;
  const std::string log_path = (dir / "render.log").string();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  std::string a0 = g_self, a1 = "--render-case", a2 = name, a3 = dir.string();
  char* argv[] = {a0.data(), a1.data(), a2.data(), a3.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, g_self.c_str(), &fa, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    r.log = std::string("posix_spawn failed: ") + std::strerror(rc);
    return r;
  }
  r.spawned = true;
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) {
    r.signalled = true;
    r.code = WTERMSIG(status);
  } else {
    r.code = WEXITSTATUS(status);
  }
  std::ifstream in(log_path);
  std::stringstream ss;
  ss << in.rdbuf();
  r.log = ss.str();
  return r;
}

std::string fmt_vec(glm::dvec2 v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "(%.2f, %.2f)", v.x, v.y);
  return buf;
}

std::string thresholds_text(const Thresholds& t) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "fail %.4g, fail-percent %.4g %%, hard-fail %.4g", t.fail,
                t.fail_percent, t.hard_fail);
  return buf;
}

// The case's thresholds in the shared comparison's terms (render/image_compare.h, idiff's).
render::CompareThresholds compare_thresholds(const Thresholds& t) {
  render::CompareThresholds c;
  c.fail = t.fail;
  c.fail_percent = t.fail_percent;
  c.hard_fail = t.hard_fail;
  return c;
}

const std::vector<std::string> kRgba{"R", "G", "B", "A"};

ReportRow make_row(const GoldenCase& c, const FrameCheck& f, Outcome o) {
  ReportRow row;
  row.case_name = c.name;
  row.frame = f.frame;
  row.time_s = f.time_s;
  row.outcome = o;
  return row;
}

void worsen(ReportRow& row, Outcome o) {
  if (static_cast<int>(o) < static_cast<int>(row.outcome)) row.outcome = o;
}

class GoldenTest : public testing::TestWithParam<GoldenCase> {};

}  // namespace

// gtest prints a failing case by its name, not its bytes (PrintTo is GoogleTest's hook name).
// NOLINTNEXTLINE(readability-identifier-naming)
void PrintTo(const GoldenCase& c, std::ostream* os) {
  *os << c.name;
}

namespace {

TEST_P(GoldenTest, FramesMatchPredictionsAndReferences) {
  const GoldenCase& c = GetParam();
  auto spec = scenes::file::load_scene_file(scene_file(c));
  ASSERT_TRUE(spec.has_value()) << spec.error().message;
  if (c.optional_model) {
    // The model is the shared corpus's (outside the repository): without the corpus the case
    // is skipped, with it the model must be there (tests/support/corpus.h).
    const test_support::CorpusCheck corpus = test_support::check_corpus({spec->model});
    if (!corpus.failure.empty()) FAIL() << c.name << ": " << corpus.failure;
    if (corpus.skip) {
      for (const FrameCheck& f : c.frames) {
        ReportRow row = make_row(c, f, Outcome::skipped);
        row.notes.push_back("model not found: " + spec->model.string());
        g_rows.push_back(row);
      }
      GTEST_SKIP() << corpus.skip_reason;
    }
  }

  const fs::path dir = out_dir(c.name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  const ChildResult child = run_child(c.name, dir);
  if (!child.log.empty()) std::cout << child.log;

  // Frame ids: the id AOV holds the index of the hierarchy frame a mesh hangs from.
  std::optional<anim::xfile::Model> model;
  if (!c.smoke) {
    auto m = anim::xfile::load_file(spec->model);
    ASSERT_TRUE(m.has_value()) << m.error().message;
    model = std::move(*m);
  }

  for (const FrameCheck& f : c.frames) {
    ReportRow row = make_row(c, f, Outcome::ok);
    row.thresholds = thresholds_text(c.thresholds);
    const std::string stem = frame_stem(c.name, f.frame);
    const fs::path exr = dir / (stem + ".exr");
    ExrFrame fresh;
    if (!fs::exists(exr)) {
      worsen(row, child.signalled ? Outcome::crash : Outcome::no_output);
      std::string why = child.signalled
                            ? "the render process died of signal " + std::to_string(child.code)
                            : "no EXR written (exit code " + std::to_string(child.code) + ")";
      row.notes.push_back(why);
      if (!child.log.empty()) row.notes.push_back(child.log);
      ADD_FAILURE() << c.name << " frame " << f.frame << ": " << label(row.outcome) << ": " << why
                    << "\n"
                    << child.log;
      g_rows.push_back(row);
      continue;
    }
    if (auto read = read_exr(exr.string(), fresh); !read) {
      worsen(row, Outcome::no_output);
      row.notes.push_back(read.error().message);
      ADD_FAILURE() << read.error().message;
      g_rows.push_back(row);
      continue;
    }
    auto fresh_rgba = render::read_channels(exr.string(), kRgba);
    if (!fresh_rgba) {
      worsen(row, Outcome::unreadable);
      row.notes.push_back(fresh_rgba.error().message);
      ADD_FAILURE() << fresh_rgba.error().message;
      g_rows.push_back(row);
      continue;
    }
    row.new_png = "out/" + c.name + "/" + stem + ".new.png";
    if (auto w = render::write_display_png((kGolden / row.new_png).string(), *fresh_rgba); !w) {
      ADD_FAILURE() << w.error().message;
    }
    if (fresh.width != kWidth || fresh.height != kHeight) {
      worsen(row, Outcome::verify);
      row.notes.push_back("size " + std::to_string(fresh.width) + "x" +
                          std::to_string(fresh.height));
      ADD_FAILURE() << c.name << " frame " << f.frame << ": wrong size";
    }

    if (c.smoke) {
      const double cov = coverage(fresh);
      char buf[96];
      std::snprintf(buf, sizeof buf, "coverage %.3f (at least %.3f)", cov, c.min_coverage);
      row.notes.push_back(buf);
      if (cov < c.min_coverage) {
        worsen(row, Outcome::verify);
        ADD_FAILURE() << c.name << " frame " << f.frame << ": " << buf;
      }
      g_rows.push_back(row);
      continue;
    }

    // VERIFY: the frame's camera is the scene's (so projecting with the EXR's matrix is
    // projecting with what the scene file says), and every object sits where predicted.
    if (!fresh.ndc_from_world || fresh.id.empty()) {
      worsen(row, Outcome::verify);
      row.notes.push_back("the EXR has no worldToNDC or no id channel");
      ADD_FAILURE() << c.name << " frame " << f.frame << ": no worldToNDC or id channel";
    } else {
      if (spec->camera.from && spec->camera.to) {
        render::Camera cam;
        cam.from = glm::vec3(*spec->camera.from);
        cam.to = glm::vec3(*spec->camera.to);
        if (spec->camera.up) cam.up = glm::vec3(*spec->camera.up);
        if (spec->camera.fov_deg) cam.vertical_fov_deg = static_cast<float>(*spec->camera.fov_deg);
        for (const ObjectCheck& o : f.objects) {
          const auto expect = render::project_to_pixel(cam, kWidth, kHeight, glm::vec3(o.world));
          const glm::dvec2 got = project(*fresh.ndc_from_world, kWidth, kHeight, o.world);
          if (!expect || glm::length(glm::dvec2(*expect) - got) > 1e-2) {
            worsen(row, Outcome::verify);
            row.notes.push_back("the EXR's worldToNDC is not the scene file's camera");
            ADD_FAILURE() << c.name << " frame " << f.frame
                          << ": worldToNDC differs from the scene file's camera";
            break;
          }
        }
      }
      for (const ObjectCheck& o : f.objects) {
        const std::size_t id = model->hierarchy.find(o.frame_name);
        if (id == anim::kNoFrame) {
          worsen(row, Outcome::verify);
          row.notes.push_back("no frame named " + o.frame_name);
          ADD_FAILURE() << c.name << ": the model has no frame " << o.frame_name;
          continue;
        }
        const Mask mask = id_mask(fresh, static_cast<uint32_t>(id));
        const glm::dvec2 predicted = project(*fresh.ndc_from_world, kWidth, kHeight, o.world);
        const double err = mask.pixels ? glm::length(mask.centroid - predicted) : 1e9;
        char buf[256];
        std::snprintf(
            buf, sizeof buf, "%s: %ld px, centroid %s, predicted %s (%.1f, %.1f, %.1f): %.3f px",
            o.frame_name.c_str(), mask.pixels, fmt_vec(mask.centroid).c_str(),
            fmt_vec(predicted).c_str(), o.world.x, o.world.y, o.world.z, mask.pixels ? err : -1.0);
        std::string note = buf;
        note.append(" [").append(o.why).append("]");
        row.notes.push_back(note);
        std::cout << c.name << " frame " << f.frame << " " << note << "\n";
        // At least a few pixels, so a vanished object or a stray pixel cannot pass.
        if (mask.pixels < 5 || err > kCentroidTolerancePx) {
          worsen(row, Outcome::verify);
          ADD_FAILURE() << c.name << " frame " << f.frame << ": " << note;
        }
      }
    }

    // The reference.
    const fs::path ref = ref_path(c.name, f.frame);
    if (update_mode()) {
      fs::create_directories(ref.parent_path());
      fs::copy_file(exr, ref, fs::copy_options::overwrite_existing);
      worsen(row, Outcome::updated);
      row.notes.push_back("reference written: " + ref.string());
      ADD_FAILURE() << "XANIM_UPDATE_GOLDEN=1: wrote " << ref
                    << "; review report.html and commit the references in a commit of their own";
    }
    if (!fs::exists(ref)) {
      worsen(row, Outcome::no_reference);
      row.notes.push_back("no reference " + ref.string());
      ADD_FAILURE() << c.name << " frame " << f.frame << ": no reference " << ref
                    << " (run with XANIM_UPDATE_GOLDEN=1 to write it)";
    } else if (auto reference = render::read_channels(ref.string(), kRgba); !reference) {
      worsen(row, Outcome::unreadable);
      row.notes.push_back(reference.error().message);
      ADD_FAILURE() << reference.error().message;
    } else if (auto comparable =
                   render::check_comparable(*fresh_rgba, exr.string(), *reference, ref.string());
               !comparable) {
      worsen(row, Outcome::mismatch);
      row.notes.push_back(comparable.error().message);
      ADD_FAILURE() << c.name << " frame " << f.frame << ": " << comparable.error().message;
    } else {
      row.ref_png = "out/" + c.name + "/" + stem + ".ref.png";
      row.diff_png = "out/" + c.name + "/" + stem + ".diff.png";
      if (auto w = render::write_display_png((kGolden / row.ref_png).string(), *reference); !w) {
        ADD_FAILURE() << w.error().message;
      }
      if (auto d =
              render::write_diff_png((kGolden / row.diff_png).string(), *fresh_rgba, *reference);
          !d) {
        ADD_FAILURE() << d.error().message;
      }
      const render::CompareResult cmp =
          render::compare_images(*fresh_rgba, *reference, compare_thresholds(c.thresholds));
      row.compared = true;
      row.max_error = cmp.max_error;
      row.max_x = cmp.max_x;
      row.max_y = cmp.max_y;
      row.max_channel = kRgba[cmp.max_channel];
      row.failed_percent = cmp.failed_percent;
      row.nonfinite_mismatches = cmp.nonfinite_mismatches;
      if (cmp.verdict == render::CompareVerdict::fail) {
        worsen(row, Outcome::failed);
        ADD_FAILURE() << c.name << " frame " << f.frame << ": differs from " << ref
                      << ": max error " << cmp.max_error << " at (" << cmp.max_x << ", "
                      << cmp.max_y << "), " << cmp.failed_percent << " % of pixels over "
                      << c.thresholds.fail << " (" << thresholds_text(c.thresholds) << ")";
      }
    }
    g_rows.push_back(row);
  }
}

INSTANTIATE_TEST_SUITE_P(Bundled, GoldenTest, testing::ValuesIn(golden_cases()),
                         [](const testing::TestParamInfo<GoldenCase>& param_info) {
                           return param_info.param.name;
                         });

// Renders are a pure function of (scene, settings, frame, pixel, sample): one thread and two
// give the same bits, which is what keeps the references stable.
TEST(GoldenDeterminism, ThreadCountDoesNotChangeTheImage) {
  const GoldenCase* c = find_case("callbacks");
  ASSERT_NE(c, nullptr);
  const fs::path dir = out_dir("determinism");
  fs::remove_all(dir);
  fs::create_directories(dir);
  const long frame = c->frames.front().frame;
  for (int threads : {1, 2}) {
    auto rendered = render_frame(*c, frame, dir, "threads" + std::to_string(threads), threads);
    ASSERT_TRUE(rendered) << rendered.error().message;
  }
  ExrFrame one, two;
  auto read1 = read_exr((dir / (frame_stem("threads1", frame) + ".exr")).string(), one);
  auto read2 = read_exr((dir / (frame_stem("threads2", frame) + ".exr")).string(), two);
  ASSERT_TRUE(read1) << read1.error().message;
  ASSERT_TRUE(read2) << read2.error().message;
  EXPECT_EQ(one.rgba, two.rgba);
  EXPECT_EQ(one.id, two.id);
}

// --sampler stratified renders the images of xanim before the Sobol sampler bit for bit: two
// golden frames as main's golden test rendered them then, frozen in tests/golden/pre-sobol/ (the
// update switch never writes there), one of them motion-blurred so that the ray-time dimension
// is covered too.
TEST(GoldenStratified, RendersTheFramesMadeBeforeSobolBitForBit) {
  const fs::path dir = out_dir("pre-sobol");
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const auto& [name, frame] : {std::pair<std::string, long>{"callbacks", 39},
                                    std::pair<std::string, long>{"spaceport_blur", 360}}) {
    const GoldenCase* c = find_case(name);
    ASSERT_NE(c, nullptr) << name;
    auto rendered = render_frame(*c, frame, dir, name, 0, render::sampling::Sampler::stratified);
    ASSERT_TRUE(rendered) << rendered.error().message;
    ExrFrame fresh, frozen;
    auto read_fresh = read_exr((dir / (frame_stem(name, frame) + ".exr")).string(), fresh);
    auto read_frozen =
        read_exr((kGolden / "pre-sobol" / (frame_stem(name, frame) + ".exr")).string(), frozen);
    ASSERT_TRUE(read_fresh) << read_fresh.error().message;
    ASSERT_TRUE(read_frozen) << read_frozen.error().message;
    EXPECT_TRUE(fresh.rgba == frozen.rgba) << name << " " << frame;
    EXPECT_EQ(fresh.id, frozen.id) << name << " " << frame;
  }
}

class ReportEnvironment : public testing::Environment {
 public:
  void TearDown() override {
    const double s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - kStart).count();
    const std::string path = (kGolden / "report.html").string();
    scenes::check::ReportText text;
    text.title = "xanim golden images";
    text.update_command = "XANIM_UPDATE_GOLDEN=1 ctest --test-dir <build> -L golden";
    if (update_mode()) text.updated_refs = (kGolden / "ref").string();
    text.compared =
        "RGBA compared (render/image_compare.h, idiff's semantics); the id AOV checked against "
        "hand-computed positions.";
    const std::string err = scenes::check::write_report(path, g_rows, s, text);
    if (!err.empty()) {
      std::cerr << err << "\n";
    } else {
      std::cout << "golden report: " << path << "\n";
    }
  }
};

}  // namespace
}  // namespace xanim::golden

int main(int argc, char** argv) {
  xanim::golden::g_self = fs::canonical("/proc/self/exe").string();
  if (argc == 4 && std::strcmp(argv[1], "--render-case") == 0) {
    return xanim::golden::render_case_child(argv[2], argv[3]);
  }
  testing::InitGoogleTest(&argc, argv);
  testing::AddGlobalTestEnvironment(new xanim::golden::ReportEnvironment);
  return RUN_ALL_TESTS();
}
