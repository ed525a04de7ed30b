// Specifies strict world loading (SPEC §7): every invalid fixture fails with its message,
// every shipped world loads, and WorldToJson round-trips.
#include "worlds/world_loader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/angle.h"
#include "worlds/true_map.h"

namespace irslam::worlds {
namespace {

namespace fs = std::filesystem;

const fs::path kSourceDir = IRSLAM_SOURCE_DIR;
const fs::path kInvalidDir = kSourceDir / "tests/worlds/invalid";

std::string ErrorOf(const std::string& path) {
  try {
    LoadWorld(path);
  } catch (const WorldError& e) {
    return e.what();
  }
  return "";
}

std::string ParseErrorOf(const std::string& text) {
  try {
    ParseWorld(text, "inline.json");
  } catch (const WorldError& e) {
    return e.what();
  }
  return "";
}

std::vector<std::string> InvalidFixtureNames() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(kInvalidDir)) {
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> ExpectedSubstrings(const std::string& name) {
  std::ifstream in(kInvalidDir / (name + ".expect"));
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(line);
  }
  return lines;
}

class InvalidWorldTest : public testing::TestWithParam<std::string> {};

TEST_P(InvalidWorldTest, FailsNamingFilePathAndCause) {
  const std::string path = (kInvalidDir / (GetParam() + ".json")).string();
  const std::vector<std::string> expected = ExpectedSubstrings(GetParam());
  ASSERT_FALSE(expected.empty()) << "no " << GetParam() << ".expect beside the fixture";
  const std::string message = ErrorOf(path);
  ASSERT_FALSE(message.empty()) << path << " loaded without error";
  EXPECT_EQ(message.rfind(path, 0), 0u) << "message does not start with the file name: " << message;
  for (const std::string& substring : expected) {
    EXPECT_NE(message.find(substring), std::string::npos)
        << "expected \"" << substring << "\" in\n  " << message;
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, InvalidWorldTest, testing::ValuesIn(InvalidFixtureNames()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

TEST(WorldLoaderTest, HasAtLeastTwentyInvalidFixtures) {
  EXPECT_GE(InvalidFixtureNames().size(), 20u);
}

TEST(WorldLoaderTest, EveryShippedWorldValidates) {
  int count = 0;
  // worlds/*.json and the imported apartments under worlds/apartments/.
  for (const auto& entry : fs::recursive_directory_iterator(kSourceDir / "worlds")) {
    if (entry.path().extension() != ".json") continue;
    ++count;
    EXPECT_NO_THROW(LoadWorld(entry.path().string())) << entry.path();
  }
  EXPECT_GE(count, 5);
  for (const char* name : {"rectangle", "l_room", "furniture_room", "two_rooms", "wet_patch"}) {
    EXPECT_TRUE(fs::exists(kSourceDir / "worlds" / (std::string(name) + ".json"))) << name;
  }
}

TEST(WorldLoaderTest, ReadsTheSpecExampleIntoTypedStructs) {
  const World world = ParseWorld(R"({
    "name": "l-room",
    "walls": [
      { "points": [[0, 0], [5, 0], [5, 3], [3, 3], [3, 5], [0, 5]], "closed": true, "thickness": 0.1 },
      { "points": [[1.5, 3.0], [1.5, 4.2]] }
    ],
    "obstacles": [
      { "polygon": [[3.6, 0.6], [4.2, 0.6], [4.2, 1.0], [3.6, 1.0]] },
      { "circle": { "center": [1.0, 1.2], "radius": 0.03 } }
    ],
    "floor": { "friction": 0.8,
      "patches": [ { "name": "wet tiles", "polygon": [[0.5, 2], [2, 2], [2, 2.6], [0.5, 2.6]], "friction": 0.1 } ] },
    "start": { "x": 0.6, "y": 0.6, "heading_deg": 90 }
  })",
                                 "spec.json");
  EXPECT_EQ(world.name, "l-room");
  ASSERT_EQ(world.walls.size(), 2u);
  EXPECT_TRUE(world.walls[0].closed);
  EXPECT_FALSE(world.walls[1].closed);
  EXPECT_DOUBLE_EQ(world.walls[1].thickness_m, 0.10);  // the default
  EXPECT_EQ(world.walls[0].points[3], (Vec2{3, 3}));
  ASSERT_EQ(world.obstacles.size(), 2u);
  EXPECT_FALSE(world.obstacles[0].is_circle());
  EXPECT_TRUE(world.obstacles[1].is_circle());
  EXPECT_DOUBLE_EQ(world.obstacles[1].circle_radius_m, 0.03);
  ASSERT_EQ(world.floor.patches.size(), 1u);
  EXPECT_EQ(world.floor.patches[0].name, "wet tiles");
  EXPECT_DOUBLE_EQ(world.floor.patches[0].friction, 0.1);
  EXPECT_DOUBLE_EQ(world.start.theta_rad, kPi / 2);
  EXPECT_EQ(world.source_path, "spec.json");
  // No robot block: every default, and the default sensor pair.
  EXPECT_DOUBLE_EQ(world.robot.radius_m, 0.17);
  ASSERT_EQ(world.robot.sensors.size(), 2u);
  EXPECT_NEAR(world.robot.sensors[0].robot_from_sensor.theta_rad, -kPi / 2, 1e-12);
  EXPECT_NEAR(world.robot.sensors[1].robot_from_sensor.theta_rad, -kPi / 4, 1e-12);
}

TEST(WorldLoaderTest, RobotBlockOverridesEveryNumber) {
  const World world = ParseWorld(R"({
    "name": "custom robot",
    "walls": [ { "points": [[0, 0], [4, 0], [4, 3], [0, 3]], "closed": true } ],
    "start": { "x": 2, "y": 1.5 },
    "robot": { "radius": 0.2, "mass": 4, "wheel_base": 0.3, "wheel_radius": 0.04,
               "encoder_counts_per_rev": 1000, "max_speed": 0.5, "cruise_speed": 0.25,
               "motor_torque_limit": 1.0, "wheel_inertia": 1e-4, "caster_weight_fraction": 0.1,
               "sensor_rate_hz": 10, "encoder_rate_hz": 50,
               "sensors": [ { "x": 0.2, "y": 0, "heading_deg": 0, "min_range": 0.05, "max_range": 1.5,
                              "noise_rel": 0.05, "dropout": 0.01, "fan_rays": 3, "fan_aperture_deg": 2 } ] }
  })",
                                 "robot.json");
  const RobotDef& r = world.robot;
  EXPECT_DOUBLE_EQ(r.radius_m, 0.2);
  EXPECT_DOUBLE_EQ(r.mass_kg, 4);
  EXPECT_DOUBLE_EQ(r.wheel_base_m, 0.3);
  EXPECT_DOUBLE_EQ(r.wheel_radius_m, 0.04);
  EXPECT_DOUBLE_EQ(r.encoder_counts_per_rev, 1000);
  EXPECT_DOUBLE_EQ(r.max_speed_m_s, 0.5);
  EXPECT_DOUBLE_EQ(r.cruise_speed_m_s, 0.25);
  EXPECT_DOUBLE_EQ(r.motor_torque_limit_n_m, 1.0);
  EXPECT_DOUBLE_EQ(r.wheel_inertia_kg_m2, 1e-4);
  EXPECT_DOUBLE_EQ(r.caster_weight_fraction, 0.1);
  EXPECT_DOUBLE_EQ(r.sensor_rate_hz, 10);
  EXPECT_DOUBLE_EQ(r.encoder_rate_hz, 50);
  ASSERT_EQ(r.sensors.size(), 1u);
  const IrSensorDef& s = r.sensors[0];
  EXPECT_DOUBLE_EQ(s.robot_from_sensor.x, 0.2);
  EXPECT_DOUBLE_EQ(s.min_range_m, 0.05);
  EXPECT_DOUBLE_EQ(s.max_range_m, 1.5);
  EXPECT_DOUBLE_EQ(s.noise_rel, 0.05);
  EXPECT_DOUBLE_EQ(s.dropout, 0.01);
  EXPECT_EQ(s.fan_rays, 3);
  EXPECT_NEAR(s.fan_aperture_rad, DegToRad(2), 1e-15);
}

