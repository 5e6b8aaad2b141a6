#pragma once

#include <cstddef>
#include <vector>

namespace pmpc::control {

/// Order statistics of a timing series [ms] (the last `capacity` samples).
struct TimingSummary {
  double medianMs = 0.0;
  double p99Ms = 0.0;
  double maxMs = 0.0;
  double meanMs = 0.0;
  long samples = 0;  ///< all samples ever added (the statistics cover the last `capacity`)
};

/// Fixed-capacity ring of timing samples: add() never allocates (storage reserved up front), so
/// it can be called from the 400 Hz tick; summary() sorts a copy (allocates, not for the tick).
class TimingSeries {
 public:
  explicit TimingSeries(std::size_t capacity = 8192);
  void add(double milliseconds);
  void clear();
  TimingSummary summary() const;

 private:
  std::vector<double> samples_;
  std::size_t next_ = 0;
  long count_ = 0;
};

}  // namespace pmpc::control
