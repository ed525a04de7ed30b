#include "engine/trap_detector.h"

#include <algorithm>
#include <cmath>

#include "core/angle.h"

namespace irslam::engine {
namespace {

constexpr double kSampleInterval_s = 0.25;
constexpr double kPathSpacing_m = 0.05;
constexpr double kCircuitHeading_rad = 0.5236;  // 30°

}  // namespace

void TrapDetector::Clear() {
  bumps_.clear();
  samples_.clear();
  path_.clear();
  observed_since_s_ = -1.0;
  trap_ = Trap::kNone;
}

void TrapDetector::ClearPath() { path_.clear(); }

void TrapDetector::Observe(double time_s, const TickOdometry& odometry, bool bump_onset) {
  trap_ = Trap::kNone;
  const Vec2 p = odometry.pose().translation();
  const double heading = odometry.heading_unwrapped_rad();
  if (have_heading_) turned_rad_ += std::abs(heading - last_heading_rad_);
  last_heading_rad_ = heading;
  have_heading_ = true;
  if (observed_since_s_ < 0.0) observed_since_s_ = time_s;

  // --- Bump cluster.
  if (bump_onset) bumps_.push_back({time_s, p});
  while (!bumps_.empty() && time_s - bumps_.front().time_s > def_.cluster_window_s) bumps_.pop_front();
  if (bump_onset && static_cast<int>(bumps_.size()) >= def_.cluster_bumps) {
    const bool close = std::all_of(bumps_.begin(), bumps_.end(), [&](const Bump& b) {
      return Distance(b.position, p) <= def_.cluster_radius_m;
    });
    if (close) {
      trap_ = Trap::kBumpCluster;
      return;
    }
  }

  // --- Samples for the pivot and no-progress tests.
  if (samples_.empty() || time_s - samples_.back().time_s >= kSampleInterval_s - 1e-9) {
    samples_.push_back({time_s, p, turned_rad_});
  }
  const double horizon = std::max(def_.pivot_window_s, def_.stuck_window_s);
  while (!samples_.empty() && time_s - samples_.front().time_s > horizon) samples_.pop_front();
  const double observed = time_s - observed_since_s_;
  auto within = [&](double window_s, double radius_m, double* turned) {
    double turned_from = turned_rad_;
    for (auto it = samples_.rbegin(); it != samples_.rend() && time_s - it->time_s <= window_s; ++it) {
      if (Distance(it->position, p) > radius_m) return false;
      turned_from = it->turned_rad;
    }
    if (turned) *turned = turned_rad_ - turned_from;
    return true;
  };
  if (observed >= def_.stuck_window_s && within(def_.stuck_window_s, def_.stuck_displacement_m, nullptr)) {
    trap_ = Trap::kNoProgress;
    return;
  }
  double turned = 0.0;
  if (observed >= def_.pivot_window_s && within(def_.pivot_window_s, def_.pivot_radius_m, &turned) &&
      turned > def_.pivot_turn_rad) {
    trap_ = Trap::kPivoting;
    return;
  }

  // --- Short circuit: the path comes back onto itself, heading the same way.
  const double s = odometry.distance_m();
  if (!path_.empty() && s - path_.back().path_m < kPathSpacing_m) return;
  for (const PathPoint& q : path_) {
    const double length = s - q.path_m;
    if (length < def_.circuit_min_m) break;  // path_ is in travel order
    if (length > def_.circuit_max_m) continue;
    if (Distance(q.position, p) <= def_.circuit_tolerance_m &&
        std::abs(WrapAngle(heading - q.heading_rad)) <= kCircuitHeading_rad) {
      trap_ = Trap::kShortCircuit;
      circuit_length_m_ = length;
      break;
    }
  }
  path_.push_back({s, p, heading});
  while (!path_.empty() && s - path_.front().path_m > def_.circuit_max_m) path_.pop_front();
}

}  // namespace irslam::engine
