#include "slam/ekf_slam.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "core/angle.h"
#include "slam/motion_model.h"
#include "slam/range_noise.h"
#include "slam/wall_model.h"

namespace irslam::slam {

JacobianMode ParseJacobianMode(std::string_view name) {
  if (name == "standard" || name == "ekf") return JacobianMode::kStandard;
  if (name == "fej") return JacobianMode::kFej;
  throw std::invalid_argument("jacobians: expected \"standard\" or \"fej\", got \"" +
                              std::string(name) + "\"");
}

EkfSlam::EkfSlam(RobotModel robot, OdometryNoise odometry, JacobianMode mode, Pose2 start,
                 const Eigen::Matrix3d& start_covariance, double max_incidence_rad)
    : robot_(std::move(robot)),
      odometry_(odometry),
      mode_(mode),
      max_incidence_rad_(max_incidence_rad),
      x_(Eigen::Vector3d(start.x, start.y, WrapAngle(start.theta_rad))),
      P_(start_covariance),
      pose_prior_(x_.head<3>()) {
  if (odometry_.wheel_scale_sigma_rel > 0.0) {
    robot_dim_ = 5;
    x_.conservativeResize(5);
    x_.tail<2>().setZero();
    P_.conservativeResizeLike(Eigen::MatrixXd::Zero(5, 5));
    const double v = odometry_.wheel_scale_sigma_rel * odometry_.wheel_scale_sigma_rel;
    P_(3, 3) = v;
    P_(4, 4) = v;
  }
}

void EkfSlam::Predict(double counts_left, double counts_right) {
  // With estimated wheel radius errors the wheels travelled as if they had counted
  // u·(1 + ε): the motion model takes those effective counts, and
  //   ∂x'/∂ε_L = ∂x'/∂u_L · u_L,  ∂x'/∂ε_R = ∂x'/∂u_R · u_R,  ε constant.
  const double left = robot_dim_ == 5 ? counts_left * (1.0 + x_(3)) : counts_left;
  const double right = robot_dim_ == 5 ? counts_right * (1.0 + x_(4)) : counts_right;
  const Eigen::Vector3d pose = x_.head<3>();
  const Eigen::Vector3d predicted = PropagatePose(pose, left, right, robot_);
  Eigen::Matrix3d F;
  if (mode_ == JacobianMode::kFej) {
    F = Eigen::Matrix3d::Identity();
    F(0, 2) = -(predicted(1) - pose_prior_(1));
    F(1, 2) = predicted(0) - pose_prior_(0);
  } else {
    F = MotionJacobianPose(pose, left, right, robot_);
  }
  const Eigen::Matrix<double, 3, 2> G = MotionJacobianCounts(pose, left, right, robot_);
  const Eigen::Matrix2d Q = OdometryCovariance(counts_left, counts_right, odometry_);

  const int n = state_size();
  const int r = robot_dim_;
  Eigen::MatrixXd F_r = Eigen::MatrixXd::Identity(r, r);
  F_r.topLeftCorner<3, 3>() = F;
  if (r == 5) {
    F_r.block<3, 1>(0, 3) = G.col(0) * counts_left;
    F_r.block<3, 1>(0, 4) = G.col(1) * counts_right;
  }
  const Eigen::MatrixXd P_rr = P_.topLeftCorner(r, r);
  Eigen::MatrixXd P_rr_next = F_r * P_rr * F_r.transpose();
  P_rr_next.topLeftCorner<3, 3>() += G * Q * G.transpose();
  P_.topLeftCorner(r, r) = 0.5 * (P_rr_next + P_rr_next.transpose());
  if (n > r) {
    const Eigen::MatrixXd P_rm = F_r * P_.topRightCorner(r, n - r);
    P_.topRightCorner(r, n - r) = P_rm;
    P_.bottomLeftCorner(n - r, r) = P_rm.transpose();
  }
  x_.head<3>() = predicted;
  pose_prior_ = predicted;
  last_F_ = F;
}

int EkfSlam::AngleIndex(const StateBlock& b) { return b.offset + b.dim - 1; }

const StateBlock* EkfSlam::Find(int id) const {
  for (const StateBlock& b : blocks_) {
    if (b.id == id) return &b;
  }
  return nullptr;
}

Eigen::VectorXd EkfSlam::value(int id) const {
  const StateBlock* b = Find(id);
  if (b == nullptr) throw std::out_of_range("EkfSlam: no state with id " + std::to_string(id));
  return x_.segment(b->offset, b->dim);
}

namespace {

RangePrediction PredictRange(const Eigen::Vector3d& pose, const StateBlock& block,
                             const Eigen::Vector3d& feature, CornerSegment segment,
                             const SensorModel& sensor, double max_incidence_rad) {
  if (block.kind == StateKind::kWall) {
    // The anchored wall in the frame translated to its anchor (ranges and Jacobians do not
    // change with a translation; `along_m` becomes relative to the anchor).
    Eigen::Vector3d local = pose;
    local(0) -= block.anchor.x;
    local(1) -= block.anchor.y;
    return PredictWallRange(local, feature.head<2>(), sensor, max_incidence_rad);
  }
  return PredictCornerRange(pose, feature, CornerTypeOf(block.kind), segment, sensor,
                            max_incidence_rad);
}

// The sensor as one ray of its spot: ray k's heading, a single ray.
SensorModel SingleRay(const SensorModel& sensor, int k) {
  SensorModel ray = sensor;
  ray.robot_from_sensor.theta_rad += sensor.RayOffsetRad(k);
  ray.fan_rays = 1;
  ray.fan_aperture_rad = 0.0;
  return ray;
}

// The spot's reading on one feature: the nearest valid ray hit (SPEC §4), `ray` its index.
// With one ray this is PredictRange itself.
RangePrediction PredictSpotRange(const Eigen::Vector3d& pose, const StateBlock& block,
                                 const Eigen::Vector3d& feature, CornerSegment segment,
                                 const SensorModel& sensor, double max_incidence_rad, int& ray) {
  ray = 0;
  if (sensor.fan_rays <= 1) {
    return PredictRange(pose, block, feature, segment, sensor, max_incidence_rad);
  }
  RangePrediction best;
  bool found = false;
  for (int k = 0; k < sensor.fan_rays; ++k) {
    const RangePrediction p =
        PredictRange(pose, block, feature, segment, SingleRay(sensor, k), max_incidence_rad);
    if (!p.valid) continue;
    if (!found || p.range_m < best.range_m) {
      best = p;
      ray = k;
      found = true;
    }
  }
  if (found) return best;
  ray = sensor.fan_rays / 2;  // no ray valid: the central ray's (invalid) prediction
  return PredictRange(pose, block, feature, segment, SingleRay(sensor, ray), max_incidence_rad);
}

}  // namespace

BeamObservation EkfSlam::PredictBeam(int feature_id, CornerSegment segment, int sensor,
                                     double range_m) const {
  const StateBlock* block = Find(feature_id);
  if (block == nullptr || !IsMapFeature(*block)) {
    throw std::out_of_range("EkfSlam::PredictBeam: no feature with id " +
                            std::to_string(feature_id));
  }
  assert(sensor >= 0 && sensor < static_cast<int>(robot_.sensors.size()));
  const SensorModel& model = robot_.sensors[sensor];
  Eigen::Vector3d feature = Eigen::Vector3d::Zero();
  feature.head(block->dim) = x_.segment(block->offset, block->dim);
  const Eigen::Vector3d pose = x_.head<3>();
  int ray = 0;
  const RangePrediction latest =
      PredictSpotRange(pose, *block, feature, segment, model, max_incidence_rad_, ray);

  BeamObservation obs;
  obs.feature_id = feature_id;
  obs.segment = segment;
  obs.sensor = sensor;
  obs.range_m = range_m;
  obs.predicted_m = latest.range_m;
  obs.nu = range_m - latest.range_m;
  obs.R = RangeVariance(model, latest.range_m);
  obs.valid = latest.valid;
  obs.along_m = latest.along_m;
  obs.feature_offset = block->offset;
  obs.feature_dim = block->dim;
  if (mode_ == JacobianMode::kFej) {
    // The same ray as the prediction's, linearised at the first estimates.
    const RangePrediction first = PredictRange(pose_prior_, *block, block->first_estimate,
                                               segment, SingleRay(model, ray),
                                               max_incidence_rad_);
    obs.H_pose = first.H_pose;
    obs.H_feature = first.H_feature;
  } else {
    obs.H_pose = latest.H_pose;
    obs.H_feature = latest.H_feature;
  }
  return obs;
}

namespace {

// P Hᵀ for one sparse beam row: O(n).
Eigen::VectorXd PHt(const Eigen::MatrixXd& P, const BeamObservation& b) {
  Eigen::VectorXd m = P.leftCols<3>() * b.H_pose.transpose();
  m.noalias() += P.middleCols(b.feature_offset, b.feature_dim) *
                 b.H_feature.head(b.feature_dim).transpose();
  return m;
}

double RowDot(const BeamObservation& b, const Eigen::VectorXd& v) {
  return b.H_pose.dot(v.head<3>()) +
         b.H_feature.head(b.feature_dim).dot(v.segment(b.feature_offset, b.feature_dim));
}

}  // namespace

Eigen::MatrixXd EkfSlam::InnovationCovariance(std::span<const BeamObservation> beams) const {
  const int m = static_cast<int>(beams.size());
  Eigen::MatrixXd S(m, m);
  for (int j = 0; j < m; ++j) {
    const Eigen::VectorXd Mj = PHt(P_, beams[j]);
    for (int i = 0; i < m; ++i) S(i, j) = RowDot(beams[i], Mj);
    S(j, j) += beams[j].R;
  }
  return 0.5 * (S + S.transpose());
}

double EkfSlam::MahalanobisSquared(std::span<const BeamObservation> beams) const {
  const int m = static_cast<int>(beams.size());
  Eigen::VectorXd nu(m);
  for (int j = 0; j < m; ++j) nu(j) = beams[j].nu;
  return nu.dot(InnovationCovariance(beams).ldlt().solve(nu));
}

void EkfSlam::ApplyUpdate(std::span<const BeamObservation> beams) {
  const int m = static_cast<int>(beams.size());
  if (m == 0) return;
  const int n = state_size();
  Eigen::MatrixXd M(n, m);  // P Hᵀ
  Eigen::VectorXd nu(m);
  for (int j = 0; j < m; ++j) {
    assert(beams[j].valid);
    M.col(j) = PHt(P_, beams[j]);
    nu(j) = beams[j].nu;
  }
  Eigen::MatrixXd S(m, m);
  for (int j = 0; j < m; ++j) {
    for (int i = 0; i < m; ++i) S(i, j) = RowDot(beams[i], M.col(j));
    S(j, j) += beams[j].R;
  }
  S = 0.5 * (S + S.transpose());
  JosephUpdate(M, S, nu);
}

void EkfSlam::ApplyLinearUpdate(const Eigen::MatrixXd& H, const Eigen::VectorXd& nu,
                                const Eigen::MatrixXd& R) {
  assert(H.cols() == state_size() && H.rows() == nu.size() && R.rows() == nu.size());
  const Eigen::MatrixXd M = P_ * H.transpose();  // P Hᵀ
  Eigen::MatrixXd S = H * M + R;
  S = 0.5 * (S + S.transpose()).eval();
  JosephUpdate(M, S, nu);
}

void EkfSlam::JosephUpdate(const Eigen::MatrixXd& M, const Eigen::MatrixXd& S,
                           const Eigen::VectorXd& nu) {
  const Eigen::MatrixXd K = S.ldlt().solve(M.transpose()).transpose();  // M S⁻¹
  x_.noalias() += K * nu;
  // Joseph form (I − KH) P (I − KH)ᵀ + K R Kᵀ = P − K Mᵀ − M Kᵀ + K S Kᵀ.
  const Eigen::MatrixXd KS_minus_M = K * S - M;
  P_.noalias() += KS_minus_M * K.transpose();
  P_.noalias() -= K * M.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  WrapAngles();
}

void EkfSlam::WrapAngles() {
  x_(2) = WrapAngle(x_(2));
  for (const StateBlock& b : blocks_) {
    const int angle = AngleIndex(b);
    x_(angle) = WrapAngle(x_(angle));
  }
}

int EkfSlam::AddPoseClone() {
  const int n = state_size();
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(3, n);
  G.leftCols<3>().setIdentity();
  return AddFeature(StateKind::kPoseClone, x_.head<3>(), G, Eigen::Matrix3d::Zero());
}

int EkfSlam::AddFeature(StateKind kind, const Eigen::VectorXd& value,
                        const Eigen::MatrixXd& G_x,
                        const Eigen::MatrixXd& measurement_covariance, Vec2 anchor) {
  const int n = state_size();
  const int dim = static_cast<int>(value.size());
  assert(dim == DimOf(kind));
  assert(G_x.rows() == dim && G_x.cols() == n);
  const Eigen::MatrixXd GP = G_x * P_;  // dim × n
  Eigen::MatrixXd P_ff = GP * G_x.transpose() + measurement_covariance;
  P_ff = 0.5 * (P_ff + P_ff.transpose()).eval();

  Eigen::VectorXd x(n + dim);
  x << x_, value;
  Eigen::MatrixXd P(n + dim, n + dim);
  P.topLeftCorner(n, n) = P_;
  P.bottomLeftCorner(dim, n) = GP;
  P.topRightCorner(n, dim) = GP.transpose();
  P.bottomRightCorner(dim, dim) = P_ff;
  x_ = std::move(x);
  P_ = std::move(P);

  StateBlock block;
  block.id = next_id_++;
  block.kind = kind;
  block.offset = n;
  block.dim = dim;
  block.anchor = kind == StateKind::kWall ? anchor : Vec2{};
  block.first_estimate.head(dim) = value;
  blocks_.push_back(block);
  WrapAngles();
  blocks_.back().first_estimate.head(dim) = x_.segment(n, dim);
  return block.id;
}

void EkfSlam::RemoveState(int id) {
  const auto it = std::find_if(blocks_.begin(), blocks_.end(),
                               [id](const StateBlock& b) { return b.id == id; });
  if (it == blocks_.end()) {
    throw std::out_of_range("EkfSlam::RemoveState: no state with id " + std::to_string(id));
  }
  const int offset = it->offset, dim = it->dim;
  const int n = state_size();
  std::vector<int> keep;
  keep.reserve(n - dim);
  for (int i = 0; i < n; ++i) {
    if (i < offset || i >= offset + dim) keep.push_back(i);
  }
  x_ = x_(keep).eval();
  P_ = P_(keep, keep).eval();
  blocks_.erase(it);
  for (StateBlock& b : blocks_) {
    if (b.offset > offset) b.offset -= dim;
  }
}

void EkfSlam::ExtendExtent(int id, CornerSegment segment, double along_m) {
  for (StateBlock& b : blocks_) {
    if (b.id != id) continue;
    if (b.kind == StateKind::kWall) {
      b.extent_min_m = std::min(b.extent_min_m, along_m);
      b.extent_max_m = std::max(b.extent_max_m, along_m);
    } else if (segment == CornerSegment::kA) {
      b.extent_min_m = std::max(b.extent_min_m, along_m);
    } else {
      b.extent_max_m = std::max(b.extent_max_m, along_m);
    }
    return;
  }
}

void EkfSlam::SetExtent(int id, double extent_min_m, double extent_max_m) {
  for (StateBlock& b : blocks_) {
    if (b.id == id) {
      b.extent_min_m = extent_min_m;
      b.extent_max_m = extent_max_m;
    }
  }
}

}  // namespace irslam::slam
