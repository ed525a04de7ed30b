// A scripted run's segments as JSON: a list of {"drive_m": d}, {"turn_deg": a} and
// {"wait_s": t}, as a script file (`irslam run --script FILE`) and config.json's
// `controller.script` hold it. One reader for both, so that the two refuse the same values
// with the same words.
#pragma once

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "apps/value_checks.h"
#include "engine/controller.h"

namespace irslam::app {

// A script of at most this many segments (a hand-written script has tens).
inline constexpr std::size_t kMaxScriptSegments = 100000;
// |d| ≤ 1 km, |a| ≤ ten turns, a wait of up to one day (SPEC's run duration limit).
inline constexpr Bounds kScriptDriveBounds{-1000.0, 1000.0, "a distance in metres"};
inline constexpr Bounds kScriptTurnBounds{-3600.0, 3600.0, "a turn in degrees"};
inline constexpr Bounds kScriptWaitBounds{0.0, 86400.0, "a wait in seconds"};

// A value that does not fit: where below the list ("/3/drive_m"; empty for the list itself),
// what was expected, and what was there.
struct ScriptValueError {
  std::string at;
  std::string expected;
  std::string got;
};

// A JSON value for a message: short values as written, long ones cut, containers by their
// size (never a dump of all of a large or deep value). For config.json's messages too.
std::string DescribeJson(const nlohmann::ordered_json& v);

// "expected a finite number (within ±1.8e308), got 1e3081" for nlohmann's out_of_range.406,
// which it throws for a number that overflows a double while parsing.
std::string NumberOverflowMessage(const nlohmann::json::exception& e);

// Throws ScriptValueError. An empty list is a script of no segments (config.json of a run
// with another controller holds one).
std::vector<engine::ScriptSegment> ScriptFromJson(const nlohmann::ordered_json& list);
nlohmann::ordered_json ScriptToJson(const std::vector<engine::ScriptSegment>& script);

}  // namespace irslam::app
