// config.json (apps/run_config_io.h): every key written and read back, and strict reading —
// an unknown key with the closest known one, a missing key, a wrong type or value, each named
// with the file, the key and what is valid.
#include "apps/run_config_io.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>

#include "apps/output_guard.h"
#include "core/angle.h"
#include "tests/apps/run_config_text.h"

namespace irslam::app {
namespace {

RunConfigFile Example() {
  RunConfigFile f;
  f.config.seed = 42;
  f.config.duration_s = 33.5;
  f.config.controller.kind = "bounce";
  f.config.controller.speed_m_s = 0.15;
  f.config.controller.vacuum.react_to_held_bumper = false;
  f.config.estimator = EstimatorKind::kEkf;
  f.config.association = AssociationKind::kScenario;
  f.config.odometry_noise = slam::OdometryNoise{0.031, 0.007};
  f.config.odometry_noise->c_u = 0.15;
  f.config.odometry_noise->correlation = 0.5;
  f.config.scenario.max_branches = 3;
  f.config.scenario.gate_one_beam_chi2 = 9.5;
  f.config.wall_init.min_samples = 9;
  f.world = {"worlds/l_room.json", std::string(64, 'a'), "l-room"};
  f.version = "irslam test";
  return f;
}

std::string Edited(const std::function<void(nlohmann::ordered_json&)>& edit) {
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(RunConfigToJson(Example()));
  edit(j);
  return j.dump(2);
}

TEST(RunConfigIoTest, EveryKeyReadsBackToTheSameConfiguration) {
  const std::string text = RunConfigToJson(Example());
  const RunConfigFile back = RunConfigFromJson(text, "c.json");
  EXPECT_EQ(RunConfigToJson(back), text);
  EXPECT_EQ(back.config.seed, 42u);
  EXPECT_EQ(back.config.estimator, EstimatorKind::kEkf);
  EXPECT_EQ(back.config.scenario.max_branches, 3);
  EXPECT_EQ(back.config.wall_init.min_samples, 9);
  EXPECT_FALSE(back.config.controller.vacuum.react_to_held_bumper);
  ASSERT_TRUE(back.config.odometry_noise.has_value());
  EXPECT_EQ(back.config.odometry_noise->b_u, 0.007);
  EXPECT_EQ(back.config.odometry_noise->c_u, 0.15);
  EXPECT_EQ(back.config.odometry_noise->correlation, 0.5);
  EXPECT_EQ(back.world.sha256, std::string(64, 'a'));
  // Units in the keys, every scenario threshold present (SPEC §5.5: all reported).
  for (const char* key : {"\"duration_s\": 33.5", "\"speed_m_s\": 0.15", "\"physics_rate_hz\": 200.0",
                          "\"gate_two_beams_chi2\": 9.21", "\"commit_log_ratio\": 6.9", "\"max_tracks\": 4"}) {
    EXPECT_NE(text.find(key), std::string::npos) << key << "\n" << text;
  }
}

// A scripted controller's segments read back as written. Reading them once bound a reference
// to a temporary (fuzz/run_config_fuzz found it on its first seed: ASan stack-use-after-scope),
// which only the sanitizer suite can see; the values are checked against the hand-written ones.
TEST(RunConfigIoTest, ScriptSegmentsReadBackAsWritten) {
  RunConfigFile f = Example();
  f.config.controller.kind = "script";
  using Kind = engine::ScriptSegment::Kind;
  f.config.controller.script = {{Kind::kDrive, 0.5, 0.0, 0.0},
                                {Kind::kTurn, 0.0, DegToRad(90.0), 0.0},
                                {Kind::kWait, 0.0, 0.0, 1.5}};
  const std::string text = RunConfigToJson(f);
  const RunConfigFile back = RunConfigFromJson(text, "c.json");
  ASSERT_EQ(back.config.controller.script.size(), 3u);
  EXPECT_EQ(back.config.controller.script[0].kind, Kind::kDrive);
  EXPECT_EQ(back.config.controller.script[0].distance_m, 0.5);
  EXPECT_EQ(back.config.controller.script[1].kind, Kind::kTurn);
  EXPECT_NEAR(back.config.controller.script[1].angle_rad, kPi / 2, 1e-15);
  EXPECT_EQ(back.config.controller.script[2].kind, Kind::kWait);
  EXPECT_EQ(back.config.controller.script[2].duration_s, 1.5);
  EXPECT_EQ(RunConfigToJson(back), text);
}

TEST(RunConfigIoTest, UnknownKeyNamesTheClosestKnownOne) {
  const std::string m = ConfigReadMessage(Edited([](auto& j) {
    j["estimator"]["scenario"]["max_branchs"] = 8;
    j["estimator"]["scenario"].erase("max_branches");
  }));
  EXPECT_EQ(m, "c.json: /estimator/scenario/max_branchs: unknown key; did you mean /estimator/scenario/max_branches?");
}

TEST(RunConfigIoTest, WrongValuesNameTheFileTheKeyAndTheValidValues) {
  EXPECT_EQ(ConfigReadMessage(Edited([](auto& j) { j["estimator"]["kind"] = "kalman"; })),
            "c.json: /estimator/kind: expected one of none, ekf, fej, oc, got \"kalman\"");
  EXPECT_EQ(ConfigReadMessage(Edited([](auto& j) { j["duration_s"] = -5; })),
            "c.json: /duration_s: expected simulated seconds in [0.1, 86400], got -5");
  EXPECT_EQ(ConfigReadMessage(Edited([](auto& j) { j["estimator"]["scenario"]["max_branches"] = 2.5; })),
            "c.json: /estimator/scenario/max_branches: expected branches (an integer) in [1, 1000], got 2.5");
  EXPECT_EQ(ConfigReadMessage(Edited([](auto& j) { j["estimator"]["model_spot"] = "yes"; })),
            "c.json: /estimator/model_spot: expected true or false, got \"yes\"");
  EXPECT_EQ(ConfigReadMessage(Edited([](auto& j) { j["seed"] = -1; })),
            "c.json: /seed: expected a non-negative integer below 2^64, got -1");
  EXPECT_EQ(ConfigReadMessage(Edited([](auto& j) { j["controller"]["kind"] = "zigzag"; })),
            "c.json: /controller/kind: expected one of vacuum, wall-follow, bounce, script, got \"zigzag\"");
}

// A key the command line also sets takes exactly the command line's values (the message
// strings of the CLI are checked in cli_test.cc: "--duration: expected simulated seconds in
// [0.1, 86400]"): its ends are accepted, the next doubles outside them are not.
TEST(RunConfigIoTest, KeysTheCommandLineAlsoSetsHaveItsRanges) {
  struct Key {
    const char* setting;
    double lo, hi;
  };
  for (const Key& k : {Key{"duration_s", 0.1, 86400.0}, Key{"physics_rate_hz", 50.0, 2000.0},
                       Key{"wheel_radius_tolerance_rel", 0.0, 0.05},
                       Key{"controller.follow_distance_m", 0.12, 0.6},
                       Key{"controller.vacuum.edge_distance_m", 0.1, 0.6},
                       Key{"controller.speed_m_s", 0.02, 0.3},
                       Key{"estimator.contact_slip_sigma_rel", 0.0, 10.0},
                       Key{"estimator.contact_slip_correlation", 0.0, 1.0},
                       Key{"estimator.wheel_base_scale", 0.9, 1.1}}) {
    auto accepts = [&](double v) {
      RunConfig c;
      char text[128];
      std::snprintf(text, sizeof text, "%s=%.17g", k.setting, v);
      try {
        ApplySetting(c, text);
      } catch (const UsageError&) {
        return false;
      }
      return true;
    };
    EXPECT_TRUE(accepts(k.lo)) << k.setting;
    EXPECT_TRUE(accepts(k.hi)) << k.setting;
    EXPECT_FALSE(accepts(std::nextafter(k.lo, -1e300))) << k.setting;
    EXPECT_FALSE(accepts(std::nextafter(k.hi, 1e300))) << k.setting;
  }
}

TEST(RunConfigIoTest, MissingKeyIsAnErrorNotASilentDefault) {
  EXPECT_EQ(ConfigReadMessage(Edited([](auto& j) { j["estimator"]["scenario"].erase("health_chi2"); })),
            "c.json: missing key /estimator/scenario/health_chi2 (a run's config.json lists every key; "
            "irslam run writes one)");
  EXPECT_NE(ConfigReadMessage("{\"seed\": 1}").find("c.json: /format: expected"), std::string::npos);
  EXPECT_NE(ConfigReadMessage("{not json").find("c.json: not valid JSON"), std::string::npos);
}

TEST(RunConfigIoTest, CalibratedOdometryNoiseMustBeThisBuildsConstants) {
  const std::string m = ConfigReadMessage(Edited([](auto& j) {
    j["estimator"]["odometry_noise"] = {{"source", "calibrated"}, {"a_u", 0.5}, {"b_u", 0.1}, {"correlation", 0.0}};
  }));
  EXPECT_NE(m.find("c.json: /estimator/odometry_noise: expected this build's calibrated values (a_u 0.0212"),
            std::string::npos) << m;
}

TEST(RunConfigIoTest, SetTakesAnyKeyWithTheSameChecks) {
  RunConfig c;
  ApplySetting(c, "estimator.scenario.max_branches=16");
  ApplySetting(c, "estimator.kind=fej");
  ApplySetting(c, "controller.speed_m_s=0.1");
  EXPECT_EQ(c.scenario.max_branches, 16);
  EXPECT_EQ(c.estimator, EstimatorKind::kFej);
  EXPECT_EQ(c.controller.speed_m_s, 0.1);
  auto message = [&](const char* s) {
    try {
      ApplySetting(c, s);
    } catch (const UsageError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message("estimator.scenario.max_branchs=4"),
            "--set estimator.scenario.max_branchs=4: unknown key estimator.scenario.max_branchs; did you mean "
            "estimator.scenario.max_branches? (the keys are config.json's, dotted)");
  EXPECT_EQ(message("controller.speed_m_s=3"),
            "--set controller.speed_m_s=3: expected cruise speed in m/s in [0.02, 0.3], got 3");
  EXPECT_EQ(message("seed"), "--set seed: expected KEY=VALUE, e.g. --set estimator.scenario.max_branches=16");
}

}  // namespace
}  // namespace irslam::app
