#include "slam/ekf_slam.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "core/angle.h"
#include "slam/gauge_projection.h"
#include "slam/motion_model.h"
#include "slam/range_noise.h"
#include "slam/wall_model.h"

namespace irslam::slam {

JacobianMode ParseJacobianMode(std::string_view name) {
  if (name == "standard" || name == "ekf") return JacobianMode::kStandard;
  if (name == "fej") return JacobianMode::kFej;
  if (name == "oc") return JacobianMode::kObservabilityConstrained;
  throw std::invalid_argument("jacobians: expected \"standard\", \"fej\" or \"oc\", got \"" +
                              std::string(name) + "\"");
}

std::string_view EstimatorName(JacobianMode mode) {
  switch (mode) {
    case JacobianMode::kStandard: return "ekf";
    case JacobianMode::kFej: return "fej";
    case JacobianMode::kObservabilityConstrained: return "oc";
  }
  return "?";
}

EkfSlam::EkfSlam(RobotModel robot, OdometryNoise odometry, JacobianMode mode, Pose2 start,
                 const Eigen::Matrix3d& start_covariance, double max_incidence_rad)
    : EkfSlam(std::move(robot), odometry, mode, start, start_covariance,
              EkfSlamOptions{max_incidence_rad, CompressedOptions{}}) {}

EkfSlam::EkfSlam(RobotModel robot, OdometryNoise odometry, JacobianMode mode, Pose2 start,
                 const Eigen::Matrix3d& start_covariance, const EkfSlamOptions& options)
    : robot_(std::move(robot)),
      odometry_(odometry),
      mode_(mode),
      options_(options),
      max_incidence_rad_(options.max_incidence_rad),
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
  N_ = Eigen::MatrixXd::Zero(robot_dim_, 3);
  N_(0, 0) = 1.0;
  N_(1, 1) = 1.0;
  N_(0, 2) = -x_(1);
  N_(1, 2) = x_(0);
  N_(2, 2) = 1.0;
  if (compressed()) {
    const CompressedOptions& c = options_.compressed;
    // Any positive radii give the same estimate (enter ≤ active ≤ leave keeps global
    // updates rare); they only move cost.
    if (!(c.enter_radius_m > 0.0 && c.active_radius_m > 0.0 && c.leave_radius_m > 0.0 &&
          c.recheck_distance_m > 0.0)) {
      throw std::invalid_argument("EkfSlam: compressed radii and recheck distance must be > 0");
    }
    P_AA_ = std::move(P_);
    P_ = Eigen::MatrixXd();
    for (int i = 0; i < robot_dim_; ++i) active_.push_back(i);
    RebuildWhere();
    last_check_ = Vec2{x_(0), x_(1)};
  }
}

void EkfSlam::Predict(double counts_left, double counts_right) {
  Predict(counts_left, counts_right, Eigen::Matrix2d::Zero());
}

void EkfSlam::Predict(double counts_left, double counts_right,
                      const Eigen::Matrix2d& extra_count_covariance) {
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
  const Eigen::Matrix2d Q =
      OdometryCovariance(counts_left, counts_right, odometry_) + extra_count_covariance;

  const int r = robot_dim_;
  Eigen::MatrixXd F_r = Eigen::MatrixXd::Identity(r, r);
  F_r.topLeftCorner<3, 3>() = F;
  if (r == 5) {
    F_r.block<3, 1>(0, 3) = G.col(0) * counts_left;
    F_r.block<3, 1>(0, 4) = G.col(1) * counts_right;
  }
  // Dense: all of P; compressed: the active part (robot slots first), and Φ ← F Φ.
  Eigen::MatrixXd& P = compressed() ? P_AA_ : P_;
  const int n = static_cast<int>(P.rows());
  const Eigen::MatrixXd P_rr = P.topLeftCorner(r, r);
  Eigen::MatrixXd P_rr_next = F_r * P_rr * F_r.transpose();
  P_rr_next.topLeftCorner<3, 3>() += G * Q * G.transpose();
  P.topLeftCorner(r, r) = 0.5 * (P_rr_next + P_rr_next.transpose());
  if (n > r && (r + r + (n - r) < 20 || r > 7)) {  // Eigen's coefficient-based product
    const Eigen::MatrixXd P_rm = F_r * P.topRightCorner(r, n - r);
    P.topRightCorner(r, n - r) = P_rm;
    P.bottomLeftCorner(n - r, r) = P_rm.transpose();
  } else if (n > r) {
    // P_rm ← F_r P_rm in place, with the arithmetic of Eigen's matrix-product kernel for an
    // inner size below 8 (each entry accumulated from 0 in k order), mirrored to P_mr.
    double* Pd = P.data();
    double v[8];
    for (int c = r; c < n; ++c) {
      double* col = Pd + static_cast<Eigen::Index>(c) * n;
      for (int i = 0; i < r; ++i) {
        double acc = 0.0;
        for (int k = 0; k < r; ++k) acc = F_r(i, k) * col[k] + acc;
        v[i] = acc;
      }
      for (int i = 0; i < r; ++i) {
        col[i] = v[i];
        Pd[static_cast<Eigen::Index>(i) * n + c] = v[i];
      }
    }
  }
  if (compressed() && passive_) Phi_.topRows(r) = (F_r * Phi_.topRows(r)).eval();
  if (mode_ == JacobianMode::kObservabilityConstrained) N_.topRows(r) = (F_r * N_.topRows(r)).eval();
  x_.head<3>() = predicted;
  pose_prior_ = predicted;
  last_F_ = F;
  Changed();
  if (compressed()) MaybeReselect();
}

