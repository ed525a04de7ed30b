#include "slam/scenario/branch.h"

#include <numeric>

namespace irslam::slam::scenario {

double ScenarioBranch::health_nis() const {
  return std::accumulate(nis_window.begin(), nis_window.end(), 0.0);
}

}  // namespace irslam::slam::scenario
