#include "cli/timing.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numeric>

namespace pmpc::cli {

TimingStats summarizeTimings(std::vector<double> timingsMs) {
  TimingStats stats;
  if (timingsMs.empty()) {
    return stats;
  }
  std::sort(timingsMs.begin(), timingsMs.end());
  const std::size_t n = timingsMs.size();
  const auto rank = [&](double fraction) {
    const auto index = static_cast<std::size_t>(std::ceil(fraction * static_cast<double>(n)));
    return timingsMs[std::min(n - 1, index == 0 ? 0 : index - 1)];
  };
  stats.samples = static_cast<int>(n);
  stats.medianMs = n % 2 == 1 ? timingsMs[n / 2] : 0.5 * (timingsMs[n / 2 - 1] + timingsMs[n / 2]);
  stats.p99Ms = rank(0.99);
  stats.minMs = timingsMs.front();
  stats.maxMs = timingsMs.back();
  stats.meanMs = std::accumulate(timingsMs.begin(), timingsMs.end(), 0.0) / static_cast<double>(n);
  return stats;
}

nlohmann::json toJson(const TimingStats& stats) {
  return {{"median_ms", stats.medianMs}, {"p99_ms", stats.p99Ms}, {"min_ms", stats.minMs},
          {"max_ms", stats.maxMs},       {"mean_ms", stats.meanMs}, {"samples", stats.samples}};
}

void printResult(const nlohmann::json& result) {
  std::cout << result.dump() << std::endl;
}

void progress(const std::string& command, const std::string& message) {
  std::cerr << "[pmpc " << command << "] " << message << std::endl;
}

}  // namespace pmpc::cli