Eigen::Matrix3d EkfSlam::pose_covariance() const {
  Eigen::Matrix3d P = compressed() ? Eigen::Matrix3d(P_AA_.topLeftCorner<3, 3>())
                                   : Eigen::Matrix3d(P_.topLeftCorner<3, 3>());
  if (odometry_.count_quantisation) P += CountQuantisationCovariance(x_(2), robot_);
  return P;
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
  return mean().segment(b->offset, b->dim);
}

namespace {

// The ray-independent trigonometry of a prediction on `block` (its angle entry).
PredictionTrig TrigOf(const Eigen::Vector3d& pose, const StateBlock& block,
                      const Eigen::Vector3d& feature, double max_incidence_rad) {
  return MakePredictionTrig(pose(2), feature(block.kind == StateKind::kWall ? 1 : 2),
                            max_incidence_rad);
}

RangePrediction PredictRange(const Eigen::Vector3d& pose, const StateBlock& block,
                             const Eigen::Vector3d& feature, CornerSegment segment,
                             const SensorModel& sensor, const PredictionTrig& trig) {
  if (block.kind == StateKind::kWall) {
    // The anchored wall in the frame translated to its anchor (ranges and Jacobians do not
    // change with a translation; `along_m` becomes relative to the anchor).
    Eigen::Vector3d local = pose;
    local(0) -= block.anchor.x;
    local(1) -= block.anchor.y;
    return PredictWallRange(local, feature.head<2>(), sensor, trig);
  }
  return PredictCornerRange(pose, feature, CornerTypeOf(block.kind), segment, sensor, trig);
}

RangePrediction PredictRange(const Eigen::Vector3d& pose, const StateBlock& block,
                             const Eigen::Vector3d& feature, CornerSegment segment,
                             const SensorModel& sensor, double max_incidence_rad) {
  return PredictRange(pose, block, feature, segment, sensor,
                      TrigOf(pose, block, feature, max_incidence_rad));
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
  const PredictionTrig trig = TrigOf(pose, block, feature, max_incidence_rad);
  RangePrediction best;
  bool found = false;
  for (int k = 0; k < sensor.fan_rays; ++k) {
    const RangePrediction p = PredictRange(pose, block, feature, segment, SingleRay(sensor, k), trig);
    if (!p.valid) continue;
    if (!found || p.range_m < best.range_m) {
      best = p;
      ray = k;
      found = true;
    }
  }
  if (found) return best;
  ray = sensor.fan_rays / 2;  // no ray valid: the central ray's (invalid) prediction
  return PredictRange(pose, block, feature, segment, SingleRay(sensor, ray), trig);
}

}  // namespace

RangePrediction EkfSlam::LatestBeamRange(const StateBlock& block, CornerSegment segment,
                                         int sensor, int& ray) const {
  assert(sensor >= 0 && sensor < static_cast<int>(robot_.sensors.size()));
  const SensorModel& model = robot_.sensors[sensor];
  if (!IsActive(block.offset)) mean();  // the passive mean is current
  Eigen::Vector3d feature = Eigen::Vector3d::Zero();
  feature.head(block.dim) = x_.segment(block.offset, block.dim);
  const Eigen::Vector3d pose = x_.head<3>();
  return PredictSpotRange(pose, block, feature, segment, model, max_incidence_rad_, ray);
}

