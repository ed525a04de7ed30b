// Writes a run's trajectories in the TUM format that evo (evo_ape, evo_rpe, evo_traj) reads.
//
// One pose per line, `timestamp tx ty tz qx qy qz qw`: the timestamp is trajectory.csv's
// time_s (same digits, so rows associate exactly), the position in metres with z = 0, and the
// heading θ as the unit quaternion of a rotation about z, (0, 0, sin θ/2, cos θ/2).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "apps/run_loop.h"
#include "core/pose2.h"

namespace irslam::app {

// trajectory_true.tum: ground truth; trajectory_est.tum: the estimator's pose (dead
// reckoning for --estimator none, as in trajectory.csv); trajectory_dr.tum: dead reckoning.
inline const std::vector<std::string> kTumOutputs = {"trajectory_true.tum", "trajectory_est.tum",
                                                     "trajectory_dr.tum"};

// One TUM line without the newline, e.g. "1.250000 1.500000 -2.250000 0 0 0 0.707106781 0.707106781"
// (positions and timestamp 6 decimals like trajectory.csv, quaternion 9).
std::string TumRow(double time_s, const Pose2& pose);

// Writes the three files of kTumOutputs into `dir` (which must exist).
void WriteTumTrajectories(const std::filesystem::path& dir, const RunResult& result);

// The same three files one step at a time, as the run goes: each is created (under its
// temporary name) now, written in 64 KiB pieces, and renamed by Commit().
class TumWriter {
 public:
  explicit TumWriter(const std::filesystem::path& dir);
  ~TumWriter();
  void Add(const StepRecord& s);
  void Commit();

 private:
  struct Track;
  std::vector<std::unique_ptr<Track>> tracks_;
};

}  // namespace irslam::app
