// SPDX-License-Identifier: MIT
#include "scenes/farm/farm_job.h"

#include <cassert>
#include <ctime>
#include <fstream>
#include <sstream>
#include <system_error>

#include <unistd.h>
#include <nlohmann/json.hpp>

#include "render/output_file.h"
#include "scenes/farm/shell.h"
#include "scenes/pipeline/render_job.h"

namespace xanim::farm {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kFormat = "xanim-farm";
constexpr int kVersion = 1;

// Flags a chunk's render command must not carry: the farm sets them itself, or they make
// outputs of the whole shot, which only the assembly step can write.
struct OwnedFlag {
  const char* flag;
  const char* why;
};
constexpr OwnedFlag kOwnedFlags[] = {
    {"--frames", "the farm gives each task its chunk; set the shot's frames on the request"},
    {"--duration", "the farm gives each task its chunk; set the shot's frames on the request"},
    {"--threads", "each task uses --cpus-per-task threads"},
    {"--skip-existing", "every task resumes with --skip-existing already"},
    {"--out", "set the output pattern on the request"},
    {"--preview", "a preview of the whole shot is made by the assembly step"},
    {"--contact-sheet", "a contact sheet of the whole shot is made by the assembly step"},
    {"--pixel", "--pixel renders no frames"},
};

fs::path resolve(const fs::path& base, const fs::path& p) {
  return (p.is_absolute() ? p : base / p).lexically_normal();
}

// A Slurm job name from the pattern's file name: "frame.####.exr" -> "xanim-frame".
std::string default_job_name(const fs::path& pattern) {
  std::string stem = pattern.stem().string();  // "frame.####"
  std::string name = "xanim-";
  for (char c : stem) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '_' || c == '.';
    if (ok) name += c;
  }
  while (!name.empty() && (name.back() == '.' || name.back() == '-')) name.pop_back();
  if (name == "xanim") name = "xanim-render";
  return name.substr(0, 64);
}

Expected<void> check_directive_value(const std::string& what, const std::string& value) {
  if (auto quoted = sbatch_directive_quote(value); !quoted) {
    return unexpected(what + " " + quoted.error().message);
  }
  return ok();
}

std::string directive(const std::string& option, const std::string& value) {
  auto quoted = sbatch_directive_quote(value);
  assert(quoted && "plan_farm checked every directive value");
  return "#SBATCH " + option + "=" + *quoted + "\n";
}

// The `#SBATCH` lines both scripts share.
std::string common_directives(const FarmPlan& plan) {
  const FarmRequest& r = plan.request;
  std::string out;
  if (!r.partition.empty()) out += directive("--partition", r.partition);
  out += "#SBATCH --cpus-per-task=" + std::to_string(r.cpus_per_task) + "\n";
  out += directive("--chdir", r.working_dir.string());
  return out;
}

Json chunk_range_json(const FrameRange& frames) {
  return {{"first", frames.first}, {"last", frames.last}};
}

Json request_json(const FarmRequest& r) {
  Json j;
  j["xanim"] = r.xanim.string();
  j["input"] = r.input.string();
  j["render_args"] = r.render_args;
  j["out"] = r.out;
  j["frames"] = chunk_range_json(r.frames);
  j["chunk_size"] = r.chunk_size;
  j["partition"] = r.partition;
  j["cpus_per_task"] = r.cpus_per_task;
  j["max_running"] = r.max_running;
  j["job_name"] = r.job_name;
  j["assemble_args"] = r.assemble_args;
  j["working_dir"] = r.working_dir.string();
  return j;
}

Json state_json(const FarmState& state) {
  Json j;
  j["format"] = kFormat;
  j["version"] = kVersion;
  j["request"] = request_json(state.plan.request);
  Json list = Json::array();
  for (const Submission& s : state.submissions) {
    list.push_back({{"render_job", s.render_job},
                    {"chunks", s.chunk_firsts},
                    {"assemble_job", s.assemble_job},
                    {"submitted_utc", s.submitted_utc}});
  }
  j["submissions"] = std::move(list);
  return j;
}

// Reads field `key` of `object` as T; the error names the file and the field's path.
template <class T>
Expected<T> field(const Json& object, const std::string& key, const std::string& where,
                  const std::string& file) {
  const std::string name = where.empty() ? key : where + "." + key;
  if (!object.is_object() || !object.contains(key)) {
    return unexpected(Error(name + " is missing", FileLocation{file}));
  }
  try {
    return object.at(key).get<T>();
  } catch (const std::exception&) {
    return unexpected(Error(name + " has the wrong type", FileLocation{file}));
  }
}

