#include "apps/script_json.h"

#include "core/angle.h"

namespace irslam::app {
namespace {

using nlohmann::ordered_json;
using Kind = engine::ScriptSegment::Kind;

constexpr const char* kSegmentForms = "one of {\"drive_m\": d}, {\"turn_deg\": a}, {\"wait_s\": t}";

}  // namespace

std::string DescribeJson(const ordered_json& v) {
  const std::string n = std::to_string(v.size());
  if (v.is_object()) return "an object of " + n + (v.size() == 1 ? " key" : " keys");
  if (v.is_array()) return "an array of " + n + (v.size() == 1 ? " value" : " values");
  std::string text = v.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  return text;
}

std::string NumberOverflowMessage(const nlohmann::json::exception& e) {
  // what(): "[json.exception.out_of_range.406] number overflow parsing '1e3081'"
  const std::string what = e.what();
  const std::size_t open = what.find('\''), close = what.rfind('\'');
  std::string token = open != std::string::npos && close > open ? what.substr(open + 1, close - open - 1) : "";
  if (token.size() > 40) token = token.substr(0, 37) + "...";
  return "expected a finite number (within ±1.8e308), got " + (token.empty() ? std::string("a larger one") : token);
}

std::vector<engine::ScriptSegment> ScriptFromJson(const ordered_json& list) {
  if (!list.is_array()) {
    throw ScriptValueError{"", "a list of segments, each " + std::string(kSegmentForms), DescribeJson(list)};
  }
  if (list.size() > kMaxScriptSegments) {
    throw ScriptValueError{"", "at most " + std::to_string(kMaxScriptSegments) + " segments",
                           std::to_string(list.size())};
  }
  std::vector<engine::ScriptSegment> script;
  script.reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    const ordered_json& s = list[i];
    const std::string at = "/" + std::to_string(i);
    if (!s.is_object() || s.size() != 1) throw ScriptValueError{at, kSegmentForms, DescribeJson(s)};
    // The one member through the object's own iterator: `*s.items().begin()` would bind to
    // an iteration proxy that dies with the statement (found by fuzz/run_config_fuzz, ASan:
    // stack-use-after-scope).
    const std::string key = s.begin().key();
    const ordered_json& value = s.begin().value();
    engine::ScriptSegment seg;
    Bounds bounds;
    if (key == "drive_m") {
      seg.kind = Kind::kDrive;
      bounds = kScriptDriveBounds;
    } else if (key == "turn_deg") {
      seg.kind = Kind::kTurn;
      bounds = kScriptTurnBounds;
    } else if (key == "wait_s") {
      seg.kind = Kind::kWait;
      bounds = kScriptWaitBounds;
    } else {
      throw ScriptValueError{at, kSegmentForms, "an unknown segment \"" + key.substr(0, 40) + "\""};
    }
    const std::string value_at = at + "/" + key;
    const std::string expected = std::string(bounds.what) + " in " + RangeText(bounds);
    if (!value.is_number()) throw ScriptValueError{value_at, expected, DescribeJson(value)};
    const double v = value.get<double>();
    if (CheckNumber(v, bounds)) throw ScriptValueError{value_at, expected, HumanNumber(v)};
    switch (seg.kind) {
      case Kind::kDrive: seg.distance_m = v; break;
      case Kind::kTurn: seg.angle_rad = DegToRad(v); break;
      case Kind::kWait: seg.duration_s = v; break;
    }
    script.push_back(seg);
  }
  return script;
}

ordered_json ScriptToJson(const std::vector<engine::ScriptSegment>& script) {
  ordered_json j = ordered_json::array();
  for (const engine::ScriptSegment& s : script) {
    switch (s.kind) {
      case Kind::kDrive: j.push_back({{"drive_m", s.distance_m}}); break;
      case Kind::kTurn: j.push_back({{"turn_deg", RadToDeg(s.angle_rad)}}); break;
      case Kind::kWait: j.push_back({{"wait_s", s.duration_s}}); break;
    }
  }
  return j;
}

}  // namespace irslam::app
