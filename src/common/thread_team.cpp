#include "pcl_greenseg/common/thread_team.h"

#include <algorithm>
#include <system_error>

namespace pcl_greenseg {

ThreadTeam::~ThreadTeam() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& worker : workers_) worker.join();
}

std::size_t ThreadTeam::workers() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return workers_.size();
}

void ThreadTeam::runShare(std::size_t share) {
  try {
    invoke_(work_, share);
  } catch (...) {
    // Shares past kMaxThreadTeam run on the caller, as share 0 does: they share its slot.
    std::exception_ptr& slot = failures_[share < kMaxThreadTeam ? share : 0];
    if (!slot) slot = std::current_exception();
  }
}

void ThreadTeam::dispatch(std::size_t count, Invoke invoke, const void* work) {
  if (count == 0) return;
  const std::size_t wanted = std::min(count, kMaxThreadTeam) - 1;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (workers_.size() < wanted) {
      workers_.reserve(kMaxThreadTeam - 1);
      try {
        // A new worker is told the current call number, so it waits for the next one: the
        // call below, which it must not miss.
        while (workers_.size() < wanted)
          workers_.emplace_back(&ThreadTeam::serve, this, workers_.size(), generation_);
      } catch (const std::system_error&) {
        // Fewer workers: their shares run on the caller below.
      }
    }
    invoke_ = invoke;
    work_ = work;
    helpers_ = std::min(wanted, workers_.size());
    unfinished_ = helpers_;
    for (auto& failure : failures_) failure = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  runShare(0);
  for (std::size_t t = helpers_ + 1; t < count; ++t) runShare(t);
  {
    std::unique_lock<std::mutex> lock(mutex_);
    finished_.wait(lock, [this] { return unfinished_ == 0; });
  }
  for (const auto& failure : failures_)
    if (failure) std::rethrow_exception(failure);
}

void ThreadTeam::serve(std::size_t index, std::size_t generation) {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    wake_.wait(lock, [this, generation] { return stopping_ || generation_ != generation; });
    if (stopping_) return;
    generation = generation_;
    if (index >= helpers_) continue;
    lock.unlock();
    runShare(index + 1);
    lock.lock();
    if (--unfinished_ == 0) finished_.notify_one();
  }
}

}  // namespace pcl_greenseg
