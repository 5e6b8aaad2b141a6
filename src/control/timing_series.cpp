#include "perceptive_mpc/control/timing_series.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace pmpc::control {

TimingSeries::TimingSeries(std::size_t capacity) {
  if (capacity == 0) {
    throw std::invalid_argument("TimingSeries: capacity must be >= 1");
  }
  samples_.assign(capacity, 0.0);
}

void TimingSeries::add(double milliseconds) {
  samples_[next_] = milliseconds;
  next_ = (next_ + 1) % samples_.size();
  ++count_;
}

void TimingSeries::clear() {
  next_ = 0;
  count_ = 0;
}

TimingSummary TimingSeries::summary() const {
  TimingSummary s;
  s.samples = count_;
  const std::size_t n = std::min<std::size_t>(samples_.size(), static_cast<std::size_t>(count_));
  if (n == 0) {
    return s;
  }
  std::vector<double> sorted(samples_.begin(), samples_.begin() + static_cast<long>(n));
  std::sort(sorted.begin(), sorted.end());
  // Nearest-rank percentiles.
  const auto rank = [&](double q) {
    const auto k = static_cast<std::size_t>(std::ceil(q * static_cast<double>(n)));
    return sorted[std::min(n - 1, k == 0 ? 0 : k - 1)];
  };
  s.medianMs = rank(0.5);
  s.p99Ms = rank(0.99);
  s.maxMs = sorted.back();
  s.meanMs = std::accumulate(sorted.begin(), sorted.end(), 0.0) / static_cast<double>(n);
  return s;
}

}  // namespace pmpc::control
