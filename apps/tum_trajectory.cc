#include "apps/tum_trajectory.h"

#include "apps/output_guard.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace irslam::app {
namespace {

void WriteTum(const std::filesystem::path& path, const std::vector<StepRecord>& steps,
              Pose2 StepRecord::*track, const char* what) {
  // Checked writes under a temporary name, renamed when complete (apps/output_guard.h).
  OutputFile out(path);
  std::string text = std::string("# irslam ") + what +
                     ": timestamp tx ty tz qx qy qz qw (m, z = 0, yaw as quaternion)\n";
  for (const StepRecord& s : steps) {
    text += TumRow(s.time_s, s.*track);
    text += '\n';
    if (text.size() >= (1u << 16)) {
      out.Write(text);
      text.clear();
    }
  }
  out.Write(text);
  out.Commit();
}

}  // namespace

std::string TumRow(double time_s, const Pose2& pose) {
  // A yaw θ about z is the quaternion (qx, qy, qz, qw) = (0, 0, sin θ/2, cos θ/2); with θ in
  // (−π, π] the scalar part qw is ≥ 0, the usual hemisphere.
  const double half = 0.5 * pose.theta_rad;
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f 0 0 0 %.9f %.9f", time_s, pose.x, pose.y,
                std::sin(half), std::cos(half));
  return buf;
}

void WriteTumTrajectories(const std::filesystem::path& dir, const RunResult& result) {
  WriteTum(dir / "trajectory_true.tum", result.steps, &StepRecord::truth, "ground truth");
  WriteTum(dir / "trajectory_est.tum", result.steps, &StepRecord::estimate, "estimate");
  WriteTum(dir / "trajectory_dr.tum", result.steps, &StepRecord::dead_reckoning,
           "dead reckoning");
}

}  // namespace irslam::app
