// Hostile config.json text (issue 13; fuzz/run_config_fuzz.cc): what crashed or passed
// silently before is refused with the file, the place and what is expected. Found by hand
// and by the fuzzer: 300 000 nested arrays as a value, or nested objects under an unknown key,
// overflowed the stack (irslam run --config: exit 139); a key given twice took its last value
// without a word; a wrong value was dumped whole into the message; a non-string "version"
// escaped as a JSON library exception.
#include <gtest/gtest.h>

#include <string>

#include "apps/output_guard.h"
#include "apps/run_config_io.h"
#include "tests/apps/run_config_text.h"

namespace irslam::app {
namespace {

std::string Valid() {
  RunConfigFile f;
  f.world = {"worlds/rectangle.json", std::string(64, 'b'), "rectangle"};
  f.version = "irslam test";
  return RunConfigToJson(f);
}

// `text` with the first occurrence of `from` replaced by `to`.
std::string Replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(RunConfigHostileTest, TheValidTextReads) { EXPECT_EQ(ConfigReadMessage(Valid()), "(no error)"); }

TEST(RunConfigHostileTest, DeepNestingIsRefusedNotAStackOverflow) {
  const std::size_t n = 300000;
  const std::string arrays = std::string(n, '[') + std::string(n, ']');
  EXPECT_EQ(ConfigReadMessage(Replaced(Valid(), "\"seed\": 1", "\"seed\": " + arrays)),
            "c.json: expected at most 16 levels of nesting (config.json has 4)");
  std::string objects;
  for (std::size_t k = 0; k < 100000; ++k) objects += "{\"a\":";
  objects += "1" + std::string(100000, '}');
  EXPECT_EQ(ConfigReadMessage(Replaced(Valid(), "\"seed\": 1", "\"seed\": 1, \"zz\": " + objects)),
            "c.json: expected at most 16 levels of nesting (config.json has 4)");
  // At the limit it is the schema that refuses it, not the parser.
  const std::string sixteen = std::string(14, '[') + std::string(14, ']');
  EXPECT_EQ(ConfigReadMessage(Replaced(Valid(), "\"max_branches\": 8", "\"max_branches\": " + sixteen)),
            "c.json: /estimator/scenario/max_branches: expected branches (an integer) in [1, 1000], "
            "got an array of 1 value");
}

TEST(RunConfigHostileTest, AKeyGivenTwiceIsRefusedNotTheLastOneTaken) {
  EXPECT_EQ(ConfigReadMessage(Replaced(Valid(), "\"seed\": 1", "\"seed\": 1, \"seed\": 2")),
            "c.json: /seed: expected each key once, got it again");
  EXPECT_EQ(ConfigReadMessage(Replaced(Valid(), "\"kind\": \"none\"", "\"kind\": \"none\", \"kind\": \"fej\"")),
            "c.json: /estimator/kind: expected each key once, got it again");
  EXPECT_EQ(ConfigReadMessage(Replaced(Valid(), "\"script\": []", "\"script\": [{\"wait_s\": 1}, {\"wait_s\": 1, \"wait_s\": 2}]")),
            "c.json: /controller/script/1/wait_s: expected each key once, got it again");
}

TEST(RunConfigHostileTest, LargeValuesAreDescribedNotDumped) {
  std::string big = "[0";
  for (int k = 1; k < 100000; ++k) big += ",0";
  big += "]";
  EXPECT_EQ(ConfigReadMessage(Replaced(Valid(), "\"seed\": 1", "\"seed\": " + big)),
            "c.json: /seed: expected a non-negative integer below 2^64, got an array of 100000 values");
  const std::string m = ConfigReadMessage(Replaced(Valid(), "\"kind\": \"none\"", "\"kind\": \"" + std::string(5000, 'x') + "\""));
  EXPECT_LT(m.size(), 200u) << m;
  EXPECT_NE(m.find("c.json: /estimator/kind: expected one of none, ekf, fej, oc, got \"xxx"), std::string::npos) << m;
}

TEST(RunConfigHostileTest, WrongTypesOfTheFreeTextKeysAreUsageErrors) {
  EXPECT_EQ(ConfigReadMessage(Replaced(Valid(), "\"version\": \"irslam test\"", "\"version\": 5")),
            "c.json: /version: expected a string (the irslam that wrote it), got 5");
  EXPECT_EQ(ConfigReadMessage(Replaced(Valid(), "\"name\": \"rectangle\"", "\"name\": [1]")),
            "c.json: /world/name: expected a string, got an array of 1 value");
}

TEST(RunConfigHostileTest, OversizedTextIsRefusedBeforeParsing) {
  const std::string huge = Valid() + std::string(9u << 20, ' ');
  EXPECT_EQ(ConfigReadMessage(huge).rfind("c.json: expected a config.json of at most 8 MiB", 0), 0u) << ConfigReadMessage(huge);
}

// A number beyond a double's range stops nlohmann's parser with out_of_range.406, not a
// parse error: found by fuzz/run_config_fuzz ("seed": 1e3081 escaped as an exception).
TEST(RunConfigHostileTest, ANumberBeyondADoubleIsRefusedWithItsPlace) {
  EXPECT_EQ(ConfigReadMessage(Replaced(Valid(), "\"seed\": 1", "\"seed\": 1e3081")),
            "c.json: /seed: expected a finite number (within ±1.8e308), got 1e3081");
  EXPECT_EQ(ConfigReadMessage(Replaced(Valid(), "\"script\": []", "\"script\": [{\"wait_s\": 1}, {\"drive_m\": -2e400}]")),
            "c.json: /controller/script/1/drive_m: expected a finite number (within ±1.8e308), got -2e400");
  EXPECT_EQ(ConfigReadMessage(Replaced(Valid(), "\"script\": []", "\"script\": [5, 1e999]")),
            "c.json: /controller/script/1: expected a finite number (within ±1.8e308), got 1e999");
}

// controller.script is read by the reader of script files (apps/script_json.h): the same
// ranges, the place of the segment below the key.
TEST(RunConfigHostileTest, ScriptSegmentsAreRangeCheckedAsInAScriptFile) {
  auto with_script = [](const std::string& script) {
    return ConfigReadMessage(Replaced(Valid(), "\"script\": []", "\"script\": " + script));
  };
  EXPECT_EQ(with_script("[{\"drive_m\": 1}, {\"turn_deg\": 90}, {\"wait_s\": 2}]"), "(no error)");
  EXPECT_EQ(with_script("[{\"drive_m\": 1e9}]"),
            "c.json: /controller/script/0/drive_m: expected a distance in metres in [-1000, 1000], got 1e+09");
  EXPECT_EQ(with_script("[{\"drive_m\": 1}, {\"wait_s\": -1}]"),
            "c.json: /controller/script/1/wait_s: expected a wait in seconds in [0, 86400], got -1");
  EXPECT_EQ(with_script("[{\"turn_deg\": \"left\"}]"),
            "c.json: /controller/script/0/turn_deg: expected a turn in degrees in [-3600, 3600], got \"left\"");
  EXPECT_EQ(with_script("[{\"fly_m\": 1}]"),
            "c.json: /controller/script/0: expected one of {\"drive_m\": d}, {\"turn_deg\": a}, "
            "{\"wait_s\": t}, got an unknown segment \"fly_m\"");
  EXPECT_EQ(with_script("{\"drive_m\": 1}"),
            "c.json: /controller/script: expected a list of segments, each one of {\"drive_m\": d}, "
            "{\"turn_deg\": a}, {\"wait_s\": t}, got an object of 1 key");
  std::string many = "[{\"wait_s\": 0}";
  for (int k = 1; k <= 100000; ++k) many += ",{\"wait_s\": 0}";
  EXPECT_EQ(with_script(many + "]"), "c.json: /controller/script: expected at most 100000 segments, got 100001");
}

TEST(RunConfigHostileTest, ScriptSetOnTheCommandLineIsRangeChecked) {
  RunConfig config;
  try {
    ApplySetting(config, R"(controller.script=[{"drive_m": 1}, {"drive_m": -2000}])");
    ADD_FAILURE() << "a 2 km drive was accepted";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), R"(--set controller.script=[{"drive_m": 1}, {"drive_m": -2000}]: at /1/drive_m: )"
                           "expected a distance in metres in [-1000, 1000], got -2000");
  }
  ApplySetting(config, R"(controller.script=[{"turn_deg": 90}])");
  ASSERT_EQ(config.controller.script.size(), 1u);
  EXPECT_NEAR(config.controller.script[0].angle_rad, 1.5707963267948966, 1e-15);
}

}  // namespace
}  // namespace irslam::app
