#pragma once

#include <memory>
#include <mutex>
#include <vector>

#include "ocs2_core/core/mode_schedule.h"
#include "ocs2_core/core/types.h"

namespace ocs2 {

/// Feedback policy of one MPC solution: u(t, x) = u*(t) + K(t) (x - x*(t)) with x*, u*, K
/// linearly interpolated between the nodes (duplicate times at events: the right limit is used,
/// i.e. the post-event plan). Plain data: cheap to copy (a few hundred small vectors).
struct Policy {
  std::vector<scalar_t> times;
  std::vector<vector_t> states;
  std::vector<vector_t> inputs;
  std::vector<matrix_t> gains;
  ModeSchedule modeSchedule;

  bool empty() const { return times.empty(); }
  scalar_t startTime() const { return times.front(); }
  scalar_t finalTime() const { return times.back(); }
  /// Writes x*(t), u*(t) (no allocation once sized). Throws std::logic_error when empty.
  void nominal(scalar_t t, vector_t& x, vector_t& u) const;
  /// u*(t) + K(t) (x - x*(t)).
  vector_t evaluate(scalar_t t, const vector_t& x) const;
};

/// Hands the latest policy from one producer (the MPC thread) to any number of readers (the
/// 400 Hz loop): publish() swaps a shared pointer under a mutex, latest() copies the pointer.
/// Readers keep using their snapshot while a new one is published; nothing is copied under the
/// lock.
class PolicyBuffer {
 public:
  void publish(Policy policy) {
    auto next = std::make_shared<const Policy>(std::move(policy));
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = std::move(next);
    ++version_;
  }
  std::shared_ptr<const Policy> latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }
  long version() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return version_;
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const Policy> latest_;
  long version_ = 0;
};

}  // namespace ocs2
