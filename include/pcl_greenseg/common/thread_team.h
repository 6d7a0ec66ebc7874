#pragma once

#include <algorithm>
#include <array>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace pcl_greenseg {

/// At most this many threads work on one call (the caller included); further shares run on
/// the caller.
constexpr std::size_t kMaxThreadTeam = 256;

/// Runs work(0) .. work(count - 1) at once, work(0) on the calling thread, and returns when
/// all have, on worker threads it keeps between calls, for work that comes again and again
/// (every frame of a stream): a call starts only the workers no earlier call has, so a
/// stream of calls of one size starts no thread and allocates nothing. A share no worker can
/// take (the system is out of threads, or more than kMaxThreadTeam were asked for) runs on
/// the calling thread after its own, so the work is always done, only with fewer threads. An
/// exception a share throws (bad_alloc) is rethrown once every share has finished, the
/// lowest failing share's. One caller at a time. A copy starts with no workers of its own
/// (an object that owns a team stays copyable, and its copies never share threads).
/// The threads for `units` pieces of work when `requested` are asked for (0 = one per
/// hardware thread): at least one, at most one per piece and kMaxThreadTeam.
inline std::size_t teamSize(std::size_t requested, std::size_t units) {
  const std::size_t hardware = std::max(1U, std::thread::hardware_concurrency());
  return std::max<std::size_t>(
      1, std::min({requested == 0 ? hardware : requested, units, kMaxThreadTeam}));
}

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

/// A ThreadTeam for one call: for work done once (a batch of files), not per frame.
template <typename Work>
void runThreads(std::size_t count, const Work& work) {
  ThreadTeam team;
  team.run(count, work);
}

}  // namespace pcl_greenseg
