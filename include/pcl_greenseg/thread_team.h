#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <exception>
#include <system_error>
#include <thread>

namespace pcl_greenseg {

/// Runs work(0) .. work(count - 1) at once, work(0) on the calling thread, and returns when
/// all have. A share whose thread cannot be started (the system is out of threads, or more
/// than kMaxThreadTeam were asked for) is run on the calling thread after its own, so the
/// work is always done, only with fewer threads. An exception a share throws (bad_alloc) is
/// rethrown here once every share has finished, the first share's first. Nothing is
/// allocated but the threads themselves.
constexpr std::size_t kMaxThreadTeam = 256;

template <typename Work>
void runThreads(std::size_t count, const Work& work) {
  std::array<std::exception_ptr, kMaxThreadTeam> failures;
  const auto share = [&work, &failures](std::size_t t) {
    try {
      work(t);
    } catch (...) {
      // Shares past the team run on the calling thread, as share 0 does: they share its slot.
      std::exception_ptr& slot = failures[t < kMaxThreadTeam ? t : 0];
      if (!slot) slot = std::current_exception();
    }
  };
  std::array<std::thread, kMaxThreadTeam> team;
  std::size_t started = 1;
  try {
    for (; started < std::min(count, kMaxThreadTeam); ++started)
      team[started] = std::thread(share, started);
  } catch (const std::system_error&) {
    // Fewer threads: the shares from `started` on run below.
  }
  if (count > 0) share(0);
  for (std::size_t t = started; t < count; ++t) share(t);
  for (std::size_t t = 1; t < started; ++t) team[t].join();
  for (const auto& failure : failures)
    if (failure) std::rethrow_exception(failure);
}

}  // namespace pcl_greenseg
