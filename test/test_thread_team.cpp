// runThreads: every share runs exactly once, on as many threads as it could start, and a
// share's exception reaches the caller only after the others have finished.
#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

#include "pcl_greenseg/thread_team.h"

namespace pcl_greenseg::test {
namespace {

TEST(ThreadTeam, EveryShareRunsOnceAndShareZeroOnTheCaller) {
  for (const std::size_t count : {std::size_t{0}, std::size_t{1}, std::size_t{5}}) {
    std::vector<std::atomic<int>> runs(count);
    std::thread::id zero;
    runThreads(count, [&](std::size_t t) {
      ++runs[t];
      if (t == 0) zero = std::this_thread::get_id();
    });
    for (std::size_t t = 0; t < count; ++t) EXPECT_EQ(runs[t].load(), 1) << t << " of " << count;
    if (count > 0) {
      EXPECT_EQ(zero, std::this_thread::get_id());
    }
  }
}

TEST(ThreadTeam, SharesBeyondTheTeamRunOnTheCaller) {
  const std::size_t count = kMaxThreadTeam + 44;
  std::vector<std::atomic<int>> runs(count);
  std::atomic<std::size_t> on_caller{0};
  const auto caller = std::this_thread::get_id();
  runThreads(count, [&](std::size_t t) {
    ++runs[t];
    if (std::this_thread::get_id() == caller) ++on_caller;
  });
  for (std::size_t t = 0; t < count; ++t) ASSERT_EQ(runs[t].load(), 1) << t;
  EXPECT_GE(on_caller.load(), 45U);  // share 0 and the 44 past the team at least
}

TEST(ThreadTeam, AnExceptionComesBackAfterEveryShareFinished) {
  std::atomic<int> finished{0};
  const auto work = [&](std::size_t t) {
    if (t == 2) throw std::runtime_error("share 2");
    if (t == 3) throw std::logic_error("share 3");
    ++finished;
  };
  try {
    runThreads(6, work);
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "share 2");  // the lowest failing share's
  }
  EXPECT_EQ(finished.load(), 4);
}

}  // namespace
}  // namespace pcl_greenseg::test