const StateBlock& EkfSlam::MapFeatureBlock(int feature_id, const char* caller) const {
  const StateBlock* block = Find(feature_id);
  if (block == nullptr || !IsMapFeature(*block)) {
    throw std::out_of_range(std::string(caller) + ": no feature with id " + std::to_string(feature_id));
  }
  return *block;
}

EkfSlam::BeamStart EkfSlam::PredictBeamStart(int feature_id, CornerSegment segment, int sensor) const {
  BeamStart start{feature_id, segment, sensor, 0, {}};
  start.latest = LatestBeamRange(MapFeatureBlock(feature_id, "EkfSlam::PredictBeamStart"), segment, sensor, start.ray);
  return start;
}

BeamObservation EkfSlam::PredictBeam(int feature_id, CornerSegment segment, int sensor,
                                     double range_m) const {
  return PredictBeam(PredictBeamStart(feature_id, segment, sensor), range_m);
}

BeamObservation EkfSlam::PredictBeam(const BeamStart& start, double range_m) const {
  const StateBlock& block = MapFeatureBlock(start.feature_id, "EkfSlam::PredictBeam");
  const int feature_id = start.feature_id, sensor = start.sensor, ray = start.ray;
  const CornerSegment segment = start.segment;
  const RangePrediction& latest = start.latest;
  const SensorModel& model = robot_.sensors[sensor];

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
  obs.feature_offset = block.offset;
  obs.feature_dim = block.dim;
  if (mode_ == JacobianMode::kFej) {
    // The same ray as the prediction's, linearised at the first estimates.
    const RangePrediction first = PredictRange(pose_prior_, block, block.first_estimate,
                                               segment, SingleRay(model, ray),
                                               max_incidence_rad_);
    obs.H_pose = first.H_pose;
    obs.H_feature = first.H_feature;
  } else {
    obs.H_pose = latest.H_pose;
    obs.H_feature = latest.H_feature;
  }
  if (mode_ == JacobianMode::kObservabilityConstrained) {
    // h ← h − (h N_s)(N_sᵀ N_s)⁻¹ N_sᵀ on the pose and the feature's entries (N_s has rank 3
    // from the pose rows alone).
    const int d = block.dim;
    Eigen::Matrix<double, 6, 3> Ns = Eigen::Matrix<double, 6, 3>::Zero();
    Ns.topRows<3>() = N_.topRows<3>();
    Ns.middleRows(3, d) = N_.middleRows(block.offset, d);
    Eigen::Matrix<double, 1, 6> h = Eigen::Matrix<double, 1, 6>::Zero();
    h.head<3>() = obs.H_pose;
    h.segment(3, d) = obs.H_feature.head(d);
    const Eigen::Matrix3d A = Ns.transpose() * Ns;
    const Eigen::RowVector3d c = h * Ns;
    h -= A.ldlt().solve(c.transpose()).transpose() * Ns.transpose();
    obs.H_pose = h.head<3>();
    obs.H_feature.head(d) = h.segment(3, d);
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

namespace {

// The compressed local update given M = P_AA H_Aᵀ, S = H_A P_AA H_Aᵀ + R and L = H_A Φ
// (empty without a passive part): Φ, ψ, μ and P_AA (Joseph form as in JosephUpdate) in
// place; returns the active part's mean increment K_A ν.
Eigen::VectorXd CompressedCore(const Eigen::MatrixXd& M, const Eigen::MatrixXd& S,
                               const Eigen::MatrixXd& L, const Eigen::VectorXd& nu,
                               Eigen::MatrixXd& P_AA, Eigen::MatrixXd& Phi, Eigen::MatrixXd& Psi,
                               Eigen::VectorXd& mu) {
  const auto ldlt = S.ldlt();
  const Eigen::MatrixXd K = ldlt.solve(M.transpose()).transpose();  // K_A = M S⁻¹
  if (L.size() > 0) {
    // With L = H Φ (Φ before this update): ψ += Lᵀ S⁻¹ L; μ += Lᵀ S⁻¹ ν; Φ ← Φ − K L.
    const Eigen::MatrixXd W = ldlt.solve(L);  // S⁻¹ L
    Psi.noalias() += L.transpose() * W;
    mu.noalias() += W.transpose() * nu;
    Phi.noalias() -= K * L;
  }
  const Eigen::MatrixXd KS_minus_M = K * S - M;
  P_AA.noalias() += KS_minus_M * K.transpose();
  P_AA.noalias() -= K * M.transpose();
  P_AA = 0.5 * (P_AA + P_AA.transpose()).eval();
  return K * nu;
}

}  // namespace

Eigen::MatrixXd EkfSlam::InnovationCovariance(std::span<const BeamObservation> beams) const {
  const int m = static_cast<int>(beams.size());
  if (compressed()) {
    bool all_active = true;
    for (const BeamObservation& b : beams) all_active = all_active && where_[b.feature_offset] >= 0;
    if (all_active) {  // the dense formula on P_AA, features at their active slots
      Eigen::MatrixXd S(m, m);
      for (int j = 0; j < m; ++j) {
        BeamObservation bj = beams[j];
        bj.feature_offset = where_[bj.feature_offset];
        const Eigen::VectorXd Mj = PHt(P_AA_, bj);
        for (int i = 0; i < m; ++i) {
          BeamObservation bi = beams[i];
          bi.feature_offset = where_[bi.feature_offset];
          S(i, j) = RowDot(bi, Mj);
        }
        S(j, j) += beams[j].R;
      }
      return 0.5 * (S + S.transpose());
    }
    // S = H_I P_II H_Iᵀ + R over the entries I the beams touch (pose and their features).
    std::vector<int> I = {0, 1, 2};
    Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, 3 + 3 * m);
    for (int j = 0; j < m; ++j) {
      H.row(j).head<3>() = beams[j].H_pose;
      for (int k = 0; k < beams[j].feature_dim; ++k) {
        H(j, static_cast<int>(I.size())) = beams[j].H_feature(k);
        I.push_back(beams[j].feature_offset + k);
      }
    }
    const int q = static_cast<int>(I.size());
    Eigen::MatrixXd S = H.leftCols(q) * CovarianceOf(I) * H.leftCols(q).transpose();
    for (int j = 0; j < m; ++j) S(j, j) += beams[j].R;
    return 0.5 * (S + S.transpose());
  }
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
  if (compressed()) {
    std::vector<char> need(n, 0);
    for (const BeamObservation& b : beams) {
      std::fill_n(need.begin() + b.feature_offset, b.feature_dim, 1);
    }
    EnsureActive(need);
    // As the dense path, on P_AA with the features at their active slots; L = H Φ by rows.
    std::vector<BeamObservation> local(beams.begin(), beams.end());
    for (BeamObservation& b : local) b.feature_offset = where_[b.feature_offset];
    Eigen::MatrixXd M(active_size(), m);
    Eigen::VectorXd nu(m);
    for (int j = 0; j < m; ++j) {
      assert(local[j].valid);
      M.col(j) = PHt(P_AA_, local[j]);
      nu(j) = local[j].nu;
    }
    Eigen::MatrixXd S(m, m);
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < m; ++i) S(i, j) = RowDot(local[i], M.col(j));
      S(j, j) += local[j].R;
    }
    S = 0.5 * (S + S.transpose()).eval();
    Eigen::MatrixXd L;
    if (passive_) {
      L.resize(m, Phi_.cols());
      for (int j = 0; j < m; ++j) {
        const BeamObservation& b = local[j];
        L.row(j) = b.H_pose * Phi_.topRows<3>();
        L.row(j).noalias() +=
            b.H_feature.head(b.feature_dim) * Phi_.middleRows(b.feature_offset, b.feature_dim);
      }
    }
    const Eigen::VectorXd dx = CompressedCore(M, S, L, nu, P_AA_, Phi_, Psi_, mu_);
    for (int s = 0; s < active_size(); ++s) x_(active_[s]) += dx(s);
    if (passive_) mu_dirty_ = true;
    WrapAngles();
    Changed();
    return;
  }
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

