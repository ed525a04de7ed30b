// What the estimator knows about the robot: wheel geometry, encoder resolution, IR sensor
// mounts and noise, and the odometric noise model (the estimator's belief, not the truth).
#pragma once

#include <cmath>
#include <vector>

#include "core/angle.h"
#include "core/pose2.h"

namespace irslam::slam {

// One IR range finder as the estimator models it.
//   z = d + w,  w ~ N(0, (noise_rel · d)²),  valid for min_range_m ≤ z ≤ max_range_m.
struct SensorModel {
  Pose2 robot_from_sensor{};  // mount position s_i and beam heading ψ_i in the robot frame
  double min_range_m{0.10};   // below this the real sensor's output is ambiguous
  double max_range_m{0.80};   // no return beyond this
  double noise_rel{0.10};     // σ = noise_rel · distance
  // The spot (SPEC §4): the reading is the nearest hit of `fan_rays` rays spread evenly over
  // `fan_aperture_rad` around the beam heading. On a line hit at incidence α the nearest ray
  // is the one closest to the normal, so a wide spot reads short: by 1 − cos α / cos(α − a/2)
  // ≈ 3 % at 45° for the default 4°, a third of σ and the same sign every time. 1 ray: a
  // single ray along ψ (the synthetic tests' sensor).
  int fan_rays{1};
  double fan_aperture_rad{0.0};

  // Heading offset of ray k (0 … fan_rays − 1) from ψ.
  double RayOffsetRad(int k) const {
    return fan_rays > 1 ? fan_aperture_rad * (static_cast<double>(k) / (fan_rays - 1) - 0.5) : 0.0;
  }
};

// The SPEC §4 default mounts on the rim (radius 0.17 m), right side, for right-hand wall
// following: ψ = −90° at (0, −0.17) and ψ = −45° at 0.17·(cos −45°, sin −45°).
inline std::vector<SensorModel> DefaultIrSensors() {
  const double rim_m = 0.17;
  const double front_rad = DegToRad(-45.0);
  return {
      SensorModel{Pose2{0.0, -rim_m, DegToRad(-90.0)}},
      SensorModel{Pose2{rim_m * std::cos(front_rad), rim_m * std::sin(front_rad), front_rad}},
  };
}

// Differential drive: wheel travel Θ = 2π r u / C per wheel for u encoder counts.
struct RobotModel {
  double wheel_radius_m{0.036};  // r
  double wheel_base_m{0.235};    // b, distance between the wheel contact points
  double counts_per_rev{508.8};  // C, encoder counts per wheel revolution
  std::vector<SensorModel> sensors;  // empty by default: fill from the robot definition or
                                     // DefaultIrSensors()

  // Metres of wheel travel per encoder count, 2π r / C (≈ 0.444 mm by default).
  double metres_per_count() const { return 2.0 * kPi * wheel_radius_m / counts_per_rev; }
};

// Odometric noise: each wheel's count u of one interval carries independent Gaussian error
//   σ_u = a_u · |u| + b_u   [counts],   Q = diag(σ_uL², σ_uR²)   (SPEC §5.1).
// Library defaults for estimators built by hand (the slam tests' synthetic robot). Runs of
// the irslam program use the calibrated constants of apps/run_loop.h
// (kCalibratedOdometryNoise, re-derived by `irslam calibrate-odometry`). These came from one 600 s Box2D wall-following run in worlds/rectangle.json (seed 1, 100 Hz
// encoder intervals, ≈ 4.3 counts per interval): summed over windows, the count error is a
// non-accumulating quantisation part (σ ≈ 0.4 counts at any window length) plus a slow drift
// (≈ −0.04 % of the counts, 0.36 counts per 1000 intervals between the wheels ⇒ 0.04 rad of
// heading in 600 s). White noise with a_u = 0.01, b_u = 0.02 counts gives a heading σ of
// ≈ 0.04 rad after 600 s of such driving, the drift the run showed.
struct OdometryNoise {
  double a_u{0.01};  // relative part, dimensionless
  double b_u{0.02};  // absolute part, counts per interval
  // Per-turn part: σ_u += c_u·t with t = |u_R − u_L|/2 the interval's turning counts (a pivot
  // in place turns with t = |u|). Wheels scrub sideways while the robot turns, so turning
  // costs more than the same travel straight; 0: none.
  double c_u{0.0};
  // Each wheel's radius error ε (true radius r·(1 + ε)) as a state of the filter, constant,
  // with this prior σ; 0: not estimated (the radii are taken as nominal). Then σ_u is
  // meant to describe the white part of the count error only.
  double wheel_scale_sigma_rel{0.0};
  // Correlation of the two wheels' count errors within an interval, each error signed along
  // its wheel's direction of rotation: Q's off-diagonal is ρ σ_uL σ_uR sgn(u_L u_R).
  // Common-mode error (both wheels slip alike) moves the robot along its path and turns it
  // little when driving; in a pivot (u_L = −u_R) the same slip turns it the most.
  double correlation{0.0};
  // While the bumper is pressed: σ_s of one unknown scale error per wheel common to the
  // contact episode (slam/contact_slip.h); 0: contact is not modelled.
  double contact_slip_sigma_rel{0.0};
  // … and ρ in [0, 1], the correlation of the two wheels' episode scale errors (common mode:
  // pinned head-on or wedged while pivoting, both wheels slip fully and together); 0: the
  // wheels slip independently.
  double contact_slip_correlation{0.0};
  // The impact of a contact (an extension, docs/estimator_extensions.md): as the bumper
  // closes, the body is stopped and turned by the obstacle while the wheels are still
  // counting, an error of the pose that no count scale describes (measured from the truth:
  // 0.47° of heading and 3 mm along the path per bump, r.m.s., slam/contact_slip.h). The
  // first interval of a contact episode adds count noise of these σ to the pose's
  // heading (the wheels' difference) and travel (their sum); 0: none.
  double contact_impact_heading_sigma_rad{0.0};
  double contact_impact_along_sigma_m{0.0};
  // The counts are floors of each wheel's angle (engine/wheel.h), so the true wheel angles
  // lead the counted ones by e ∈ [0, 1)² counts: a bounded error of the pose now, not a random
  // walk (it telescopes over intervals). true: the reported pose covariance adds its second
  // moment (CountQuantisationCovariance, motion_model.h); false: left out (the start pose is
  // known, so the covariance starts at zero while the pose already lags by up to a count).
  bool count_quantisation{false};
};

}  // namespace irslam::slam
