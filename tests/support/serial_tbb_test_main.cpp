// The test main of the ThreadSanitizer build (tests/CMakeLists.txt links it instead of
// gtest_main there). TBB's worker pool lives in the uninstrumented libtbb, so TSan cannot see how
// it hands a parallel_for's work to its workers and back, and reports TBB's own work stealing
// as races. The thread tests check our threads (mapping, detection, prefetch, the background
// global BA, signals), not TBB's; with TBB limited to one thread every parallel_for runs inline
// on the thread that called it, so those bodies are still checked, against our other threads.
#include <gtest/gtest.h>
#include <oneapi/tbb/global_control.h>

int main(int argc, char** argv) {
  const tbb::global_control serial(tbb::global_control::max_allowed_parallelism, 1);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
