// SPDX-License-Identifier: MIT
//
// scenes/check/check_json: the file's reader (every bad input named by line and column), its
// writer (read back equal), the rules that make a stored flag a default or a contradiction, the
// frames an update keeps, and the pasteable command — read back by bash, its one reader.
#include "scenes/check/check_json.h"

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "scenes/playback/frame_loop.h"
#include "tests/support/cli_run.h"
#include "tests/support/files.h"

namespace xanim::scenes::check {
namespace {

using xanim::test_support::TempDir;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

std::string error_of(std::string_view text) {
  auto parsed = parse_check_json(text, "refs/check.json");
  return parsed ? std::string("(parsed)") : to_string(parsed.error());
}

TEST(CheckJson, EveryBadInputIsNamedByLineAndColumn) {
  EXPECT_TRUE(contains(error_of(""), "refs/check.json:1:1: ")) << error_of("");
  EXPECT_TRUE(contains(error_of("{\"schema\": \"xanim-check/1\",\n  \"flags\": {\"size\": }}"),
                       "refs/check.json:2:21: "));
  EXPECT_EQ(error_of("[]"), "refs/check.json:1:1: expected an object, found an array");
  EXPECT_EQ(error_of("{}"),
            "refs/check.json:1:1: schema: missing (a check.json starts with \"schema\": "
            "\"xanim-check/1\")");
  EXPECT_EQ(error_of("{\"schema\": 1}"),
            "refs/check.json:1:12: schema: expected a string, found a number");
  EXPECT_EQ(error_of("{\"flags\": {}, \"schema\": \"xanim-timeline/1\"}"),
            "refs/check.json:1:25: schema: is \"xanim-timeline/1\"; this xanim reads "
            "xanim-check/1 (write the file again with --update)");
  const std::string head = "{\"schema\": \"xanim-check/1\",\n";
  EXPECT_EQ(error_of(head + "\"frames\": 1}"),
            "refs/check.json:2:1: frames: unknown field (expected one of: schema, xanim, "
            "command, input, references, flags)");
  EXPECT_EQ(error_of(head + "\"xanim\": 1}"),
            "refs/check.json:2:10: xanim: expected a string, found a number");
  EXPECT_EQ(error_of(head + "\"references\": {\"size\": \"32y18\"}}"),
            "refs/check.json:2:24: references.size: expected WxH (\"160x90\"), found \"32y18\"");
  EXPECT_EQ(error_of(head + "\"references\": {\"spp\": 1.5}}"),
            "refs/check.json:2:23: references.spp: expected a whole number of samples >= 1");
  EXPECT_TRUE(contains(error_of(head + "\"references\": {\"frames\": \"9-3\"}}"),
                       "refs/check.json:2:26: references.frames: "));
  EXPECT_EQ(error_of(head + "\"references\": {\"sizes\": 1}}"),
            "refs/check.json:2:16: references.sizes: unknown field (expected one of: files, "
            "frames, size, spp, sampler)");
  EXPECT_EQ(error_of(head + "\"flags\": {\"--size\": \"1x1\"}}"),
            "refs/check.json:2:11: flags.--size: a flag is named without its dashes (\"size\" "
            "for --size)");
  EXPECT_EQ(error_of(head + "\"flags\": {\"aovs\": false}}"),
            "refs/check.json:2:19: flags.aovs: a switch is stored as true (leave it out for off)");
  EXPECT_EQ(error_of(head + "\"flags\": {\"anim\": []}}"),
            "refs/check.json:2:19: flags.anim: expected values, found []");
  EXPECT_EQ(error_of(head + "\"flags\": {\"anim\": [\"a.x\", null]}}"),
            "refs/check.json:2:27: flags.anim: expected a string or a number, found null");
  EXPECT_EQ(error_of(head + "\"flags\": {\"size\": {}}}"),
            "refs/check.json:2:19: flags.size: expected a string or a number, found an object");
  EXPECT_TRUE(contains(error_of(head + "\"flags\": {\"a\": 1, \"a\": 2}}"), "refs/check.json:2:"));

  TempDir dir;
  auto missing = read_check_json(dir.path() / "check.json");
  ASSERT_TRUE(missing) << missing.error().message;
  EXPECT_FALSE(missing->has_value());
  std::filesystem::create_directories(dir.path() / "folder.json");
  auto folder = read_check_json(dir.path() / "folder.json");
  ASSERT_FALSE(folder);
  EXPECT_EQ(to_string(folder.error()), (dir / "folder.json") + ": cannot read the file");
}

TEST(CheckJson, WrittenFileReadsBackTheSame) {
  CheckJson c;
  c.xanim = "0.1.0 (git 7c05a88d1e2f)";
  c.command = "xanim check 'a b.x' --refs r --update";
  c.input = "a b.x";
  c.files = "a b.####.exr";
  c.frames = {0, 8, 16, 24, 30};
  c.width = 32;
  c.height = 18;
  c.spp = 4;
  c.flags = {{"size", {"32x18"}, {}},
             {"spp", {"4"}, {}},
             {"fail", {"1e-9"}, {}},
             {"warn", {"0.004"}, {}},
             {"aovs", {}, {}},
             {"anim", {"walk.x", "\"run\".x"}, {}},
             {"set", {"W\xC3\xA4lk </script>"}, {}},
             {"key-dir", {"-1,1,-1"}, {}}};
  const std::string text = check_json_text(c);
  // Numbers are numbers only where they read back as the text typed.
  EXPECT_TRUE(contains(text, "\"spp\": 4,")) << text;
  EXPECT_TRUE(contains(text, "\"fail\": \"1e-9\"")) << text;
  EXPECT_TRUE(contains(text, "\"warn\": 0.004")) << text;
  EXPECT_TRUE(contains(text, "\"aovs\": true")) << text;
  EXPECT_TRUE(contains(text, "\"frames\": \"0-24x8,30\"")) << text;
  // The version right after the schema, before what it made.
  EXPECT_TRUE(contains(
      text, "\"schema\": \"xanim-check/1\",\n  \"xanim\": \"0.1.0 (git 7c05a88d1e2f)\",\n"))
      << text;
  auto back = parse_check_json(text, "check.json");
  ASSERT_TRUE(back) << back.error().message << "\n" << text;
  EXPECT_EQ(back->xanim, c.xanim);
  EXPECT_EQ(back->command, c.command);
  EXPECT_EQ(back->input, c.input);
  EXPECT_EQ(back->files, c.files);
  EXPECT_EQ(back->frames, c.frames);
  EXPECT_EQ(back->width, 32);
  EXPECT_EQ(back->height, 18);
  EXPECT_EQ(back->spp, 4);
  ASSERT_EQ(back->flags.size(), c.flags.size());
  for (std::size_t i = 0; i < c.flags.size(); ++i) {
    EXPECT_EQ(back->flags[i].name, c.flags[i].name);
    EXPECT_EQ(back->flags[i].values, c.flags[i].values) << c.flags[i].name;
    EXPECT_EQ(back->flags[i].where.file, "check.json");
    EXPECT_GT(back->flags[i].where.line, 1);
  }
  // An empty record is still a valid file.
  EXPECT_TRUE(parse_check_json(check_json_text(CheckJson{}), "c.json"));

  TempDir dir;
  ASSERT_TRUE(write_check_json(dir.path() / "check.json", c));
  auto read = read_check_json(dir.path() / "check.json");
  ASSERT_TRUE(read && read->has_value());
  EXPECT_EQ((*read)->flags.size(), c.flags.size());
  EXPECT_FALSE(write_check_json(dir.path() / "no/such/folder/check.json", c));
}

TEST(CheckJson, ValuesAreTheSameWhenTheyReadAsTheSameNumbers) {
  auto same = [](std::string a, std::string b) {
    return same_values({"x", {a}, {}}, {"x", {b}, {}});
  };
  EXPECT_TRUE(same("0.004", "4e-3"));
  EXPECT_TRUE(same("32x18", "32x18.0"));
  EXPECT_TRUE(same("-1,1,-1", "-1.0,1,-1"));
  EXPECT_TRUE(same("30000/1001", "30000/1001"));
  EXPECT_TRUE(same("+Z", "+Z"));
  EXPECT_FALSE(same("32x18", "18x32"));
  EXPECT_FALSE(same("32x18", "32,18"));
  EXPECT_FALSE(same("+Z", "Z"));
  EXPECT_FALSE(same("a.x", "./a.x"));
  EXPECT_FALSE(same_values({"x", {"a"}, {}}, {"x", {"a", "a"}, {}}));
  EXPECT_TRUE(same_values({"aovs", {}, {}}, {"aovs", {}, {}}));
}

// A rule set as the check's command line has it.
FlagRules rules() {
  FlagRules r;
  r.selections = {"frames", "duration"};
  r.excludes["camera-from"] = {"turntable", "azimuth"};
  r.needs["camera-to"] = {"camera-from"};
  return r;
}

std::vector<std::string> names(const std::vector<Flag>& flags) {
  std::vector<std::string> out;
  for (const Flag& f : flags) out.push_back(f.name);
  return out;
}

TEST(CheckJson, StoredFlagsAreDefaultsAndContradictionsAreErrors) {
  CheckJson stored;
  stored.width = 32;
  stored.height = 18;
  stored.spp = 4;
  stored.spp_where = {"c.json", 5, 12};
  stored.flags = {{"size", {"32x18"}, {"c.json", 9, 13}},
                  {"frames", {"0-40x8"}, {"c.json", 10, 15}},
                  {"turntable", {"90"}, {"c.json", 11, 18}},
                  {"fail", {"0.004"}, {"c.json", 12, 13}}};
  // Nothing given: everything is taken.
  auto taken = flags_to_take(stored, "c.json", {}, rules(), false);
  ASSERT_TRUE(taken) << taken.error().message;
  // (and the references' sampler: the file records none, so they are the stratified sampler's)
  EXPECT_EQ(names(*taken),
            (std::vector<std::string>{"sampler", "size", "frames", "turntable", "fail"}));
  // The same values, spelled otherwise: agreed, not taken again; a selection is a choice.
  taken = flags_to_take(stored, "c.json",
                        {{"size", {"32x18"}, {}}, {"fail", {"4e-3"}, {}}, {"duration", {"1"}, {}}},
                        rules(), false);
  ASSERT_TRUE(taken) << taken.error().message;
  EXPECT_EQ(names(*taken), (std::vector<std::string>{"sampler", "turntable"}));
  // Other values: a usage error at the stored value, both values named.
  taken = flags_to_take(stored, "c.json", {{"size", {"640x360"}, {}}}, rules(), false);
  ASSERT_FALSE(taken);
  EXPECT_EQ(taken.error().kind, ErrorKind::usage);
  EXPECT_EQ(to_string(taken.error()),
            "c.json:9:13: size is 32x18, --size gives 640x360; run with --update to make new "
            "references");
  // references.spp stands for a stored spp flag.
  taken = flags_to_take(stored, "c.json", {{"spp", {"16"}, {}}}, rules(), false);
  ASSERT_FALSE(taken);
  EXPECT_EQ(to_string(taken.error()),
            "c.json:5:12: spp is 4, --spp gives 16; run with --update to make new references");
  EXPECT_TRUE(flags_to_take(stored, "c.json", {{"spp", {"4"}, {}}}, rules(), false));
  // A given flag that excludes a stored one.
  taken = flags_to_take(stored, "c.json", {{"camera-from", {"0,0,9"}, {}}}, rules(), false);
  ASSERT_FALSE(taken);
  EXPECT_EQ(to_string(taken.error()),
            "c.json:11:18: turntable is 90, which --camera-from cannot be combined with; run "
            "with --update to make new references");
  // With --update the command line wins: contradicted and excluded flags are not taken, and a
  // stored flag whose need went with them goes too.
  stored.flags.push_back({"camera-to", {"0,1,0"}, {"c.json", 13, 17}});
  taken = flags_to_take(stored, "c.json", {{"size", {"640x360"}, {}}, {"spp", {"16"}, {}}}, rules(),
                        true);
  ASSERT_TRUE(taken) << taken.error().message;
  EXPECT_EQ(names(*taken), (std::vector<std::string>{"sampler", "frames", "turntable", "fail"}));
  taken = flags_to_take(stored, "c.json", {}, rules(), false);
  ASSERT_FALSE(taken);  // camera-to stored without camera-from: a hand edit, named
  EXPECT_EQ(to_string(taken.error()),
            "c.json:13:17: camera-to is 0,1,0 but needs --camera-from, which neither the command "
            "line nor the file gives; run with --update to make new references");
  stored.flags.push_back({"camera-from", {"0,0,9"}, {"c.json", 14, 19}});
  stored.flags.erase(stored.flags.begin() + 2);  // turntable
  taken = flags_to_take(stored, "c.json", {}, rules(), false);
  ASSERT_TRUE(taken) << taken.error().message;
  EXPECT_EQ(names(*taken), (std::vector<std::string>{"sampler", "size", "frames", "fail",
                                                     "camera-to", "camera-from"}));
}

// The references' sampler (issue 25): references.sampler, or "stratified" in a file written
// before it was recorded (every reference then was stratified), is taken when --sampler is not
// given, so old references keep passing after the default became sobol; a --sampler that
// contradicts it is refused, naming the stored value's place; --update lets it win. A sampler
// kept among the flags is an ordinary stored flag.
TEST(CheckJson, TheReferencesSamplerIsTakenAndOldFilesMeanStratified) {
  const std::string head = "{\"schema\": \"xanim-check/1\",\n";
  EXPECT_EQ(error_of(head + "\"references\": {\"sampler\": \"halton\"}}"),
            "refs/check.json:2:27: references.sampler: expected \"sobol\" or \"stratified\", "
            "found \"halton\"");
  EXPECT_EQ(error_of(head + "\"references\": {\"sampler\": 1}}"),
            "refs/check.json:2:27: references.sampler: expected a string, found a number");
  EXPECT_TRUE(contains(error_of(head + "\"references\": {\"samplers\": 1}}"),
                       "(expected one of: files, frames, size, spp, sampler)"));

  auto sampler_taken = [](const std::vector<Flag>& taken) {
    for (const Flag& f : taken)
      if (f.name == "sampler") return f.values;
    return std::vector<std::string>{};
  };
  CheckJson old;  // written before references.sampler existed
  auto taken = flags_to_take(old, "c.json", {}, rules(), false);
  ASSERT_TRUE(taken) << taken.error().message;
  EXPECT_EQ(sampler_taken(*taken), std::vector<std::string>{"stratified"});
  EXPECT_TRUE(flags_to_take(old, "c.json", {{"sampler", {"stratified"}, {}}}, rules(), false));
  taken = flags_to_take(old, "c.json", {{"sampler", {"sobol"}, {}}}, rules(), false);
  ASSERT_FALSE(taken);
  EXPECT_EQ(taken.error().kind, ErrorKind::usage);
  EXPECT_EQ(to_string(taken.error()),
            "c.json: sampler is stratified, --sampler gives sobol; run with --update to make new "
            "references");
  taken = flags_to_take(old, "c.json", {{"sampler", {"sobol"}, {}}}, rules(), true);
  ASSERT_TRUE(taken) << taken.error().message;
  EXPECT_TRUE(sampler_taken(*taken).empty());

  // Recorded: its value, and its place in the file when contradicted.
  auto recorded =
      parse_check_json(head + "\"references\": {\"spp\": 4, \"sampler\": \"sobol\"}}", "c.json");
  ASSERT_TRUE(recorded) << recorded.error().message;
  EXPECT_EQ(recorded->sampler, "sobol");
  taken = flags_to_take(*recorded, "c.json", {}, rules(), false);
  ASSERT_TRUE(taken) << taken.error().message;
  EXPECT_EQ(sampler_taken(*taken), std::vector<std::string>{"sobol"});
  taken = flags_to_take(*recorded, "c.json", {{"sampler", {"stratified"}, {}}}, rules(), false);
  ASSERT_FALSE(taken);
  EXPECT_EQ(to_string(taken.error()),
            "c.json:2:37: sampler is sobol, --sampler gives stratified; run with --update to "
            "make new references");
  EXPECT_TRUE(contains(check_json_text(*recorded), "\"sampler\": \"sobol\""));
  // Kept among the flags too: that one rules, taken once.
  recorded->flags.push_back({"sampler", {"sobol"}, {"c.json", 3, 14}});
  taken = flags_to_take(*recorded, "c.json", {}, rules(), false);
  ASSERT_TRUE(taken) << taken.error().message;
  EXPECT_EQ(names(*taken), std::vector<std::string>{"sampler"});
}

//   before (on disk)      update                       kept in check.json
//   none                  --frames 0-40x8 (given)      frames 0-40x8, as typed
//   0-59 (default range)  --frames 10 (given)          none: a refresh of the default range
//   0-59 (default range)  --frames 55-70 (given)       frames 0-70: the folder's frames
//   0-40x8 (stored)       --frames 48 (given)          frames 0-48x8
//   0-40x8 (stored)       none given (taken)           frames 0-40x8, as stored
//   any                   default range                none
TEST(CheckJson, AnUpdateKeepsTheFramesTheFolderHolds) {
  auto range = [](long a, long b, long step = 1) {
    std::set<long> s;
    for (long k = a; k <= b; k += step) s.insert(k);
    return s;
  };
  const Flag given{"frames", {"0-40x8"}, {}};
  auto kept =
      frames_after_update(&given, true, nullptr, {}, {0, 8, 16, 24, 32, 40}, range(0, 40, 8));
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->values, std::vector<std::string>{"0-40x8"});
  const Flag ten{"frames", {"10"}, {}};
  EXPECT_FALSE(frames_after_update(&ten, true, nullptr, range(0, 59), {10}, range(0, 59)));
  const Flag late{"frames", {"55-70"}, {}};
  std::vector<long> late_frames;
  for (long k = 55; k <= 70; ++k) late_frames.push_back(k);
  kept = frames_after_update(&late, true, nullptr, range(0, 59), late_frames, range(0, 70));
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->values, std::vector<std::string>{"0-70"});
  const Flag stored{"frames", {"0-40x8"}, {"c.json", 3, 4}};
  const Flag more{"frames", {"48"}, {}};
  kept = frames_after_update(&more, true, &stored, range(0, 40, 8), {48}, range(0, 48, 8));
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->values, std::vector<std::string>{"0-48x8"});
  kept = frames_after_update(&stored, false, &stored, range(0, 40, 8), {0, 8, 16, 24, 32, 40},
                             range(0, 40, 8));
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->values, std::vector<std::string>{"0-40x8"});
  EXPECT_TRUE(kept->where.empty());
  EXPECT_FALSE(frames_after_update(nullptr, false, &stored, range(0, 40, 8), {0}, range(0, 59)));
}

