// Writes a run's files (SPEC §8): metrics.json, trajectory.csv, map.json, timing.json.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "apps/output_guard.h"
#include "apps/run_metrics.h"

namespace irslam::app {

inline const std::vector<std::string> kRunOutputs = {"metrics.json", "trajectory.csv",
                                                     "map.json", "timing.json"};

std::string MetricsToJson(const RunMetrics& metrics);
// Each writes one file's bytes into `out` (checked writes; the caller commits it).
void WriteMetrics(OutputFile& out, const RunMetrics& metrics);
void WriteTrajectoryCsv(OutputFile& out, const RunResult& result, std::size_t num_sensors);
void WriteMapJson(OutputFile& out, const RunResult& result, const RunConfig& config);
// trajectory.csv one step at a time, as the run goes (written in 64 KiB pieces): the bytes
// of WriteTrajectoryCsv for the steps added, once Finish() has been called.
class TrajectoryCsvWriter {
 public:
  TrajectoryCsvWriter(OutputFile& out, std::size_t num_sensors);
  void Add(const StepRecord& s);
  void Finish();  // writes what is buffered (the caller commits the file)

 private:
  OutputFile& out_;
  std::size_t num_sensors_;
  std::string buffer_;
};
// The same into a file of that name (written under a temporary name, renamed when complete).
void WriteMetrics(const std::filesystem::path& path, const RunMetrics& metrics);
// timing.json: wall time and real-time factor, kept out of metrics.json so that every other
// output of a run is byte-identical for the same configuration.
void WriteTiming(const std::filesystem::path& path, const RunMetrics& metrics);
void WriteTrajectoryCsv(const std::filesystem::path& path, const RunResult& result,
                        std::size_t num_sensors);
void WriteMapJson(const std::filesystem::path& path, const RunResult& result,
                  const RunConfig& config);
// One line for the terminal.
std::string SummaryLine(const RunMetrics& metrics);

}  // namespace irslam::app
