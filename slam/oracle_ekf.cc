#include "slam/oracle_ekf.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "slam/corner_init.h"
#include "slam/map_conversion.h"
#include "slam/map_lines.h"
#include "slam/motion_model.h"

namespace irslam::slam {

OracleEkf::OracleEkf(const EstimatorDef& def, OracleTopology topology)
    : def_(def),
      topology_(std::move(topology)),
      filter_(MakeFilter(def, def.max_incidence_rad)),
      slip_(def.odometry.contact_slip_sigma_rel, def.odometry.contact_slip_correlation,
            ContactImpactCountCovariance(def.odometry, def.robot)),
      rectilinear_(def.rectilinear) {}

std::string_view OracleEkf::name() const {
  return EstimatorName(filter_.mode());
}

void OracleEkf::Predict(std::int32_t ticks_left, std::int32_t ticks_right) {
  filter_.Predict(ticks_left, ticks_right, slip_.Next(bumper_, ticks_left, ticks_right));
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
    ++counters_.nis_beams;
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
  rectilinear_.Apply(filter_);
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
    const CornerSegment known_segment = KnownSegmentOf(type, known_is_incoming);
    const CornerAugmentation added = AddCornerFromLine(
        filter_, MapLineOf(filter_, *filter_.Find(known_it->second.feature_id), CornerSegment::kA),
        type, known_segment, sensor, range_m);
    const int corner_id = added.corner_id;
    const CornerSegment new_segment = added.new_segment;
    associations_[known] = Association{corner_id, known_segment, false};
    associations_[true_wall] = Association{corner_id, new_segment, false};
    pending_.erase(true_wall);
    ++counters_.corners_initialised;
    return true;
  }
  return false;
}

std::vector<MapFeature> OracleEkf::map() const { return MapOfFilter(filter_); }

std::unique_ptr<Estimator> MakeOracleEkf(const EstimatorDef& def, OracleTopology topology) {
  return std::make_unique<OracleEkf>(def, std::move(topology));
}

}  // namespace irslam::slam