TEST(CheckJson, FrameListsReadBackAsTheSameFrames) {
  EXPECT_EQ(frame_list_text({}), "");
  EXPECT_EQ(frame_list_text({7}), "7");
  EXPECT_EQ(frame_list_text({0, 1, 2, 3}), "0-3");
  EXPECT_EQ(frame_list_text({4, 9}), "4,9");
  EXPECT_EQ(frame_list_text({0, 8, 16, 24}), "0-24x8");
  EXPECT_EQ(frame_list_text({1, 5, 9, 10, 11, 12, 20}), "1-9x4,10-12,20");
  const std::vector<std::vector<long>> lists = {
      {0}, {3, 4}, {0, 2, 3, 5, 8, 13, 21}, {0, 10, 20, 21, 22, 40, 60, 80, 81}, {5, 100, 1000}};
  for (const std::vector<long>& frames : lists) {
    auto back = scenes::playback::parse_frame_list(frame_list_text(frames));
    ASSERT_TRUE(back) << frame_list_text(frames);
    EXPECT_EQ(*back, frames) << frame_list_text(frames);
  }
}

// What bash makes of a line: one word per line of output.
std::string words_as_bash_reads_them(const std::string& line) {
  TempDir dir;
  dir.write("line.sh", "printf '%s\\n' " + line + "\n");
  return test_support::shell_output("bash '" + (dir / "line.sh") + "'");
}

