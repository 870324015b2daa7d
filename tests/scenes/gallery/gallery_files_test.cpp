// SPDX-License-Identifier: MIT
// Which files a gallery shows and what it calls them (scenes/gallery/gallery_files.h).
#include "scenes/gallery/gallery_files.h"

#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "tests/support/files.h"

namespace xanim::scenes::gallery {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> names(const std::vector<GalleryFile>& files) {
  std::vector<std::string> out;
  for (const GalleryFile& f : files) out.push_back(f.name);
  return out;
}

TEST(FindModels, AMissingInputIsAnInputErrorNamingIt) {
  test_support::TempDir dir;
  auto found = find_models({dir / "nowhere"});
  ASSERT_FALSE(found);
  EXPECT_EQ(found.error().kind, ErrorKind::input);
  EXPECT_EQ(found.error().message, dir / "nowhere" + ": no such file or folder");
}

TEST(FindModels, NoFileFoundIsAnInputErrorNamingTheFoldersAndPatterns) {
  test_support::TempDir dir;
  dir.write("a.txt", "");
  auto found = find_models({dir.path().string()}, {{"*.nothing"}, {}});
  ASSERT_FALSE(found);
  EXPECT_EQ(found.error().message,
            "found no .x file under " + dir.path().string() + " matching --glob *.nothing");
}

TEST(FindModels, FindsDotXAndDotCapitalXFilesRecursivelyButNeverAFolderNamedDotX) {
  test_support::TempDir dir;
  fs::create_directories(dir.path() / "sub/.x");
  fs::create_directories(dir.path() / "out/files");
  dir.write("b.X", "");
  dir.write("a.x", "");
  dir.write("sub/c.x", "");
  dir.write("sub/.x/d.x", "");
  dir.write("sub/e.xx", "");
  dir.write("notes.txt", "");
  dir.write("out/files/old.x", "");  // the gallery's own folder
  fs::create_symlink(dir.path() / "a.x", dir.path() / "link.x");
  fs::create_directory_symlink(dir.path() / "sub", dir.path() / "loop");
  FindOptions options;
  options.exclude = dir.path() / "out";
  auto found = find_models({dir.path().string()}, options);
  ASSERT_TRUE(found) << to_string(found.error());
  const std::string d = dir.path().string();
  // a.x and link.x are one file: the first spelling in name order is kept.
  EXPECT_EQ(names(*found),
            (std::vector<std::string>{d + "/a.x", d + "/b.X", d + "/sub/.x/d.x", d + "/sub/c.x"}));
}

TEST(FindModels, GlobsFilterFoundFilesButNotFilesGivenByName) {
  test_support::TempDir dir;
  fs::create_directories(dir.path() / "chars");
  dir.write("chars/hero.x", "");
  dir.write("props.x", "");
  dir.write("given.bin", "");
  auto found = find_models({dir.path().string(), dir / "given.bin"}, {{"chars/*"}, {}});
  ASSERT_TRUE(found) << to_string(found.error());
  EXPECT_EQ(names(*found), (std::vector<std::string>{dir / "chars/hero.x", dir / "given.bin"}));
  // '*' crosses folders.
  found = find_models({dir.path().string()}, {{"*hero*"}, {}});
  ASSERT_TRUE(found);
  EXPECT_EQ(names(*found), std::vector<std::string>{dir / "chars/hero.x"});
}

TEST(FileId, IsSafeInUrlsAndShellsAndDistinctForDistinctNames) {
  const std::string id = file_id("in/<img src=x onerror=alert(1)>.x");
  EXPECT_EQ(id.substr(0, id.size() - 9), "in__img_src_x_onerror_alert_1__.x");
  EXPECT_EQ(
      id.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789-_."),
      std::string::npos);
  EXPECT_NE(file_id("a/b.x"), file_id("a_b.x"));  // same readable part, other hash
  EXPECT_EQ(file_id("-.x").front(), '_');         // never an option, never hidden
  EXPECT_LE(file_id(std::string(300, 'a') + ".x").size(), 48u + 9u);
}

TEST(FileHash, IsFnv1aOfTheBytes) {
  // The FNV-1a 64 test vectors.
  EXPECT_EQ(fnv1a64_hex(""), "cbf29ce484222325");
  EXPECT_EQ(fnv1a64_hex("a"), "af63dc4c8601ec8c");
  test_support::TempDir dir;
  std::uintmax_t size = 0;
  auto h = file_hash(dir.write("a.x", "a"), &size);
  ASSERT_TRUE(h);
  EXPECT_EQ(*h, "af63dc4c8601ec8c");
  EXPECT_EQ(size, 1u);
  EXPECT_FALSE(file_hash(dir / "missing.x"));
}

}  // namespace
}  // namespace xanim::scenes::gallery