TEST(WorldLoaderTest, EmptySensorListMeansTheDefaultPairOnTheGivenBody) {
  const World world = ParseWorld(R"({
    "name": "big robot", "walls": [ { "points": [[0, 0], [4, 0], [4, 3], [0, 3]], "closed": true } ],
    "start": { "x": 2, "y": 1.5 }, "robot": { "radius": 0.25, "wheel_base": 0.3, "sensors": [] } })",
                                 "big.json");
  ASSERT_EQ(world.robot.sensors.size(), 2u);
  // Right-looking sensor on the rim: (0, −R) in the robot frame.
  EXPECT_NEAR(world.robot.sensors[0].robot_from_sensor.y, -0.25, 1e-12);
  EXPECT_NEAR(Norm(world.robot.sensors[1].robot_from_sensor.translation()), 0.25, 1e-12);
}

TEST(WorldLoaderTest, SuggestsTheClosestKeyForATypo) {
  const std::string message =
      ParseErrorOf(R"({"name": "x", "walls": [], "strat": {"x": 0, "y": 0}})");
  EXPECT_NE(message.find("inline.json: /strat: unknown key \"strat\" (did you mean \"start\"?)"),
            std::string::npos)
      << message;
}

TEST(WorldLoaderTest, GivesNoHintForAKeyFarFromEveryAllowedOne) {
  const std::string message = ParseErrorOf(R"({"name": "x", "walls": [], "colour": "red"})");
  EXPECT_NE(message.find("/colour: unknown key \"colour\""), std::string::npos) << message;
  EXPECT_EQ(message.find("did you mean"), std::string::npos) << message;
}

