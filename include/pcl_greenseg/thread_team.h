#pragma once

#include <algorithm>
#include <array>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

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

/// runThreads with its worker threads kept between calls, for work that comes again and
/// again (every frame of a stream): a call starts only the workers no earlier call has, so a
/// stream of calls of one size starts no thread and allocates nothing. Same contract as
/// runThreads: work(0) on the caller, shares a worker cannot take run on the caller, the
/// lowest failing share's exception rethrown once every share has finished. One caller at a
/// time. A copy starts with no workers of its own (an object that owns a team stays copyable,
/// and its copies never share threads).
class ThreadTeam {
 public:
  ThreadTeam() = default;
  ThreadTeam(const ThreadTeam& /*other*/) {}
  /// Assignment keeps this team's own workers: nothing is taken from the other, so self
  /// assignment needs no care either.
  // NOLINTBEGIN(bugprone-unhandled-self-assignment)
  // cppcheck-suppress operatorEqVarError
  ThreadTeam& operator=(const ThreadTeam& /*other*/) { return *this; }
  // NOLINTEND(bugprone-unhandled-self-assignment)
  ~ThreadTeam();

  template <typename Work>
  void run(std::size_t count, const Work& work) {
    dispatch(
        count, [](const void* w, std::size_t t) { (*static_cast<const Work*>(w))(t); }, &work);
  }

  /// Worker threads started so far (the caller is not one).
  std::size_t workers() const;

 private:
  using Invoke = void (*)(const void* work, std::size_t share);

  void dispatch(std::size_t count, Invoke invoke, const void* work);
  /// Worker `index` takes share index + 1 of every call that has one for it.
  void serve(std::size_t index, std::size_t generation);
  void runShare(std::size_t share);

  mutable std::mutex mutex_;
  std::condition_variable wake_, finished_;
  std::vector<std::thread> workers_;
  std::size_t generation_ = 0;  ///< calls so far: a worker's cue
  std::size_t helpers_ = 0;     ///< workers with a share in this call
  std::size_t unfinished_ = 0;  ///< of those, still running
  bool stopping_ = false;
  Invoke invoke_ = nullptr;
  const void* work_ = nullptr;
  std::array<std::exception_ptr, kMaxThreadTeam> failures_;
};

}  // namespace pcl_greenseg
