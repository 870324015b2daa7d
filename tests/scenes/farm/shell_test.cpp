// SPDX-License-Identifier: MIT
// Quoting for batch scripts (scenes/farm/shell.h). Shell words are checked with the reader
// that matters, bash itself; #SBATCH values are checked against the real sbatch in
// slurm_behaviour_test.cpp (SlurmBehaviour.DirectiveQuotingAsSbatchReadsIt).
#include "scenes/farm/shell.h"

#include <gtest/gtest.h>

#include "scenes/farm/process.h"

namespace xanim::scenes::farm {
namespace {

const std::vector<std::string> kAwkwardWords = {
    "",     "plain", "with space",  "it's",      "\"double\"", "$HOME", "${x:-y}",
    "`id`", "$(id)", "back\\slash", "new\nline", "tab\there",  "*",     "?",
    "[a]",  "~root", "!!",          ";&|<>()",   "#comment",   "-n",    "--frames",
    "é ü",  "'",     "''",          "a'b'c",     "\\'",        "%04d",  "frame.####.exr"};

TEST(ShellQuote, BareWordsStayBare) {
  EXPECT_EQ(shell_quote("plain"), "plain");
  EXPECT_EQ(shell_quote("/abs/path/frame.####.exr"), "'/abs/path/frame.####.exr'");
  EXPECT_EQ(shell_quote("/abs/path-1/x_2.exr"), "/abs/path-1/x_2.exr");
  EXPECT_EQ(shell_quote("--size=160x90"), "--size=160x90");
  EXPECT_EQ(shell_quote("a,b:c@d%e+f"), "a,b:c@d%e+f");
}

TEST(ShellQuote, EverythingElseIsSingleQuoted) {
  EXPECT_EQ(shell_quote(""), "''");
  EXPECT_EQ(shell_quote("with space"), "'with space'");
  EXPECT_EQ(shell_quote("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quote("$HOME"), "'$HOME'");
  EXPECT_EQ(shell_join({"a", "b c", ""}), "a 'b c' ''");
}

// bash reads every quoted word back byte for byte: printf '%s\0' WORDS prints them
// NUL-separated, as bash parsed them.
TEST(ShellQuote, BashReadsTheWordsBack) {
  const std::string script = "printf '%s\\0' " + shell_join(kAwkwardWords);
  auto result = run_process({"bash", "-c", script});
  ASSERT_TRUE(result) << result.error().message;
  ASSERT_TRUE(result->succeeded()) << describe_failure(*result);
  std::vector<std::string> words;
  std::string::size_type begin = 0;
  for (std::string::size_type end; (end = result->out.find('\0', begin)) != std::string::npos;
       begin = end + 1) {
    words.push_back(result->out.substr(begin, end - begin));
  }
  EXPECT_EQ(words, kAwkwardWords);
}

TEST(SbatchDirectiveQuote, RejectsWhatSbatchCannotCarry) {
  for (const std::string& bad :
       std::vector<std::string>{"a\\b", "a\nb", "a\rb", std::string("a\0b", 3)}) {
    auto quoted = sbatch_directive_quote(bad);
    ASSERT_FALSE(quoted);
    EXPECT_NE(quoted.error().message.find("which an #SBATCH line cannot carry"), std::string::npos)
        << quoted.error().message;
  }
  EXPECT_NE(sbatch_directive_quote("a\\b").error().message.find("a backslash"), std::string::npos);
  EXPECT_NE(sbatch_directive_quote("a\nb").error().message.find("a line break"), std::string::npos);
}

TEST(SbatchDirectiveQuote, DoubleQuotesWithEscapedQuotes) {
  EXPECT_EQ(*sbatch_directive_quote("/tmp/a b/log-%A_%a.txt"), "\"/tmp/a b/log-%A_%a.txt\"");
  EXPECT_EQ(*sbatch_directive_quote("it's \"x\""), "\"it's \\\"x\\\"\"");
  EXPECT_EQ(*sbatch_directive_quote(""), "\"\"");
}

TEST(SlurmFilenameEscape, DoublesPercentSigns) {
  EXPECT_EQ(slurm_filename_escape("/out/100%/log"), "/out/100%%/log");
  EXPECT_EQ(slurm_filename_escape("%%"), "%%%%");
  EXPECT_EQ(slurm_filename_escape("/plain"), "/plain");
}

}  // namespace
}  // namespace xanim::scenes::farm
