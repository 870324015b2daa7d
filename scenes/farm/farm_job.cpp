// SPDX-License-Identifier: MIT
#include "scenes/farm/farm_job.h"

#include <algorithm>
#include <cassert>
#include <ctime>
#include <fstream>
#include <sstream>
#include <string_view>
#include <system_error>

#include <unistd.h>
#include <nlohmann/json.hpp>

#include "base/output_file.h"
#include "base/text_location.h"
#include "scenes/farm/shell.h"
#include "scenes/playback/output_pattern.h"

namespace xanim::scenes::farm {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

constexpr const char* kFormat = "xanim-farm";
// 2: array task ids are chunk indices (1: first frames); the request carries Slurm's limits
// and accounting, free sbatch options and what the frames carry.
constexpr int kVersion = 2;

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

// sbatch options the farm writes itself, or takes from a request field: a free sbatch option
// may not set them (nor abbreviate them: sbatch takes any unambiguous prefix of a long option).
struct OwnedSbatchOption {
  const char* name;
  const char* instead;
};
constexpr OwnedSbatchOption kOwnedSbatchOptions[] = {
    {"array", "the farm makes one array task per chunk"},
    {"job-name", "the farm names the jobs after the output pattern"},
    {"output", "the logs go to the farm folder's logs/"},
    {"error", "the logs go to the farm folder's logs/"},
    {"chdir", "the tasks run in the folder xanim farm slurm ran in"},
    {"partition", "give --partition"},
    {"cpus-per-task", "give --cpus-per-task"},
    {"time", "give --time"},
    {"mem", "give --mem"},
    {"account", "give --account"},
    {"qos", "give --qos"},
    {"dependency", "the assembly job waits for the chunks itself"},
    {"wrap", "the farm writes the scripts"},
    {"parsable", "the farm reads sbatch's output itself"},
    {"wait", "a submission must not wait for the jobs to end"},
    {"test-only", "use --dry-run"},
    {"help", "see man sbatch"},
    {"usage", "see man sbatch"},
    {"version", "see man sbatch"},
};

bool all_of_chars(std::string_view text, bool (*ok)(char)) {
  if (text.empty()) return false;
  for (char c : text) {
    if (!ok(c)) return false;
  }
  return true;
}

bool is_digit(char c) {
  return c >= '0' && c <= '9';
}

bool is_word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || is_digit(c) || c == '_' || c == '.' ||
         c == '-' || c == '+' || c == '@' || c == ':';
}

bool is_option_char(char c) {
  return (c >= 'a' && c <= 'z') || is_digit(c) || c == '-';
}

std::vector<std::string_view> split_on(std::string_view text, char separator) {
  std::vector<std::string_view> parts;
  for (;;) {
    const std::size_t at = text.find(separator);
    parts.push_back(text.substr(0, at));
    if (at == std::string_view::npos) return parts;
    text.remove_prefix(at + 1);
  }
}

// Slurm's time formats: minutes, M:S, H:M:S, D-H, D-H:M, D-H:M:S, or no limit.
bool is_slurm_time(std::string_view text) {
  for (const char* unlimited : {"UNLIMITED", "INFINITE", "unlimited", "infinite"}) {
    if (text == unlimited) return true;
  }
  std::string_view clock = text;
  const std::size_t dash = text.find('-');
  if (dash != std::string_view::npos) {
    if (!all_of_chars(text.substr(0, dash), is_digit)) return false;
    clock = text.substr(dash + 1);
  }
  const std::vector<std::string_view> parts = split_on(clock, ':');
  if (parts.size() > 3) return false;
  for (std::string_view part : parts) {
    if (!all_of_chars(part, is_digit)) return false;
  }
  return true;
}

// A size for --mem: a whole number, optionally K, M, G or T (MB without).
bool is_slurm_size(std::string_view text) {
  if (!text.empty() && std::string_view("KMGTkmgt").find(text.back()) != std::string_view::npos) {
    text.remove_suffix(1);
  }
  return all_of_chars(text, is_digit);
}

