// SPDX-License-Identifier: MIT
// The README's `xanim render` flag table against `xanim render --help` (issue 29: "the README and
// every --help agree"): every default the table documents, "(640x360)", "(16)", "(+Y)", …, is the
// one CLI11 parses and prints, and every table flag with a parsed default documents it, so
// neither can change alone.
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/cli_run.h"
#include "tests/support/files.h"

#if XANIM_HAVE_RENDER
namespace {

namespace fs = std::filesystem;

// The first cell of a README table row split into (flag, documented default or "").
std::vector<std::pair<std::string, std::string>> documented_flags(const std::string& cell) {
  std::vector<std::pair<std::string, std::string>> out;
  for (std::size_t at = cell.find('`'); at != std::string::npos;) {
    const std::size_t end = cell.find('`', at + 1);
    if (end == std::string::npos) break;
    const std::string code = cell.substr(at + 1, end - at - 1);
    std::size_t next = cell.find('`', end + 1);
    if (code.rfind("--", 0) == 0) {
      const std::string flag = code.substr(0, code.find(' '));
      std::string value;
      // "`--size WxH` (640x360)": the default in brackets right after the flag ("(repeatable)"
      // says something else).
      if (cell.compare(end + 1, 2, " (") == 0) {
        const std::size_t close = cell.find(')', end + 3);
        value = cell.substr(end + 3, close - end - 3);
        if (value == "repeatable") value.clear();
      }
      out.emplace_back(flag, value);
    }
    at = next;
  }
  return out;
}

// The flags of `xanim render`'s README table with their documented defaults.
std::map<std::string, std::string> readme_defaults(const std::string& readme) {
  std::map<std::string, std::string> flags;
  const std::size_t section = readme.find("### `xanim render`");
  EXPECT_NE(section, std::string::npos);
  const std::size_t table = readme.find("| flag | meaning |", section);
  EXPECT_NE(table, std::string::npos);
  std::istringstream lines(readme.substr(table));
  std::string line;
  std::getline(lines, line);  // the header
  std::getline(lines, line);  // | --- | --- |
  while (std::getline(lines, line) && line.rfind("| ", 0) == 0) {
    // The first cell ends at the first '|' that is not escaped ("+Y\|-Y" is one cell).
    std::size_t end = 2;
    while (end < line.size() && (line[end] != '|' || line[end - 1] == '\\')) ++end;
    for (const auto& [flag, value] : documented_flags(line.substr(2, end - 2))) {
      flags[flag] = value;
    }
  }
  return flags;
}

// Every option of `xanim render --help` with the default CLI11 prints ("--spp INT:… =16"), or "".
std::map<std::string, std::string> help_defaults(const std::string& help) {
  std::map<std::string, std::string> flags;
  std::istringstream lines(help);
  std::string line;
  while (std::getline(lines, line)) {
    const std::size_t start = line.find_first_not_of(' ');
    if (start != 2 || line.compare(start, 1, "-") != 0) continue;
    // The name and type run to the column gap (two spaces); "Excludes:"/"Needs:" may follow.
    std::string head = line.substr(start, line.find("  ", start) - start);
    for (const char* tail : {" Excludes:", " Needs:"}) head = head.substr(0, head.find(tail));
    std::string name = head.substr(0, head.find(' '));
    if (const std::size_t comma = name.find(','); comma != std::string::npos) {
      name = name.substr(comma + 1);  // "-q,--quiet"
    }
    const std::size_t eq = head.rfind('=');
    flags[name] = eq == std::string::npos ? "" : head.substr(eq + 1);
  }
  return flags;
}

// The defaults must agree both ways for every flag of the table: a default changed in the code
// alone, or in the README alone, fails here; so does a table flag --help does not know.
std::vector<std::string> disagreements(const std::map<std::string, std::string>& readme,
                                       const std::map<std::string, std::string>& help) {
  std::vector<std::string> out;
  for (const auto& [flag, documented] : readme) {
    const auto parsed = help.find(flag);
    if (parsed == help.end()) {
      out.push_back(flag + ": in the README's table, unknown to --help");
    } else if (parsed->second != documented) {
      out.push_back(flag + ": the README says (" + documented + "), --help parses [" +
                    parsed->second + "]");
    }
  }
  return out;
}

TEST(CliRenderReadme, TheFlagTablesDefaultsAreTheParsedDefaults) {
  const std::string readme =
      xanim::test_support::read_bytes(fs::path(XANIM_SOURCE_DIR) / "README.md");
  const xanim::test_support::CliRun r =
      xanim::test_support::run_program(XANIM_BINARY, {"render", "--help"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto documented = readme_defaults(readme);
  const auto parsed = help_defaults(r.out);
  // The parsers themselves: enough rows and options found, the known ones read right.
  ASSERT_GE(documented.size(), 30u);
  ASSERT_GE(parsed.size(), 40u);
  EXPECT_EQ(documented.at("--size"), "640x360");
  EXPECT_EQ(documented.at("--up-axis"), "+Y");
  EXPECT_EQ(documented.at("--set"), "");
  EXPECT_EQ(parsed.at("--spp"), "16");
  EXPECT_EQ(parsed.at("--quiet"), "");
  const std::vector<std::string> found = disagreements(documented, parsed);
  for (const std::string& d : found) ADD_FAILURE() << d;
  // And the comparison fails when either side changes alone.
  auto readme_changed = documented;
  readme_changed["--spp"] = "8";
  EXPECT_EQ(disagreements(readme_changed, parsed).size(), found.size() + 1);
  auto help_changed = parsed;
  help_changed["--fov"] = "45";
  EXPECT_EQ(disagreements(documented, help_changed).size(), found.size() + 1);
}

}  // namespace
#endif  // XANIM_HAVE_RENDER
