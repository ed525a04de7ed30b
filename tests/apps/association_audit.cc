// association_audit: scores scenario association against ground truth beam by beam (issue 10
// diagnostics; never part of the estimator). For one run it prints
//   - the wrong-association fraction by *identity*: every map line (wall, or a corner's
//     segment) represents the true line (a class of collinear true walls) most of its beams
//     hit; a beam put on a line of another identity is wrong. The scoring is
//     slam/association_evaluation.h, the same metrics.json's association_confusion reports;
//     its feature_off_final_map (the comparison with the *final* map's geometry, which calls
//     every beam of a drifted map wrong) is printed beside it.
//   - where the wrong beams come from: beams on lines that were impure from their
//     initialisation, beams of a true wall adjacent to the line's (sharing a vertex),
//     parallel, or other; beams whose hit (in the estimate frame) lay beyond the line's
//     observed extent when they were decided.
//   - wall initialisations: how many tracks mixed true lines, and their direction error.
//   - corner initialisations: whether the new segment's beam hit a true wall meeting the
//     known line's true wall at a right-angle vertex.
//
// Usage: association_audit WORLD.json [--seed N] [--duration S] [--model-spot]
//                          [--estimate-wheels] [--controller vacuum|wall-follow|bounce]
//                          [--set key=value]... [--lines]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "apps/run_config_io.h"
#include "apps/run_loop.h"
#include "apps/run_metrics.h"
#include "core/angle.h"
#include "slam/association_evaluation.h"
#include "slam/feature_init.h"
#include "slam/map_lines.h"
#include "slam/scenario/scenario_estimator.h"
#include "worlds/true_map.h"
#include "worlds/world_loader.h"