Expected<void> check_slurm_values(const FarmRequest& r) {
  if (!r.time_limit.empty() && !is_slurm_time(r.time_limit)) {
    return unexpected("time limit \"" + r.time_limit +
                      "\" is not one of Slurm's forms: minutes, M:S, H:M:S, D-H, D-H:M, D-H:M:S "
                      "or UNLIMITED (e.g. 90, 1:30:00, 2-0)");
  }
  if (!r.memory.empty() && !is_slurm_size(r.memory)) {
    return unexpected("memory \"" + r.memory +
                      "\" is not a size: a whole number with an optional K, M, G or T (e.g. "
                      "4G; MB without)");
  }
  for (const auto& [what, value] :
       {std::pair<std::string, std::string>{"account", r.account}, {"qos", r.qos}}) {
    if (!value.empty() && !all_of_chars(value, is_word_char)) {
      return unexpected(what + " \"" + value +
                        "\" must be one word of letters, digits and _ . - + @ :");
    }
  }
  for (const std::string& arg : r.sbatch_args) {
    const std::string_view text = arg;
    const std::size_t eq = text.find('=');
    const std::string_view name = text.substr(0, eq);
    if (!name.starts_with("--") || !all_of_chars(name.substr(2), is_option_char)) {
      return unexpected("sbatch option \"" + arg +
                        "\": give one long option, --name or --name=value (e.g. "
                        "--constraint=avx2 for -C avx2; see man sbatch)");
    }
    const std::string_view bare = name.substr(2);
    for (const OwnedSbatchOption& owned : kOwnedSbatchOptions) {
      if (std::string_view(owned.name).starts_with(bare)) {
        return unexpected(
            "sbatch option " + std::string(name) +
            (bare == owned.name ? "" : " (short for --" + std::string(owned.name) + ")") +
            " cannot be given to a farm job: " + owned.instead);
      }
    }
    if (eq != std::string_view::npos) {
      if (auto quoted = sbatch_directive_quote(text.substr(eq + 1)); !quoted) {
        return unexpected("sbatch option " + std::string(name) + ": value " +
                          quoted.error().message);
      }
    }
  }
  return ok();
}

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
  if (!r.time_limit.empty()) out += directive("--time", r.time_limit);
  if (!r.memory.empty()) out += directive("--mem", r.memory);
  if (!r.account.empty()) out += directive("--account", r.account);
  if (!r.qos.empty()) out += directive("--qos", r.qos);
  for (const std::string& arg : r.sbatch_args) {
    const std::size_t eq = arg.find('=');
    if (eq == std::string::npos) {
      out += "#SBATCH " + arg + "\n";
    } else {
      out += directive(arg.substr(0, eq), arg.substr(eq + 1));
    }
  }
  return out;
}

Json chunk_range_json(const FrameRange& frames) {
  return {{"first", frames.first}, {"last", frames.last}};
}

