// SPDX-License-Identifier: MIT
// The atomic-write rule of every file xanim writes (render/'s EXR/PNG writers, Cryptomatte and
// the movie writers; the timeline, check.json, JUnit XML and the farm's scripts and manifest):
// data goes to a hidden temporary file in the destination's folder,
// ".<stem>.tmp-<pid>-<n><ext>", which is renamed over the final name only once complete. On
// failure the temporary is removed and a file already under the final name is left as it was.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "base/expected.h"

namespace xanim {

// Checks that `path` names a file in an existing folder (not a folder itself) and returns a
// fresh temporary name beside it. Errors name the path and what is wrong with it. Thread-safe.
Expected<std::string> temporary_path_for(const std::string& path);

// Renames `temporary` to `path`, replacing it; on failure removes `temporary`.
Expected<void> rename_into_place(const std::string& temporary, const std::string& path);

// Writes `text` to `path` by the rule above (a temporary beside it, renamed when complete),
// with `permissions` when given (set on the temporary, so the final name never has others; a
// farm's job scripts are made executable this way). Errors name the path; on failure nothing
// is left under either name.
Expected<void> write_text_file(const std::string& path, std::string_view text,
                               std::optional<std::filesystem::perms> permissions = std::nullopt);

// Removes `path` if it exists; ignores every error (cleanup after a failure).
void remove_quietly(const std::string& path);

}  // namespace xanim
