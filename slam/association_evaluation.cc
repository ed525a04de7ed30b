#include "slam/association_evaluation.h"

#include <cmath>
#include <numeric>
#include <optional>

#include "core/angle.h"
#include "core/vec2.h"

namespace irslam::slam {
namespace {

using Kind = BeamDecision::Kind;

// The infinite line {p : n(φ)·p = r} a committed beam's feature has in a map.
struct Line {
  double r_m, phi_rad;
};

std::optional<Line> FinalLine(const BeamDecision& d, const std::vector<MapFeature>& map) {
  for (const MapFeature& f : map) {
    if (f.id != d.feature_id) continue;
    if (f.type == MapFeature::Type::kWall) return Line{f.params[0], f.params[1]};
    const Vec2 c{f.params[0], f.params[1]};
    const double phi = d.kind == Kind::kCornerB ? f.params[2] + 0.5 * kPi : f.params[2];
    return Line{Dot(Perp(UnitVector(phi)), c), phi};
  }
  return std::nullopt;
}

// Same line as the true wall, orientation-free, within the feature matching gates (offset
// measured at the true wall's midpoint).
bool SameLine(const Line& line, const TrueMapRef::Wall& wall, const MapMatchOptions& gates) {
  const double angle = std::abs(WrapAngle(2.0 * (line.phi_rad - wall.phi_rad))) / 2.0;
  const Vec2 mid = 0.5 * (wall.a + wall.b);
  const double offset = std::abs(Dot(Perp(UnitVector(line.phi_rad)), mid) - line.r_m);
  return angle <= gates.max_wall_angle_rad && offset <= gates.max_wall_offset_m;
}

// The key with the most votes; ties to the lowest key.
int Majority(const std::map<int, int>& votes) {
  int best = -1, best_n = 0;
  for (const auto& [c, n] : votes) {
    if (n > best_n) {
      best = c;
      best_n = n;
    }
  }
  return best;
}

}  // namespace

bool IsKnownDecision(BeamDecision::Kind kind) {
  return kind == Kind::kKnownWall || kind == Kind::kCornerA || kind == Kind::kCornerB;
}

MapLineKey LineKeyOf(const BeamDecision& d) {
  return {d.feature_id, d.kind == Kind::kCornerB ? 1 : 0};
}

int LabelOf(const BeamDecision& d, const ScanLabels& labels) {
  if (d.scan < 0 || d.scan >= static_cast<std::int64_t>(labels.size())) return kLabelInvalid;
  const std::vector<int>& scan = labels[static_cast<std::size_t>(d.scan)];
  if (d.sensor < 0 || d.sensor >= static_cast<int>(scan.size())) return kLabelInvalid;
  return scan[static_cast<std::size_t>(d.sensor)];
}

std::vector<int> TrueLineClasses(const TrueMapRef& truth) {
  const int n = static_cast<int>(truth.walls.size());
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const TrueMapRef::Wall& a = truth.walls[i];
      const TrueMapRef::Wall& b = truth.walls[j];
      if (std::abs(WrapAngle(a.phi_rad - b.phi_rad)) > DegToRad(2.0)) continue;
      if (std::abs(a.r_m - b.r_m) > 0.03) continue;
      const int ra = find(i), rb = find(j);
      parent[std::max(ra, rb)] = std::min(ra, rb);  // the root stays the lowest index
    }
  }
  std::vector<int> class_of(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) class_of[i] = find(i);
  return class_of;
}

bool ClassesAdjacent(const TrueMapRef& truth, const std::vector<int>& class_of, int a, int b,
                     bool right_angle_only) {
  const int n = static_cast<int>(class_of.size());
  for (const TrueMapRef::Corner& c : truth.corners) {
    if (right_angle_only && !c.right_angle) continue;
    if (c.wall_in < 0 || c.wall_in >= n || c.wall_out < 0 || c.wall_out >= n) continue;
    const int x = class_of[c.wall_in], y = class_of[c.wall_out];
    if ((x == a && y == b) || (x == b && y == a)) return true;
  }
  return false;
}

int AssociationIdentity::IdentityOf(const MapLineKey& key) const {
  const auto it = identity.find(key);
  return it == identity.end() ? -1 : it->second;
}

bool AssociationIdentity::Right(const MapLineKey& key, int label) const {
  if (label < 0 || label >= static_cast<int>(class_of.size())) return false;
  const int id = IdentityOf(key);
  return id >= 0 && class_of[static_cast<std::size_t>(label)] == id;
}

