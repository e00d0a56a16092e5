// SPDX-License-Identifier: BSD-3-Clause
// Heap allocations counted program-wide by the replaced operator new of test_tracking.cpp,
// for the tests that check that a tracker frame allocates nothing after warm-up.
#pragma once

namespace abcm_test {
/// Number of operator new calls so far (all threads).
long allocation_count();
}  // namespace abcm_test