Eigen::MatrixXd EkfSlam::ObservabilityConstrained(const Eigen::MatrixXd& H) const {
  std::vector<int> support;
  for (int j = 0; j < state_size(); ++j) {
    if ((H.col(j).array() != 0.0).any()) support.push_back(j);
  }
  if (support.empty()) return H;
  const Eigen::MatrixXd U = OrthonormalGaugeBasis(Eigen::MatrixXd(N_(support, Eigen::all)));
  Eigen::MatrixXd out = H;
  Eigen::MatrixXd Hs = H(Eigen::all, support);
  Hs -= (Hs * U) * U.transpose();
  out(Eigen::all, support) = Hs;
  return out;
}

void EkfSlam::ApplyLinearUpdate(const Eigen::MatrixXd& H_given, const Eigen::VectorXd& nu,
                                const Eigen::MatrixXd& R) {
  assert(H_given.cols() == state_size() && H_given.rows() == nu.size() && R.rows() == nu.size());
  Eigen::MatrixXd constrained;
  if (mode_ == JacobianMode::kObservabilityConstrained) constrained = ObservabilityConstrained(H_given);
  const Eigen::MatrixXd& H = constrained.size() > 0 ? constrained : H_given;
  if (compressed()) {
    std::vector<char> need(state_size(), 0);
    for (int j = 0; j < state_size(); ++j) need[j] = (H.col(j).array() != 0.0).any();
    EnsureActive(need);
    LocalUpdate(H(Eigen::all, active_), nu, R);  // H is zero off A
    return;
  }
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
  const Eigen::Index n = P_.rows(), m = K.cols();
  if (m + 2 * n < 20 || m > 7) {
    // Small states: Eigen's coefficient-based product (EIGEN_GEMM_TO_COEFFBASED_THRESHOLD).
    P_.noalias() += KS_minus_M * K.transpose();
    P_.noalias() -= K * M.transpose();
    P_ = 0.5 * (P_ + P_.transpose()).eval();
  } else {
    // The same three steps in place, with the arithmetic of Eigen's matrix-product kernel
    // for an inner size below its peeling (8): each entry's products accumulated from 0 in k
    // order, added to (then subtracted from) the entry; then each pair averaged. No temporary
    // n × n matrix; the first pass runs down columns (vectorisable across rows, each entry's
    // own operations unchanged).
    const double* A = KS_minus_M.data();
    const double* Kd = K.data();
    const double* Md = M.data();
    double* P = P_.data();
    for (Eigen::Index j = 0; j < n; ++j) {
      double* col = P + j * n;
      if (m == 1) {
        const double k0 = Kd[j], m0 = Md[j];
        for (Eigen::Index i = 0; i < n; ++i) {
          const double plus = A[i] * k0 + 0.0;
          const double minus = Kd[i] * m0 + 0.0;
          col[i] = (col[i] + plus) - minus;
        }
      } else if (m == 2) {
        const double k0 = Kd[j], k1 = Kd[n + j], m0 = Md[j], m1 = Md[n + j];
        for (Eigen::Index i = 0; i < n; ++i) {
          const double plus = A[n + i] * k1 + (A[i] * k0 + 0.0);
          const double minus = Kd[n + i] * m1 + (Kd[i] * m0 + 0.0);
          col[i] = (col[i] + plus) - minus;
        }
      } else {
        for (Eigen::Index i = 0; i < n; ++i) {
          double plus = 0.0, minus = 0.0;
          for (Eigen::Index k = 0; k < m; ++k) {
            plus = A[k * n + i] * Kd[k * n + j] + plus;
            minus = Kd[k * n + i] * Md[k * n + j] + minus;
          }
          col[i] = (col[i] + plus) - minus;
        }
      }
    }
    constexpr Eigen::Index kTile = 16;  // the averaging pass, in tiles (column and row access)
    for (Eigen::Index j0 = 0; j0 < n; j0 += kTile) {
      for (Eigen::Index i0 = 0; i0 <= j0; i0 += kTile) {
        const Eigen::Index j1 = std::min(n, j0 + kTile), i1 = std::min(n, i0 + kTile);
        for (Eigen::Index j = j0; j < j1; ++j) {
          for (Eigen::Index i = i0; i < std::min(i1, j); ++i) {
            const double v = 0.5 * (P[j * n + i] + P[i * n + j]);
            P[j * n + i] = v;
            P[i * n + j] = v;
          }
        }
      }
    }
  }
  WrapAngles();
  Changed();
}

