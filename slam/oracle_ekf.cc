#include "slam/oracle_ekf.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "slam/feature_init.h"
#include "slam/motion_model.h"

namespace irslam::slam {

namespace {

EkfSlam MakeFilter(const EstimatorDef& def) {
  if (def.robot.sensors.empty()) {
    throw std::invalid_argument("estimator: robot has no IR sensors");
  }
  return EkfSlam(def.robot, def.odometry, ParseJacobianMode(def.jacobians), def.start,
                 def.start_covariance, def.max_incidence_rad);
}

}  // namespace

OracleEkf::OracleEkf(const EstimatorDef& def, OracleTopology topology)
    : def_(def), topology_(std::move(topology)), filter_(MakeFilter(def)) {}

std::string_view OracleEkf::name() const {
  return filter_.mode() == JacobianMode::kFej ? "fej" : "ekf";
}

void OracleEkf::Predict(std::int32_t ticks_left, std::int32_t ticks_right) {
  filter_.Predict(ticks_left, ticks_right);
  odometer_m_ += std::abs(IncrementFromCounts(ticks_left, ticks_right, def_.robot).ds_m);
}

void OracleEkf::Update(const std::vector<RangeReading>& scan,
                       const std::vector<OracleLabel>* oracle) {
  if (oracle == nullptr) {
    throw std::invalid_argument("oracle association: the scan carries no ground-truth labels");
  }
  const int sensors = static_cast<int>(def_.robot.sensors.size());
  if (static_cast<int>(scan.size()) != sensors || static_cast<int>(oracle->size()) != sensors) {
    throw std::invalid_argument("oracle association: expected " + std::to_string(sensors) +
                                " readings and labels per scan, got " +
                                std::to_string(scan.size()) + " and " +
                                std::to_string(oracle->size()));
  }
  std::vector<BeamObservation> accepted;
  std::vector<int> unmapped;  // sensors whose beam hit a wall not yet in the map
  for (int i = 0; i < sensors; ++i) {
    if (!scan[i].valid()) continue;
    const int label = (*oracle)[i].true_wall;
    if (label < 0) {
      ++counters_.beams_unlabelled;
      continue;
    }
    const auto it = associations_.find(label);
    if (it == associations_.end()) {
      unmapped.push_back(i);
      continue;
    }
    const BeamObservation obs =
        filter_.PredictBeam(it->second.feature_id, it->second.segment, i, scan[i].range_m);
    if (!obs.valid) {
      ++counters_.beams_invalid;
      continue;
    }
    const double d2 = filter_.MahalanobisSquared(std::span(&obs, 1));
    if (d2 > def_.oracle_gate_chi2) {
      ++counters_.beams_gated_out;
      continue;
    }
    accepted.push_back(obs);
    counters_.nis_sum += d2;
  }
  if (!accepted.empty()) {
    filter_.ApplyUpdate(accepted);
    counters_.beams_used += static_cast<int>(accepted.size());
    for (const BeamObservation& obs : accepted) {
      filter_.ExtendExtent(obs.feature_id, obs.segment, obs.along_m);
    }
  }

  int scan_clone_id = -1;
  for (int i : unmapped) {
    const int label = (*oracle)[i].true_wall;
    if (associations_.contains(label)) continue;  // mapped by an earlier beam of this scan
    if (def_.oracle_corners && TryInitCorner(label, i, scan[i].range_m)) continue;
    AddPendingSample(label, i, scan[i].range_m, scan_clone_id);
  }

  // Initialise what is ready, forget what has not been seen for a while.
  for (auto it = pending_.begin(); it != pending_.end();) {
    PendingWall& p = it->second;
    if (odometer_m_ - p.last_sample_odometer_m > def_.wall_init.timeout_m) {
      it = pending_.erase(it);
      continue;
    }
    const auto candidate = FitPendingWall(filter_, p);
    if (candidate && WallCandidateReady(*candidate, p, def_.wall_init)) {
      const int id = AddWall(filter_, *candidate);
      associations_[it->first] = Association{id, CornerSegment::kA, true};
      ++counters_.walls_initialised;
      it = pending_.erase(it);
      continue;
    }
    ++it;
  }
  std::vector<const PendingWall*> live;
  for (const auto& [label, p] : pending_) live.push_back(&p);
  RemoveUnusedClones(filter_, live);
}

void OracleEkf::AddPendingSample(int true_wall, int sensor, double range_m,
                                 int& scan_clone_id) {
  PendingWall& p = pending_[true_wall];
  const bool same_scan = scan_clone_id >= 0 && !p.samples.empty() &&
                         p.samples.back().clone_id == scan_clone_id;
  if (!same_scan && odometer_m_ - p.last_sample_odometer_m < def_.wall_init.sample_spacing_m) {
    return;
  }
  if (scan_clone_id < 0) scan_clone_id = filter_.AddPoseClone();
  p.samples.push_back({scan_clone_id, sensor, range_m});
  p.last_sample_odometer_m = odometer_m_;
  ++counters_.beams_for_init;
  // Keep the window: drop the oldest scan's samples beyond the cap.
  while (static_cast<int>(p.samples.size()) > def_.wall_init.max_samples) {
    p.samples.erase(p.samples.begin());
  }
}

bool OracleEkf::TryInitCorner(int true_wall, int sensor, double range_m) {
  for (const OracleTopology::Corner& corner : topology_.corners) {
    if (!corner.right_angle) continue;
    int known = -1;
    bool known_is_incoming = false;
    if (corner.wall_out == true_wall) {
      known = corner.wall_in;
      known_is_incoming = true;
    } else if (corner.wall_in == true_wall) {
      known = corner.wall_out;
    } else {
      continue;
    }
    const auto known_it = associations_.find(known);
    if (known_it == associations_.end() || !known_it->second.is_wall) continue;

    const CornerType type = corner.concave ? CornerType::kConcave : CornerType::kConvex;
    // Concave: incoming wall = B, outgoing = A; convex: incoming = A, outgoing = B.
    const CornerSegment known_segment =
        (known_is_incoming == corner.concave) ? CornerSegment::kB : CornerSegment::kA;
    const CornerSegment new_segment =
        known_segment == CornerSegment::kA ? CornerSegment::kB : CornerSegment::kA;

    const int wall_id = known_it->second.feature_id;
    const StateBlock wall_block = *filter_.Find(wall_id);
    const Eigen::Vector2d wall = filter_.value(wall_id);
    const Eigen::Vector3d pose = filter_.mean().head<3>();
    const SensorModel& model = def_.robot.sensors[sensor];
    const HitPoint hit = ComputeHitPoint(pose, model, range_m);
    const CornerInit init = InitCornerFromWall(wall, hit.point, type, known_segment);

    Eigen::MatrixXd G_x = Eigen::MatrixXd::Zero(3, filter_.state_size());
    G_x.leftCols<3>() = init.J_point * hit.J_pose;
    G_x.middleCols<2>(wall_block.offset) = init.J_wall;
    const Eigen::Vector3d g_z = init.J_point * hit.J_range;
    const double sigma = model.noise_rel * range_m;
    const Eigen::Matrix3d measurement_cov = g_z * g_z.transpose() * sigma * sigma;
    const StateKind kind =
        corner.concave ? StateKind::kConcaveCorner : StateKind::kConvexCorner;
    const int corner_id = filter_.AddFeature(kind, init.corner, G_x, measurement_cov);

    // The wall's observed extent, measured from the corner point along the segment.
    const double s_c = Dot(UnitVector(wall(1)), Vec2{init.corner(0), init.corner(1)});
    const bool segment_runs_along_wall =
        (type == CornerType::kConcave) == (known_segment == CornerSegment::kA);
    const double known_extent = segment_runs_along_wall ? wall_block.extent_max_m - s_c
                                                        : s_c - wall_block.extent_min_m;
    filter_.ExtendExtent(corner_id, known_segment, known_extent);
    const BeamObservation obs = filter_.PredictBeam(corner_id, new_segment, sensor, range_m);
    filter_.ExtendExtent(corner_id, new_segment, obs.along_m);

    filter_.RemoveState(wall_id);
    associations_[known] = Association{corner_id, known_segment, false};
    associations_[true_wall] = Association{corner_id, new_segment, false};
    pending_.erase(true_wall);
    ++counters_.corners_initialised;
    return true;
  }
  return false;
}

std::vector<MapFeature> OracleEkf::map() const {
  std::vector<MapFeature> out;
  for (const StateBlock& b : filter_.blocks()) {
    if (b.kind == StateKind::kPoseClone) continue;
    MapFeature f;
    f.id = b.id;
    f.type = b.kind == StateKind::kWall            ? MapFeature::Type::kWall
             : b.kind == StateKind::kConcaveCorner ? MapFeature::Type::kConcaveCorner
                                                   : MapFeature::Type::kConvexCorner;
    f.params.head(b.dim) = filter_.mean().segment(b.offset, b.dim);
    f.covariance.topLeftCorner(b.dim, b.dim) =
        filter_.covariance().block(b.offset, b.offset, b.dim, b.dim);
    f.extent_min = b.extent_min_m;
    f.extent_max = b.extent_max_m;
    out.push_back(f);
  }
  return out;
}

std::unique_ptr<Estimator> MakeOracleEkf(const EstimatorDef& def, OracleTopology topology) {
  return std::make_unique<OracleEkf>(def, std::move(topology));
}

}  // namespace irslam::slam
