#include "apps/run_config_io.h"

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>
#include <set>

#include "apps/cli_hints.h"
#include "apps/file_hash.h"
#include "apps/output_guard.h"
#include "apps/script_json.h"
#include "apps/value_checks.h"
#include "apps/version.h"
#include "core/angle.h"
#include "core/bounded_read.h"

namespace irslam::app {
namespace {

using nlohmann::ordered_json;
constexpr const char* kFormat = "irslam-run-config 1";

// A value that does not fit its key: the text after "expected"; for a value inside the key's
// (a segment of controller.script), where below the key it is and what is there.
struct BadValue {
  std::string expected;
  std::string at{};
  std::string got{};
};

// One key of the configuration: how to write it and how to read it back.
struct Field {
  std::string key;  // dotted path, e.g. "estimator.scenario.max_branches"
  std::function<ordered_json(const RunConfig&)> get;
  std::function<void(RunConfig&, const ordered_json&)> set;  // throws BadValue
};

template <typename Ref>
Field Number(std::string key, Ref ref, double lo, double hi, std::string what, bool lo_open = false) {
  return {std::move(key),
          [ref](const RunConfig& c) { return ordered_json(ref(const_cast<RunConfig&>(c))); },
          [ref, lo, hi, what, lo_open](RunConfig& c, const ordered_json& v) {
            const std::string range = RangeText({lo, hi, "", lo_open});
            if (!v.is_number() || !std::isfinite(v.get<double>()) || v.get<double>() > hi ||
                (lo_open ? v.get<double>() <= lo : v.get<double>() < lo)) {
              throw BadValue{what + " in " + range};
            }
            ref(c) = v.get<double>();
          }};
}

// A number whose range the command line shares (apps/value_checks.h): one range, one message.
template <typename Ref>
Field Number(std::string key, Ref ref, const Bounds& b) {
  return Number(std::move(key), ref, b.lo, b.hi, b.what, b.lo_open);
}

template <typename Ref>
Field Integer(std::string key, Ref ref, std::int64_t lo, std::int64_t hi, std::string what) {
  return {std::move(key),
          [ref](const RunConfig& c) { return ordered_json(ref(const_cast<RunConfig&>(c))); },
          [ref, lo, hi, what](RunConfig& c, const ordered_json& v) {
            if (!v.is_number_integer() || v.get<std::int64_t>() < lo || v.get<std::int64_t>() > hi) {
              throw BadValue{what + " (an integer) in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]"};
            }
            ref(c) = static_cast<std::remove_reference_t<decltype(ref(c))>>(v.get<std::int64_t>());
          }};
}

template <typename Ref>
Field Flag(std::string key, Ref ref) {
  return {std::move(key),
          [ref](const RunConfig& c) { return ordered_json(ref(const_cast<RunConfig&>(c))); },
          [ref](RunConfig& c, const ordered_json& v) {
            if (!v.is_boolean()) throw BadValue{"true or false"};
            ref(c) = v.get<bool>();
          }};
}

// A name from a fixed list, stored typed: `name` and `parse` convert.
template <typename Get, typename Set>
Field Choice(std::string key, std::vector<std::string> names, Get get, Set set) {
  return {std::move(key), [get](const RunConfig& c) { return ordered_json(std::string(get(c))); },
          [names, set](RunConfig& c, const ordered_json& v) {
            std::string list;
            for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
            if (!v.is_string()) throw BadValue{"one of " + list};
            for (const std::string& n : names) {
              if (v.get<std::string>() == n) return set(c, n);
            }
            throw BadValue{"one of " + list};
          }};
}

// The calibrated noise a configuration without given noise uses (apps/run_loop.h).
slam::OdometryNoise CalibratedNoise(const RunConfig& c) {
  return c.estimate_wheels ? kCalibratedWhiteOdometryNoise : kCalibratedOdometryNoise;
}

const std::vector<Field>& Schema() {
  using Scenario = slam::scenario::ScenarioOptions;
  static const std::vector<Field> fields = [] {
    std::vector<Field> f;
    f.push_back({"seed", [](const RunConfig& c) { return ordered_json(c.seed); },
                 [](RunConfig& c, const ordered_json& v) {
                   if (!v.is_number_unsigned()) throw BadValue{"a non-negative integer below 2^64"};
                   c.seed = v.get<std::uint64_t>();
                 }});
    f.push_back(Number("duration_s", [](RunConfig& c) -> double& { return c.duration_s; }, kDurationBounds));
    f.push_back(Number("physics_rate_hz", [](RunConfig& c) -> double& { return c.physics_rate_hz; },
                       kPhysicsRateBounds));
    f.push_back(Number("wheel_radius_tolerance_rel",
                       [](RunConfig& c) -> double& { return c.wheel_radius_tolerance_rel; },
                       kWheelToleranceBounds));
    f.push_back(Choice("controller.kind", {"vacuum", "wall-follow", "bounce", "script"},
                       [](const RunConfig& c) { return c.controller.kind; },
                       [](RunConfig& c, const std::string& n) { c.controller.kind = n; }));
    f.push_back(Number("controller.follow_distance_m",
                       [](RunConfig& c) -> double& { return c.controller.follow_distance_m; },
                       kFollowDistanceBounds));
    f.push_back(Number("controller.vacuum.edge_distance_m",
                       [](RunConfig& c) -> double& { return c.controller.vacuum.edge_distance_m; },
                       kEdgeDistanceBounds));
    f.push_back(Flag("controller.vacuum.react_to_held_bumper",
                     [](RunConfig& c) -> bool& { return c.controller.vacuum.react_to_held_bumper; }));
    f.push_back(Number("controller.speed_m_s", [](RunConfig& c) -> double& { return c.controller.speed_m_s; },
                       kSpeedBounds));
    f.push_back({"controller.script", [](const RunConfig& c) { return ScriptToJson(c.controller.script); },
                 [](RunConfig& c, const ordered_json& v) {
                   try {
                     c.controller.script = ScriptFromJson(v);
                   } catch (const ScriptValueError& e) {
                     throw BadValue{e.expected, e.at, e.got};
                   }
                 }});
    f.push_back(Choice("estimator.kind", {"none", "ekf", "fej", "oc"},
                       [](const RunConfig& c) { return Name(c.estimator); },
                       [](RunConfig& c, const std::string& n) { c.estimator = ParseEstimatorKind(n); }));
    f.push_back(Choice("estimator.association", {"oracle", "scenario"},
                       [](const RunConfig& c) { return Name(c.association); },
                       [](RunConfig& c, const std::string& n) { c.association = ParseAssociationKind(n); }));
    f.push_back(Flag("estimator.model_spot", [](RunConfig& c) -> bool& { return c.model_spot; }));
    f.push_back(Flag("estimator.estimate_wheels", [](RunConfig& c) -> bool& { return c.estimate_wheels; }));
    f.push_back(Number("estimator.contact_slip_sigma_rel",
                       [](RunConfig& c) -> double& { return c.contact_slip_sigma_rel; }, kContactSlipBounds));
    f.push_back(Number("estimator.contact_slip_correlation",
                       [](RunConfig& c) -> double& { return c.contact_slip_correlation; },
                       kContactSlipCorrelationBounds));
    f.push_back(Number("estimator.contact_impact_heading_sigma_rad",
                       [](RunConfig& c) -> double& { return c.contact_impact_heading_sigma_rad; }, 0.0, 1.0,
                       "heading sigma of a contact's impact (rad)"));
    f.push_back(Number("estimator.contact_impact_along_sigma_m",
                       [](RunConfig& c) -> double& { return c.contact_impact_along_sigma_m; }, 0.0, 0.5,
                       "travel sigma of a contact's impact (m)"));
    f.push_back(Flag("estimator.model_quantisation", [](RunConfig& c) -> bool& { return c.model_quantisation; }));
    f.push_back(Number("estimator.wheel_base_scale", [](RunConfig& c) -> double& { return c.wheel_base_scale; },
                       kWheelBaseScaleBounds));
    // The odometry noise: "calibrated" (this build's constants for the mode, shown) or given.
    f.push_back({"estimator.odometry_noise",
                 [](const RunConfig& c) {
                   const slam::OdometryNoise n = c.odometry_noise.value_or(CalibratedNoise(c));
                   return ordered_json{{"source", c.odometry_noise ? "given" : "calibrated"},
                                       {"a_u", n.a_u},
                                       {"b_u", n.b_u},
                                       {"c_u", n.c_u},
                                       {"correlation", n.correlation}};
                 },
                 [](RunConfig& c, const ordered_json& v) {
                   // The ranges of --odometry-noise (c_u shares a_u's).
                   const BadValue bad{"{\"source\": \"calibrated\" | \"given\", \"a_u\": a in " +
                                      RangeText(kOdometryNoiseABounds) + ", \"b_u\": b in " +
                                      RangeText(kOdometryNoiseBBounds) + " counts, \"c_u\": c in " +
                                      RangeText(kOdometryNoiseABounds) +
                                      " (optional, 0), \"correlation\": rho in [-1, 1]}"};
                   const bool has_c = v.is_object() && v.contains("c_u");
                   if (!v.is_object() || v.size() != (has_c ? 5u : 4u) || !v.contains("source") ||
                       !v["source"].is_string()) {
                     throw bad;
                   }
                   if (has_c && (!v["c_u"].is_number() || !std::isfinite(v["c_u"].get<double>()))) throw bad;
                   for (const char* k : {"a_u", "b_u", "correlation"}) {
                     if (!v.contains(k) || !v[k].is_number() || !std::isfinite(v[k].get<double>())) throw bad;
                   }
                   slam::OdometryNoise n;
                   n.a_u = v["a_u"].get<double>();
                   n.b_u = v["b_u"].get<double>();
                   n.correlation = v["correlation"].get<double>();
                   n.c_u = has_c ? v["c_u"].get<double>() : 0.0;
                   if (CheckNumber(n.a_u, kOdometryNoiseABounds) || CheckNumber(n.b_u, kOdometryNoiseBBounds) ||
                       CheckNumber(n.c_u, kOdometryNoiseABounds) || std::abs(n.correlation) > 1) {
                     throw bad;
                   }
                   const std::string source = v["source"].get<std::string>();
                   if (source == "given") {
                     c.odometry_noise = n;
                   } else if (source == "calibrated") {
                     c.odometry_noise.reset();
                     const slam::OdometryNoise k = CalibratedNoise(c);  // needs estimate_wheels read first
                     if (n.a_u != k.a_u || n.b_u != k.b_u || n.c_u != k.c_u || n.correlation != k.correlation) {
                       throw BadValue{"this build's calibrated values (a_u " + HumanNumber(k.a_u) + ", b_u " +
                                      HumanNumber(k.b_u) + ", c_u " + HumanNumber(k.c_u) + ", correlation " + HumanNumber(k.correlation) +
                                      ") with source \"calibrated\"; other values need \"source\": \"given\""};
                     }
                   } else {
                     throw bad;
                   }
                 }});
    auto W = [&f](const char* key, auto ref, double lo, double hi, const char* what) {
      f.push_back(Number(std::string("estimator.wall_init.") + key, ref, lo, hi, what));
    };
    W("max_direction_sigma_rad", [](RunConfig& c) -> double& { return c.wall_init.max_direction_sigma_rad; },
      0.0, kPi, "direction sigma in radians");
    f.push_back(Integer("estimator.wall_init.min_samples", [](RunConfig& c) -> int& { return c.wall_init.min_samples; },
                        2, 1000, "hit points"));
    f.push_back(Integer("estimator.wall_init.max_samples", [](RunConfig& c) -> int& { return c.wall_init.max_samples; },
                        2, 1000, "hit points"));
    W("sample_spacing_m", [](RunConfig& c) -> double& { return c.wall_init.sample_spacing_m; }, 0.0, 10.0, "metres");
    W("timeout_m", [](RunConfig& c) -> double& { return c.wall_init.timeout_m; }, 0.0, 1000.0, "metres");
    W("min_spread_m", [](RunConfig& c) -> double& { return c.wall_init.min_spread_m; }, 0.0, 10.0, "metres");

    // The rectilinear prior (slam/rectilinear.h).
    f.push_back(Flag("estimator.rectilinear.enabled", [](RunConfig& c) -> bool& { return c.rectilinear.enabled; }));
    auto A = [&f](const char* key, auto ref, double lo, double hi, const char* what) {
      f.push_back(Number(std::string("estimator.rectilinear.") + key, ref, lo, hi, what));
    };
    A("on_axis_prior", [](RunConfig& c) -> double& { return c.rectilinear.on_axis_prior; }, 0.001, 0.999,
      "a probability");
    A("tolerance_rad", [](RunConfig& c) -> double& { return c.rectilinear.tolerance_rad; }, 1e-6, kPi / 4,
      "an angle in radians");
    A("decide_sigma_rad", [](RunConfig& c) -> double& { return c.rectilinear.decide_sigma_rad; }, 0.0, kPi / 4,
      "an angle in radians");
    A("decide_log_ratio", [](RunConfig& c) -> double& { return c.rectilinear.decide_log_ratio; }, 0.0, 1e3,
      "a natural log likelihood ratio");
    A("found_sigma_rad", [](RunConfig& c) -> double& { return c.rectilinear.found_sigma_rad; }, 0.0, kPi / 4,
      "an angle in radians");
    f.push_back(Integer("estimator.rectilinear.max_families",
                        [](RunConfig& c) -> int& { return c.rectilinear.max_families; }, 0, 16, "axis families"));

    // The filter's representation (slam/ekf_slam.h: compressed gives the dense estimate).
    f.push_back(Flag("estimator.compressed.enabled",
                     [](RunConfig& c) -> bool& { return c.compressed_filter.enabled; }));
    auto C = [&f](const char* key, auto ref, const char* what) {
      f.push_back(Number(std::string("estimator.compressed.") + key, ref, 0.01, 100.0, what));
    };
    C("active_radius_m", [](RunConfig& c) -> double& { return c.compressed_filter.active_radius_m; }, "metres");
    C("enter_radius_m", [](RunConfig& c) -> double& { return c.compressed_filter.enter_radius_m; }, "metres");
    C("leave_radius_m", [](RunConfig& c) -> double& { return c.compressed_filter.leave_radius_m; }, "metres");
    C("recheck_distance_m", [](RunConfig& c) -> double& { return c.compressed_filter.recheck_distance_m; },
      "metres");

    // Scenario based data association (SPEC §5.5): every threshold.
#define IRSLAM_SCENARIO_NUMBER(name, lo, hi, what) \
  f.push_back(Number("estimator.scenario." #name, [](RunConfig& c) -> double& { return c.scenario.name; }, lo, hi, what))
#define IRSLAM_SCENARIO_INT(name, lo, hi, what) \
  f.push_back(Integer("estimator.scenario." #name, [](RunConfig& c) -> int& { return c.scenario.name; }, lo, hi, what))
    const char* chi2 = "a chi-square threshold";
    const char* metres = "metres";
    IRSLAM_SCENARIO_NUMBER(gate_one_beam_chi2, 0.0, 1e6, chi2);
    IRSLAM_SCENARIO_NUMBER(gate_two_beams_chi2, 0.0, 1e6, chi2);
    IRSLAM_SCENARIO_NUMBER(max_incidence_rad, 0.0, kPi / 2, "an angle in radians");
    IRSLAM_SCENARIO_NUMBER(extent_margin_m, 0.0, 100.0, metres);
    IRSLAM_SCENARIO_NUMBER(corner_tip_margin_m, 0.0, 100.0, metres);
    IRSLAM_SCENARIO_NUMBER(extend_extent_max_nis, 0.0, 1e6, chi2);
    IRSLAM_SCENARIO_NUMBER(detection_probability, 0.0, 1.0, "a probability");
    IRSLAM_SCENARIO_NUMBER(p_unexplained, 0.0, 1.0, "a probability");
    IRSLAM_SCENARIO_NUMBER(p_new_corner, 0.0, 1.0, "a probability");
    IRSLAM_SCENARIO_NUMBER(missed_sigmas, 0.0, 1e3, "a number of sigmas");
    IRSLAM_SCENARIO_NUMBER(missed_inner_margin_m, 0.0, 100.0, metres);
    IRSLAM_SCENARIO_NUMBER(missed_range_margin_m, 0.0, 100.0, metres);
    IRSLAM_SCENARIO_INT(health_window, 1, 100000, "beams");
    IRSLAM_SCENARIO_NUMBER(health_chi2, 0.0, 1e6, chi2);
    IRSLAM_SCENARIO_NUMBER(prune_log_ratio, 0.0, 1e6, "a log-likelihood ratio");
    IRSLAM_SCENARIO_INT(max_branches, 1, 1000, "branches");
    IRSLAM_SCENARIO_NUMBER(commit_log_ratio, 0.0, 1e6, "a log-likelihood ratio");
    IRSLAM_SCENARIO_INT(ambiguity_max_beams, 1, 1000000, "beams");
    IRSLAM_SCENARIO_NUMBER(ambiguity_max_travel_m, 0.0, 1e4, metres);
    IRSLAM_SCENARIO_NUMBER(ambiguity_commit_log_ratio, 0.0, 1e6, "a log-likelihood ratio");
    IRSLAM_SCENARIO_NUMBER(merge_pose_chi2, 0.0, 1e6, chi2);
    IRSLAM_SCENARIO_NUMBER(merge_wall_chi2, 0.0, 1e6, chi2);
    IRSLAM_SCENARIO_NUMBER(merge_corner_chi2, 0.0, 1e6, chi2);
    IRSLAM_SCENARIO_NUMBER(corner_min_offset_m, 0.0, 100.0, metres);
    IRSLAM_SCENARIO_NUMBER(corner_min_offset_sigmas, 0.0, 1e3, "a number of sigmas");
    IRSLAM_SCENARIO_NUMBER(corner_max_offset_m, 0.0, 100.0, metres);
    IRSLAM_SCENARIO_NUMBER(corner_max_distance_m, 0.0, 100.0, metres);
    f.push_back(Flag("estimator.scenario.chain_corners", [](RunConfig& c) -> bool& { return c.scenario.chain_corners; }));
    IRSLAM_SCENARIO_NUMBER(chain_min_length_m, 0.0, 100.0, metres);
    IRSLAM_SCENARIO_NUMBER(corner_inside_m, 0.0, 100.0, metres);
    IRSLAM_SCENARIO_NUMBER(corner_ahead_m, 0.0, 100.0, metres);
    IRSLAM_SCENARIO_NUMBER(track_line_gate_chi2, 0.0, 1e6, chi2);
    IRSLAM_SCENARIO_NUMBER(track_point_gate_m, 0.0, 100.0, metres);
    IRSLAM_SCENARIO_NUMBER(track_min_spread_m, 0.0, 100.0, metres);
    IRSLAM_SCENARIO_NUMBER(track_residual_p, 0.0, 1.0, "a probability");
    IRSLAM_SCENARIO_INT(max_tracks, 0, 1000, "tracks");
    IRSLAM_SCENARIO_NUMBER(duplicate_angle_rad, 0.0, kPi, "an angle in radians");
    IRSLAM_SCENARIO_NUMBER(duplicate_angle_sigmas, 0.0, 1e3, "a number of sigmas");
    IRSLAM_SCENARIO_NUMBER(duplicate_offset_m, 0.0, 100.0, metres);
    f.push_back(Flag("estimator.scenario.fuse_lines", [](RunConfig& c) -> bool& { return c.scenario.fuse_lines; }));
    f.push_back(Flag("estimator.scenario.fuse_observability_constrained", [](RunConfig& c) -> bool& { return c.scenario.fuse_observability_constrained; }));
    IRSLAM_SCENARIO_NUMBER(fuse_sigma_m, 0.0, 100.0, metres);
    IRSLAM_SCENARIO_NUMBER(fuse_sigma_rad, 0.0, kPi, "an angle in radians");
#undef IRSLAM_SCENARIO_NUMBER
#undef IRSLAM_SCENARIO_INT
    static_assert(sizeof(Scenario) > 0);
    return f;
  }();
  return fields;
}

// "/estimator/scenario/max_branches" for "estimator.scenario.max_branches".
std::string Pointer(const std::string& key) {
  std::string p = "/" + key;
  for (char& ch : p) ch = ch == '.' ? '/' : ch;
  return p;
}

void Put(ordered_json& j, const std::string& key, ordered_json value) {
  ordered_json* node = &j;
  std::size_t start = 0;
  for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', start)) {
    node = &(*node)[key.substr(start, dot - start)];
    start = dot + 1;
  }
  (*node)[key.substr(start)] = std::move(value);
}

// Leaf keys of a JSON object, dotted; objects whose key is itself a field are leaves.
void Leaves(const ordered_json& j, const std::string& prefix, const std::set<std::string>& fields,
            std::vector<std::string>& out) {
  for (const auto& [k, v] : j.items()) {
    const std::string key = prefix.empty() ? k : prefix + "." + k;
    if (v.is_object() && !fields.count(key)) {
      Leaves(v, key, fields, out);
    } else {
      out.push_back(key);
    }
  }
}

const ordered_json* Find(const ordered_json& j, const std::string& key) {
  const ordered_json* node = &j;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    const std::string part = key.substr(start, dot == std::string::npos ? key.npos : dot - start);
    if (!node->is_object() || !node->contains(part)) return nullptr;
    node = &(*node)[part];
    if (dot == std::string::npos) return node;
    start = dot + 1;
  }
}

std::string Closest(const std::string& key) {
  std::string best;
  int best_d = std::numeric_limits<int>::max();
  for (const Field& f : Schema()) {
    const int d = EditDistance(key, f.key);
    if (d < best_d) {
      best_d = d;
      best = f.key;
    }
  }
  return best_d <= std::max<int>(2, static_cast<int>(key.size()) / 4) ? best : "";
}

}  // namespace

std::vector<std::string> ConfigKeys() {
  std::vector<std::string> keys;
  for (const Field& f : Schema()) keys.push_back(f.key);
  return keys;
}

std::string RunConfigToJson(const RunConfigFile& file) {
  ordered_json j;
  j["format"] = kFormat;
  j["version"] = file.version;
  j["world"] = {{"path", file.world.path}, {"sha256", file.world.sha256}, {"name", file.world.name}};
  for (const Field& f : Schema()) Put(j, f.key, f.get(file.config));
  return j.dump(2) + "\n";
}

// Parses config.json text within kMaxConfigBytes and kMaxConfigDepth, each key once per
// object. The parser itself keeps its stack on the heap; the limits keep every later walk of
// the value (its keys, its messages) shallow and small.
ordered_json ParseConfigText(const std::string& text, const std::string& where) {
  if (text.size() > kMaxConfigBytes) {
    throw UsageError(where + ": expected a config.json of at most 8 MiB (irslam run writes about 4 KB), got " +
                     std::to_string(text.size()) + " bytes");
  }
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;       // the latest key (objects)
    std::size_t index{0};  // values so far (arrays)
  };
  std::vector<Frame> frames;
  auto pointer = [&frames](const std::string& last) {
    std::string p;
    for (const Frame& f : frames) p += "/" + (f.object ? f.key : std::to_string(f.index - 1));
    return p + "/" + last;
  };
  using Event = ordered_json::parse_event_t;
  const ordered_json::parser_callback_t limits = [&](int depth, Event event, ordered_json& parsed) {
    if (depth > kMaxConfigDepth) {
      throw UsageError(where + ": expected at most " + std::to_string(kMaxConfigDepth) +
                       " levels of nesting (config.json has 4)");
    }
    const bool element = event == Event::object_start || event == Event::array_start || event == Event::value;
    if (element && !frames.empty() && !frames.back().object) ++frames.back().index;
    switch (event) {
      case Event::object_start: frames.push_back({true, {}, {}, 0}); break;
      case Event::array_start: frames.push_back({false, {}, {}, 0}); break;
      case Event::object_end:
      case Event::array_end:
        if (!frames.empty()) frames.pop_back();
        break;
      case Event::key: {
        Frame& f = frames.back();
        f.key = parsed.get<std::string>();
        if (!f.keys.insert(f.key).second) {
          frames.pop_back();
          throw UsageError(where + ": " + pointer(parsed.get<std::string>()) +
                           ": expected each key once, got it again");
        }
        break;
      }
      case Event::value: break;
    }
    return true;
  };
  try {
    return ordered_json::parse(text, limits);
  } catch (const nlohmann::json::parse_error& e) {
    throw UsageError(where + ": not valid JSON: " + e.what());
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond a double's range, found by the lexer before the value's event: the
    // innermost container is where it stands (its latest key, or the next index).
    std::string at;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const Frame& f = frames[i];
      const bool inner = i + 1 == frames.size();
      at += "/" + (f.object ? f.key : std::to_string(inner ? f.index : f.index - 1));
    }
    throw UsageError(where + ": " + (at.empty() ? "" : at + ": ") + NumberOverflowMessage(e));
  }
}

RunConfigFile RunConfigFromJson(const std::string& text, const std::string& where) {
  const ordered_json j = ParseConfigText(text, where);
  if (!j.is_object()) throw UsageError(where + ": expected a JSON object (a run's config.json)");
  if (!j.contains("format") || j["format"] != kFormat) {
    throw UsageError(where + ": /format: expected \"" + std::string(kFormat) + "\" (a config.json written by irslam run)");
  }
  RunConfigFile file;
  if (j.contains("version") && !j["version"].is_string()) {
    throw UsageError(where + ": /version: expected a string (the irslam that wrote it), got " + DescribeJson(j["version"]));
  }
  file.version = j.value("version", "");
  const ordered_json* world = Find(j, "world");
  if (!world || !world->is_object() || !world->contains("path") || !(*world)["path"].is_string() ||
      !world->contains("sha256") || !(*world)["sha256"].is_string()) {
    throw UsageError(where + ": /world: expected {\"path\": \"…\", \"sha256\": \"…\", \"name\": \"…\"}");
  }
  file.world.path = (*world)["path"].get<std::string>();
  file.world.sha256 = (*world)["sha256"].get<std::string>();
  if (world->contains("name") && !(*world)["name"].is_string()) {
    throw UsageError(where + ": /world/name: expected a string, got " + DescribeJson((*world)["name"]));
  }
  file.world.name = world->value("name", "");

  std::set<std::string> known = {"format", "version", "world"};
  for (const Field& f : Schema()) known.insert(f.key);
  std::vector<std::string> leaves;
  Leaves(j, "", known, leaves);
  for (const std::string& key : leaves) {
    if (known.count(key) || key.rfind("world.", 0) == 0) continue;
    const std::string hint = Closest(key);
    throw UsageError(where + ": " + Pointer(key) + ": unknown key" +
                     (hint.empty() ? std::string() : "; did you mean " + Pointer(hint) + "?"));
  }
  // In schema order, so that a key read after another (the noise after estimate_wheels) sees it.
  for (const Field& f : Schema()) {
    const ordered_json* v = Find(j, f.key);
    if (!v) {
      throw UsageError(where + ": missing key " + Pointer(f.key) +
                       " (a run's config.json lists every key; irslam run writes one)");
    }
    try {
      f.set(file.config, *v);
    } catch (const BadValue& bad) {
      throw UsageError(where + ": " + Pointer(f.key) + bad.at + ": expected " + bad.expected + ", got " +
                       (bad.got.empty() ? DescribeJson(*v) : bad.got));
    }
  }
  return file;
}

RunConfigFile ReadRunConfigFile(const std::string& path) {
  // At most one byte more than a config may have: ParseConfigText refuses the size.
  const BoundedRead file = ReadFileAtMost(path, kMaxConfigBytes);
  switch (file.status) {
    case BoundedRead::Status::kDirectory: throw UsageError(path + ": expected a config.json, got a directory");
    case BoundedRead::Status::kCannotOpen: throw UsageError(path + ": cannot open");
    case BoundedRead::Status::kReadError: throw UsageError(path + ": cannot read");
    case BoundedRead::Status::kOk:
    case BoundedRead::Status::kTooLarge: break;
  }
  return RunConfigFromJson(file.text, path);
}

std::string RunConfigText(const RunConfig& config, const std::string& world_path,
                          const worlds::World& world) {
  RunConfigFile file;
  file.config = config;
  file.world = {world_path, Sha256OfFile(world_path), world.name};
  file.version = VersionLine();
  return RunConfigToJson(file);
}

void WriteRunConfig(const std::filesystem::path& path, const RunConfig& config,
                    const std::string& world_path, const worlds::World& world) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << RunConfigText(config, world_path, world);
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

void ApplySetting(RunConfig& config, std::string_view setting) {
  const std::size_t eq = setting.find('=');
  const std::string s(setting);
  if (eq == std::string_view::npos) {
    throw UsageError("--set " + s + ": expected KEY=VALUE, e.g. --set estimator.scenario.max_branches=16");
  }
  const std::string key = s.substr(0, eq), text = s.substr(eq + 1);
  for (const Field& f : Schema()) {
    if (f.key != key) continue;
    ordered_json v;
    try {
      v = ordered_json::parse(text);
    } catch (const nlohmann::json::exception&) {
      // A bare word (a name), or a number beyond a double's range: as text, which every
      // numeric key refuses with what it expects.
      v = text;
    }
    try {
      f.set(config, v);
    } catch (const BadValue& bad) {
      throw UsageError("--set " + s + (bad.at.empty() ? "" : ": at " + bad.at) + ": expected " + bad.expected +
                       ", got " + (bad.got.empty() ? text : bad.got));
    }
    return;
  }
  const std::string hint = Closest(key);
  throw UsageError("--set " + s + ": unknown key " + key +
                   (hint.empty() ? std::string("") : "; did you mean " + hint + "?") +
                   " (the keys are config.json's, dotted)");
}

}  // namespace irslam::app
