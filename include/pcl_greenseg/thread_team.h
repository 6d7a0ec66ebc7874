#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <system_error>
#include <thread>

namespace pcl_greenseg {

/// Runs work(0) .. work(count - 1) at once, work(0) on the calling thread, and returns when
/// all have. A share whose thread cannot be started (the system is out of threads, or more
/// than kMaxThreadTeam were asked for) is run on the calling thread after its own, so the
/// work is always done, only with fewer threads. `work` must not throw. Nothing is allocated
/// but the threads themselves.
constexpr std::size_t kMaxThreadTeam = 256;

template <typename Work>
void runThreads(std::size_t count, const Work& work) {
  std::array<std::thread, kMaxThreadTeam> team;
  std::size_t started = 1;
  try {
    for (; started < std::min(count, kMaxThreadTeam); ++started)
      team[started] = std::thread(work, started);
  } catch (const std::system_error&) {
    // Fewer threads: the shares from `started` on run below.
  }
  if (count > 0) work(std::size_t{0});
  for (std::size_t t = started; t < count; ++t) work(t);
  for (std::size_t t = 1; t < started; ++t) team[t].join();
}

}  // namespace pcl_greenseg
