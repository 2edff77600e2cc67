#pragma once
/// @file
/// When a planner or primitive must stop: a wall-clock deadline, a cap on counted work, a
/// cancellation from another thread (Ctrl-C in the Python module), or any of them. Passed by
/// value into every solve/extend call (OMPL's PlannerTerminationCondition, as a value). Copies
/// share one work counter and one cancellation, so work counted by a primitive inside a task
/// planner counts against the planner's cap, and cancelling any copy stops them all. Work units
/// are: one task-planner iteration, one primitive search node (an mRS recursion or an fmRS MCR
/// query). With only a work cap, runs are deterministic.

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>

#include "rearrange/core/error.hpp"

namespace rearrange {

/// @brief When to stop: a wall-clock deadline, a cap on counted work, a cancellation, or any of
/// them; passed by value into every solve and extend call.
class Termination {
 public:
  using Clock = std::chrono::steady_clock;

  /// Never stops on its own.
  static Termination never() { return Termination(); }
  /// Stops `seconds` after now.
  static Termination afterSeconds(double seconds) { return Termination().withTimeLimit(seconds); }
  /// Stops once `units` units of work have been counted.
  static Termination afterWork(std::uint64_t units) { return Termination().withWorkLimit(units); }

  /// This condition with a deadline `seconds` from now added (the earlier deadline wins).
  /// A limit beyond what the clock can represent (1e10 s, infinity) adds no deadline; a
  /// negative one is a deadline already passed. The duration is converted in floating point
  /// and compared before any integer conversion, so no limit overflows.
  /// @throws Error(InvalidArgument) for NaN.
  Termination withTimeLimit(double seconds) const {
    if (std::isnan(seconds))
      throw Error(ErrorKind::InvalidArgument, "time limit", "NaN is not a number of seconds");
    const auto now = Clock::now();
    const double room = std::chrono::duration<double>(Clock::time_point::max() - now).count();
    // Half the room: the double rounding of `room` cannot then reach the clock's maximum.
    if (seconds >= 0.5 * room) return *this;
    Termination t = *this;
    const auto d = now + std::chrono::duration_cast<Clock::duration>(
                             std::chrono::duration<double>(std::max(seconds, 0.0)));
    if (!t.state_->hasDeadline || d < t.state_->deadline) {
      t.state_ = std::make_shared<State>(*state_);
      t.state_->hasDeadline = true;
      t.state_->deadline = d;
    }
    return t;
  }

  /// This condition with a work cap added (shares the counter).
  Termination withWorkLimit(std::uint64_t units) const {
    Termination t = *this;
    t.state_ = std::make_shared<State>(*state_);
    t.state_->workLimit = units;
    return t;
  }

  /// This condition with the limits a user gives (`--time-limit`, `--work-limit`): a deadline
  /// `seconds` from now if `seconds` > 0, a work cap of `units` if `units` > 0; 0 is no limit.
  Termination withLimits(double seconds, std::uint64_t units) const {
    Termination t = *this;
    if (seconds > 0.0) t = t.withTimeLimit(seconds);
    if (units > 0) t = t.withWorkLimit(units);
    return t;
  }

  /// Counts `units` of work.
  void count(std::uint64_t units = 1) const {
    state_->work->fetch_add(units, std::memory_order_relaxed);
  }

  /// Work counted so far (by every copy).
  std::uint64_t work() const { return state_->work->load(std::memory_order_relaxed); }

  /// Makes this condition and every copy of it (those derived by withTimeLimit() and
  /// withWorkLimit() included) stop from now on. Safe to call from any thread.
  void cancel() const { state_->cancelled->store(true, std::memory_order_relaxed); }

  /// True once cancel() was called on this condition or a copy.
  bool cancelled() const { return state_->cancelled->load(std::memory_order_relaxed); }

  /// True once the deadline has passed, the work cap is reached or the condition is cancelled.
  bool shouldStop() const {
    if (cancelled() || work() >= state_->workLimit) return true;
    return state_->hasDeadline && Clock::now() >= state_->deadline;
  }

  /// Seconds since this condition (or the one it was derived from) was made.
  double elapsedSeconds() const {
    return std::chrono::duration<double>(Clock::now() - state_->start).count();
  }

  bool hasDeadline() const { return state_->hasDeadline; }

  /// Seconds until the deadline (0 once it has passed), infinity without one.
  double remainingSeconds() const {
    if (!state_->hasDeadline) return std::numeric_limits<double>::infinity();
    return std::max(0.0, std::chrono::duration<double>(state_->deadline - Clock::now()).count());
  }

 private:
  struct State {
    Clock::time_point start = Clock::now();
    bool hasDeadline = false;
    Clock::time_point deadline{};
    std::uint64_t workLimit = std::numeric_limits<std::uint64_t>::max();
    std::shared_ptr<std::atomic<std::uint64_t>> work = std::make_shared<std::atomic<std::uint64_t>>(0);
    std::shared_ptr<std::atomic<bool>> cancelled = std::make_shared<std::atomic<bool>>(false);
  };
  Termination() : state_(std::make_shared<State>()) {}
  std::shared_ptr<State> state_;
};

}  // namespace rearrange
