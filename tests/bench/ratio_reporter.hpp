// Console reporter that also keeps each benchmark's time, so a run can print ratios of side-by-side cases.
#pragma once
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

namespace gd::bench {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) time_[r.benchmark_name()] = r.GetAdjustedRealTime();
    ConsoleReporter::ReportRuns(runs);
  }
  // Time per iteration in the benchmark's unit; 0 if it did not run.
  double time(const std::string& name) const {
    const auto it = time_.find(name);
    return it == time_.end() ? 0.0 : it->second;
  }

 private:
  std::map<std::string, double> time_;
};

}  // namespace gd::bench