TEST(CheckJson, CommandLinesReadBackInBashAsTheirWords) {
  EXPECT_EQ(shell_word("a.x"), "a.x");
  EXPECT_EQ(shell_word("--size=32x18"), "--size=32x18");
  EXPECT_EQ(shell_word(""), "''");
  EXPECT_EQ(shell_word("it's"), "'it'\\''s'");
  const std::vector<std::string> words = {
      "xanim",       "check",  "it's here/a b.x", "$HOME",       "`id`",      "a;b",
      "*",           "~",      "\"q\"",           "W\xC3\xA4lk", "tab\there", "",
      "back\\slash", "!event", "#hash",           "<x>",         "(paren)"};
  std::string expected;
  for (const std::string& w : words) expected += w + "\n";
  EXPECT_EQ(words_as_bash_reads_them(command_line(words)), expected) << command_line(words);

  EXPECT_EQ(flag_words({"aovs", {}, {}}), std::vector<std::string>{"--aovs"});
  EXPECT_EQ(flag_words({"size", {"32x18"}, {}}), (std::vector<std::string>{"--size", "32x18"}));
  EXPECT_EQ(flag_words({"key-dir", {"-1,1,-1"}, {}}),
            std::vector<std::string>{"--key-dir=-1,1,-1"});
  EXPECT_EQ(flag_words({"anim", {"a.x", "b.x"}, {}}),
            (std::vector<std::string>{"--anim", "a.x", "--anim", "b.x"}));
}

}  // namespace
}  // namespace xanim::scenes::check