Expected<FarmRequest> request_from_json(const Json& j, const std::string& file) {
  FarmRequest r;
  auto xanim = field<std::string>(j, "xanim", "request", file);
  auto input = field<std::string>(j, "input", "request", file);
  auto args = field<std::vector<std::string>>(j, "render_args", "request", file);
  auto out = field<std::string>(j, "out", "request", file);
  auto frames = field<Json>(j, "frames", "request", file);
  auto chunk = field<long>(j, "chunk_size", "request", file);
  auto partition = field<std::string>(j, "partition", "request", file);
  auto cpus = field<int>(j, "cpus_per_task", "request", file);
  auto max_running = field<long>(j, "max_running", "request", file);
  auto name = field<std::string>(j, "job_name", "request", file);
  auto assemble = field<std::vector<std::string>>(j, "assemble_args", "request", file);
  auto dir = field<std::string>(j, "working_dir", "request", file);
  for (const Error* e :
       {xanim ? nullptr : &xanim.error(), input ? nullptr : &input.error(),
        args ? nullptr : &args.error(), out ? nullptr : &out.error(),
        frames ? nullptr : &frames.error(), chunk ? nullptr : &chunk.error(),
        partition ? nullptr : &partition.error(), cpus ? nullptr : &cpus.error(),
        max_running ? nullptr : &max_running.error(), name ? nullptr : &name.error(),
        assemble ? nullptr : &assemble.error(), dir ? nullptr : &dir.error()}) {
    if (e) return unexpected(*e);
  }
  auto first = field<long>(*frames, "first", "request.frames", file);
  if (!first) return unexpected(first.error());
  auto last = field<long>(*frames, "last", "request.frames", file);
  if (!last) return unexpected(last.error());
  r.xanim = *xanim;
  r.input = *input;
  r.render_args = *args;
  r.out = *out;
  r.frames = {*first, *last};
  r.chunk_size = *chunk;
  r.partition = *partition;
  r.cpus_per_task = *cpus;
  r.max_running = *max_running;
  r.job_name = *name;
  r.assemble_args = *assemble;
  r.working_dir = *dir;
  return r;
}

}  // namespace

std::string FarmPlan::frame_path(long frame) const {
  auto pattern = scenes::OutputPattern::parse(request.out);
  assert(pattern && "plan_farm checked the pattern");
  return pattern->exr_path(frame);
}

namespace {

// check_files: whether xanim and the input must exist (not when reading back a record: the
// status of a shot does not depend on them).
Expected<FarmPlan> make_plan(FarmRequest r, bool check_files) {
  std::error_code ec;
  if (r.working_dir.empty()) {
    r.working_dir = fs::current_path(ec);
    if (ec) return unexpected("cannot determine the current folder: " + ec.message());
  }
  if (!r.working_dir.is_absolute()) {
    return unexpected("working folder " + r.working_dir.string() + " is not an absolute path");
  }
  r.working_dir = r.working_dir.lexically_normal();

  if (r.xanim.empty()) return unexpected("no xanim binary given");
  r.xanim = resolve(r.working_dir, r.xanim);
  if (check_files && (!fs::is_regular_file(r.xanim, ec) || ::access(r.xanim.c_str(), X_OK) != 0)) {
    return unexpected("xanim binary " + r.xanim.string() + " is not an executable file");
  }
  if (r.input.empty()) return unexpected("no scene or model file given");
  r.input = resolve(r.working_dir, r.input);
  if (check_files && !fs::is_regular_file(r.input, ec)) {
    return unexpected("input " + r.input.string() + " is not a file");
  }

  for (const std::string& arg : r.render_args) {
    for (const OwnedFlag& owned : kOwnedFlags) {
      const std::string flag = owned.flag;
      if (arg == flag || arg.rfind(flag + "=", 0) == 0) {
        return unexpected("render flag " + arg + " cannot be given to a farm job: " + owned.why);
      }
    }
  }

  if (r.out.empty()) return unexpected("no output pattern given");
  r.out = resolve(r.working_dir, r.out).string();
  auto pattern = scenes::OutputPattern::parse(r.out);
  if (!pattern) return unexpected(pattern.error());
  if (!pattern->has_placeholder() && r.frames.count() > 1) {
    return unexpected("output " + r.out + " has no frame number placeholder ('#' or '%04d')");
  }

  auto chunks = make_chunks(r.frames, r.chunk_size);
  if (!chunks) return unexpected(chunks.error());
  if (r.cpus_per_task < 1) {
    return unexpected("cpus per task " + std::to_string(r.cpus_per_task) + ": must be >= 1");
  }
  if (r.max_running < 0) {
    return unexpected("max running tasks " + std::to_string(r.max_running) +
                      ": must be >= 0 (0 = no cap)");
  }
  if (r.job_name.empty()) r.job_name = default_job_name(r.out);

  FarmPlan plan;
  plan.out_dir = fs::path(r.out).parent_path();
  plan.chunks = std::move(*chunks);
  plan.request = std::move(r);
  // Everything that goes on an #SBATCH line must survive sbatch's own quoting rules.
  const FarmRequest& q = plan.request;
  for (const auto& [what, value] : {std::pair<std::string, std::string>{"partition", q.partition},
                                    {"job name", q.job_name},
                                    {"working folder", q.working_dir.string()},
                                    {"log folder", plan.logs_dir().string()}}) {
    if (auto checked = check_directive_value(what, value); !checked) {
      return unexpected(checked.error());
    }
  }
  return plan;
}

}  // namespace

