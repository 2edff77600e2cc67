#pragma once
// Long calls of the module run on a worker thread with the GIL released, so other Python threads
// run meanwhile; the calling thread wakes every kSignalPoll, takes the GIL and runs the signal
// handlers (PyErr_CheckSignals()): a Ctrl-C cancels the call's Termination, the worker returns
// soon after (the planners check it as they check their deadlines) and KeyboardInterrupt is
// raised. Work that takes no Termination (loading or building an environment) runs to its end
// first.

#include <pybind11/pybind11.h>

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <utility>

#include "rearrange/core/termination.hpp"

namespace rearrange::python {

/// How often a waiting call checks for signals: short enough that Ctrl-C feels immediate.
constexpr std::chrono::milliseconds kSignalPoll{50};

/// Runs `work()` (which must not touch Python objects) on a worker thread, the GIL released,
/// until it returns; a signal handler that raises (Ctrl-C: KeyboardInterrupt) cancels
/// `cancellation`, and its exception is raised once the worker has returned. An exception of
/// `work` is rethrown here.
template <class Work>
void runInterruptibly(const Termination& cancellation, Work&& work) {
  std::exception_ptr failure;
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  bool interrupted = false;
  {
    pybind11::gil_scoped_release release;
    std::thread worker([&] {
      try {
        work();
      } catch (...) {
        failure = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mutex);
      done = true;
      finished.notify_one();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!finished.wait_for(lock, kSignalPoll, [&] { return done; })) {
      if (interrupted) continue;
      lock.unlock();
      {
        // The exception a handler raises stays set on this thread until it is thrown below.
        pybind11::gil_scoped_acquire acquire;
        interrupted = PyErr_CheckSignals() != 0;
      }
      if (interrupted) cancellation.cancel();
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (interrupted) throw pybind11::error_already_set();
  if (failure) std::rethrow_exception(failure);
}

/// runInterruptibly() for work without a Termination: Ctrl-C is raised once it returns.
template <class Work>
void runWithoutGil(Work&& work) {
  runInterruptibly(Termination::never(), std::forward<Work>(work));
}

}  // namespace rearrange::python