TEST(WorldLoaderTest, ReportsLineAndColumnOfASyntaxError) {
  // The stray ']' is on line 3, column 15.
  const std::string message = ParseErrorOf("{\n  \"name\": \"x\",\n  \"walls\": [1, ]]\n}");
  EXPECT_EQ(message.rfind("inline.json:3:", 0), 0u) << message;
  EXPECT_NE(message.find("JSON syntax error near /walls/"), std::string::npos) << message;
}

TEST(WorldLoaderTest, AppendsLineAndColumnOfTheOffendingValue) {
  const std::string message = ParseErrorOf(
      "{\n"
      "  \"name\": \"x\",\n"
      "  \"walls\": [ {\n"
      "    \"points\": [[0, 0], [4, 0], [4, 3], [0, 3]], \"closed\": true,\n"
      "    \"thickness\": -1 } ],\n"
      "  \"start\": {\"x\": 1, \"y\": 1}\n"
      "}\n");
  // "-1" starts at column 18 of line 5.
  EXPECT_EQ(message,
            "inline.json: /walls/0/thickness: expected thickness in metres in [0.01, 2], got -1 "
            "(line 5, column 18)");
}

TEST(WorldLoaderTest, ReportsAMissingFileAndADirectory) {
  const std::string message = ErrorOf("/nonexistent/world.json");
  EXPECT_NE(message.find("/nonexistent/world.json: cannot open"), std::string::npos) << message;
  const std::string dir = (kSourceDir / "worlds").string();
  EXPECT_EQ(ErrorOf(dir), dir + ": expected a world file, got a directory");
}

// A world text with `walls` (JSON) in the 4 × 3 m fixture room.
std::string RoomWith(const std::string& extra_walls) {
  return R"({"name": "x", "walls": [ { "points": [[-0.05, -0.05], [4.05, -0.05], [4.05, 3.05],
          [-0.05, 3.05]], "closed": true })" + extra_walls + R"(], "start": {"x": 1, "y": 1}})";
}

// A zig-zag polyline of n points from (0.5, 2) rightwards, 2 mm apart in x and 1 cm in y.
std::string ZigZag(int n) {
  std::string points;
  for (int i = 0; i < n; ++i) {
    points += (i ? ", [" : "[") + std::to_string(0.5 + 0.0002 * i) + ", " +
              std::to_string(2.0 + 0.01 * (i % 2)) + "]";
  }
  return R"(, { "points": [)" + points + "] }";
}

TEST(WorldLoaderTest, RefusesAWallOfTwentyThousandPointsAtOnce) {
  const std::string message = ParseErrorOf(RoomWith(ZigZag(20000)));
  EXPECT_NE(message.find("/walls/1/points: expected a polyline [[x, y], ...] with at most 1000 "
                         "points, got 20000"),
            std::string::npos)
      << message;
}

TEST(WorldLoaderTest, RefusesMoreThanTenThousandPointsInAll) {
  std::string walls;
  for (int k = 0; k < 11; ++k) walls += ZigZag(1000);
  const std::string message = ParseErrorOf(RoomWith(walls));
  // The room's 4 points and 9 zig-zags fit; the 10th (wall 10) makes 10 004.
  EXPECT_NE(message.find("/walls/10/points: expected at most 10000 points in all walls, "
                         "obstacles and patches together"),
            std::string::npos)
      << message;
}

