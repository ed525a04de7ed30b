#include "apps/run_outputs.h"

#include "slam/chi_square.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "core/angle.h"
#include "core/number_text.h"
#include "slam/chi_square.h"

namespace irslam::app {
namespace {

using nlohmann::ordered_json;

// Rounds for output so files read well and stay byte-stable: 1e-9 relative is far below
// every physical resolution in the run.
double Round(double v, int digits = 9) {
  if (!std::isfinite(v)) return v;
  const double scale = std::pow(10.0, digits);
  return std::round(v * scale) / scale;
}

ordered_json TrajectoryJson(const slam::TrajectoryMetrics& t) {
  ordered_json j;
  j["ate_rmse_m"] = Round(t.ate_rmse_m);
  j["final_position_error_m"] = Round(t.final_position_error_m);
  j["final_heading_error_rad"] = Round(t.final_heading_error_rad);
  j["rpe_translation_per_m"] = Round(t.rpe_translation_per_m);
  j["rpe_heading_rad_per_m"] = Round(t.rpe_heading_rad_per_m);
  j["anees_pose"] = Round(t.mean_nees_pose);
  j["anees_position"] = Round(t.mean_nees_position);
  j["anees_heading"] = Round(t.mean_nees_heading);
  j["nees_steps"] = t.nees_steps;
  j["nees_steps_excluded"] = t.nees_steps_excluded;  // covariance not positive definite
  return j;
}

const char* FeatureTypeName(slam::MapFeature::Type type) {
  switch (type) {
    case slam::MapFeature::Type::kWall: return "wall";
    case slam::MapFeature::Type::kConcaveCorner: return "concave_corner";
    case slam::MapFeature::Type::kConvexCorner: return "convex_corner";
  }
  return "unknown";
}

// The leading dim × dim block of a feature covariance (2 for walls, 3 for corners), rows.
ordered_json CovarianceJson(const Eigen::Matrix3d& P, int dim) {
  ordered_json rows = ordered_json::array();
  for (int r = 0; r < dim; ++r) {
    ordered_json row = ordered_json::array();
    for (int c = 0; c < dim; ++c) row.push_back(Round(P(r, c), 12));
    rows.push_back(row);
  }
  return rows;
}

void AppendNumber(std::string& line, double v) {
  if (std::isnan(v)) {
    line += "nan";
    return;
  }
  AppendFixed(line, v, 6);
}

}  // namespace

std::string MetricsToJson(const RunMetrics& m) {
  ordered_json j;
  j["world"] = m.world;
  j["seed"] = m.seed;
  j["duration_s"] = Round(m.duration_s);
  j["physics_steps"] = m.physics_steps;
  j["distance_m"] = Round(m.distance_m);
  j["bumps"] = m.bumps;
  j["boundary_seen_fraction"] = Round(m.boundary_seen_fraction);
  // Floor coverage (apps/coverage.h): times are null when the fraction was never reached.
  const CoverageMetrics& c = m.coverage;
  auto optional_time = [](const std::optional<double>& t) {
    return t ? ordered_json(Round(*t, 2)) : ordered_json(nullptr);
  };
  j["floor_coverage_fraction"] = Round(c.floor_coverage_fraction);
  j["reachable_floor_m2"] = Round(c.reachable_floor_m2, 4);
  j["free_floor_m2"] = Round(c.free_floor_m2, 4);
  j["coverage_time_50_s"] = optional_time(c.time_to_50_s);
  j["coverage_time_90_s"] = optional_time(c.time_to_90_s);
  j["bumps_per_minute"] = Round(c.bumps_per_minute, 4);
  j["trap_windows"] = c.trap_windows;
  j["low_gain_windows"] = c.low_gain_windows;
  j["trapped_s"] = Round(c.trapped_s, 2);
  j["first_trap_s"] = optional_time(c.first_trap_s);
  j["in_place_turning_s"] = Round(c.in_place_turning_s, 2);
  j["bumper_pressed_s"] = Round(c.bumper_pressed_s, 2);
  j["odometry"] = TrajectoryJson(m.odometry);
  if (m.slam) {
    ordered_json out;
    out["estimator"] = m.estimator;
    out["association"] = m.association;
    out.update(TrajectoryJson(*m.slam));
    out["hypotheses_max"] = m.hypotheses_max;
    const slam::MapMetrics& mm = m.map;
    ordered_json map;
    map["walls_true"] = m.walls_true;
    map["walls_seen"] = mm.walls_seen;
    map["walls_found"] = mm.walls_found;
    map["walls_missed"] = mm.walls_missed;
    map["walls_spurious"] = mm.walls_spurious;
    map["wall_angle_rmse_rad"] = Round(mm.wall_angle_rmse_rad);
    map["wall_offset_rmse_m"] = Round(mm.wall_offset_rmse_m);
    map["wall_angle_max_rad"] = Round(mm.wall_angle_max_rad);
    map["wall_offset_max_m"] = Round(mm.wall_offset_max_m);
    // By length over every mapped line, corner segments included (SPEC §6).
    map["lines_mapped"] = mm.lines_mapped;
    map["lines_spurious"] = mm.lines_spurious;
    map["lines_duplicate"] = mm.lines_duplicate;
    map["mapped_length_m"] = Round(mm.mapped_length_m);
    map["phantom_length_m"] = Round(mm.phantom_length_m);
    map["duplicate_length_m"] = Round(mm.duplicate_length_m);
    map["seen_wall_length_m"] = Round(mm.seen_wall_length_m);
    map["line_precision"] = Round(mm.line_precision);
    map["line_recall"] = Round(mm.line_recall);
    map["corners_true"] = m.corners_true;
    map["corners_seen"] = mm.corners_seen;
    map["corners_seen_other"] = mm.corners_seen_other;
    map["corners_matched"] = mm.corners_matched;
    map["corners_found"] = mm.corners_found;
    map["corners_wrong"] = mm.corners_wrong;
    map["corners_missed"] = mm.corners_missed;
    map["corners_type_correct"] = mm.corners_type_correct;
    map["corners_spurious"] = mm.corners_spurious;
    map["corners_at_non_right_vertex"] = mm.corners_at_non_right_vertex;
    map["corners_duplicate"] = mm.corners_duplicate;
    map["corner_position_rmse_m"] = Round(mm.corner_position_rmse_m);
    map["corner_angle_rmse_rad"] = Round(mm.corner_angle_rmse_rad);
    map["corner_angle_max_rad"] = Round(mm.corner_angle_max_rad);
    out["map"] = map;
    const slam::EstimatorCounters& c = m.counters;
    out["beams"] = {{"used", c.beams_used},         {"gated_out", c.beams_gated_out},
                    {"invalid", c.beams_invalid},   {"unlabelled", c.beams_unlabelled},
                    {"for_init", c.beams_for_init}, {"walls_initialised", c.walls_initialised},
                    {"corners_initialised", c.corners_initialised}};
    // Time-averaged NIS of the used beams, each alone (SPEC §6), with the two-sided 95 %
    // band of χ²_n / n for that many beams.
    if (c.nis_beams > 0) {
      const slam::ChiSquareBand band = slam::AverageNeesBand(c.nis_beams, 1);
      out["nis"] = {{"mean", Round(c.nis_sum / c.nis_beams)},
                    {"beams", c.nis_beams},
                    {"band", {Round(band.lower), Round(band.upper)}}};
    }
    if (m.confusion) {
      // Scored by identity (slam/association_evaluation.h): feature_wrong is a beam put on a
      // map line that stands for another true line; feature_off_final_map is the geometric
      // comparison with the final map, which also counts every beam of a line the map has
      // since turned or moved.
      const slam::AssociationScore& a = *m.confusion;
      out["association_confusion"] = {
          {"beams", a.beams},
          {"feature_correct", a.feature_correct},
          {"feature_wrong", a.feature_wrong},
          {"feature_wrong_adjacent", a.feature_wrong_adjacent},
          {"feature_wrong_parallel", a.feature_wrong_parallel},
          {"feature_wrong_other", a.feature_wrong_other},
          {"clutter_as_feature", a.clutter_as_feature},
          {"wall_as_clutter", a.wall_as_clutter},
          {"clutter_as_clutter", a.clutter_as_clutter},
          {"new_feature", a.new_feature},
          {"new_feature_on_clutter", a.new_feature_on_clutter},
          {"dropped", a.dropped},
          {"lines", a.lines},
          {"lines_impure", a.lines_impure},
          {"wall_inits", a.wall_inits},
          {"wall_inits_mixed", a.wall_inits_mixed},
          {"feature_off_final_map", a.feature_off_final_map}};
    }
    j["slam"] = out;
  } else {
    j["slam"] = nullptr;
  }
  return j.dump(2) + "\n";
}

void WriteMetrics(OutputFile& out, const RunMetrics& metrics) { out.Write(MetricsToJson(metrics)); }

void WriteTiming(const std::filesystem::path& path, const RunMetrics& m) {
  ordered_json j;
  j["wall_time_s"] = Round(m.wall_time_s, 3);
  j["realtime_factor"] = Round(m.realtime_factor, 1);
  j["note"] = "wall-clock figures: they differ between runs of the same configuration (the other files do not)";
  WriteOutputFile(path, j.dump(2) + "\n");
}

TrajectoryCsvWriter::TrajectoryCsvWriter(OutputFile& out, std::size_t num_sensors)
    : out_(out), num_sensors_(num_sensors) {
  std::string header =
      "time_s,true_x,true_y,true_theta,dr_x,dr_y,dr_theta,est_x,est_y,est_theta,"
      "est_cov_xx,est_cov_xy,est_cov_xtheta,est_cov_yy,est_cov_ytheta,est_cov_thetatheta,"
      "ticks_left,ticks_right,bumper";
  for (std::size_t i = 0; i < num_sensors; ++i) {
    header += ",ir" + std::to_string(i) + "_m,ir" + std::to_string(i) + "_status";
  }
  buffer_ = header + "\n";
}

void TrajectoryCsvWriter::Add(const StepRecord& s) {
  std::string& line = buffer_;
  for (double v : {s.time_s, s.truth.x, s.truth.y, s.truth.theta_rad, s.dead_reckoning.x,
                   s.dead_reckoning.y, s.dead_reckoning.theta_rad, s.estimate.x, s.estimate.y,
                   s.estimate.theta_rad}) {
    AppendNumber(line, v);
    line += ',';
  }
  for (double v : s.estimate_cov) {
    AppendScientific(line, v, 6);
    line += ',';
  }
  line += std::to_string(s.ticks_left) + ',' + std::to_string(s.ticks_right) + ',' +
          (s.bumper ? "1" : "0");
  for (std::size_t i = 0; i < num_sensors_; ++i) {
    line += ',';
    if (i >= s.ranges.size()) {
      line += ',';  // no scan in this interval: both columns empty
      continue;
    }
    const RangeReading& r = s.ranges[i];
    AppendNumber(line, r.valid() ? r.range_m : std::nan(""));
    line += r.status == RangeReading::Status::kValid      ? ",valid"
            : r.status == RangeReading::Status::kNoReturn ? ",no_return"
                                                          : ",invalid";
  }
  line += '\n';
  if (line.size() >= (1u << 16)) {  // written in 64 KiB pieces
    out_.Write(line);
    line.clear();
  }
}

void TrajectoryCsvWriter::Finish() {
  out_.Write(buffer_);
  buffer_.clear();
}

void WriteTrajectoryCsv(OutputFile& out, const RunResult& result, std::size_t num_sensors) {
  TrajectoryCsvWriter writer(out, num_sensors);
  for (const StepRecord& s : result.steps) writer.Add(s);
  writer.Finish();
}

void WriteMapJson(OutputFile& out, const RunResult& result, const RunConfig& config) {
  ordered_json j;
  j["estimator"] = Name(config.estimator);
  j["association"] = Name(config.association);
  ordered_json features = ordered_json::array();
  for (const slam::MapFeature& f : result.map) {
    ordered_json o;
    o["id"] = f.id;
    o["type"] = FeatureTypeName(f.type);
    const bool wall = f.type == slam::MapFeature::Type::kWall;
    if (wall) {
      o["r_m"] = Round(f.params[0]);
      o["phi_rad"] = Round(f.params[1]);
    } else {
      o["x_m"] = Round(f.params[0]);
      o["y_m"] = Round(f.params[1]);
      o["phi_rad"] = Round(f.params[2]);
    }
    o["covariance"] = CovarianceJson(f.covariance, wall ? 2 : 3);
    o["extent_m"] = {Round(f.extent_min), Round(f.extent_max)};
    features.push_back(o);
  }
  j["features"] = features;
  out.Write(j.dump(2) + "\n");
}

void WriteMetrics(const std::filesystem::path& path, const RunMetrics& metrics) {
  OutputFile out(path);
  WriteMetrics(out, metrics);
  out.Commit();
}

void WriteTrajectoryCsv(const std::filesystem::path& path, const RunResult& result,
                        std::size_t num_sensors) {
  OutputFile out(path);
  WriteTrajectoryCsv(out, result, num_sensors);
  out.Commit();
}

void WriteMapJson(const std::filesystem::path& path, const RunResult& result,
                  const RunConfig& config) {
  OutputFile out(path);
  WriteMapJson(out, result, config);
  out.Commit();
}

std::string SummaryLine(const RunMetrics& m) {
  char buf[512];
  int n = std::snprintf(buf, sizeof buf,
                        "%s seed %llu: %.0f s simulated in %.2f s (%.0fx real time), %.1f m, "
                        "%d bumps | floor covered %.1f%% of %.1f m², boundary seen %.1f%% | "
                        "dead reckoning ATE %.3f m",
                        m.world.c_str(), static_cast<unsigned long long>(m.seed), m.duration_s,
                        m.wall_time_s, m.realtime_factor, m.distance_m, m.bumps,
                        100.0 * m.coverage.floor_coverage_fraction, m.coverage.reachable_floor_m2,
                        100.0 * m.boundary_seen_fraction, m.odometry.ate_rmse_m);
  if (m.slam && n > 0 && n < static_cast<int>(sizeof buf)) {
    std::snprintf(buf + n, sizeof buf - n,
                  " | %s/%s ATE %.3f m, final heading %.2f deg, ANEES %.2f, walls %d/%d found "
                  "(%d spurious), corners %d/%d",
                  m.estimator.c_str(), m.association.c_str(), m.slam->ate_rmse_m,
                  RadToDeg(m.slam->final_heading_error_rad),
                  m.slam->mean_nees_pose, m.map.walls_found, m.map.walls_seen, m.map.walls_spurious,
                  m.map.corners_found, m.map.corners_seen);
  }
  return buf;
}

}  // namespace irslam::app