Expected<FarmPlan> plan_farm(FarmRequest request) {
  return make_plan(std::move(request), true);
}

std::vector<std::string> chunk_command(const FarmPlan& plan, const Chunk& chunk,
                                       const std::string& threads) {
  const FarmRequest& r = plan.request;
  std::vector<std::string> argv = {r.xanim.string(), "render", r.input.string()};
  argv.insert(argv.end(), r.render_args.begin(), r.render_args.end());
  // "A-B" even for a one-frame chunk ("7-7"), exactly as the script's "$first-$last".
  argv.insert(argv.end(), {"--out", r.out, "--frames",
                           std::to_string(chunk.first) + "-" + std::to_string(chunk.last),
                           "--threads", threads, "--skip-existing"});
  return argv;
}

std::string render_script(const FarmPlan& plan) {
  const FarmRequest& r = plan.request;
  const std::string first = std::to_string(r.frames.first);
  const std::string last = std::to_string(r.frames.last);
  const std::string size = std::to_string(r.chunk_size);
  std::vector<std::string> head = {r.xanim.string(), "render", r.input.string()};
  head.insert(head.end(), r.render_args.begin(), r.render_args.end());
  head.insert(head.end(), {"--out", r.out});

  std::string s = "#!/bin/bash\n";
  s += "# xanim farm: frames " + first + "-" + last + " of " + r.input.string() + " in " +
       std::to_string(plan.chunks.size()) + " chunks of " + size +
       " frames, one Slurm array task\n";
  s += "# per chunk; a task's id (SLURM_ARRAY_TASK_ID) is the first frame of its chunk.\n";
  s += "# Render some chunks again: sbatch --array=<first frames> " +
       shell_quote(plan.render_script_path().string()) + "\n";
  s += directive("--job-name", r.job_name);
  s += "#SBATCH --array=" + slurm_array_spec(plan.chunks, r.chunk_size, r.max_running) + "\n";
  s += common_directives(plan);
  s += directive("--output", slurm_filename_escape(plan.logs_dir().string()) + "/render-%A_%a.log");
  s += "set -eu\n";
  s +=
      "first=${SLURM_ARRAY_TASK_ID:?'not an array task: submit this script with sbatch --array'}\n";
  // A hand-made resubmission with a wrong id would render frames that overlap two chunks.
  s += "if ((first < " + first + " || first > " + last + " || (first - " + first + ") % " + size +
       " != 0)); then\n";
  s += "  echo \"xanim farm: task id $first is not the first frame of a chunk of frames " + first +
       "-" + last + " in chunks of " + size + "\" >&2\n";
  s += "  exit 2\n";
  s += "fi\n";
  s += "last=$((first + " + size + " - 1))\n";
  s += "if ((last > " + last + ")); then last=" + last + "; fi\n";
  // exec: the task's process is xanim itself, so Slurm's signals (scancel, time limit) reach
  // the renderer, which stops between frames and keeps the finished ones.
  s += "exec " + shell_join(head) +
       " --frames \"$first-$last\" --threads \"${SLURM_CPUS_PER_TASK:-1}\" --skip-existing\n";
  return s;
}

