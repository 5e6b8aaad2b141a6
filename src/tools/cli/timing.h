#pragma once

#include <chrono>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace pmpc::cli {

/// Wall-clock stopwatch in milliseconds (steady clock).
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  void restart() { start_ = std::chrono::steady_clock::now(); }
  double elapsedMs() const {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_)
        .count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

/// Order statistics of a set of timings [ms]; percentiles by nearest rank.
struct TimingStats {
  int samples = 0;
  double medianMs = 0.0;
  double p99Ms = 0.0;
  double minMs = 0.0;
  double maxMs = 0.0;
  double meanMs = 0.0;
};

TimingStats summarizeTimings(std::vector<double> timingsMs);

/// {"median_ms":..,"p99_ms":..,"min_ms":..,"max_ms":..,"mean_ms":..,"samples":..}
nlohmann::json toJson(const TimingStats& stats);

/// Times `body` `repeats` times after `warmup` untimed calls; returns the per-call statistics.
template <typename Body>
TimingStats timeRepeated(int warmup, int repeats, Body&& body) {
  for (int i = 0; i < warmup; ++i) {
    body();
  }
  std::vector<double> timings;
  timings.reserve(static_cast<std::size_t>(repeats));
  for (int i = 0; i < repeats; ++i) {
    Stopwatch watch;
    body();
    timings.push_back(watch.elapsedMs());
  }
  return summarizeTimings(std::move(timings));
}

/// Prints the result object as one line: the LAST line of stdout, per the CLI contract.
void printResult(const nlohmann::json& result);

/// Progress line on stderr ("[pmpc bench qp] 120/1000 solves").
void progress(const std::string& command, const std::string& message);

}  // namespace pmpc::cli
