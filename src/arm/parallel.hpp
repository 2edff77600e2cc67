#pragma once
/// @file
/// Internal to src/arm: a parallel loop for the precomputations (sample validity, edge
/// checks, grasp IK, labels). Each index writes only its own result slot, so the outcome does not
/// depend on how indices are scheduled over the threads: results are deterministic.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace rearrange::arm {

/// Calls fn(i) for every i in [0, n) on up to `threads` threads (the calling thread included).
/// The first exception thrown by fn is rethrown once every thread has stopped.
template <typename Fn>
void parallelFor(std::size_t n, int threads, const Fn& fn) {
  const std::size_t workers =
      std::min<std::size_t>(n, static_cast<std::size_t>(std::max(threads, 1)));
  if (workers <= 1) {
    for (std::size_t i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex errorMutex;
  auto work = [&] {
    for (std::size_t i = next++; i < n && !failed; i = next++) {
      try {
        fn(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(errorMutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < workers; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace rearrange::arm