std::string assemble_script(const FarmPlan& plan) {
  const FarmRequest& r = plan.request;
  std::vector<std::string> command = {r.xanim.string(), "assemble", plan.out_dir.string()};
  command.insert(command.end(), r.assemble_args.begin(), r.assemble_args.end());
  std::string s = "#!/bin/bash\n";
  s += "# xanim farm: after every chunk of frames " + std::to_string(r.frames.first) + "-" +
       std::to_string(r.frames.last) +
       " has rendered (submitted with --dependency=afterok on the\n";
  s += "# render tasks), checks that each frame is a complete EXR and builds the shot's outputs.\n";
  s += directive("--job-name", r.job_name + "-assemble");
  s += common_directives(plan);
  s += directive("--output", slurm_filename_escape(plan.logs_dir().string()) + "/assemble-%j.log");
  s += "set -eu\n";
  s += "exec " + shell_join(command) + "\n";
  return s;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  ::gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

Expected<void> save_manifest(const FarmState& state) {
  return render::write_text_file(state.plan.manifest_path().string(),
                                 state_json(state).dump(2) + "\n",
                                 fs::perms::owner_read | fs::perms::owner_write |
                                     fs::perms::group_read | fs::perms::others_read);
}

Expected<FarmState> load_farm(const fs::path& out_dir_or_manifest) {
  std::error_code ec;
  const fs::path file = fs::is_directory(out_dir_or_manifest, ec)
                            ? out_dir_or_manifest / "farm" / "farm.json"
                            : out_dir_or_manifest;
  const std::string name = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    return unexpected(
        Error("cannot read the farm job record (was the shot submitted with "
              "xanim farm?)",
              FileLocation{name}));
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  Json j = Json::parse(buffer.str(), nullptr, false);
  if (j.is_discarded()) return unexpected(Error("not valid JSON", FileLocation{name}));
  auto format = field<std::string>(j, "format", "", name);
  if (!format || *format != kFormat) {
    return unexpected(
        Error("not an xanim farm record (format must be \"xanim-farm\")", FileLocation{name}));
  }
  auto version = field<int>(j, "version", "", name);
  if (!version) return unexpected(version.error());
  if (*version != kVersion) {
    return unexpected(Error("version " + std::to_string(*version) +
                                " is not supported (this "
                                "xanim reads version " +
                                std::to_string(kVersion) + ")",
                            FileLocation{name}));
  }
  auto request_j = field<Json>(j, "request", "", name);
  if (!request_j) return unexpected(request_j.error());
  auto request = request_from_json(*request_j, name);
  if (!request) return unexpected(request.error());
  auto plan = make_plan(std::move(*request), false);
  if (!plan) return unexpected(Error("request: " + plan.error().message, FileLocation{name}));

  FarmState state;
  state.plan = std::move(*plan);
  auto list = field<Json>(j, "submissions", "", name);
  if (!list) return unexpected(list.error());
  if (!list->is_array()) return unexpected(Error("submissions must be a list", FileLocation{name}));
  for (std::size_t i = 0; i < list->size(); ++i) {
    const std::string where = "submissions[" + std::to_string(i) + "]";
    const Json& s = (*list)[i];
    auto job = field<std::string>(s, "render_job", where, name);
    auto chunks = field<std::vector<long>>(s, "chunks", where, name);
    auto assemble = field<std::string>(s, "assemble_job", where, name);
    auto when = field<std::string>(s, "submitted_utc", where, name);
    if (!job) return unexpected(job.error());
    if (!chunks) return unexpected(chunks.error());
    if (!assemble) return unexpected(assemble.error());
    if (!when) return unexpected(when.error());
    for (long first : *chunks) {
      const FrameRange& f = state.plan.request.frames;
      if (first < f.first || first > f.last ||
          (first - f.first) % state.plan.request.chunk_size != 0) {
        return unexpected(Error(
            where + ".chunks: " + std::to_string(first) + " is not the first frame of a chunk",
            FileLocation{name}));
      }
    }
    state.submissions.push_back({*job, *chunks, *assemble, *when});
  }
  return state;
}

Expected<FarmState> write_farm_files(const FarmPlan& plan) {
  std::error_code ec;
  fs::create_directories(plan.logs_dir(), ec);
  if (ec) {
    return unexpected("cannot create " + plan.logs_dir().string() + ": " + ec.message());
  }
  FarmState state;
  state.plan = plan;
  if (fs::exists(plan.manifest_path(), ec)) {
    auto existing = load_farm(plan.manifest_path());
    if (!existing) return unexpected(existing.error());
    if (request_json(existing->plan.request) != request_json(plan.request)) {
      return unexpected(
          Error("holds another farm job (a different request); render this one "
                "into another folder, or remove " +
                    plan.farm_dir().string() + " first",
                FileLocation{plan.manifest_path().string()}));
    }
    state.submissions = std::move(existing->submissions);
  }
  const fs::perms script = fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                           fs::perms::others_read | fs::perms::others_exec;
  if (auto w =
          render::write_text_file(plan.render_script_path().string(), render_script(plan), script);
      !w) {
    return unexpected(w.error());
  }
  if (auto w = render::write_text_file(plan.assemble_script_path().string(), assemble_script(plan),
                                       script);
      !w) {
    return unexpected(w.error());
  }
  if (auto w = save_manifest(state); !w) return unexpected(w.error());
  return state;
}

}  // namespace xanim::farm
