#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/angle.h"
#include "worlds/world_loader.h"

namespace irslam::worlds {
namespace {

// Degrees for the JSON boundary, rounded to 1e-10° so that 90° reads 90 rather than
// 90.00000000000001 (the radian value moves by < 2e-12 rad).
double Degrees(double rad) { return std::round(RadToDeg(rad) * 1e10) / 1e10 + 0.0; }

bool SameSensors(const std::vector<IrSensorDef>& a, const std::vector<IrSensorDef>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const IrSensorDef &s = a[i], &t = b[i];
    if (s.robot_from_sensor.x != t.robot_from_sensor.x ||
        s.robot_from_sensor.y != t.robot_from_sensor.y ||
        s.robot_from_sensor.theta_rad != t.robot_from_sensor.theta_rad ||
        s.min_range_m != t.min_range_m || s.max_range_m != t.max_range_m ||
        s.noise_rel != t.noise_rel || s.dropout != t.dropout || s.fan_rays != t.fan_rays ||
        s.fan_aperture_rad != t.fan_aperture_rad) {
      return false;
    }
  }
  return true;
}

// Pretty JSON with objects one key per line and arrays of numbers (points, point lists)
// on one line: [[0, 0], [4, 0]] rather than a column of coordinates.
void WriteCompact(const nlohmann::ordered_json& v, int indent, std::string& out) {
  const auto is_flat = [](const nlohmann::ordered_json& a) {
    for (const auto& e : a) {
      if (e.is_object()) return false;
      if (e.is_array()) {
        for (const auto& x : e) {
          if (x.is_structured()) return false;
        }
      }
    }
    return true;
  };
  const std::string pad(indent, ' ');
  if (v.is_object() && !v.empty()) {
    out += "{\n";
    std::size_t k = 0;
    for (const auto& [key, value] : v.items()) {
      out += pad + "  " + nlohmann::ordered_json(key).dump() + ": ";
      WriteCompact(value, indent + 2, out);
      out += ++k < v.size() ? ",\n" : "\n";
    }
    out += pad + "}";
  } else if (v.is_array() && !v.empty() && !is_flat(v)) {
    out += "[\n";
    for (std::size_t i = 0; i < v.size(); ++i) {
      out += pad + "  ";
      WriteCompact(v[i], indent + 2, out);
      out += i + 1 < v.size() ? ",\n" : "\n";
    }
    out += pad + "]";
  } else if (v.is_array()) {
    out += "[";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i > 0) out += ", ";
      WriteCompact(v[i], indent, out);
    }
    out += "]";
  } else {
    out += v.dump();
  }
}

}  // namespace

std::string WorldToJson(const World& world) {
  using Ordered = nlohmann::ordered_json;
  auto point = [](Vec2 p) { return Ordered::array({p.x, p.y}); };
  auto points = [&](const std::vector<Vec2>& ps) {
    Ordered out = Ordered::array();
    for (Vec2 p : ps) out.push_back(point(p));
    return out;
  };
  Ordered root;
  root["name"] = world.name;
  if (!world.description.empty()) root["description"] = world.description;
  root["walls"] = Ordered::array();
  for (const WallDef& wall : world.walls) {
    Ordered w;
    w["points"] = points(wall.points);
    w["closed"] = wall.closed;
    w["thickness"] = wall.thickness_m;
    root["walls"].push_back(w);
  }
  if (!world.obstacles.empty()) {
    root["obstacles"] = Ordered::array();
    for (const ObstacleDef& obstacle : world.obstacles) {
      Ordered o;
      if (obstacle.is_circle()) {
        o["circle"]["center"] = point(*obstacle.circle_center);
        o["circle"]["radius"] = obstacle.circle_radius_m;
      } else {
        o["polygon"] = points(obstacle.polygon);
      }
      root["obstacles"].push_back(o);
    }
  }
  root["floor"]["friction"] = world.floor.friction;
  if (!world.floor.patches.empty()) {
    root["floor"]["patches"] = Ordered::array();
    for (const FloorPatch& patch : world.floor.patches) {
      Ordered p;
      p["name"] = patch.name;
      p["polygon"] = points(patch.polygon);
      p["friction"] = patch.friction;
      root["floor"]["patches"].push_back(p);
    }
  }
  root["start"]["x"] = world.start.x;
  root["start"]["y"] = world.start.y;
  root["start"]["heading_deg"] = Degrees(world.start.theta_rad);

  // The robot block holds only what differs from RobotDef's defaults (and the sensors only
  // when they differ from DefaultSensors; none, as in a world built in code, also means the
  // default pair), so written files follow future default changes and read back unchanged.
  const RobotDef& r = world.robot;
  const RobotDef d;
  Ordered robot = Ordered::object();
  auto put = [&](const char* key, double value, double default_value) {
    if (value != default_value) robot[key] = value;
  };
  put("radius", r.radius_m, d.radius_m);
  put("mass", r.mass_kg, d.mass_kg);
  put("wheel_base", r.wheel_base_m, d.wheel_base_m);
  put("wheel_radius", r.wheel_radius_m, d.wheel_radius_m);
  put("encoder_counts_per_rev", r.encoder_counts_per_rev, d.encoder_counts_per_rev);
  put("max_speed", r.max_speed_m_s, d.max_speed_m_s);
  put("cruise_speed", r.cruise_speed_m_s, d.cruise_speed_m_s);
  put("motor_torque_limit", r.motor_torque_limit_n_m, d.motor_torque_limit_n_m);
  put("wheel_inertia", r.wheel_inertia_kg_m2, d.wheel_inertia_kg_m2);
  put("caster_weight_fraction", r.caster_weight_fraction, d.caster_weight_fraction);
  put("sensor_rate_hz", r.sensor_rate_hz, d.sensor_rate_hz);
  put("encoder_rate_hz", r.encoder_rate_hz, d.encoder_rate_hz);
  if (!r.sensors.empty() && !SameSensors(r.sensors, DefaultSensors(r.radius_m))) {
    robot["sensors"] = Ordered::array();
    for (const IrSensorDef& s : r.sensors) {
      Ordered o;
      o["x"] = s.robot_from_sensor.x;
      o["y"] = s.robot_from_sensor.y;
      o["heading_deg"] = Degrees(s.robot_from_sensor.theta_rad);
      o["min_range"] = s.min_range_m;
      o["max_range"] = s.max_range_m;
      o["noise_rel"] = s.noise_rel;
      o["dropout"] = s.dropout;
      o["fan_rays"] = s.fan_rays;
      o["fan_aperture_deg"] = Degrees(s.fan_aperture_rad);
      robot["sensors"].push_back(o);
    }
  }
  if (!robot.empty()) root["robot"] = robot;
  std::string out;
  WriteCompact(root, 0, out);
  return out + "\n";
}

}  // namespace irslam::worlds
