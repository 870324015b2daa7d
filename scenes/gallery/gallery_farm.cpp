// SPDX-License-Identifier: MIT
#include "scenes/gallery/gallery_farm.h"

#include <fstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "base/output_file.h"
#include "scenes/farm/chunks.h"
#include "scenes/farm/process.h"
#include "scenes/farm/shell.h"

namespace xanim::scenes::gallery {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

fs::path farm_dir(const fs::path& out) {
  return out / "farm";
}

Expected<std::string> directive(const std::string& name, const std::string& value) {
  auto quoted = farm::sbatch_directive_quote(value);
  if (!quoted)
    return unexpected(Error("--" + name + ": " + quoted.error().message, ErrorKind::usage));
  return "#SBATCH --" + name + "=" + *quoted + "\n";
}

Expected<std::string> common_directives(const GalleryFarmRequest& r, const std::string& job_name,
                                        const std::string& log) {
  std::string text;
  const std::vector<std::pair<std::string, std::string>> lines = {
      {"job-name", job_name},
      {"chdir", r.chdir.string()},
      {"output", farm::slurm_filename_escape((farm_dir(r.out) / "logs").string()) + "/" + log},
      {"partition", r.partition},
      {"time", r.time_limit},
      {"mem", r.memory},
      {"account", r.account},
      {"qos", r.qos}};
  for (const auto& [name, value] : lines) {
    if (value.empty()) continue;
    auto line = directive(name, value);
    if (!line) return unexpected(line.error());
    text += *line;
  }
  return text;
}

}  // namespace

Expected<std::string> gallery_task_script(const GalleryFarmRequest& r) {
  std::vector<long> ids;
  for (long i = 0; i < static_cast<long>(r.files.size()); ++i) ids.push_back(i);
  if (ids.empty()) return unexpected(Error("a gallery of no file", ErrorKind::usage));
  auto common = common_directives(r, "xanim-gallery", "gallery-%A_%a.log");
  if (!common) return unexpected(common.error());
  std::string s = "#!/bin/bash\n";
  s += "#SBATCH --array=" + farm::slurm_array_spec(ids, 1, r.max_running) + "\n";
  s += "#SBATCH --cpus-per-task=" + std::to_string(r.cpus_per_task) + "\n";
  s += *common;
  s += "set -eu\n";
  s += "task=${SLURM_ARRAY_TASK_ID:?'not an array task: submit this script with sbatch --array'}\n";
  const long last = static_cast<long>(r.files.size()) - 1;
  s += "if ! [[ $task =~ ^[0-9]+$ ]] || ((10#$task > " + std::to_string(last) + ")); then\n";
  s += "  echo \"xanim gallery: task id $task is not a file index (0-" + std::to_string(last) +
       ") of this gallery\" >&2\n  exit 2\nfi\n";
  std::vector<std::string> words = {r.xanim, "gallery"};
  words.insert(words.end(), r.arguments.begin(), r.arguments.end());
  s += "exec " + farm::shell_join(words) + " --farm-task \"$((10#$task))\"\n";
  return s;
}

Expected<std::string> gallery_index_script(const GalleryFarmRequest& r) {
  auto common = common_directives(r, "xanim-gallery-index", "index-%j.log");
  if (!common) return unexpected(common.error());
  std::string s = "#!/bin/bash\n" + *common + "set -eu\n";
  std::vector<std::string> words = {r.xanim, "gallery"};
  words.insert(words.end(), r.arguments.begin(), r.arguments.end());
  s += "exec " + farm::shell_join(words) + " --farm-assemble\n";
  return s;
}

Expected<void> write_farm_files(const fs::path& out, const std::vector<GalleryFile>& files) {
  Json list = Json::array();
  for (const GalleryFile& f : files) {
    list.push_back(Json{{"name", f.name}, {"id", f.id}, {"source", f.source.string()}});
  }
  std::error_code ec;
  fs::create_directories(farm_dir(out) / "logs", ec);
  if (ec) {
    return unexpected(
        Error(farm_dir(out).string() + ": cannot create: " + ec.message(), ErrorKind::output));
  }
  auto w =
      write_text_file((farm_dir(out) / "files.json").string(),
                      Json{{"schema", "xanim-gallery-files/1"}, {"files", list}}.dump(2) + "\n");
  if (!w) return unexpected(Error(w.error().message, ErrorKind::output));
  return ok();
}

Expected<std::vector<GalleryFile>> read_farm_files(const fs::path& out) {
  const fs::path path = farm_dir(out) / "files.json";
  std::ifstream in(path);
  if (!in) {
    return unexpected(path.string() +
                      ": cannot read the farm's file list (made by `xanim farm "
                      "slurm --gallery`)");
  }
  try {
    const Json j = Json::parse(in);
    std::vector<GalleryFile> files;
    for (const Json& f : j.at("files")) {
      GalleryFile g;
      g.name = f.at("name").get<std::string>();
      g.id = f.at("id").get<std::string>();
      g.source = f.at("source").get<std::string>();
      files.push_back(std::move(g));
    }
    return files;
  } catch (const Json::exception& e) {
    return unexpected(path.string() + ": not a gallery's file list: " + e.what());
  }
}

Expected<GallerySubmission> submit_gallery(const GalleryFarmRequest& r,
                                           const farm::SlurmTools& tools) {
  auto task = gallery_task_script(r);
  if (!task) return unexpected(task.error());
  auto index = gallery_index_script(r);
  if (!index) return unexpected(index.error());
  if (auto w = write_farm_files(r.out, r.files); !w) return unexpected(w.error());
  const fs::path task_path = farm_dir(r.out) / "gallery.sbatch";
  const fs::path index_path = farm_dir(r.out) / "index.sbatch";
  for (const auto& [path, text] : {std::pair{task_path, *task}, std::pair{index_path, *index}}) {
    if (auto w =
            write_text_file(path.string(), text,
                            fs::perms::owner_all | fs::perms::group_read | fs::perms::others_read);
        !w) {
      return unexpected(Error(w.error().message, ErrorKind::output));
    }
  }
  auto sbatch = [&](std::vector<std::string> args) -> Expected<std::string> {
    args.insert(args.begin(), {tools.sbatch, "--parsable"});
    auto run = farm::run_process(args, tools.process);
    if (!run) return unexpected(Error(run.error().message, ErrorKind::external));
    if (!run->succeeded()) {
      return unexpected(Error("sbatch: " + farm::describe_failure(*run), ErrorKind::external));
    }
    auto id = farm::parse_sbatch_job_id(run->out);
    if (!id) return unexpected(Error(id.error().message, ErrorKind::external));
    return *id;
  };
  GallerySubmission s;
  auto array = sbatch({task_path.string()});
  if (!array) return unexpected(array.error().with_context("nothing was submitted"));
  s.array_job = *array;
  auto after = sbatch({"--dependency=afterok:" + s.array_job, index_path.string()});
  if (!after) {
    return unexpected(after.error().with_context("the array job " + s.array_job +
                                                 " was submitted, the index job was not"));
  }
  s.index_job = *after;
  return s;
}

}  // namespace xanim::scenes::gallery
