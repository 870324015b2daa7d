// SPDX-License-Identifier: MIT
// main() of the real-Slurm tests: when a private cluster cannot be started here (not root,
// Slurm not installed), say so on one line that ctest's SKIP_REGULAR_EXPRESSION recognises and
// run nothing, so the tests show as skipped with the reason, never as passed. Only this case
// is reported as a skip: a test that fails while Slurm is available fails.
#include <cstdio>

#include <gtest/gtest.h>

#include "slurm_cluster.h"

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  if (auto reason = xanim::scenes::farm::test::SlurmCluster::unavailable({})) {
    std::printf("xanim farm tests skipped: %s\n", reason->c_str());
    return 0;
  }
  return RUN_ALL_TESTS();
}
