// runThreads and ThreadTeam: every share runs exactly once, on as many threads as could be
// started, and a share's exception reaches the caller only after the others have finished;
// a ThreadTeam keeps its workers from call to call.
#include <gtest/gtest.h>

#include <atomic>
#include <iterator>
#include <stdexcept>
#include <thread>
#include <vector>

#include "pcl_greenseg/common/thread_team.h"

namespace pcl_greenseg::test {
namespace {

// kMaxThreadTeam + 44 shares through `run`: each runs once, share 0 and the 44 past the
// team at least on the caller.
template <typename Run>
void expectSharesBeyondTheTeamOnTheCaller(const Run& run) {
  const std::size_t count = kMaxThreadTeam + 44;
  std::vector<std::atomic<int>> runs(count);
  std::atomic<std::size_t> on_caller{0};
  const auto caller = std::this_thread::get_id();
  run(count, [&](std::size_t t) {
    ++runs[t];
    if (std::this_thread::get_id() == caller) ++on_caller;
  });
  for (std::size_t t = 0; t < count; ++t) ASSERT_EQ(runs[t].load(), 1) << t;
  EXPECT_GE(on_caller.load(), 45U);
}

// Six shares through `run`, shares 2 and 3 throwing: share 2's exception comes back, after
// the other four have finished.
template <typename Run>
void expectTheLowestFailureAfterTheRest(const Run& run) {
  std::atomic<int> finished{0};
  const auto work = [&](std::size_t t) {
    if (t == 2) throw std::runtime_error("share 2");
    if (t == 3) throw std::logic_error("share 3");
    ++finished;
  };
  try {
    run(6, work);
    FAIL() << "no exception";
  } catch (const std::runtime_error& error) {
    EXPECT_STREQ(error.what(), "share 2");
  }
  EXPECT_EQ(finished.load(), 4);
}

TEST(RunThreads, EveryShareRunsOnceAndShareZeroOnTheCaller) {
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

TEST(RunThreads, SharesBeyondTheTeamRunOnTheCaller) {
  expectSharesBeyondTheTeamOnTheCaller(
      [](std::size_t count, const auto& work) { runThreads(count, work); });
}

TEST(RunThreads, AnExceptionComesBackAfterEveryShareFinished) {
  expectTheLowestFailureAfterTheRest(
      [](std::size_t count, const auto& work) { runThreads(count, work); });
}

TEST(ThreadTeam, EveryShareOfEveryCallRunsOnceOnWorkersItKeeps) {
  ThreadTeam team;
  const auto caller = std::this_thread::get_id();
  // Growing, shrinking and growing again: workers are started only past the most so far.
  const std::size_t counts[] = {0, 1, 3, 2, 5, 1, 5, 4, 2, 5};
  const std::size_t workers_after[] = {0, 0, 2, 2, 4, 4, 4, 4, 4, 4};
  for (std::size_t c = 0; c < std::size(counts); ++c) {
    const std::size_t count = counts[c];
    std::vector<std::atomic<int>> runs(count);
    std::vector<std::thread::id> ids(count);
    team.run(count, [&](std::size_t t) {
      ++runs[t];
      ids[t] = std::this_thread::get_id();
    });
    for (std::size_t t = 0; t < count; ++t)
      EXPECT_EQ(runs[t].load(), 1) << "share " << t << " of call " << c;
    if (count > 0) {
      EXPECT_EQ(ids[0], caller);
    }
    for (std::size_t t = 1; t < count; ++t) EXPECT_NE(ids[t], caller) << "share " << t;
    EXPECT_EQ(team.workers(), workers_after[c]) << "after call " << c;
  }
}

TEST(ThreadTeam, AnExceptionComesBackAfterEveryShareFinishedAndTheTeamCarriesOn) {
  ThreadTeam team;
  expectTheLowestFailureAfterTheRest(
      [&team](std::size_t count, const auto& work) { team.run(count, work); });
  // The failure is not carried into the next call.
  std::atomic<int> runs{0};
  team.run(6, [&](std::size_t) { ++runs; });
  EXPECT_EQ(runs.load(), 6);
}

TEST(ThreadTeam, ACopyHasWorkersOfItsOwn) {
  ThreadTeam team;
  team.run(3, [](std::size_t) {});
  ASSERT_EQ(team.workers(), 2U);
  ThreadTeam copy(team);
  EXPECT_EQ(copy.workers(), 0U);
  std::atomic<int> runs{0};
  copy.run(2, [&](std::size_t) { ++runs; });
  team.run(3, [&](std::size_t) { ++runs; });
  EXPECT_EQ(runs.load(), 5);
  EXPECT_EQ(copy.workers(), 1U);
  EXPECT_EQ(team.workers(), 2U);
}

TEST(ThreadTeam, SharesBeyondTheTeamRunOnTheCaller) {
  ThreadTeam team;
  expectSharesBeyondTheTeamOnTheCaller(
      [&team](std::size_t count, const auto& work) { team.run(count, work); });
  EXPECT_LE(team.workers(), kMaxThreadTeam - 1);
}

}  // namespace
}  // namespace pcl_greenseg::test
