// SPDX-License-Identifier: MIT
//
// The output folder of a render job (internal/render_job_parts.h): created and probed before any
// rendering, and cleared of the temporaries a killed earlier run left behind.
#define XANIM_PIPELINE_INTERNAL  // scenes/pipeline/internal/ is private to scenes/pipeline/
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include <signal.h>
#include <unistd.h>

#include "scenes/pipeline/internal/render_job_parts.h"

namespace xanim::scenes::pipeline {

namespace fs = std::filesystem;

namespace internal {

// A temporary's name carries its writer's pid, so a run can tell a file another live process is
// still writing (kill(pid, 0) succeeds, or fails other than ESRCH) from one nobody will finish.
void remove_stale_temporaries(const fs::path& dir, const std::set<std::string>& stems) {
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.size() < 2 || name[0] != '.') continue;
    const std::size_t tmp = name.find(".tmp-", 1);
    if (tmp == std::string::npos || !stems.count(name.substr(1, tmp - 1))) continue;
    long pid = 0;
    const char* begin = name.c_str() + tmp + 5;
    const auto [end_ptr, err] = std::from_chars(begin, name.c_str() + name.size(), pid);
    if (err != std::errc() || end_ptr == begin || *end_ptr != '-' || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;  // still running
    std::error_code ignored;
    fs::remove(it->path(), ignored);
  }
}

Expected<void> prepare_output_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) {
    return unexpected(fail(ErrorKind::output,
                           "cannot create output folder " + dir.string() + ": " + ec.message()));
  }
  if (!fs::is_directory(dir, ec)) {
    return unexpected(
        fail(ErrorKind::output, "output folder " + dir.string() + " is not a folder"));
  }
  const fs::path probe = dir / (".xanim-probe-" + std::to_string(::getpid()));
  {
    std::ofstream f(probe);
    if (!f) {
      return unexpected(fail(ErrorKind::output, "cannot write in output folder " + dir.string() +
                                                    ": " + std::strerror(errno)));
    }
  }
  fs::remove(probe, ec);
  return ok();
}

fs::path parent_or_dot(const fs::path& p) {
  return p.has_parent_path() ? p.parent_path() : fs::path(".");
}

}  // namespace internal
}  // namespace xanim::scenes::pipeline
