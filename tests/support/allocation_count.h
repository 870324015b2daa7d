// SPDX-License-Identifier: MIT
// The allocations of a whole test binary, counted, so that a test can show that a hot path
// allocates nothing:
//   const long before = test_support::allocations();
//   ...the hot path...
//   EXPECT_EQ(test_support::allocations(), before);
// A binary opts in by linking xanim::test_allocation_count, which replaces the global operator
// new and delete of that binary (they only count: memory still comes from malloc and goes back
// to free). Under AddressSanitizer, whose own operator new and delete must stay so that it can
// check that each delete matches its new, nothing is replaced: the sanitizer's allocation hook
// counts instead, and it counts malloc, calloc and realloc too, so the check there is stricter.
#pragma once

namespace xanim::test_support {

// Allocations since the program started (under AddressSanitizer: since static initialisation
// installed the hook). Any thread; the count is atomic.
long allocations();

}  // namespace xanim::test_support