TEST(WorldLoaderTest, AcceptsAUtf8ByteOrderMark) {
  const World world = ParseWorld("\xEF\xBB\xBF" + RoomWith(""), "bom.json");
  EXPECT_EQ(world.name, "x");
  // Messages still find their value after the mark.
  const std::string message = ParseErrorOf("\xEF\xBB\xBF{\"name\": 5}");
  EXPECT_NE(message.find("/name: expected a name string, got 5 (line 1, column"), std::string::npos)
      << message;
}

TEST(WorldLoaderTest, RefusesDeepNestingWithoutRecursingIntoIt) {
  // A few hundred KB of nested arrays once crashed `validate` (unbounded recursion).
  const std::string deep = std::string(200000, '[') + std::string(200000, ']');
  const std::string message = ParseErrorOf("{\"name\": \"x\", \"walls\": " + deep + "}");
  // The root object is level 1: the 32nd '[' (byte 54, column 55) opens level 33.
  EXPECT_EQ(message, "inline.json:1:55: expected at most 32 levels of nested arrays and objects, "
                     "got deeper nesting");
}

TEST(WorldLoaderTest, RefusesTextBeyondSixteenMebibytes) {
  const std::string text = "{\"name\": \"" + std::string(17u << 20, 'a') + "\"}";
  const std::string message = ParseErrorOf(text);
  EXPECT_EQ(message.rfind("inline.json: expected a JSON file of at most 16 MiB, got ", 0), 0u)
      << message.substr(0, 200);
}

TEST(WorldLoaderTest, ReadsNoMoreThanTheLimitFromAnEndlessFile) {
  // /dev/zero never ends: the loader stops after 16 MiB instead of filling the memory.
  const std::string message = ErrorOf("/dev/zero");
  EXPECT_EQ(message.rfind("/dev/zero: expected a JSON file of at most 16 MiB", 0), 0u) << message;
}

TEST(WorldLoaderTest, DescribesALargeValueInAFewCharacters) {
  std::string big = "[";
  for (int i = 0; i < 100000; ++i) big += (i ? ",[" : "[") + std::to_string(i) + "]";
  big += "]";
  const std::string message = ParseErrorOf("{\"name\": " + big + "}");
  EXPECT_NE(message.find("/name: expected a name string, got [[0],[1],[2],"), std::string::npos)
      << message.substr(0, 200);
  EXPECT_LT(message.size(), 120u);
}