void EkfSlam::WrapAngles() {
  x_(2) = WrapAngle(x_(2));
  for (const StateBlock& b : blocks_) {
    const int angle = AngleIndex(b);
    if (IsActive(angle)) x_(angle) = WrapAngle(x_(angle));  // passive: at FlushPassiveMean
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
  if (compressed()) {
    std::vector<char> need(n, 0);
    for (int j = 0; j < n; ++j) need[j] = (G_x.col(j).array() != 0.0).any();
    EnsureActive(need);
    // f = g(x_A, z): P_fA = G_A P_AA, P_ff = G_A P_AA G_Aᵀ + G_z R G_zᵀ, P_fB = G_A Φ P_A₀B.
    const Eigen::MatrixXd G_A = G_x(Eigen::all, active_);
    const int a = active_size();
    const Eigen::MatrixXd GP = G_A * P_AA_;
    Eigen::MatrixXd P_ff = GP * G_A.transpose() + measurement_covariance;
    P_ff = 0.5 * (P_ff + P_ff.transpose()).eval();
    Eigen::MatrixXd P(a + dim, a + dim);
    P.topLeftCorner(a, a) = P_AA_;
    P.bottomLeftCorner(dim, a) = GP;
    P.topRightCorner(a, dim) = GP.transpose();
    P.bottomRightCorner(dim, dim) = P_ff;
    P_AA_ = std::move(P);
    if (passive_) {
      Eigen::MatrixXd Phi(a + dim, Phi_.cols());
      Phi.topRows(a) = Phi_;
      Phi.bottomRows(dim) = G_A * Phi_;
      Phi_ = std::move(Phi);
    }
    x_.conservativeResize(n + dim);
    x_.tail(dim) = value;
    for (int k = 0; k < dim; ++k) {
      where_.push_back(static_cast<int>(active_.size()));
      active_.push_back(n + k);
    }
  } else {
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
  }
  Changed();

  StateBlock block;
  block.id = next_id_++;
  block.kind = kind;
  block.offset = n;
  block.dim = dim;
  block.anchor = kind == StateKind::kWall ? anchor : Vec2{};
  block.first_estimate.head(dim) = value;
  blocks_.push_back(block);
  if (mode_ == JacobianMode::kObservabilityConstrained) {
    Eigen::MatrixXd N(n + dim, 3);
    N.topRows(n) = N_;
    N.bottomRows(dim) = G_x * N_;
    N_ = std::move(N);
  }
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
  if (compressed()) {
    // Marginalisation: drop the block's rows of the current representation. Active: its
    // slots of P_AA and rows of Φ (Φ's columns are the base's and stay); passive: its base
    // entries are left unused until the next global update.
    const auto shift = [offset, dim](int i) { return i > offset ? i - dim : i; };
    if (where_[offset] >= 0) {
      const int slot = where_[offset];
      std::vector<int> slots;
      for (int s = 0; s < active_size(); ++s) {
        if (s < slot || s >= slot + dim) slots.push_back(s);
      }
      P_AA_ = P_AA_(slots, slots).eval();
      if (passive_) Phi_ = Phi_(slots, Eigen::all).eval();
      active_.erase(active_.begin() + slot, active_.begin() + slot + dim);
    } else {
      for (int& i : passive_index_) {
        if (i >= offset && i < offset + dim) i = -1;
      }
    }
    for (int& i : active_) i = shift(i);
    for (int& i : passive_index_) {
      if (i >= 0) i = shift(i);
    }
    x_ = x_(keep).eval();
    RebuildWhere();
  } else {
    x_ = x_(keep).eval();
    P_ = P_(keep, keep).eval();
  }
  if (mode_ == JacobianMode::kObservabilityConstrained) N_ = N_(keep, Eigen::all).eval();
  Changed();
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

// ---- Compressed representation (see ekf_slam.h) ----

const Eigen::MatrixXd& EkfSlam::covariance() const {
  if (!compressed()) return P_;
  if (!cov_valid_) {
    // A copy of this filter may share the cache: write a fresh one then.
    if (!cov_cache_ || cov_cache_.use_count() > 1) cov_cache_ = std::make_shared<Eigen::MatrixXd>();
    *cov_cache_ = AssembleCovariance();
    cov_valid_ = true;
  }
  return *cov_cache_;
}

double EkfSlam::CovarianceEntry(int i, int j) const {
  if (!compressed()) return P_(i, j);
  const int wi = where_[i], wj = where_[j];
  if (wi >= 0 && wj >= 0) return P_AA_(wi, wj);
  const Eigen::MatrixXd& Z = passive_->P_AB;
  if (wi >= 0) return Phi_.row(wi).dot(Z.col(-1 - wj));
  if (wj >= 0) return Phi_.row(wj).dot(Z.col(-1 - wi));
  const int bi = -1 - wi, bj = -1 - wj;
  return passive_->P_BB(bi, bj) - Z.col(bi).dot(Psi_ * Z.col(bj));
}

Eigen::MatrixXd EkfSlam::CovarianceOf(const std::vector<int>& indices) const {
  const int q = static_cast<int>(indices.size());
  if (!compressed()) return P_(indices, indices);
  bool all_active = true;
  for (int i : indices) all_active = all_active && where_[i] >= 0;
  if (all_active) {
    std::vector<int> slots;
    slots.reserve(q);
    for (int i : indices) slots.push_back(where_[i]);
    return P_AA_(slots, slots);
  }
  // Each index as a row of its "base" representation: active slot s → Φ_s (over A₀);
  // passive b → its base column Z_b with the ψ correction.
  Eigen::MatrixXd P(q, q);
  for (int a = 0; a < q; ++a) {
    for (int b = a; b < q; ++b) {
      P(a, b) = P(b, a) = CovarianceEntry(indices[a], indices[b]);
    }
  }
  return P;
}

Eigen::MatrixXd EkfSlam::CovarianceBlock(int offset, int dim) const {
  std::vector<int> indices(dim);
  for (int k = 0; k < dim; ++k) indices[k] = offset + k;
  return CovarianceOf(indices);
}

Eigen::MatrixXd EkfSlam::ProjectedCovariance(const Eigen::MatrixXd& G) const {
  assert(G.cols() == state_size());
  std::vector<int> cols;
  for (int j = 0; j < G.cols(); ++j) {
    if ((G.col(j).array() != 0.0).any()) cols.push_back(j);
  }
  const Eigen::MatrixXd G_c = G(Eigen::all, cols);
  Eigen::MatrixXd GPG = G_c * CovarianceOf(cols) * G_c.transpose();
  return 0.5 * (GPG + GPG.transpose());
}

void EkfSlam::FlushPassiveMean() const {
  // x_B ← x_B + P_BA₀ μ, then μ = 0 (μ only ever feeds x_B; ψ and Φ are unaffected).
  mu_dirty_ = false;
  if (!passive_) return;
  const Eigen::VectorXd dx = passive_->P_AB.transpose() * mu_;
  for (int b = 0; b < static_cast<int>(passive_index_.size()); ++b) {
    if (passive_index_[b] >= 0) x_(passive_index_[b]) += dx(b);
  }
  mu_.setZero();
  for (const StateBlock& b : blocks_) {
    const int angle = AngleIndex(b);
    if (where_[angle] < 0) x_(angle) = WrapAngle(x_(angle));
  }
}

Eigen::MatrixXd EkfSlam::AssembleCovariance() const {
  const int n = state_size();
  Eigen::MatrixXd P(n, n);
  P(active_, active_) = P_AA_;
  if (passive_) {
    std::vector<int> bs, xs;  // live base indices and their state indices
    for (int b = 0; b < static_cast<int>(passive_index_.size()); ++b) {
      if (passive_index_[b] >= 0) {
        bs.push_back(b);
        xs.push_back(passive_index_[b]);
      }
    }
    const Eigen::MatrixXd Z = passive_->P_AB(Eigen::all, bs);   // P_A₀B
    const Eigen::MatrixXd P_AB = Phi_ * Z;                      // Φ P_A₀B
    Eigen::MatrixXd P_BB = passive_->P_BB(bs, bs);
    P_BB.noalias() -= Z.transpose() * (Psi_ * Z);                // P_BB⁰ − P_BA₀ ψ P_A₀B
    P(active_, xs) = P_AB;
    P(xs, active_) = P_AB.transpose();
    P(xs, xs) = 0.5 * (P_BB + P_BB.transpose());
  }
  return P;
}

void EkfSlam::RebuildWhere() {
  where_.assign(state_size(), 0);
  for (int b = 0; b < static_cast<int>(passive_index_.size()); ++b) {
    if (passive_index_[b] >= 0) where_[passive_index_[b]] = -1 - b;
  }
  for (int s = 0; s < active_size(); ++s) where_[active_[s]] = s;
}

double EkfSlam::FeatureDistance(const StateBlock& b, Vec2 p) const {
  const auto to_segment = [p](Vec2 a, Vec2 c) {
    const Vec2 d = c - a;
    const double len2 = Dot(d, d);
    const double t = len2 > 0.0 ? std::clamp(Dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
    const Vec2 e = p - (a + t * d);
    return std::sqrt(Dot(e, e));
  };
  if (b.kind == StateKind::kWall) {  // as map_lines.cc draws it
    const Eigen::Vector2d anchored = x_.segment<2>(b.offset);
    const Eigen::Vector2d l = WallAboutOrigin(anchored, b.anchor);
    const Vec2 u = UnitVector(l(1)), foot = b.anchor + anchored(0) * Perp(u);
    return to_segment(foot + b.extent_min_m * u, foot + b.extent_max_m * u);
  }
  const Eigen::Vector3d c = x_.segment<3>(b.offset);
  const Vec2 cp{c(0), c(1)};
  return std::min(to_segment(cp, cp + b.extent_min_m * UnitVector(c(2))),
                  to_segment(cp, cp + b.extent_max_m * UnitVector(c(2) + 0.5 * kPi)));
}

void EkfSlam::GlobalUpdate() {
  if (compressed()) Rebase({});
}

void EkfSlam::Rebase(const std::vector<char>& force) {
  mean();  // x_B current
  Eigen::MatrixXd P = AssembleCovariance();
  const Vec2 p{x_(0), x_(1)};
  const int n = state_size();
  std::vector<char> active(n, 0);
  std::fill_n(active.begin(), robot_dim_, 1);
  for (const StateBlock& b : blocks_) {
    bool on = !IsMapFeature(b);  // clones and axis directions are always active
    for (int k = 0; k < b.dim && !on && !force.empty(); ++k) on = force[b.offset + k] != 0;
    if (!on) on = FeatureDistance(b, p) <= options_.compressed.active_radius_m;
    if (on) std::fill_n(active.begin() + b.offset, b.dim, 1);
  }
  active_.clear();
  std::vector<int> passive;
  for (int i = 0; i < n; ++i) (active[i] ? active_ : passive).push_back(i);
  P_AA_ = P(active_, active_);
  const int a = active_size();
  if (passive.empty()) {
    passive_.reset();
    Phi_.resize(0, 0);
    Psi_.resize(0, 0);
    mu_.resize(0);
  } else {
    auto base = std::make_shared<PassiveBase>();
    base->P_BB = P(passive, passive);
    base->P_AB = P(active_, passive);
    passive_ = std::move(base);
    Phi_.setIdentity(a, a);
    Psi_.setZero(a, a);
    mu_.setZero(a);
  }
  mu_dirty_ = false;
  passive_index_ = std::move(passive);
  RebuildWhere();
  cov_cache_ = std::make_shared<Eigen::MatrixXd>(std::move(P));
  cov_valid_ = true;
  last_check_ = p;
  ++global_updates_;
}

void EkfSlam::EnsureActive(const std::vector<char>& need) {
  for (int i = 0; i < state_size(); ++i) {
    if (need[i] && where_[i] < 0) {
      Rebase(need);
      return;
    }
  }
}

void EkfSlam::MaybeReselect() {
  const Vec2 p{x_(0), x_(1)};
  const Vec2 d = p - last_check_;
  const CompressedOptions& c = options_.compressed;
  if (Dot(d, d) < c.recheck_distance_m * c.recheck_distance_m) return;
  last_check_ = p;
  mean();
  for (const StateBlock& b : blocks_) {
    if (!IsMapFeature(b)) continue;
    const double distance = FeatureDistance(b, p);
    if (IsActive(b.offset) ? distance > c.leave_radius_m : distance <= c.enter_radius_m) {
      Rebase({});
      return;
    }
  }
}

void EkfSlam::LocalUpdate(const Eigen::MatrixXd& H_A, const Eigen::VectorXd& nu,
                          const Eigen::MatrixXd& R) {
  const Eigen::MatrixXd M = P_AA_ * H_A.transpose();  // P_AA H_Aᵀ
  Eigen::MatrixXd S = H_A * M + R;
  S = 0.5 * (S + S.transpose()).eval();
  Eigen::MatrixXd L;
  if (passive_) L = H_A * Phi_;
  const Eigen::VectorXd dx = CompressedCore(M, S, L, nu, P_AA_, Phi_, Psi_, mu_);
  for (int s = 0; s < active_size(); ++s) x_(active_[s]) += dx(s);
  if (passive_) mu_dirty_ = true;
  WrapAngles();
  Changed();
}


}  // namespace irslam::slam