// {"width": 32, "height": 24, "attributes": [{"name": "xanim:spp", "value": 16, "path": false},
// ...]}: an int value is a JSON integer, a double a JSON number with a fraction or exponent
// (nlohmann writes 30.0, never 30), a string a string, an absent attribute null.
Json identity_json(const render::ExrIdentity& id) {
  Json attributes = Json::array();
  for (const render::ExpectedAttribute& a : id.attributes) {
    Json value = nullptr;
    if (a.value) {
      std::visit([&](const auto& v) { value = v; }, *a.value);
    }
    attributes.push_back({{"name", a.name}, {"value", value}, {"path", a.is_path}});
  }
  return {{"width", id.width}, {"height", id.height}, {"attributes", attributes}};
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
  j["time"] = r.time_limit;
  j["mem"] = r.memory;
  j["account"] = r.account;
  j["qos"] = r.qos;
  j["sbatch_args"] = r.sbatch_args;
  j["assemble_args"] = r.assemble_args;
  j["working_dir"] = r.working_dir.string();
  j["frame_identity"] = r.frame_identity ? identity_json(*r.frame_identity) : Json(nullptr);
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
                    {"chunks", s.chunks},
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

Expected<render::ExrIdentity> identity_from_json(const Json& j, const std::string& file) {
  const std::string where = "request.frame_identity";
  auto width = field<int>(j, "width", where, file);
  if (!width) return unexpected(width.error());
  auto height = field<int>(j, "height", where, file);
  if (!height) return unexpected(height.error());
  auto attributes = field<Json>(j, "attributes", where, file);
  if (!attributes) return unexpected(attributes.error());
  if (!attributes->is_array()) {
    return unexpected(Error(where + ".attributes must be a list", FileLocation{file}));
  }
  render::ExrIdentity id{*width, *height, {}};
  for (std::size_t i = 0; i < attributes->size(); ++i) {
    const std::string at = where + ".attributes[" + std::to_string(i) + "]";
    const Json& a = (*attributes)[i];
    auto name = field<std::string>(a, "name", at, file);
    if (!name) return unexpected(name.error());
    auto path = field<bool>(a, "path", at, file);
    if (!path) return unexpected(path.error());
    auto value = field<Json>(a, "value", at, file);
    if (!value) return unexpected(value.error());
    std::optional<render::MetadataValue> v;
    if (value->is_string()) {
      v = value->get<std::string>();
    } else if (value->is_number_integer() && *value >= INT32_MIN && *value <= INT32_MAX) {
      v = value->get<int>();
    } else if (value->is_number_float()) {
      v = value->get<double>();
    } else if (!value->is_null()) {
      return unexpected(
          Error(at + ".value must be a string, an int, a number or null", FileLocation{file}));
    }
    id.attributes.push_back({*name, v, *path});
  }
  return id;
}

// `version` 1 records have none of version 2's fields (Slurm's limits, sbatch options, the
// frames' identity): they read as unset.
Expected<FarmRequest> request_from_json(const Json& j, int version, const std::string& file) {
  FarmRequest r;
  if (version >= 2) {
    auto time_limit = field<std::string>(j, "time", "request", file);
    auto memory = field<std::string>(j, "mem", "request", file);
    auto account = field<std::string>(j, "account", "request", file);
    auto qos = field<std::string>(j, "qos", "request", file);
    auto sbatch_args = field<std::vector<std::string>>(j, "sbatch_args", "request", file);
    auto identity = field<Json>(j, "frame_identity", "request", file);
    for (const Error* e :
         {time_limit ? nullptr : &time_limit.error(), memory ? nullptr : &memory.error(),
          account ? nullptr : &account.error(), qos ? nullptr : &qos.error(),
          sbatch_args ? nullptr : &sbatch_args.error(), identity ? nullptr : &identity.error()}) {
      if (e) return unexpected(*e);
    }
    r.time_limit = *time_limit;
    r.memory = *memory;
    r.account = *account;
    r.qos = *qos;
    r.sbatch_args = *sbatch_args;
    if (!identity->is_null()) {
      auto id = identity_from_json(*identity, file);
      if (!id) return unexpected(id.error());
      r.frame_identity = std::move(*id);
    }
  }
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
  auto pattern = scenes::playback::OutputPattern::parse(request.out);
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
  auto pattern = scenes::playback::OutputPattern::parse(r.out);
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
  if (auto values = check_slurm_values(r); !values) return unexpected(values.error());

  FarmPlan plan;
  plan.out_dir = fs::path(r.out).parent_path();
  if (!r.farm_dir.empty()) r.farm_dir = resolve(r.working_dir, r.farm_dir);
  plan.farm_dir = r.farm_dir.empty() ? plan.out_dir / "farm" : r.farm_dir;
  r.farm_dir = plan.farm_dir;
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

RenderArgs sort_render_args(const std::vector<std::string>& args) {
  constexpr std::string_view kShotFlags[] = {"--frames", "--duration", "--out"};
  constexpr std::string_view kAssemblyFlags[] = {"--preview",   "--contact-sheet", "--tiles",
                                                 "--tile-size", "--page",          "--outputs"};
  auto in = [](std::string_view flag, const auto& list) {
    return std::find(std::begin(list), std::end(list), flag) != std::end(list);
  };
  RenderArgs sorted;
  for (std::size_t i = 0; i < args.size(); ++i) {
    // "--flag=value" → "--flag" with its value inline.
    const std::size_t eq = args[i].starts_with("--") ? args[i].find('=') : std::string::npos;
    const std::string flag = eq == std::string::npos ? args[i] : args[i].substr(0, eq);
    std::vector<std::string>* to = &sorted.task;
    if (in(flag, kShotFlags)) to = &sorted.shot;
    if (in(flag, kAssemblyFlags)) to = &sorted.assembly;
    to->push_back(args[i]);
    if (to != &sorted.task && eq == std::string::npos && i + 1 < args.size()) {
      to->push_back(args[++i]);
    }
  }
  return sorted;
}

Expected<FarmPlan> plan_farm(FarmRequest request) {
  auto plan = make_plan(std::move(request), true);
  // Every problem is a value of the request, as the command line gave it.
  if (!plan) {
    Error e = std::move(plan).error();
    e.kind = ErrorKind::usage;
    return unexpected(std::move(e));
  }
  return plan;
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
  const std::string last_index = std::to_string(plan.chunks.size() - 1);
  std::vector<std::string> head = {r.xanim.string(), "render", r.input.string()};
  head.insert(head.end(), r.render_args.begin(), r.render_args.end());
  head.insert(head.end(), {"--out", r.out});
  std::vector<long> indices;
  for (const Chunk& c : plan.chunks) indices.push_back(c.index);

  std::string s = "#!/bin/bash\n";
  s += "# xanim farm: frames " + first + "-" + last + " of " + r.input.string() + " in " +
       std::to_string(plan.chunks.size()) + " chunks of " + size +
       " frames, one Slurm array task\n";
  s += "# per chunk; a task's id (SLURM_ARRAY_TASK_ID) is its chunk's index, 0-" + last_index +
       ": chunk i renders\n";
  s += "# frames " + first + " + " + size + "i to " + first + " + " + size + "i + " +
       std::to_string(r.chunk_size - 1) + " (the last ends at " + last + ").\n";
  s += "# Render some chunks again: sbatch --array=<chunk indices> " +
       shell_quote(plan.render_script_path().string()) + "\n";
  s += directive("--job-name", r.job_name);
  s += "#SBATCH --array=" + slurm_array_spec(indices, 1, r.max_running) + "\n";
  s += common_directives(plan);
  s += directive("--output", slurm_filename_escape(plan.logs_dir().string()) + "/render-%A_%a.log");
  s += "set -eu\n";
  s +=
      "chunk=${SLURM_ARRAY_TASK_ID:?'not an array task: submit this script with sbatch --array'}\n";
  // A hand-made resubmission with a wrong id would render frames of no chunk (10#: a decimal
  // number even with a leading zero).
  s += "if ! [[ $chunk =~ ^[0-9]+$ ]] || ((10#$chunk > " + last_index + ")); then\n";
  s += "  echo \"xanim farm: task id $chunk is not a chunk index (0-" + last_index +
       ") of frames " + first + "-" + last + " in chunks of " + size + "\" >&2\n";
  s += "  exit 2\n";
  s += "fi\n";
  s += "first=$((" + first + " + 10#$chunk * " + size + "))\n";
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
  std::vector<std::string> command = {r.xanim.string(), "assemble", plan.job_folder().string()};
  command.insert(command.end(), r.assemble_args.begin(), r.assemble_args.end());
  std::string s = "#!/bin/bash\n";
  s += "# xanim farm: after every chunk of frames " + std::to_string(r.frames.first) + "-" +
       std::to_string(r.frames.last) +
       " has rendered (submitted with --dependency=afterok on the\n";
  s += "# render tasks), checks that each frame is a complete EXR of this job and builds the "
       "shot's outputs.\n";
  s += directive("--job-name", r.job_name + "-assemble");
  s += common_directives(plan);
  s += directive("--output", slurm_filename_escape(plan.logs_dir().string()) + "/assemble-%j.log");
  s += "set -eu\n";
  s += "exec " + shell_join(command) + "\n";
  return s;
}

std::vector<std::string> sbatch_commands(const FarmPlan& plan) {
  return {"sbatch --parsable " + shell_quote(plan.render_script_path().string()),
          "sbatch --parsable --dependency=afterok:JOB " +
              shell_quote(plan.assemble_script_path().string())};
}

std::string submit_script(const FarmPlan& plan) {
  const std::vector<std::string> commands = sbatch_commands(plan);
  std::string s = "#!/bin/bash\n";
  s += "# xanim farm: submits the shot's two jobs as render.sbatch and assemble.sbatch are now\n";
  s += "# (edit them first if you like) and records their job ids in farm.json, so that\n";
  s += "# `xanim farm status` follows them and --resubmit renders what failed. It runs\n";
  s += "#   " + commands[0] + "    -> JOB\n";
  s += "#   " + commands[1] + "\n";
  s += "# Jobs submitted with these commands by hand are not recorded: `xanim farm status` then\n";
  s += "# judges the frames alone, and --resubmit refuses to guess what is running.\n";
  s += "set -eu\n";
  s += "exec " +
       shell_join({plan.request.xanim.string(), "farm", "submit", plan.job_folder().string()}) +
       "\n";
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
  return write_text_file(state.plan.manifest_path().string(), state_json(state).dump(2) + "\n",
                         fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                             fs::perms::others_read);
}

fs::path manifest_for(const fs::path& folder_or_manifest) {
  std::error_code ec;
  const fs::path& given = folder_or_manifest;
  if (fs::is_directory(given, ec)) {
    return fs::exists(given / "farm.json", ec) ? given / "farm.json" : given / "farm" / "farm.json";
  }
  // A file, or a folder that does not exist (named as OUTDIR in the message).
  return fs::exists(given, ec) || given.extension() == ".json" ? given
                                                               : given / "farm" / "farm.json";
}

Expected<FarmState> load_farm(const fs::path& folder_or_manifest) {
  std::error_code ec;
  const fs::path file = manifest_for(folder_or_manifest);
  const std::string name = file.string();
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    return unexpected(
        Error("cannot read the farm job record (was the shot submitted with "
              "xanim farm? a folder written with --write-only DIR is found by giving DIR)",
              FileLocation{name}));
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    return unexpected(Error("not valid JSON", location_of_byte(text, e.byte, name)));
  }
  auto format = field<std::string>(j, "format", "", name);
  if (!format || *format != kFormat) {
    return unexpected(
        Error("not an xanim farm record (format must be \"xanim-farm\")", FileLocation{name}));
  }
  auto version = field<int>(j, "version", "", name);
  if (!version) return unexpected(version.error());
  if (*version != 1 && *version != kVersion) {
    return unexpected(Error("version " + std::to_string(*version) +
                                " is not supported (this xanim reads versions 1 and " +
                                std::to_string(kVersion) + ")",
                            FileLocation{name}));
  }
  auto request_j = field<Json>(j, "request", "", name);
  if (!request_j) return unexpected(request_j.error());
  auto request = request_from_json(*request_j, *version, name);
  if (!request) return unexpected(request.error());
  // The record's folder is where it is read from, wherever it was written.
  request->farm_dir = fs::absolute(file, ec).parent_path().lexically_normal();
  auto plan = make_plan(std::move(*request), false);
  if (!plan) return unexpected(Error("request: " + plan.error().message, FileLocation{name}));

  FarmState state;
  state.plan = std::move(*plan);
  state.task_ids = *version == 1 ? TaskIds::first_frame : TaskIds::chunk_index;
  auto list = field<Json>(j, "submissions", "", name);
  if (!list) return unexpected(list.error());
  if (!list->is_array()) return unexpected(Error("submissions must be a list", FileLocation{name}));
  const FrameRange& f = state.plan.request.frames;
  const long chunk_size = state.plan.request.chunk_size;
  const long count = static_cast<long>(state.plan.chunks.size());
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
    std::vector<long> indices;
    for (long id : *chunks) {
      if (state.task_ids == TaskIds::first_frame) {
        // Version 1 recorded the chunks by their first frames.
        if (id < f.first || id > f.last || (id - f.first) % chunk_size != 0) {
          return unexpected(
              Error(where + ".chunks: " + std::to_string(id) + " is not the first frame of a chunk",
                    FileLocation{name}));
        }
        indices.push_back((id - f.first) / chunk_size);
      } else {
        if (id < 0 || id >= count) {
          return unexpected(Error(where + ".chunks: " + std::to_string(id) +
                                      " is not a chunk index (0-" + std::to_string(count - 1) + ")",
                                  FileLocation{name}));
        }
        indices.push_back(id);
      }
    }
    state.submissions.push_back({*job, indices, *assemble, *when});
  }
  return state;
}