void ExpectSameWorld(const World& a, const World& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  ASSERT_EQ(a.walls.size(), b.walls.size());
  for (std::size_t i = 0; i < a.walls.size(); ++i) {
    EXPECT_EQ(a.walls[i].points, b.walls[i].points);
    EXPECT_EQ(a.walls[i].closed, b.walls[i].closed);
    EXPECT_EQ(a.walls[i].thickness_m, b.walls[i].thickness_m);
  }
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].polygon, b.obstacles[i].polygon);
    EXPECT_EQ(a.obstacles[i].circle_center, b.obstacles[i].circle_center);
    EXPECT_EQ(a.obstacles[i].circle_radius_m, b.obstacles[i].circle_radius_m);
  }
  EXPECT_EQ(a.floor.friction, b.floor.friction);
  ASSERT_EQ(a.floor.patches.size(), b.floor.patches.size());
  for (std::size_t i = 0; i < a.floor.patches.size(); ++i) {
    EXPECT_EQ(a.floor.patches[i].name, b.floor.patches[i].name);
    EXPECT_EQ(a.floor.patches[i].polygon, b.floor.patches[i].polygon);
    EXPECT_EQ(a.floor.patches[i].friction, b.floor.patches[i].friction);
  }
  EXPECT_EQ(a.start.x, b.start.x);
  EXPECT_EQ(a.start.y, b.start.y);
  // Degrees at the JSON boundary: radians → degrees → radians may move the last bit.
  EXPECT_NEAR(a.start.theta_rad, b.start.theta_rad, 2e-12);  // written to 1e-10°
  EXPECT_EQ(a.robot.radius_m, b.robot.radius_m);
  EXPECT_EQ(a.robot.wheel_base_m, b.robot.wheel_base_m);
  EXPECT_EQ(a.robot.encoder_counts_per_rev, b.robot.encoder_counts_per_rev);
  EXPECT_EQ(a.robot.mass_kg, b.robot.mass_kg);
  EXPECT_EQ(a.robot.wheel_radius_m, b.robot.wheel_radius_m);
  EXPECT_EQ(a.robot.max_speed_m_s, b.robot.max_speed_m_s);
  EXPECT_EQ(a.robot.cruise_speed_m_s, b.robot.cruise_speed_m_s);
  EXPECT_EQ(a.robot.motor_torque_limit_n_m, b.robot.motor_torque_limit_n_m);
  EXPECT_EQ(a.robot.wheel_inertia_kg_m2, b.robot.wheel_inertia_kg_m2);
  EXPECT_EQ(a.robot.caster_weight_fraction, b.robot.caster_weight_fraction);
  EXPECT_EQ(a.robot.sensor_rate_hz, b.robot.sensor_rate_hz);
  EXPECT_EQ(a.robot.encoder_rate_hz, b.robot.encoder_rate_hz);
  ASSERT_EQ(a.robot.sensors.size(), b.robot.sensors.size());
  for (std::size_t i = 0; i < a.robot.sensors.size(); ++i) {
    EXPECT_EQ(a.robot.sensors[i].robot_from_sensor.x, b.robot.sensors[i].robot_from_sensor.x);
    EXPECT_EQ(a.robot.sensors[i].robot_from_sensor.y, b.robot.sensors[i].robot_from_sensor.y);
    EXPECT_NEAR(a.robot.sensors[i].robot_from_sensor.theta_rad,
                b.robot.sensors[i].robot_from_sensor.theta_rad, 2e-12);
    EXPECT_EQ(a.robot.sensors[i].max_range_m, b.robot.sensors[i].max_range_m);
    EXPECT_EQ(a.robot.sensors[i].fan_rays, b.robot.sensors[i].fan_rays);
    EXPECT_NEAR(a.robot.sensors[i].fan_aperture_rad, b.robot.sensors[i].fan_aperture_rad, 2e-12);
    EXPECT_EQ(a.robot.sensors[i].min_range_m, b.robot.sensors[i].min_range_m);
    EXPECT_EQ(a.robot.sensors[i].noise_rel, b.robot.sensors[i].noise_rel);
    EXPECT_EQ(a.robot.sensors[i].dropout, b.robot.sensors[i].dropout);
  }
}

TEST(WorldLoaderTest, WorldToJsonRoundTripsEveryShippedWorld) {
  for (const char* name : {"rectangle", "l_room", "furniture_room", "two_rooms", "wet_patch"}) {
    SCOPED_TRACE(name);
    const World original =
        LoadWorld((kSourceDir / "worlds" / (std::string(name) + ".json")).string());
    const std::string text = WorldToJson(original);
    const World again = ParseWorld(text, original.source_path);
    ExpectSameWorld(original, again);
    EXPECT_EQ(WorldToJson(again), text);  // a fixed point: stable key order and numbers
  }
}

TEST(WorldLoaderTest, WorldToJsonRoundTripsACustomRobotAndOmitsDefaults) {
  const World custom = ParseWorld(R"({
    "name": "custom robot",
    "walls": [ { "points": [[0, 0], [4, 0], [4, 3], [0, 3]], "closed": true } ],
    "start": { "x": 2, "y": 1.5, "heading_deg": 123.4 },
    "robot": { "radius": 0.2, "mass": 4, "sensor_rate_hz": 10,
               "sensors": [ { "x": 0.2, "y": 0, "heading_deg": 17, "max_range": 1.5,
                              "dropout": 0.01, "fan_rays": 3, "fan_aperture_deg": 2 } ] } })",
                                  "custom.json");
  const std::string text = WorldToJson(custom);
  ExpectSameWorld(custom, ParseWorld(text, "custom.json"));
  EXPECT_NE(text.find("\"mass\": 4"), std::string::npos) << text;
  EXPECT_EQ(text.find("\"wheel_base\""), std::string::npos) << "a default was written:\n" << text;

  const World plain = LoadWorld(std::string(IRSLAM_SOURCE_DIR) + "/worlds/rectangle.json");
  EXPECT_EQ(WorldToJson(plain).find("\"robot\""), std::string::npos)
      << "the default robot is implied, not written";
}

}  // namespace
}  // namespace irslam::worlds