namespace irslam::app {
namespace {

using Kind = slam::BeamDecision::Kind;

struct LineSnap {
  int id;
  slam::CornerSegment segment;
  Eigen::Vector2d wall;
  Vec2 a, b;
};

struct ScanTruth {
  double time_s{0.0};
  Eigen::Vector3d est_pose;  // the estimate before this scan's update
  Eigen::Vector3d est_after, truth;  // the estimate after it, the true pose
  std::vector<int> labels;   // per sensor
  std::vector<double> ranges;
  std::vector<LineSnap> lines;  // the best branch's map before this scan
  double heading_error_before{0.0}, heading_error_after{0.0};  // estimate − truth, rad
  std::set<int> new_ids;  // features that appeared in the best map with this scan
  bool lost_ids{false};   // features left it (a wall absorbed, a branch switch)
};

// Signed distance of p from the line (r, φ): n(φ)·p − r.
double WallSignedDistanceTo(const Eigen::Vector2d& wall, Vec2 p) {
  return Dot(Perp(UnitVector(wall(1))), p) - wall(0);
}

// Whether two line classes meet at a true vertex (slam/association_evaluation.h).
bool Adjacent(const slam::TrueMapRef& truth, const std::vector<int>& cls, int ca, int cb,
              bool right_angle_only) {
  return slam::ClassesAdjacent(truth, cls, ca, cb, right_angle_only);
}

int Main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: association_audit WORLD.json [--seed N] [--duration S] "
                         "[--model-spot] [--estimate-wheels] [--set k=v]... [--lines]\n");
    return 2;
  }
  const std::string world_path = argv[1];
  RunConfig config;
  config.estimator = EstimatorKind::kFej;
  config.association = AssociationKind::kScenario;
  config.controller.kind = "vacuum";  // the irslam program's default (apps/commands.h)
  bool print_lines = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seed" && i + 1 < argc) {
      config.seed = std::stoull(argv[++i]);
    } else if (a == "--duration" && i + 1 < argc) {
      config.duration_s = std::stod(argv[++i]);
    } else if (a == "--oracle") {
      config.association = AssociationKind::kOracle;
    } else if (a == "--controller" && i + 1 < argc) {
      config.controller.kind = argv[++i];
    } else if (a == "--model-spot") {
      config.model_spot = true;
    } else if (a == "--estimate-wheels") {
      config.estimate_wheels = true;
    } else if (a == "--set" && i + 1 < argc) {
      ApplySetting(config, argv[++i]);
    } else if (a == "--events" && i + 2 < argc) {
      i += 2;
    } else if (a == "--series" || a == "--inits") {
    } else if (a == "--lines") {
      print_lines = true;
    } else {
      std::fprintf(stderr, "association_audit: unknown argument %s\n", a.c_str());
      return 2;
    }
  }
  const worlds::World world = worlds::LoadWorld(world_path);
  const worlds::TrueMap true_map = worlds::ComputeTrueMap(world);
  const slam::EstimatorDef def = MakeEstimatorDef(world, config);

  std::vector<ScanTruth> scans;
  std::vector<LineSnap> last_lines;
  Eigen::Vector3d last_pose(world.start.x, world.start.y, world.start.theta_rad);
  double last_heading_error = 0.0;
  const StepObserver observer = [&](const StepView& v) {
    const double heading_error = WrapAngle(v.step.estimate.theta_rad - v.step.truth.theta_rad);
    std::vector<LineSnap> lines;
    if (const auto* se = dynamic_cast<const slam::scenario::ScenarioEstimator*>(v.slam)) {
      for (const slam::MapLine& m : slam::MapLines(se->best().filter)) {
        lines.push_back({m.block->id, m.segment, m.wall, m.a, m.b});
      }
    }
    if (!v.step.ranges.empty()) {
      ScanTruth s;
      s.time_s = v.step.time_s;
      s.est_pose = last_pose;
      s.lines = last_lines;
      s.heading_error_before = last_heading_error;
      s.est_after = Eigen::Vector3d(v.step.estimate.x, v.step.estimate.y, v.step.estimate.theta_rad);
      s.truth = Eigen::Vector3d(v.step.truth.x, v.step.truth.y, v.step.truth.theta_rad);
      s.heading_error_after = heading_error;
      std::set<int> before, after;
      for (const LineSnap& l : last_lines) before.insert(l.id);
      for (const LineSnap& l : lines) after.insert(l.id);
      for (int id : after) {
        if (!before.contains(id)) s.new_ids.insert(id);
      }
      for (int id : before) {
        if (!after.contains(id)) s.lost_ids = true;
      }
      for (std::size_t i = 0; i < v.step.ranges.size(); ++i) {
        const engine::BeamTruth& bt = v.sim.truth().beams[i];
        s.labels.push_back(v.step.ranges[i].valid() ? (bt.hit ? bt.true_wall : -1) : -2);
        s.ranges.push_back(v.step.ranges[i].range_m);
      }
      scans.push_back(std::move(s));
    }
    last_pose = Eigen::Vector3d(v.step.estimate.x, v.step.estimate.y, v.step.estimate.theta_rad);
    last_lines = std::move(lines);
    last_heading_error = heading_error;
  };
  const RunResult result = Run(world, config, observer);
  bool print_series = false;
  for (int i = 2; i < argc; ++i) print_series |= std::strcmp(argv[i], "--series") == 0;
  if (print_series) {
    double next_t = 0.0;
    for (const StepRecord& st : result.steps) {
      if (st.time_s + 1e-9 < next_t) continue;
      next_t += 20.0;
      const Eigen::Matrix3d P = ToMatrix(st.estimate_cov);
      std::printf("  t %5.0f  pos err %6.1f cm  heading err %+6.2f deg  σθ %5.2f deg  DR pos %6.1f cm  DR head %+6.2f\n",
                  st.time_s, 100.0 * Distance(st.estimate.translation(), st.truth.translation()),
                  RadToDeg(WrapAngle(st.estimate.theta_rad - st.truth.theta_rad)),
                  RadToDeg(std::sqrt(std::max(0.0, P(2, 2)))),
                  100.0 * Distance(st.dead_reckoning.translation(), st.truth.translation()),
                  RadToDeg(WrapAngle(st.dead_reckoning.theta_rad - st.truth.theta_rad)));
    }
  }
  const RunMetrics metrics = ComputeMetrics(world, true_map, config, result);

  // Identity of every map line: the class most of its beams (known and initialising) hit —
  // the one implementation metrics.json's association_confusion uses.
  const slam::TrueMapRef truth = MakeTrueMapRef(true_map, result.wall_seen, result.corner_seen,
                                                result.wall_seen_intervals);
  slam::ScanLabels scan_labels;
  for (const ScanTruth& s : scans) scan_labels.push_back(s.labels);
  const slam::AssociationIdentity ident =
      slam::ComputeAssociationIdentity(result.decisions, scan_labels, truth);
  const std::vector<int>& cls = ident.class_of;
  using Key = slam::MapLineKey;
  std::map<Key, int> identity = ident.identity;
  std::map<int, std::map<int, int>> wall_init_votes = ident.init_votes;  // wall → class → beams
  const auto key_of = [](const slam::BeamDecision& d) { return slam::LineKeyOf(d); };
  const auto label_of = [&](const slam::BeamDecision& d) { return slam::LabelOf(d, scan_labels); };

  int known = 0, wrong = 0, wrong_beyond = 0, known_beyond = 0;
  std::vector<int> known_by_min(11, 0), wrong_by_min(11, 0);
  std::map<Key, std::pair<int, int>> line_counts;  // known, wrong
  for (const slam::BeamDecision& d : result.decisions) {
    if (d.kind != Kind::kKnownWall && d.kind != Kind::kCornerA && d.kind != Kind::kCornerB) {
      continue;
    }
    const ScanTruth& s = scans[static_cast<std::size_t>(d.scan)];
    const int label = label_of(d);
    ++known;
    const int minute = std::min(10, static_cast<int>(s.time_s / 60.0));
    ++known_by_min[minute];
    const Key key = key_of(d);
    ++line_counts[key].first;
    // Beyond the line's extent (estimate frame, the map before the scan)?
    bool beyond = false;
    for (const LineSnap& l : s.lines) {
      if (l.id != d.feature_id || static_cast<int>(l.segment) != key.segment) continue;
      const slam::HitPoint hp = slam::ComputeHitPoint(
          s.est_pose, def.robot.sensors[static_cast<std::size_t>(d.sensor)],
          s.ranges[static_cast<std::size_t>(d.sensor)]);
      const Vec2 u = UnitVector(l.wall(1));
      const double t = Dot(u, hp.point), ta = Dot(u, l.a), tb = Dot(u, l.b);
      beyond = t < std::min(ta, tb) - 0.10 || t > std::max(ta, tb) + 0.10;
    }
    if (beyond) ++known_beyond;
    if (ident.Right(key, label)) continue;
    ++wrong;
    ++wrong_by_min[minute];
    ++line_counts[key].second;
    if (beyond) ++wrong_beyond;
  }
  // Corner initialisations: the new segment's beam vs the known line's identity.
  int corners_init = 0, corners_adjacent_right = 0, corners_same_line = 0, corners_clutter = 0;
  for (const slam::BeamDecision& d : result.decisions) {
    if (d.kind != Kind::kNewCorner || d.feature_id < 0) continue;
    ++corners_init;
    const int label = label_of(d);
    if (label < 0) {
      ++corners_clutter;
      continue;
    }
    // The corner's two segments' identities; the init beam should be on one of them and the
    // two should meet at a right-angle vertex.
    const int c = cls[label];
    const auto ia = identity.find({d.feature_id, 0});
    const auto ib = identity.find({d.feature_id, 1});
    const int other = ia != identity.end() && ia->second != c   ? ia->second
                      : ib != identity.end() && ib->second != c ? ib->second
                                                                : -1;
    if (other < 0) {
      ++corners_same_line;
    } else if (Adjacent(truth, cls, c, other, true)) {
      ++corners_adjacent_right;
    }
  }
  int impure_lines = 0, impure_beams = 0;
  for (const auto& [key, kc] : line_counts) {
    if (kc.second > 0.2 * kc.first) {
      ++impure_lines;
      impure_beams += kc.second;
    }
  }

  // Heading error budget: how |estimate − truth| of the heading changed over each scan's
  // step, by what the scan did (the worst thing in it wins).
  enum Cat { kRightOnly, kWrongBeam, kNewWall, kNewCorner, kLost, kNoKnown, kCats };
  const char* cat_names[kCats] = {"right beams only", "a wrong beam", "a new wall",
                                  "a new corner", "features left", "no known beam"};
  double budget[kCats] = {}, signed_budget[kCats] = {};
  int cat_scans[kCats] = {};
  std::map<std::int64_t, std::vector<const slam::BeamDecision*>> by_scan;
  for (const slam::BeamDecision& d : result.decisions) by_scan[d.scan].push_back(&d);
  for (std::size_t k = 0; k < scans.size(); ++k) {
    const ScanTruth& s = scans[k];
    Cat cat = kNoKnown;
    bool any_known = false, any_wrong = false, any_corner = false;
    for (const slam::BeamDecision* d : by_scan[static_cast<std::int64_t>(k)]) {
      if (d->kind == Kind::kNewCorner) any_corner = true;
      if (d->kind != Kind::kKnownWall && d->kind != Kind::kCornerA && d->kind != Kind::kCornerB) {
        continue;
      }
      any_known = true;
      const int label = s.labels[static_cast<std::size_t>(d->sensor)];
      if (!ident.Right(key_of(*d), label)) any_wrong = true;
    }
    bool new_wall = false;
    for (int id : s.new_ids) {
      if (wall_init_votes.contains(id) && !wall_init_votes.at(id).empty()) new_wall = true;
    }
    if (any_known) cat = any_wrong ? kWrongBeam : kRightOnly;
    if (s.lost_ids && !any_corner) cat = kLost;
    if (new_wall) cat = kNewWall;
    if (any_corner) cat = kNewCorner;
    const double grow = std::abs(s.heading_error_after) - std::abs(s.heading_error_before);
    budget[cat] += grow;
    signed_budget[cat] += s.heading_error_after - s.heading_error_before;
    ++cat_scans[cat];
  }

  std::printf("%s seed %llu: ATE %.1f cm (DR %.1f), ANEES %.1f, walls %d corners %d\n",
              world.name.c_str(), static_cast<unsigned long long>(config.seed),
              100.0 * metrics.slam->ate_rmse_m, 100.0 * metrics.odometry.ate_rmse_m,
              metrics.slam->mean_nees_pose, result.counters.walls_initialised,
              result.counters.corners_initialised);
  // The counts metrics.json reports (the same scoring); the audit adds where they came from.
  const slam::AssociationScore score =
      slam::ScoreAssociation(result.decisions, scan_labels, truth, &result.map);
  std::printf("  final-map geometry: %d of %d known beams on a true wall off their feature's "
              "final line (feature_off_final_map)\n",
              score.feature_off_final_map, score.feature_wrong + score.feature_correct);
  std::printf("  identity: %d of %d known beams wrong (%.1f %%): clutter %d adjacent %d "
              "parallel %d other %d; beyond extent %d (of %d known beyond)\n",
              wrong, known, known ? 100.0 * wrong / known : 0.0, score.clutter_as_feature,
              score.feature_wrong_adjacent, score.feature_wrong_parallel, score.feature_wrong_other,
              wrong_beyond, known_beyond);
  std::printf("  lines with > 20 %% wrong: %d of %d (%d wrong beams)\n", impure_lines,
              static_cast<int>(line_counts.size()), impure_beams);
  std::printf("  wall inits %d, from mixed tracks %d; corner inits %d: at a right vertex %d, "
              "one line %d, on clutter %d\n",
              score.wall_inits, score.wall_inits_mixed, corners_init, corners_adjacent_right,
              corners_same_line, corners_clutter);
  std::printf("  wrong / known by minute:");
  for (int m = 0; m < 10; ++m) std::printf(" %d/%d", wrong_by_min[m], known_by_min[m]);
  std::printf("\n");
  double ev0 = -1.0, ev1 = -1.0;
  for (int i = 2; i + 2 < argc; ++i) {
    if (std::strcmp(argv[i], "--events") == 0) {
      ev0 = std::stod(argv[i + 1]);
      ev1 = std::stod(argv[i + 2]);
    }
  }
  for (std::size_t k = 0; k < scans.size() && ev0 >= 0.0; ++k) {
    const ScanTruth& s = scans[k];
    if (s.time_s < ev0 || s.time_s > ev1) continue;
    const double dh = RadToDeg(s.heading_error_after - s.heading_error_before);
    std::string what;
    for (const slam::BeamDecision* d : by_scan[static_cast<std::int64_t>(k)]) {
      const int label = s.labels[static_cast<std::size_t>(d->sensor)];
      const int lc = label >= 0 ? cls[label] : -1;
      char buf[160];
      switch (d->kind) {
        case Kind::kKnownWall:
        case Kind::kCornerA:
        case Kind::kCornerB: {
          const Key key = key_of(*d);
          if (ident.Right(key, label)) continue;
          std::snprintf(buf, sizeof buf, " WRONG s%d on %d%c(id %d) true %d;", d->sensor,
                        d->feature_id, key.segment ? 'B' : 'A',
                        identity.contains(key) ? identity[key] : -9, lc);
          break;
        }
        case Kind::kNewCorner:
          std::snprintf(buf, sizeof buf, " NEWCORNER %d s%d true %d (A %d B %d);", d->feature_id,
                        d->sensor, lc,
                        identity.contains({d->feature_id, 0}) ? identity[{d->feature_id, 0}] : -9,
                        identity.contains({d->feature_id, 1}) ? identity[{d->feature_id, 1}] : -9);
          break;
        case Kind::kDropped: std::snprintf(buf, sizeof buf, " dropped s%d;", d->sensor); break;
        default: continue;
      }
      what += buf;
    }
    for (int id : s.new_ids) {
      // Direction error of the new line(s) vs their identity's true line.
      for (const ScanTruth* nx = k + 1 < scans.size() ? &scans[k + 1] : nullptr; nx; nx = nullptr) {
        for (const LineSnap& l : nx->lines) {
          if (l.id != id) continue;
          const Key key{id, static_cast<int>(l.segment)};
          char buf[200];
          if (identity.contains(key)) {
            const worlds::TrueWall& tw = true_map.walls[identity[key]];
            std::snprintf(buf, sizeof buf, " NEW %d%c id %d dir err %+.2f deg off %+.3f m;", id,
                          key.segment ? 'B' : 'A', identity[key],
                          RadToDeg(WrapAngle(l.wall(1) - tw.phi_rad)), l.wall(0) - tw.r_m);
          } else {
            std::snprintf(buf, sizeof buf, " NEW %d%c (no beams);", id, key.segment ? 'B' : 'A');
          }
          what += buf;
        }
      }
      if (wall_init_votes.contains(id)) {
        what += " track{";
        for (const auto& [c, n] : wall_init_votes.at(id)) what += std::to_string(c) + ":" + std::to_string(n) + " ";
        what += "}";
      }
    }
    if (s.lost_ids) what += " LOST";
    if (std::abs(dh) < 0.3 && what.empty()) continue;
    std::printf("  t %7.2f dθ %+6.3f err %+6.2f:%s\n", s.time_s, dh,
                RadToDeg(s.heading_error_after), what.c_str());
  }
  bool print_inits = false;
  for (int i = 2; i < argc; ++i) print_inits |= std::strcmp(argv[i], "--inits") == 0;
  // Wall initialisations: purity of the track and the first estimate's error against the
  // true line most of its points were on.
  int inits_bad = 0, inits_mixed_bad = 0, inits_pure_bad = 0, inits_mixed = 0, inits_n = 0;
  std::set<int> reported;
  for (std::size_t k = 0; k + 1 < scans.size(); ++k) {
    const ScanTruth& sk = scans[k];
    for (int id : sk.new_ids) {
      if (!wall_init_votes.contains(id) || wall_init_votes[id].empty() || reported.contains(id)) {
        continue;
      }
      reported.insert(id);
      const auto& v = wall_init_votes[id];
      int total = 0, top = 0, top_c = -1;
      for (const auto& [c, n] : v) {
        total += n;
        if (n > top) {
          top = n;
          top_c = c;
        }
      }
      for (const LineSnap& l : sk.lines.empty() ? scans[k + 1].lines : scans[k + 1].lines) {
        if (l.id != id) continue;
        const worlds::TrueWall& tw = true_map.walls[top_c];
        // The first estimate relative to the robot (what the initialisation controls): its
        // direction and its distance from the robot, against the true ones.
        const double rel_dir_err = WrapAngle((l.wall(1) - sk.est_after(2)) - (tw.phi_rad - sk.truth(2)));
        const double d_est = WallSignedDistanceTo(l.wall, Vec2{sk.est_after(0), sk.est_after(1)});
        const double d_true = Dot(Perp(UnitVector(tw.phi_rad)), Vec2{sk.truth(0), sk.truth(1)}) - tw.r_m;
        const bool bad = std::abs(rel_dir_err) > DegToRad(5.0) || std::abs(d_est - d_true) > 0.10;
        ++inits_n;
        inits_mixed += top < total;
        inits_bad += bad;
        if (bad) ++(top < total ? inits_mixed_bad : inits_pure_bad);
        if (print_inits) {
          std::string votes_text;
          for (const auto& [c, n] : v) votes_text += std::to_string(c) + ":" + std::to_string(n) + " ";
          std::printf("    t %6.1f wall %d purity %.2f {%s} relative dir err %+6.2f deg, distance "
                      "err %+6.3f m%s\n",
                      sk.time_s, id, static_cast<double>(top) / total, votes_text.c_str(),
                      RadToDeg(rel_dir_err), d_est - d_true, bad ? " BAD" : "");
        }
      }
    }
  }
  // Corner initialisations: the wall they came from (the one that left the map with them),
  // its age and confirmations, and whether the corner is at a true right-angle vertex.
  std::map<int, double> first_seen_s;
  for (const ScanTruth& sk : scans) {
    for (int id : sk.new_ids) first_seen_s.try_emplace(id, sk.time_s);
  }
  int corners_n = 0, corners_ok = 0, corners_unconfirmed = 0, corners_unconfirmed_ok = 0;
  for (const slam::BeamDecision& d : result.decisions) {
    if (d.kind != Kind::kNewCorner || d.feature_id < 0) continue;
    const std::size_t k = static_cast<std::size_t>(d.scan);
    if (k + 1 >= scans.size()) continue;
    // The source: a line of the map before the scan that is gone after it.
    int source = -1;
    std::set<int> after;
    for (const LineSnap& l : scans[k + 1].lines) after.insert(l.id);
    for (const LineSnap& l : scans[k].lines) {
      if (!after.contains(l.id)) source = l.id;
    }
    int confirmations = 0;
    for (const slam::BeamDecision& e : result.decisions) {
      if (e.scan < d.scan && e.feature_id == d.feature_id &&
          (e.kind == Kind::kKnownWall || e.kind == Kind::kCornerA || e.kind == Kind::kCornerB)) {
        ++confirmations;
      }
    }
    int src_cls = -1;
    double purity = 0.0;
    if (source >= 0 && wall_init_votes.contains(source) && !wall_init_votes[source].empty()) {
      int total = 0, top = 0;
      for (const auto& [c, n] : wall_init_votes[source]) {
        total += n;
        if (n > top) {
          top = n;
          src_cls = c;
        }
      }
      purity = static_cast<double>(top) / total;
    }
    const int label = scans[k].labels[static_cast<std::size_t>(d.sensor)];
    const bool ok = label >= 0 && src_cls >= 0 && Adjacent(truth, cls, cls[label], src_cls, true);
    ++corners_n;
    corners_ok += ok;
    if (confirmations < 5) {
      ++corners_unconfirmed;
      corners_unconfirmed_ok += ok;
    }
    if (print_inits) {
      const double age = source >= 0 && first_seen_s.contains(source)
                             ? scans[k].time_s - first_seen_s[source] : -1.0;
      std::printf("    t %6.1f corner %d from %d (age %.1f s, %d beams before, purity %.2f, line %d)"
                  " beam on %d: %s\n",
                  scans[k].time_s, d.feature_id, source, age, confirmations, purity, src_cls,
                  label >= 0 ? cls[label] : -1, ok ? "right vertex" : "WRONG");
    }
  }
  std::printf("  corner inits %d, at a right vertex of the source's line %d; from walls with < 5 "
              "beams %d (right %d)\n",
              corners_n, corners_ok, corners_unconfirmed, corners_unconfirmed_ok);
  std::printf("  wall inits (first appearance) %d, mixed %d; off (relative to the robot) by > 5 deg "
              "or > 10 cm: %d (mixed %d, pure %d)\n",
              inits_n, inits_mixed, inits_bad, inits_mixed_bad, inits_pure_bad);
  std::printf("  heading |error| grown over scans (deg; signed sum in brackets), by what the scan did:\n");
  for (int c = 0; c < kCats; ++c) {
    std::printf("    %-18s %5d scans  %+7.2f  (%+7.2f)\n", cat_names[c], cat_scans[c],
                RadToDeg(budget[c]), RadToDeg(signed_budget[c]));
  }
  if (print_lines) {
    for (const auto& [key, kc] : line_counts) {
      std::printf("    line %d%c identity %d: %d known, %d wrong\n", key.feature_id,
                  key.segment ? 'B' : 'A', identity[key], kc.first, kc.second);
    }
  }
  return 0;
}

}  // namespace
}  // namespace irslam::app

int main(int argc, char** argv) {
  try {
    return irslam::app::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "association_audit: %s\n", e.what());
    return 2;
  }
}