Expected<FarmState> write_farm_files(const FarmPlan& plan) {
  std::error_code ec;
  FarmState state;
  state.plan = plan;
  if (fs::exists(plan.manifest_path(), ec)) {
    auto existing = load_farm(plan.manifest_path());
    if (!existing) return unexpected(existing.error());
    const FileLocation where{plan.manifest_path().string()};
    if (!existing->submissions.empty()) {
      return unexpected(Error("the shot was submitted already (render job " +
                                  existing->submissions.front().render_job +
                                  "); `xanim farm status " + plan.job_folder().string() +
                                  "` says where it stands and --resubmit renders what failed "
                                  "(to start over, remove " +
                                  plan.farm_dir.string() + ")",
                              where, ErrorKind::usage));
    }
    // A version 1 record that was never submitted is simply replaced.
    if (existing->task_ids == TaskIds::chunk_index &&
        request_json(existing->plan.request) != request_json(plan.request)) {
      return unexpected(
          Error("holds another farm job (a different request); render this one "
                "into another folder, or remove " +
                    plan.farm_dir.string() + " first",
                where, ErrorKind::usage));
    }
  }
  fs::create_directories(plan.logs_dir(), ec);
  if (ec) {
    return unexpected(Error("cannot create " + plan.logs_dir().string() + ": " + ec.message(),
                            ErrorKind::output));
  }
  const fs::perms script = fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                           fs::perms::others_read | fs::perms::others_exec;
  for (const auto& [path, text] :
       {std::pair<fs::path, std::string>{plan.render_script_path(), render_script(plan)},
        {plan.assemble_script_path(), assemble_script(plan)},
        {plan.submit_script_path(), submit_script(plan)}}) {
    if (auto w = write_text_file(path.string(), text, script); !w) {
      return unexpected(Error(w.error().message, w.error().where, ErrorKind::output));
    }
  }
  if (auto w = save_manifest(state); !w) {
    return unexpected(Error(w.error().message, w.error().where, ErrorKind::output));
  }
  return state;
}

}  // namespace xanim::scenes::farm
