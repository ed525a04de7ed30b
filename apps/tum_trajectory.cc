#include "apps/tum_trajectory.h"

#include "apps/output_guard.h"
#include "core/number_text.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace irslam::app {

std::string TumRow(double time_s, const Pose2& pose) {
  // A yaw θ about z is the quaternion (qx, qy, qz, qw) = (0, 0, sin θ/2, cos θ/2); with θ in
  // (−π, π] the scalar part qw is ≥ 0, the usual hemisphere.
  const double half = 0.5 * pose.theta_rad;
  std::string row;
  AppendFixed(row, time_s, 6);  // "%.6f %.6f %.6f 0 0 0 %.9f %.9f"
  row += ' ';
  AppendFixed(row, pose.x, 6);
  row += ' ';
  AppendFixed(row, pose.y, 6);
  row += " 0 0 0 ";
  AppendFixed(row, std::sin(half), 9);
  row += ' ';
  AppendFixed(row, std::cos(half), 9);
  return row;
}

struct TumWriter::Track {
  Track(const std::filesystem::path& path, Pose2 StepRecord::*member, const char* what)
      : out(path), track(member) {
    text = std::string("# irslam ") + what +
           ": timestamp tx ty tz qx qy qz qw (m, z = 0, yaw as quaternion)\n";
  }
  // Checked writes under a temporary name, renamed when complete (apps/output_guard.h).
  OutputFile out;
  Pose2 StepRecord::*track;
  std::string text;
};

TumWriter::TumWriter(const std::filesystem::path& dir) {
  tracks_.push_back(std::make_unique<Track>(dir / "trajectory_true.tum", &StepRecord::truth, "ground truth"));
  tracks_.push_back(std::make_unique<Track>(dir / "trajectory_est.tum", &StepRecord::estimate, "estimate"));
  tracks_.push_back(std::make_unique<Track>(dir / "trajectory_dr.tum", &StepRecord::dead_reckoning,
                                            "dead reckoning"));
}

TumWriter::~TumWriter() = default;

void TumWriter::Add(const StepRecord& s) {
  for (const std::unique_ptr<Track>& t : tracks_) {
    t->text += TumRow(s.time_s, s.*(t->track));
    t->text += '\n';
    if (t->text.size() >= (1u << 16)) {
      t->out.Write(t->text);
      t->text.clear();
    }
  }
}

void TumWriter::Commit() {
  for (const std::unique_ptr<Track>& t : tracks_) {
    t->out.Write(t->text);
    t->text.clear();
    t->out.Commit();
  }
}

void WriteTumTrajectories(const std::filesystem::path& dir, const RunResult& result) {
  TumWriter writer(dir);
  for (const StepRecord& s : result.steps) writer.Add(s);
  writer.Commit();
}

}  // namespace irslam::app