AssociationIdentity ComputeAssociationIdentity(const std::vector<BeamDecision>& decisions,
                                               const ScanLabels& labels, const TrueMapRef& truth) {
  AssociationIdentity out;
  out.class_of = TrueLineClasses(truth);
  const int walls = static_cast<int>(out.class_of.size());
  std::map<MapLineKey, std::map<int, int>> votes;
  for (const BeamDecision& d : decisions) {
    const int label = LabelOf(d, labels);
    if (label < 0 || label >= walls || d.feature_id < 0) continue;
    const int c = out.class_of[static_cast<std::size_t>(label)];
    if (IsKnownDecision(d.kind)) {
      ++votes[LineKeyOf(d)][c];
    } else if (d.kind == Kind::kNewWall) {
      ++out.init_votes[d.feature_id][c];
    }
  }
  // A wall's initialising beams vote for the wall (a wall absorbed into a corner has its
  // committed beams reported on the corner's segment; its initialising beams keep the wall's
  // id, so they vote where the wall id still has committed beams of its own).
  for (const auto& [key, v] : votes) {
    std::map<int, int> all = v;
    if (key.segment == 0) {
      if (const auto it = out.init_votes.find(key.feature_id); it != out.init_votes.end()) {
        for (const auto& [c, n] : it->second) all[c] += n;
      }
    }
    out.identity[key] = Majority(all);
  }
  return out;
}

AssociationScore ScoreAssociation(const std::vector<BeamDecision>& decisions,
                                  const ScanLabels& labels, const TrueMapRef& truth,
                                  const std::vector<MapFeature>* final_map,
                                  const MapMatchOptions& gates) {
  const AssociationIdentity id = ComputeAssociationIdentity(decisions, labels, truth);
  const int walls = static_cast<int>(truth.walls.size());
  AssociationScore s;
  if (final_map) s.feature_off_final_map = 0;
  std::map<MapLineKey, std::pair<int, int>> per_line;  // committed, wrong
  for (const BeamDecision& d : decisions) {
    const int label = LabelOf(d, labels);
    if (label == kLabelInvalid || label < kLabelClutter || label >= walls) continue;
    ++s.beams;
    const bool on_wall = label >= 0;
    switch (d.kind) {
      case Kind::kDropped: ++s.dropped; break;
      case Kind::kClutter: ++(on_wall ? s.wall_as_clutter : s.clutter_as_clutter); break;
      case Kind::kNewWall:
      case Kind::kNewCorner:
        ++s.new_feature;
        if (!on_wall) ++s.new_feature_on_clutter;
        break;
      case Kind::kKnownWall:
      case Kind::kCornerA:
      case Kind::kCornerB: {
        const MapLineKey key = LineKeyOf(d);
        std::pair<int, int>& line = per_line[key];
        ++line.first;
        if (!on_wall) {
          ++s.clutter_as_feature;
          ++line.second;
          break;
        }
        const TrueMapRef::Wall& wall = truth.walls[static_cast<std::size_t>(label)];
        if (final_map) {
          const std::optional<Line> fl = FinalLine(d, *final_map);
          if (!fl || !SameLine(*fl, wall, gates)) ++s.feature_off_final_map;
        }
        if (id.Right(key, label)) {
          ++s.feature_correct;
          break;
        }
        ++s.feature_wrong;
        ++line.second;
        const int line_class = id.IdentityOf(key);  // ≥ 0: the beam itself voted for the line
        const int beam_class = id.class_of[static_cast<std::size_t>(label)];
        const double dphi = std::abs(
            WrapAngle(wall.phi_rad - truth.walls[static_cast<std::size_t>(line_class)].phi_rad));
        if (ClassesAdjacent(truth, id.class_of, beam_class, line_class)) {
          ++s.feature_wrong_adjacent;
        } else if (dphi < DegToRad(10.0) || dphi > kPi - DegToRad(10.0)) {
          ++s.feature_wrong_parallel;
        } else {
          ++s.feature_wrong_other;
        }
        break;
      }
    }
  }
  for (const auto& [key, counts] : per_line) {
    ++s.lines;
    if (counts.second > 0.2 * counts.first) ++s.lines_impure;
  }
  for (const auto& [wall, votes] : id.init_votes) {
    ++s.wall_inits;
    if (votes.size() > 1) ++s.wall_inits_mixed;
  }
  return s;
}

}  // namespace irslam::slam
