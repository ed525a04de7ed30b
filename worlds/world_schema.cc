#include "worlds/world_schema.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <sstream>
#include <string_view>
#include <vector>

#include "core/angle.h"
#include "worlds/polygon.h"
#include "worlds/world_error.h"
#include "worlds/world_limits.h"

namespace irslam::worlds {
namespace {

// Levenshtein distance: the number of single-character edits turning a into b.
int EditDistance(std::string_view a, std::string_view b) {
  std::vector<int> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= a.size(); ++i) {
    int diagonal = row[0];
    row[0] = static_cast<int>(i);
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const int substitution = diagonal + (a[i - 1] == b[j - 1] ? 0 : 1);
      diagonal = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, substitution});
    }
  }
  return row[b.size()];
}

// Six significant digits: "0.17", "1e-09", "1e+300".
std::string FormatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

std::string RangeText(const Limit& limit) {
  return "[" + FormatNumber(limit.lo) + ", " + FormatNumber(limit.hi) + "]";
}

// Reads one world document strictly; every failure names file, JSON path and expectation.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  World Document(const Json& root) {
    ExpectObject(root, "/", "a world object {\"name\", \"walls\", \"start\", ...}");
    CheckKeys(root, "/", {"name", "description", "walls", "obstacles", "floor", "start", "robot"});
    World world;
    world.name = String(Require(root, "/", "name", "a name string"), "/name", "a name string",
                        kMaxNameBytes);
    if (world.name.empty()) Fail("/name", "expected a non-empty name, got \"\"");
    Optional(root, "/", "description", world.description, [&](const Json& x, const std::string& p) {
      return String(x, p, "a description string", kMaxDescriptionBytes);
    });
    const Json& walls = Require(root, "/", "walls", "an array of walls");
    ExpectArray(walls, "/walls", "an array of walls", kMaxWalls, "walls");
    for (std::size_t i = 0; i < walls.size(); ++i)
      world.walls.push_back(Wall(walls[i], Child("/walls", i)));
    if (root.contains("obstacles")) {
      const Json& obstacles = root["obstacles"];
      ExpectArray(obstacles, "/obstacles", "an array of obstacles", kMaxObstacles, "obstacles");
      for (std::size_t i = 0; i < obstacles.size(); ++i) {
        world.obstacles.push_back(Obstacle(obstacles[i], Child("/obstacles", i)));
      }
    }
    if (root.contains("floor")) world.floor = Floor(root["floor"], "/floor");
    world.start = Start(Require(root, "/", "start", "a start pose {\"x\", \"y\", \"heading_deg\"}"),
                        "/start");
    if (root.contains("robot")) world.robot = Robot(root["robot"], "/robot");
    if (world.robot.sensors.empty()) world.robot.sensors = DefaultSensors(world.robot.radius_m);
    world.source_path = file_;
    return world;
  }

 private:
  [[noreturn]] void Fail(const std::string& path, const std::string& message) const {
    throw WorldError(file_, path, message);
  }

  static std::string Child(const std::string& path, const std::string& key) {
    return (path == "/" ? "" : path) + "/" + key;
  }
  static std::string Child(const std::string& path, std::size_t index) {
    return Child(path, std::to_string(index));
  }

  void ExpectObject(const Json& v, const std::string& path, const std::string& what) const {
    if (!v.is_object()) Fail(path, "expected " + what + ", got " + DescribeJson(v));
  }

  // An array of at most `max_size` elements (`elements` names them in the message).
  void ExpectArray(const Json& v, const std::string& path, const std::string& what,
                   std::size_t max_size, const std::string& elements) const {
    if (!v.is_array()) Fail(path, "expected " + what + ", got " + DescribeJson(v));
    if (v.size() > max_size) {
      Fail(path, "expected at most " + std::to_string(max_size) + " " + elements + ", got " +
                     std::to_string(v.size()));
    }
  }

  // Rejects keys outside `allowed`, suggesting the closest allowed key.
  void CheckKeys(const Json& obj, const std::string& path,
                 std::initializer_list<std::string_view> allowed) const {
    for (const auto& [key, value] : obj.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      const std::string shown = key.size() > 40 ? key.substr(0, 37) + "..." : key;
      std::string_view best;
      int best_distance = 1 << 30;
      if (key.size() <= 64) {  // edit distances of long keys cost much and suggest nothing
        for (std::string_view candidate : allowed) {
          const int d = EditDistance(key, candidate);
          if (d < best_distance) {
            best_distance = d;
            best = candidate;
          }
        }
      }
      std::string message = "unknown key \"" + shown + "\"";
      const int limit = std::max<int>(2, static_cast<int>(best.size()) / 3);
      if (!best.empty() && best_distance <= limit) {
        message += " (did you mean \"" + std::string(best) + "\"?)";
      }
      message += "; expected one of:";
      for (std::string_view candidate : allowed) {
        message += ' ';
        message.append(candidate);
      }
      Fail(Child(path, shown), message);
    }
  }

  const Json& Require(const Json& obj, const std::string& path, const std::string& key,
                      const std::string& what) const {
    const auto it = obj.find(key);
    if (it == obj.end()) {
      Fail(path, "missing required key \"" + key + "\" (expected " + what + ")");
    }
    return *it;
  }

  double Number(const Json& v, const std::string& path, const std::string& what) const {
    if (!v.is_number()) Fail(path, "expected " + what + ", got " + DescribeJson(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(path, "expected a finite number (" + what + "), got " + v.dump());
    return x;
  }

  double InRange(const Json& v, const std::string& path, const std::string& what,
                 const Limit& limit) const {
    const double x = Number(v, path, what);
    if (x < limit.lo || x > limit.hi) {
      Fail(path, "expected " + what + " in " + RangeText(limit) + ", got " + FormatNumber(x));
    }
    return x;
  }

  double Coordinate(const Json& v, const std::string& path, const std::string& what) const {
    return InRange(v, path, what, {-kMaxCoordinate_m, kMaxCoordinate_m});
  }

  // Reads obj[key] with `read` when present, else keeps `value`.
  template <typename T, typename F>
  void Optional(const Json& obj, const std::string& path, const std::string& key, T& value,
                F read) const {
    const auto it = obj.find(key);
    if (it != obj.end()) value = read(*it, Child(path, key));
  }

  std::string String(const Json& v, const std::string& path, const std::string& what,
                     std::size_t max_bytes) const {
    if (!v.is_string()) Fail(path, "expected " + what + ", got " + DescribeJson(v));
    const std::string& s = v.get_ref<const std::string&>();
    if (s.size() > max_bytes) {
      Fail(path, "expected " + what + " of at most " + std::to_string(max_bytes) +
                     " bytes, got " + std::to_string(s.size()));
    }
    return s;
  }

  bool Bool(const Json& v, const std::string& path, const std::string& what) const {
    if (!v.is_boolean()) Fail(path, "expected " + what + " (true or false), got " + DescribeJson(v));
    return v.get<bool>();
  }

  Vec2 Point(const Json& v, const std::string& path) const {
    const std::string what = "[x, y] in metres";
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
      Fail(path, "expected " + what + ", got " + DescribeJson(v));
    }
    return {Coordinate(v[0], Child(path, 0), "x in metres"),
            Coordinate(v[1], Child(path, 1), "y in metres")};
  }

  // A point list of min_points … kMaxPolylinePoints points whose consecutive points (and the
  // last and the first when `closed`) lie at least kMinEdge_m apart.
  std::vector<Vec2> Points(const Json& v, const std::string& path, std::size_t min_points,
                           bool closed, const std::string& what) {
    if (!v.is_array()) Fail(path, "expected " + what + ", got " + DescribeJson(v));
    if (v.size() < min_points) {
      Fail(path, "expected " + what + " with at least " + std::to_string(min_points) +
                     " points, got " + std::to_string(v.size()));
    }
    if (v.size() > kMaxPolylinePoints) {
      Fail(path, "expected " + what + " with at most " + std::to_string(kMaxPolylinePoints) +
                     " points, got " + std::to_string(v.size()));
    }
    points_total_ += v.size();
    if (points_total_ > kMaxWorldPoints) {
      Fail(path, "expected at most " + std::to_string(kMaxWorldPoints) +
                     " points in all walls, obstacles and patches together, got more here");
    }
    std::vector<Vec2> points;
    for (std::size_t i = 0; i < v.size(); ++i) points.push_back(Point(v[i], Child(path, i)));
    for (std::size_t i = 1; i < points.size(); ++i) {
      const double d = Distance(points[i], points[i - 1]);
      if (d == 0.0) {
        Fail(Child(path, i), "expected a point distinct from the previous one, got a repeat");
      }
      if (d < kMinEdge_m) {
        Fail(Child(path, i), "expected a point at least " + FormatNumber(kMinEdge_m) +
                                 " m from the previous one, got one " + FormatNumber(d) +
                                 " m from it");
      }
    }
    if (closed) {
      const double d = Distance(points.front(), points.back());
      if (d < kMinEdge_m) {
        Fail(Child(path, points.size() - 1),
             "expected the last point at least " + FormatNumber(kMinEdge_m) +
                 " m from the first (the ring closes by itself), got " + FormatNumber(d) + " m");
      }
    }
    return points;
  }

  // A simple polygon with at least 3 points and non-zero area.
  std::vector<Vec2> Polygon(const Json& v, const std::string& path) {
    std::vector<Vec2> polygon = Points(v, path, 3, /*closed=*/true, "a polygon [[x, y], ...]");
    CheckSimple(polygon, true, path, "polygon");
    if (std::abs(SignedArea(polygon)) < 1e-12) {
      Fail(path, "expected a polygon enclosing an area, got one of zero area");
    }
    return polygon;
  }

  void CheckSimple(const std::vector<Vec2>& points, bool closed, const std::string& path,
                   const std::string& what) const {
    if (const auto crossing = FindSelfIntersection(points, closed)) {
      const int n = static_cast<int>(points.size());
      auto edge = [&](int e) {
        return "edge " + std::to_string(e) + " (points " + std::to_string(e) + "-" +
               std::to_string((e + 1) % n) + ")";
      };
      Fail(path, "expected a simple " + what + ", got a self-intersecting one: " +
                     edge(crossing->first) + " meets " + edge(crossing->second));
    }
  }

  WallDef Wall(const Json& v, const std::string& path) {
    ExpectObject(v, path, "a wall object {\"points\", \"closed\", \"thickness\"}");
    CheckKeys(v, path, {"points", "closed", "thickness"});
    WallDef wall;
    Optional(v, path, "closed", wall.closed,
             [&](const Json& x, const std::string& p) { return Bool(x, p, "closed"); });
    const std::string points_path = Child(path, "points");
    wall.points = Points(
        Require(v, path, "points", "a polyline [[x, y], ...]"), points_path, wall.closed ? 3 : 2,
        wall.closed, wall.closed ? "a closed polyline [[x, y], ...]" : "a polyline [[x, y], ...]");
    if (wall.closed) {
      CheckSimple(wall.points, true, points_path, "closed wall");
      if (std::abs(SignedArea(wall.points)) < 1e-12) {
        Fail(points_path, "expected a closed wall enclosing an area, got one of zero area");
      }
    }
    Optional(v, path, "thickness", wall.thickness_m, [&](const Json& x, const std::string& p) {
      return InRange(x, p, "thickness in metres", kWallThickness_m);
    });
    return wall;
  }

  ObstacleDef Obstacle(const Json& v, const std::string& path) {
    ExpectObject(v, path, "an obstacle {\"polygon\": [...]} or {\"circle\": {...}}");
    CheckKeys(v, path, {"polygon", "circle"});
    const bool has_polygon = v.contains("polygon"), has_circle = v.contains("circle");
    if (has_polygon == has_circle) {
      Fail(path, std::string("expected exactly one of \"polygon\" or \"circle\", got ") +
                     (has_polygon ? "both" : "neither"));
    }
    ObstacleDef obstacle;
    if (has_polygon) {
      obstacle.polygon = Polygon(v["polygon"], Child(path, "polygon"));
      return obstacle;
    }
    const std::string circle_path = Child(path, "circle");
    const Json& circle = v["circle"];
    ExpectObject(circle, circle_path, "a circle {\"center\": [x, y], \"radius\": r}");
    CheckKeys(circle, circle_path, {"center", "radius"});
    obstacle.circle_center = Point(Require(circle, circle_path, "center", "[x, y] in metres"),
                                   Child(circle_path, "center"));
    obstacle.circle_radius_m =
        InRange(Require(circle, circle_path, "radius", "radius in metres"),
                Child(circle_path, "radius"), "radius in metres", kCircleRadius_m);
    return obstacle;
  }

  FloorDef Floor(const Json& v, const std::string& path) {
    ExpectObject(v, path, "a floor object {\"friction\", \"patches\"}");
    CheckKeys(v, path, {"friction", "patches"});
    FloorDef floor;
    Optional(v, path, "friction", floor.friction, [&](const Json& x, const std::string& p) {
      return InRange(x, p, "friction coefficient", kFriction);
    });
    if (v.contains("patches")) {
      const std::string patches_path = Child(path, "patches");
      const Json& patches = v["patches"];
      ExpectArray(patches, patches_path, "an array of patches", kMaxPatches, "patches");
      for (std::size_t i = 0; i < patches.size(); ++i) {
        const std::string p = Child(patches_path, i);
        const Json& patch = patches[i];
        ExpectObject(patch, p, "a patch {\"name\", \"polygon\", \"friction\"}");
        CheckKeys(patch, p, {"name", "polygon", "friction"});
        FloorPatch fp;
        fp.name = "patch " + std::to_string(i);
        Optional(patch, p, "name", fp.name, [&](const Json& x, const std::string& q) {
          return String(x, q, "a name string", kMaxNameBytes);
        });
        fp.polygon =
            Polygon(Require(patch, p, "polygon", "a polygon [[x, y], ...]"), Child(p, "polygon"));
        fp.friction = InRange(Require(patch, p, "friction", "friction coefficient in [0, 2]"),
                              Child(p, "friction"), "friction coefficient", kFriction);
        floor.patches.push_back(std::move(fp));
      }
    }
    return floor;
  }

  // Degrees within ±kMaxAngle_deg, returned in radians wrapped to (−π, π].
  double HeadingDeg(const Json& v, const std::string& path, const std::string& what) const {
    return WrapAngle(DegToRad(InRange(v, path, what, {-kMaxAngle_deg, kMaxAngle_deg})));
  }

  Pose2 Start(const Json& v, const std::string& path) const {
    ExpectObject(v, path, "a start pose {\"x\", \"y\", \"heading_deg\"}");
    CheckKeys(v, path, {"x", "y", "heading_deg"});
    Pose2 start;
    start.x = Coordinate(Require(v, path, "x", "x in metres"), Child(path, "x"), "x in metres");
    start.y = Coordinate(Require(v, path, "y", "y in metres"), Child(path, "y"), "y in metres");
    Optional(v, path, "heading_deg", start.theta_rad, [&](const Json& x, const std::string& p) {
      return HeadingDeg(x, p, "heading in degrees");
    });
    return start;
  }

  IrSensorDef Sensor(const Json& v, const std::string& path, double robot_radius_m) const {
    ExpectObject(v, path, "a sensor object");
    CheckKeys(v, path,
              {"x", "y", "heading_deg", "min_range", "max_range", "noise_rel", "dropout",
               "fan_rays", "fan_aperture_deg"});
    IrSensorDef s;
    // Finite here; within the body (so bounded) below.
    s.robot_from_sensor.x = Number(Require(v, path, "x", "mount x in metres (robot frame)"),
                                   Child(path, "x"), "mount x in metres");
    s.robot_from_sensor.y = Number(Require(v, path, "y", "mount y in metres (robot frame)"),
                                   Child(path, "y"), "mount y in metres");
    s.robot_from_sensor.theta_rad =
        HeadingDeg(Require(v, path, "heading_deg", "beam heading in degrees (robot frame)"),
                   Child(path, "heading_deg"), "beam heading in degrees");
    const double mount_radius = std::hypot(s.robot_from_sensor.x, s.robot_from_sensor.y);
    if (mount_radius > robot_radius_m * (1.0 + 1e-9) + 1e-9) {
      Fail(path, "expected the mount point within the robot body (radius " +
                     FormatNumber(robot_radius_m) + " m), got one at " +
                     FormatNumber(mount_radius) + " m from the centre");
    }
    auto range = [&](const std::string& what) {
      return [&, what](const Json& x, const std::string& p) {
        return InRange(x, p, what, kSensorRange_m);
      };
    };
    Optional(v, path, "min_range", s.min_range_m, range("min_range in metres"));
    Optional(v, path, "max_range", s.max_range_m, range("max_range in metres"));
    if (!(s.max_range_m > s.min_range_m)) {
      Fail(Child(path, "max_range"), "expected max_range > min_range (" +
                                         FormatNumber(s.min_range_m) + " m), got " +
                                         FormatNumber(s.max_range_m));
    }
    Optional(v, path, "noise_rel", s.noise_rel, [&](const Json& x, const std::string& p) {
      return InRange(x, p, "relative noise sigma/d", kNoiseRel);
    });
    Optional(v, path, "dropout", s.dropout, [&](const Json& x, const std::string& p) {
      return InRange(x, p, "dropout probability", kDropout);
    });
    Optional(v, path, "fan_rays", s.fan_rays, [&](const Json& x, const std::string& p) {
      const bool whole = x.is_number_integer() ||
                         (x.is_number_float() && std::isfinite(x.get<double>()) &&
                          x.get<double>() == std::floor(x.get<double>()));
      const double n = x.is_number() ? x.get<double>() : 0.0;
      if (!whole || n < 1 || n > kMaxFanRays) {
        Fail(p, "expected an integer number of rays in [1, " + std::to_string(kMaxFanRays) +
                    "], got " + DescribeJson(x));
      }
      return static_cast<int>(n);
    });
    Optional(v, path, "fan_aperture_deg", s.fan_aperture_rad,
             [&](const Json& x, const std::string& p) {
               return DegToRad(InRange(x, p, "fan aperture in degrees", kFanAperture_deg));
             });
    return s;
  }

  RobotDef Robot(const Json& v, const std::string& path) const {
    ExpectObject(v, path, "a robot object");
    CheckKeys(v, path,
              {"radius", "mass", "wheel_base", "wheel_radius", "encoder_counts_per_rev",
               "max_speed", "cruise_speed", "motor_torque_limit", "wheel_inertia",
               "caster_weight_fraction", "sensor_rate_hz", "encoder_rate_hz", "sensors"});
    RobotDef r;
    auto in = [&](const std::string& what, const Limit& limit) {
      return [&, what, limit](const Json& x, const std::string& p) {
        return InRange(x, p, what, limit);
      };
    };
    Optional(v, path, "radius", r.radius_m, in("body radius in metres", kRobotRadius_m));
    Optional(v, path, "mass", r.mass_kg, in("mass in kg", kRobotMass_kg));
    Optional(v, path, "wheel_base", r.wheel_base_m, in("wheel base in metres", kWheelBase_m));
    Optional(v, path, "wheel_radius", r.wheel_radius_m,
             in("wheel radius in metres", kWheelRadius_m));
    Optional(v, path, "encoder_counts_per_rev", r.encoder_counts_per_rev,
             in("encoder counts per wheel revolution", kEncoderCountsPerRev));
    Optional(v, path, "max_speed", r.max_speed_m_s, in("top speed in m/s", kRobotSpeed_m_s));
    Optional(v, path, "cruise_speed", r.cruise_speed_m_s,
             in("cruise speed in m/s", kRobotSpeed_m_s));
    Optional(v, path, "motor_torque_limit", r.motor_torque_limit_n_m,
             in("motor torque limit in N·m", kMotorTorque_n_m));
    Optional(v, path, "wheel_inertia", r.wheel_inertia_kg_m2,
             in("wheel inertia in kg·m²", kWheelInertia_kg_m2));
    Optional(v, path, "caster_weight_fraction", r.caster_weight_fraction,
             in("caster weight fraction", kCasterWeightFraction));
    Optional(v, path, "encoder_rate_hz", r.encoder_rate_hz,
             in("encoder rate in Hz", kEncoderRate_hz));
    Optional(v, path, "sensor_rate_hz", r.sensor_rate_hz, in("sensor rate in Hz", kSensorRate_hz));
    if (r.wheel_base_m > 2.0 * r.radius_m) {
      Fail(Child(path, "wheel_base"), "expected wheel base <= body diameter (" +
                                          FormatNumber(2.0 * r.radius_m) + " m), got " +
                                          FormatNumber(r.wheel_base_m));
    }
    if (r.cruise_speed_m_s > r.max_speed_m_s) {
      Fail(Child(path, "cruise_speed"), "expected cruise speed <= max_speed (" +
                                            FormatNumber(r.max_speed_m_s) + " m/s), got " +
                                            FormatNumber(r.cruise_speed_m_s));
    }
    // A scan every k-th encoder interval, k whole.
    const double ratio = r.encoder_rate_hz / r.sensor_rate_hz;
    if (ratio < 1.0 - 1e-9 || std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
      std::string examples;
      for (int k : {1, 2, 4, 5, 10}) {
        examples += (examples.empty() ? "" : k == 10 ? " or " : ", ") +
                    FormatNumber(r.encoder_rate_hz / k);
      }
      Fail(Child(path, "sensor_rate_hz"),
           "expected a sensor rate that divides the encoder rate (" +
               FormatNumber(r.encoder_rate_hz) + " Hz) a whole number of times, e.g. " +
               examples + ", got " + FormatNumber(r.sensor_rate_hz));
    }
    if (v.contains("sensors")) {
      const std::string sensors_path = Child(path, "sensors");
      const Json& sensors = v["sensors"];
      ExpectArray(sensors, sensors_path, "an array of sensors", kMaxSensors, "sensors");
      for (std::size_t i = 0; i < sensors.size(); ++i) {
        r.sensors.push_back(Sensor(sensors[i], Child(sensors_path, i), r.radius_m));
      }
    }
    return r;
  }

  std::string file_;
  std::size_t points_total_{0};  // points read so far (kMaxWorldPoints)
};

}  // namespace

World ReadWorldDocument(const Json& root, const std::string& source_name) {
  return Reader(source_name).Document(root);
}

}  // namespace irslam::worlds
