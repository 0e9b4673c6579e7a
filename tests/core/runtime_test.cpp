#include "core/runtime.h"

#include <gtest/gtest.h>
#include <sched.h>
#include <stdlib.h>

#include <optional>
#include <string>

namespace sa {
namespace {

// Sets or clears OMP_NUM_THREADS for one test, restoring it after.
class OmpNumThreads {
 public:
  explicit OmpNumThreads(const char* value) {
    if (const char* v = std::getenv("OMP_NUM_THREADS")) saved_ = v;
    if (value)
      setenv("OMP_NUM_THREADS", value, 1);
    else
      unsetenv("OMP_NUM_THREADS");
  }
  ~OmpNumThreads() {
    if (saved_)
      setenv("OMP_NUM_THREADS", saved_->c_str(), 1);
    else
      unsetenv("OMP_NUM_THREADS");
  }

 private:
  std::optional<std::string> saved_;
};

TEST(Runtime, ThreadsFollowOmpNumThreads) {
  {
    OmpNumThreads env("3");
    EXPECT_EQ(available_threads(), 3);
  }
  {
    OmpNumThreads env("4,2");  // a list: the outer level counts
    EXPECT_EQ(available_threads(), 4);
  }
  OmpNumThreads env("many");  // not a number: as if unset
  cpu_set_t mask;
  ASSERT_EQ(sched_getaffinity(0, sizeof(mask), &mask), 0);
  EXPECT_EQ(available_threads(), CPU_COUNT(&mask));
}

TEST(Runtime, ThreadsFollowTheAffinityMask) {
  OmpNumThreads env(nullptr);
  cpu_set_t saved, one;
  ASSERT_EQ(sched_getaffinity(0, sizeof(saved), &saved), 0);
  int first = 0;
  while (!CPU_ISSET(first, &saved)) ++first;
  CPU_ZERO(&one);
  CPU_SET(first, &one);
  ASSERT_EQ(sched_setaffinity(0, sizeof(one), &one), 0);  // as `taskset -c <first>` would
  EXPECT_EQ(available_threads(), 1);
  ASSERT_EQ(sched_setaffinity(0, sizeof(saved), &saved), 0);
  EXPECT_EQ(available_threads(), CPU_COUNT(&saved));
  EXPECT_EQ(apply_runtime(RuntimeConfig{}).threads, CPU_COUNT(&saved));
  RuntimeConfig two;
  two.threads = 2;
  EXPECT_EQ(apply_runtime(two).threads, 2);  // an explicit runtime.threads wins
}

}  // namespace
}  // namespace sa
