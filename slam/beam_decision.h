// What an association estimator took one beam to be, as finally decided: for reports and
// for scoring association against the simulator's ground-truth labels.
#pragma once

#include <cstdint>

namespace irslam::slam {

struct BeamDecision {
  enum class Kind {
    kKnownWall,  // a mapped stand-alone wall (feature_id)
    kCornerA,    // segment A of a mapped corner (feature_id)
    kCornerB,    // segment B of a mapped corner
    kNewWall,    // a point of a wall being initialised (feature_id: the wall, −1 still pending)
    kNewCorner,  // initialised a corner from a known wall (feature_id: the corner)
    kClutter,    // explained by nothing in the map (its track never became a wall)
    kDropped,    // stayed ambiguous too long: not used
  };
  std::int64_t scan{0};  // index of the scan since the start
  int sensor{0};
  Kind kind{Kind::kClutter};
  int feature_id{-1};  // kNewWall before resolution: the branch's track id
};

}  // namespace irslam::slam
