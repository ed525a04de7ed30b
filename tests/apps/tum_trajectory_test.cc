// evo-ready trajectories (apps/tum_trajectory.h): TUM rows `timestamp tx ty tz qx qy qz qw`
// with z = 0 and yaw as a unit quaternion, timestamps identical to trajectory.csv's.
#include "apps/tum_trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>

#include "core/angle.h"
#include "tests/apps/program_runner.h"

namespace irslam::app {
namespace {

namespace fs = std::filesystem;
using irslam::testing::Irslam;
using irslam::testing::Lines;
using irslam::testing::Slurp;
using irslam::testing::Split;

TEST(TumTrajectoryTest, RowIsTimestampPositionZeroAndYawQuaternion) {
  // Hand-built: a yaw of +90° is (0, 0, sin 45°, cos 45°) = (0, 0, 0.707106781, 0.707106781);
  // −60° is (0, 0, sin −30°, cos −30°) = (0, 0, −0.5, 0.866025404).
  EXPECT_EQ(TumRow(1.25, Pose2{1.5, -2.25, kPi / 2}),
            "1.250000 1.500000 -2.250000 0 0 0 0.707106781 0.707106781");
  EXPECT_EQ(TumRow(600.0, Pose2{0.0, 3.0, -kPi / 3}),
            "600.000000 0.000000 3.000000 0 0 0 -0.500000000 0.866025404");
  EXPECT_EQ(TumRow(0.01, Pose2{-1.0, 0.5, 0.0}),
            "0.010000 -1.000000 0.500000 0 0 0 0.000000000 1.000000000");
}

TEST(TumTrajectoryTest, RunFilesParseAsEightColumnsWithUnitQuaternionsAndTrajectoryCsvTimestamps) {
  const fs::path out = irslam::testing::FreshDir("tum");
  const auto r = Irslam("run " + irslam::testing::kWorldsDir +
                        "l_room.json --duration 20 --estimator fej -q --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;

  // trajectory.csv: time_s and the true / dead-reckoning / estimated poses, as written.
  const std::vector<std::string> csv = Lines(Slurp(out / "trajectory.csv"));
  ASSERT_GT(csv.size(), 1000u);
  const std::vector<std::string> header = Split(csv[0], ',');
  std::map<std::string, std::size_t> col;
  for (std::size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  const std::map<std::string, std::string> prefix = {
      {"trajectory_true.tum", "true_"}, {"trajectory_est.tum", "est_"}, {"trajectory_dr.tum", "dr_"}};

  for (const auto& [file, p] : prefix) {
    SCOPED_TRACE(file);
    std::vector<std::string> rows;
    for (const std::string& line : Lines(Slurp(out / file))) {
      if (!line.empty() && line[0] != '#') rows.push_back(line);
    }
    ASSERT_EQ(rows.size(), csv.size() - 1) << "one TUM row per trajectory.csv row";
    for (std::size_t k = 0; k < rows.size(); ++k) {
      const std::vector<std::string> f = Split(rows[k], ' ');
      ASSERT_EQ(f.size(), 8u) << rows[k];
      double v[8];
      for (int i = 0; i < 8; ++i) {
        char* end = nullptr;
        v[i] = std::strtod(f[i].c_str(), &end);
        ASSERT_TRUE(end != f[i].c_str() && *end == '\0' && std::isfinite(v[i])) << rows[k];
      }
      const std::vector<std::string> c = Split(csv[k + 1], ',');
      // Same timestamp text: evo associates the files row by row, exactly.
      ASSERT_EQ(f[0], c[col.at("time_s")]) << "row " << k;
      ASSERT_EQ(f[1], c[col.at(p + "x")]) << "row " << k;
      ASSERT_EQ(f[2], c[col.at(p + "y")]) << "row " << k;
      EXPECT_EQ(v[3], 0.0);  // z
      EXPECT_EQ(v[4], 0.0);  // qx
      EXPECT_EQ(v[5], 0.0);  // qy
      // Unit quaternion up to the 9-decimal rounding of its two non-zero parts (each off by
      // at most 5e-10, so the norm by at most 1e-9).
      ASSERT_NEAR(std::hypot(v[6], v[7]), 1.0, 1e-9) << rows[k];
      // Its yaw is the CSV's heading, which is rounded to 6 decimals (5e-7) — the quaternion's
      // rounding adds at most ~1e-9.
      const double yaw = 2.0 * std::atan2(v[6], v[7]);
      const double theta = std::strtod(c[col.at(p + "theta")].c_str(), nullptr);
      ASSERT_LE(std::abs(WrapAngle(yaw - theta)), 5.1e-7) << rows[k] << " vs θ " << theta;
    }
  }
  fs::remove_all(out);
}

}  // namespace
}  // namespace irslam::app
