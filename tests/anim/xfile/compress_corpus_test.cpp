// SPDX-License-Identifier: MIT
// Compression of every animation set of the shared corpus (anim/compressed_set.h) at the
// reference precision H/18000 with virtual vertices at H/60: the world-space bound holds at every
// grid time (every key and three times between), and the four sets the issue measured ACL 2.1 on
// come out smaller than ACL's bytes. Here rather than in tests/anim because it loads .X files.
#include "anim/compressed_set.h"
#include "anim/compression_error.h"
#include "anim/xfile/loader.h"
#include "tests/support/corpus.h"

#include <gtest/gtest.h>

#include <map>
#include <string>

namespace xanim::anim::xfile {
namespace {

struct CorpusSet {
  const char* file;
  std::map<std::string, std::size_t> acl_bytes;  // set name → ACL's bytes (0: not measured)
};

TEST(CompressCorpus, EverySetHoldsTheBoundAndTheMeasuredOnesBeatAcl) {
  XANIM_REQUIRE_CORPUS("dxsdk/tiny.x", "assimp/Testwuson.X", "assimp/BCN_Epileptic.X",
                       "assimp/anim_test.x");
  const CorpusSet files[] = {
      {"dxsdk/tiny.x", {{"", 9607}}},
      {"assimp/Testwuson.X", {{"Wuson_Run", 4925}, {"Wuson_Walk", 13372}}},
      {"assimp/BCN_Epileptic.X", {{"Epileptisch", 9641}}},
      {"assimp/anim_test.x", {}},
  };
  for (const CorpusSet& f : files) {
    auto model = load_file(test_support::corpus_dir() / f.file);
    ASSERT_TRUE(model) << to_string(model.error());
    ASSERT_FALSE(model->animation_sets.empty()) << f.file;
    for (const auto& set : model->animation_sets) {
      const std::string label = std::string(f.file) + " \"" + std::string(set->name()) + "\"";
      const double h = model_size(*set, &model->hierarchy);
      const CompressTarget target = CompressTarget::error(default_precision(h));
      auto compressed = compress_set(*set, CompressFlags::standard, target, &model->hierarchy);
      ASSERT_TRUE(compressed) << label << ": " << compressed.error().message;
      ErrorMeasureOptions o;
      o.shell_distance = default_shell_distance(h);
      o.hierarchy = &model->hierarchy;
      o.keep_series = false;
      auto report = measure_error(*set, **compressed, o);
      ASSERT_TRUE(report) << label;
      EXPECT_LE(report->max, default_precision(h))
          << label << " at frame \"" << report->outputs[report->max_output].name << "\", "
          << report->max_time_s << " s";
      const std::size_t bytes = (*compressed)->compressed_data().size();
      EXPECT_LT(bytes, raw_key_bytes(*set)) << label;
      const auto acl = f.acl_bytes.find(std::string(set->name()));
      if (acl != f.acl_bytes.end()) {
        EXPECT_LT(bytes, acl->second) << label;
      }
    }
  }
}

}  // namespace
}  // namespace xanim::anim::xfile
