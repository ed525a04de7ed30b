#include "slam/rectilinear.h"

#include <cmath>
#include <optional>

namespace irslam::slam {

namespace {

constexpr double kQuarter = 0.5 * kPi;

// d − k·π/2 for the k that puts it in [−π/4, π/4].
double QuarterDeviation(double d) { return d - kQuarter * std::round(d / kQuarter); }

double LogNormal(double x, double variance) {
  return -0.5 * (x * x / variance + std::log(2.0 * kPi * variance));
}

struct FamilyTest {
  int family_id{-1};
  double deviation_rad{0.0};  // δ
  double variance{0.0};       // S
  double log_on{0.0};         // ln L_on
};

}  // namespace

int RectilinearPrior::Apply(EkfSlam& filter) {
  if (!options_.enabled) return 0;
  const double sigma_t = options_.tolerance_rad;
  const double log_free = std::log(1.0 - options_.on_axis_prior) + std::log(2.0 / kPi);
  int applied = 0;
  // Features in id order; the filter's blocks move when a family is founded, so the list of
  // ids is taken first and each block looked up again.
  std::vector<int> ids;
  for (const StateBlock& b : filter.blocks()) {
    if (IsMapFeature(b) && !on_axis_.contains(b.id) && !free_.contains(b.id)) ids.push_back(b.id);
  }
  for (int id : ids) {
    const StateBlock* b = filter.Find(id);
    if (b == nullptr) continue;
    const int angle = EkfSlam::AngleIndex(*b);
    const double phi = filter.mean()(angle);
    const double phi_sigma = std::sqrt(std::max(0.0, filter.CovarianceEntry(angle, angle)));
    std::optional<FamilyTest> best;
    for (int family : families_) {
      const StateBlock* a = filter.Find(family);
      if (a == nullptr) continue;
      const int alpha = a->offset;
      FamilyTest t;
      t.family_id = family;
      t.deviation_rad = QuarterDeviation(WrapAngle(phi - filter.mean()(alpha)));
      t.variance = std::max(0.0, filter.CovarianceEntry(angle, angle) +
                                     filter.CovarianceEntry(alpha, alpha) -
                                     2.0 * filter.CovarianceEntry(angle, alpha));
      t.log_on = std::log(options_.on_axis_prior) +
                 LogNormal(t.deviation_rad, t.variance + sigma_t * sigma_t);
      if (!best || t.log_on > best->log_on) best = t;
    }
    if (!best) {  // no family yet: this wall founds the first
      if (b->kind == StateKind::kWall && phi_sigma <= options_.found_sigma_rad) {
        FoundFamily(filter, id);
      }
      continue;
    }
    const double sigma = std::sqrt(best->variance);
    if (sigma > options_.decide_sigma_rad) continue;  // not yet decidable
    if (sigma <= 1.5 * sigma_t && std::abs(best->deviation_rad) <= 3.0 * sigma_t) {
      on_axis_.insert(id);  // already on the axis (a corner made from an axis wall)
      continue;
    }
    const double log_ratio = best->log_on - log_free;
    if (log_ratio >= options_.decide_log_ratio) {
      const StateBlock* a = filter.Find(best->family_id);
      Eigen::MatrixXd H = Eigen::MatrixXd::Zero(1, filter.state_size());
      H(0, angle) = 1.0;
      H(0, a->offset) = -1.0;
      filter.ApplyLinearUpdate(H, Eigen::VectorXd::Constant(1, -best->deviation_rad),
                               Eigen::MatrixXd::Constant(1, 1, sigma_t * sigma_t));
      on_axis_.insert(id);
      ++applied;
    } else if (log_ratio <= -options_.decide_log_ratio) {
      free_.insert(id);
      if (b->kind == StateKind::kWall && static_cast<int>(families_.size()) < options_.max_families &&
          phi_sigma <= options_.found_sigma_rad) {
        FoundFamily(filter, id);
      }
    }
  }
  return applied;
}

void RectilinearPrior::FoundFamily(EkfSlam& filter, int wall_id) {
  const StateBlock* b = filter.Find(wall_id);
  const int angle = EkfSlam::AngleIndex(*b);
  const double phi = filter.mean()(angle);
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(1, filter.state_size());
  G(0, angle) = 1.0;
  const double alpha = phi - kQuarter * std::round(phi / kQuarter);  // α ∈ [−π/4, π/4]
  families_.push_back(filter.AddFeature(StateKind::kAxis, Eigen::VectorXd::Constant(1, alpha), G,
                                        Eigen::MatrixXd::Zero(1, 1)));
  free_.erase(wall_id);
  on_axis_.insert(wall_id);
  // Walls free of the earlier families may lie on the new one.
  free_.clear();
}

}  // namespace irslam::slam
