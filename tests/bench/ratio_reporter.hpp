// Console reporter that also keeps each benchmark's time, so a run can print ratios of side-by-side cases.
#pragma once
#include <benchmark/benchmark.h>

#include <map>
#include <string>
#include <vector>

namespace gd::bench {

// With --benchmark_repetitions, a benchmark's time is the median of its repetitions (the aggregates are
// reported after the runs, so the median replaces the last run's time); other aggregates (mean, min,
// ...) are kept under their own names.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      reps_[r.run_name.str()] = static_cast<int>(r.repetitions);
      if (r.run_type == Run::RT_Iteration) {
        time_[r.benchmark_name()] = r.GetAdjustedRealTime();
      } else if (r.aggregate_unit == benchmark::kTime) {
        aggregate_[r.run_name.str() + "/" + r.aggregate_name] = r.GetAdjustedRealTime();
        if (r.aggregate_name == "median") time_[r.run_name.str()] = r.GetAdjustedRealTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  // Time per iteration in the benchmark's unit (the median of its repetitions); 0 if it did not run.
  double time(const std::string& name) const { return find(time_, name); }
  // An aggregate of the repetitions ("min", "mean", ...); 0 without repetitions.
  double aggregate(const std::string& name, const std::string& which) const { return find(aggregate_, name + "/" + which); }
  // How many repetitions its time is the median of (1 without --benchmark_repetitions).
  int repetitions(const std::string& name) const {
    const auto it = reps_.find(name);
    return it == reps_.end() ? 0 : it->second;
  }

 private:
  static double find(const std::map<std::string, double>& m, const std::string& k) {
    const auto it = m.find(k);
    return it == m.end() ? 0.0 : it->second;
  }
  std::map<std::string, double> time_, aggregate_;
  std::map<std::string, int> reps_;
};

}  // namespace gd::bench
