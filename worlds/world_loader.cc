#include "worlds/world_loader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string_view>

#include "core/angle.h"
#include "worlds/polygon.h"
#include "worlds/true_map.h"

namespace irslam::worlds {
namespace {

using Json = nlohmann::json;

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

// "1.5", "\"3,2\"", "[1, 2, 3]", cut to a readable length.
std::string Describe(const Json& value) {
  std::string text = value.dump();
  if (text.size() > 40) text = text.substr(0, 37) + "...";
  if (value.is_null()) return "null";
  if (value.is_boolean()) return "boolean " + text;
  if (value.is_object()) return "an object " + text;
  return text;
}

std::string FormatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

// 1-based line and column of byte offset `byte` in text.
std::pair<int, int> LineColumn(const std::string& text, std::size_t byte) {
  int line = 1, column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return {line, column};
}

// Builds the DOM like nlohmann's own parser, and keeps the JSON pointer of the value being
// read so that a syntax or overflow error can name where it happened.
class TrackingSax : public nlohmann::json_sax<Json> {
 public:
  explicit TrackingSax(Json& root) : dom_(root, /*allow_exceptions=*/false) {}

  bool null() override { return Value(dom_.null()); }
  bool boolean(bool v) override { return Value(dom_.boolean(v)); }
  bool number_integer(number_integer_t v) override { return Value(dom_.number_integer(v)); }
  bool number_unsigned(number_unsigned_t v) override { return Value(dom_.number_unsigned(v)); }
  bool number_float(number_float_t v, const string_t& s) override {
    return Value(dom_.number_float(v, s));
  }
  bool string(string_t& v) override { return Value(dom_.string(v)); }
  bool binary(binary_t& v) override { return Value(dom_.binary(v)); }
  bool start_object(std::size_t n) override {
    BeginValue();
    stack_.push_back({true, 0, ""});
    return dom_.start_object(n);
  }
  bool key(string_t& k) override {
    Level& level = stack_.back();
    level.key = k;
    // nlohmann keeps the last of repeated keys; a world file must not say two things.
    if (std::find(level.seen.begin(), level.seen.end(), k) != level.seen.end()) {
      duplicate_path_ = Path();
      duplicate_key_ = k;
      return false;
    }
    level.seen.push_back(k);
    return dom_.key(k);
  }
  bool end_object() override {
    stack_.pop_back();
    return dom_.end_object();
  }
  bool start_array(std::size_t n) override {
    BeginValue();
    stack_.push_back({false, -1, ""});
    return dom_.start_array(n);
  }
  bool end_array() override {
    stack_.pop_back();
    return dom_.end_array();
  }
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    error_position_ = position;
    error_token_ = last_token;
    error_id_ = ex.id;
    // Strip nlohmann's "[json.exception.parse_error.101] parse error at line 1, column 2: ".
    std::string what = ex.what();
    const std::size_t colon = what.rfind(": ");
    error_message_ = colon == std::string::npos ? what : what.substr(colon + 2);
    error_path_ = Path();
    return false;
  }

  std::size_t error_position() const { return error_position_; }
  const std::string& error_message() const { return error_message_; }
  const std::string& error_token() const { return error_token_; }
  const std::string& error_path() const { return error_path_; }
  int error_id() const { return error_id_; }
  const std::string& duplicate_path() const { return duplicate_path_; }
  const std::string& duplicate_key() const { return duplicate_key_; }

 private:
  struct Level {
    bool object;
    int index;                        // arrays: index of the current element
    std::string key;                  // objects: the current key
    std::vector<std::string> seen{};  // objects: keys so far
  };

  void BeginValue() {
    if (!stack_.empty() && !stack_.back().object) ++stack_.back().index;
  }
  bool Value(bool ok) {
    BeginValue();
    return ok;
  }
  std::string Path() const {
    std::string path;
    for (const Level& level : stack_) {
      path += "/";
      path += level.object ? level.key : std::to_string(std::max(level.index, 0));
    }
    return path.empty() ? "/" : path;
  }

  // nlohmann's own DOM builder (what json::parse uses), so the tree is the same as parse's.
  nlohmann::detail::json_sax_dom_parser<Json> dom_;
  std::vector<Level> stack_;
  std::size_t error_position_{0};
  std::string error_message_, error_token_, error_path_;
  std::string duplicate_path_, duplicate_key_;
  int error_id_{0};
};

// Reads one world document strictly; every failure names file, JSON path and expectation.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const std::string& path, const std::string& message) const {
    throw WorldError(file_ + ": " + path + ": " + message);
  }

  static std::string Child(const std::string& path, const std::string& key) {
    return (path == "/" ? "" : path) + "/" + key;
  }
  static std::string Child(const std::string& path, std::size_t index) {
    return Child(path, std::to_string(index));
  }

  void ExpectObject(const Json& v, const std::string& path, const std::string& what) const {
    if (!v.is_object()) Fail(path, "expected " + what + ", got " + Describe(v));
  }

  // Rejects keys outside `allowed`, suggesting the closest allowed key.
  void CheckKeys(const Json& obj, const std::string& path,
                 std::initializer_list<std::string_view> allowed) const {
    for (const auto& [key, value] : obj.items()) {
      if (std::find(allowed.begin(), allowed.end(), key) != allowed.end()) continue;
      std::string_view best;
      int best_distance = 1 << 30;
      for (std::string_view candidate : allowed) {
        const int d = EditDistance(key, candidate);
        if (d < best_distance) {
          best_distance = d;
          best = candidate;
        }
      }
      std::string message = "unknown key \"" + key + "\"";
      const int limit = std::max<int>(2, static_cast<int>(best.size()) / 3);
      if (!best.empty() && best_distance <= limit) {
        message += " (did you mean \"" + std::string(best) + "\"?)";
      }
      message += "; expected one of:";
      for (std::string_view candidate : allowed) {
        message += ' ';
        message.append(candidate);
      }
      Fail(Child(path, key), message);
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
    if (!v.is_number()) Fail(path, "expected " + what + ", got " + Describe(v));
    const double x = v.get<double>();
    if (!std::isfinite(x)) Fail(path, "expected a finite number (" + what + "), got " + v.dump());
    return x;
  }

  double Positive(const Json& v, const std::string& path, const std::string& what) const {
    const double x = Number(v, path, what);
    if (!(x > 0.0)) Fail(path, "expected " + what + " > 0, got " + FormatNumber(x));
    return x;
  }

  double InRange(const Json& v, const std::string& path, const std::string& what, double lo,
                 double hi) const {
    const double x = Number(v, path, what);
    if (x < lo || x > hi) {
      Fail(path, "expected " + what + " in [" + FormatNumber(lo) + ", " + FormatNumber(hi) +
                     "], got " + FormatNumber(x));
    }
    return x;
  }

  // Reads obj[key] with `read` when present, else keeps `value`.
  template <typename T, typename F>
  void Optional(const Json& obj, const std::string& path, const std::string& key, T& value,
                F read) const {
    const auto it = obj.find(key);
    if (it != obj.end()) value = read(*it, Child(path, key));
  }

  std::string String(const Json& v, const std::string& path, const std::string& what) const {
    if (!v.is_string()) Fail(path, "expected " + what + ", got " + Describe(v));
    return v.get<std::string>();
  }

  bool Bool(const Json& v, const std::string& path, const std::string& what) const {
    if (!v.is_boolean()) Fail(path, "expected " + what + " (true or false), got " + Describe(v));
    return v.get<bool>();
  }

  Vec2 Point(const Json& v, const std::string& path) const {
    const std::string what = "[x, y] in metres";
    if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number()) {
      Fail(path, "expected " + what + ", got " + Describe(v));
    }
    return {Number(v[0], Child(path, 0), "x in metres"),
            Number(v[1], Child(path, 1), "y in metres")};
  }

  std::vector<Vec2> Points(const Json& v, const std::string& path, std::size_t min_points,
                           const std::string& what) const {
    if (!v.is_array()) Fail(path, "expected " + what + ", got " + Describe(v));
    if (v.size() < min_points) {
      Fail(path, "expected " + what + " with at least " + std::to_string(min_points) +
                     " points, got " + std::to_string(v.size()));
    }
    std::vector<Vec2> points;
    for (std::size_t i = 0; i < v.size(); ++i) points.push_back(Point(v[i], Child(path, i)));
    return points;
  }

  // A simple polygon with at least 3 points and non-zero area.
  std::vector<Vec2> Polygon(const Json& v, const std::string& path) const {
    std::vector<Vec2> polygon = Points(v, path, 3, "a polygon [[x, y], ...]");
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

  WallDef Wall(const Json& v, const std::string& path) const {
    ExpectObject(v, path, "a wall object {\"points\", \"closed\", \"thickness\"}");
    CheckKeys(v, path, {"points", "closed", "thickness"});
    WallDef wall;
    Optional(v, path, "closed", wall.closed,
             [&](const Json& x, const std::string& p) { return Bool(x, p, "closed"); });
    const std::string points_path = Child(path, "points");
    wall.points = Points(
        Require(v, path, "points", "a polyline [[x, y], ...]"), points_path, wall.closed ? 3 : 2,
        wall.closed ? "a closed polyline [[x, y], ...]" : "a polyline [[x, y], ...]");
    for (std::size_t i = 1; i < wall.points.size(); ++i) {
      if (wall.points[i] == wall.points[i - 1]) {
        Fail(Child(points_path, i),
             "expected a point distinct from the previous one, got a repeat");
      }
    }
    if (wall.closed) {
      CheckSimple(wall.points, true, points_path, "closed wall");
      if (std::abs(SignedArea(wall.points)) < 1e-12) {
        Fail(points_path, "expected a closed wall enclosing an area, got one of zero area");
      }
    }
    Optional(v, path, "thickness", wall.thickness_m, [&](const Json& x, const std::string& p) {
      return Positive(x, p, "thickness in metres");
    });
    return wall;
  }

  ObstacleDef Obstacle(const Json& v, const std::string& path) const {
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
    obstacle.circle_radius_m = Positive(Require(circle, circle_path, "radius", "radius in metres"),
                                        Child(circle_path, "radius"), "radius in metres");
    return obstacle;
  }

  FloorDef Floor(const Json& v, const std::string& path) const {
    ExpectObject(v, path, "a floor object {\"friction\", \"patches\"}");
    CheckKeys(v, path, {"friction", "patches"});
    FloorDef floor;
    Optional(v, path, "friction", floor.friction, [&](const Json& x, const std::string& p) {
      return InRange(x, p, "friction coefficient", 0.0, 2.0);
    });
    if (v.contains("patches")) {
      const std::string patches_path = Child(path, "patches");
      const Json& patches = v["patches"];
      if (!patches.is_array())
        Fail(patches_path, "expected an array of patches, got " + Describe(patches));
      for (std::size_t i = 0; i < patches.size(); ++i) {
        const std::string p = Child(patches_path, i);
        const Json& patch = patches[i];
        ExpectObject(patch, p, "a patch {\"name\", \"polygon\", \"friction\"}");
        CheckKeys(patch, p, {"name", "polygon", "friction"});
        FloorPatch fp;
        fp.name = "patch " + std::to_string(i);
        Optional(patch, p, "name", fp.name, [&](const Json& x, const std::string& q) {
          return String(x, q, "a name string");
        });
        fp.polygon =
            Polygon(Require(patch, p, "polygon", "a polygon [[x, y], ...]"), Child(p, "polygon"));
        fp.friction = InRange(Require(patch, p, "friction", "friction coefficient in [0, 2]"),
                              Child(p, "friction"), "friction coefficient", 0.0, 2.0);
        floor.patches.push_back(std::move(fp));
      }
    }
    return floor;
  }

  Pose2 Start(const Json& v, const std::string& path) const {
    ExpectObject(v, path, "a start pose {\"x\", \"y\", \"heading_deg\"}");
    CheckKeys(v, path, {"x", "y", "heading_deg"});
    Pose2 start;
    start.x = Number(Require(v, path, "x", "x in metres"), Child(path, "x"), "x in metres");
    start.y = Number(Require(v, path, "y", "y in metres"), Child(path, "y"), "y in metres");
    double heading_deg = 0.0;
    Optional(v, path, "heading_deg", heading_deg, [&](const Json& x, const std::string& p) {
      return Number(x, p, "heading in degrees");
    });
    start.theta_rad = WrapAngle(DegToRad(heading_deg));
    return start;
  }

  IrSensorDef Sensor(const Json& v, const std::string& path, double robot_radius_m) const {
    ExpectObject(v, path, "a sensor object");
    CheckKeys(v, path,
              {"x", "y", "heading_deg", "min_range", "max_range", "noise_rel", "dropout",
               "fan_rays", "fan_aperture_deg"});
    IrSensorDef s;
    s.robot_from_sensor.x = Number(Require(v, path, "x", "mount x in metres (robot frame)"),
                                   Child(path, "x"), "mount x in metres");
    s.robot_from_sensor.y = Number(Require(v, path, "y", "mount y in metres (robot frame)"),
                                   Child(path, "y"), "mount y in metres");
    s.robot_from_sensor.theta_rad = WrapAngle(
        DegToRad(Number(Require(v, path, "heading_deg", "beam heading in degrees (robot frame)"),
                        Child(path, "heading_deg"), "beam heading in degrees")));
    const double mount_radius = std::hypot(s.robot_from_sensor.x, s.robot_from_sensor.y);
    if (mount_radius > robot_radius_m * (1.0 + 1e-9) + 1e-9) {
      Fail(path, "expected the mount point within the robot body (radius " +
                     FormatNumber(robot_radius_m) + " m), got one at " +
                     FormatNumber(mount_radius) + " m from the centre");
    }
    auto positive = [&](const std::string& what) {
      return [&, what](const Json& x, const std::string& p) { return Positive(x, p, what); };
    };
    Optional(v, path, "min_range", s.min_range_m, positive("min_range in metres"));
    Optional(v, path, "max_range", s.max_range_m, positive("max_range in metres"));
    if (!(s.max_range_m > s.min_range_m)) {
      Fail(Child(path, "max_range"), "expected max_range > min_range (" +
                                         FormatNumber(s.min_range_m) + " m), got " +
                                         FormatNumber(s.max_range_m));
    }
    Optional(v, path, "noise_rel", s.noise_rel, [&](const Json& x, const std::string& p) {
      return InRange(x, p, "relative noise sigma/d", 0.0, 1.0);
    });
    Optional(v, path, "dropout", s.dropout, [&](const Json& x, const std::string& p) {
      return InRange(x, p, "dropout probability", 0.0, 1.0);
    });
    Optional(v, path, "fan_rays", s.fan_rays, [&](const Json& x, const std::string& p) {
      if (!x.is_number_integer() || x.get<long long>() < 1 || x.get<long long>() > 64) {
        Fail(p, "expected an integer number of rays in [1, 64], got " + Describe(x));
      }
      return static_cast<int>(x.get<long long>());
    });
    Optional(v, path, "fan_aperture_deg", s.fan_aperture_rad,
             [&](const Json& x, const std::string& p) {
               return DegToRad(InRange(x, p, "fan aperture in degrees", 0.0, 90.0));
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
    auto positive = [&](const std::string& what) {
      return [&, what](const Json& x, const std::string& p) { return Positive(x, p, what); };
    };
    Optional(v, path, "radius", r.radius_m, positive("body radius in metres"));
    Optional(v, path, "mass", r.mass_kg, positive("mass in kg"));
    Optional(v, path, "wheel_base", r.wheel_base_m, positive("wheel base in metres"));
    Optional(v, path, "wheel_radius", r.wheel_radius_m, positive("wheel radius in metres"));
    Optional(v, path, "encoder_counts_per_rev", r.encoder_counts_per_rev,
             positive("encoder counts per wheel revolution"));
    Optional(v, path, "max_speed", r.max_speed_m_s, positive("top speed in m/s"));
    Optional(v, path, "cruise_speed", r.cruise_speed_m_s, positive("cruise speed in m/s"));
    Optional(v, path, "motor_torque_limit", r.motor_torque_limit_n_m,
             positive("motor torque limit in N·m"));
    Optional(v, path, "wheel_inertia", r.wheel_inertia_kg_m2, positive("wheel inertia in kg·m²"));
    Optional(v, path, "caster_weight_fraction", r.caster_weight_fraction,
             [&](const Json& x, const std::string& p) {
               const double f = InRange(x, p, "caster weight fraction", 0.0, 1.0);
               if (f >= 1.0)
                 Fail(p, "expected caster weight fraction < 1 (the wheels need weight), got 1");
               return f;
             });
    Optional(v, path, "sensor_rate_hz", r.sensor_rate_hz, positive("sensor rate in Hz"));
    Optional(v, path, "encoder_rate_hz", r.encoder_rate_hz, positive("encoder rate in Hz"));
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
    if (v.contains("sensors")) {
      const std::string sensors_path = Child(path, "sensors");
      const Json& sensors = v["sensors"];
      if (!sensors.is_array())
        Fail(sensors_path, "expected an array of sensors, got " + Describe(sensors));
      for (std::size_t i = 0; i < sensors.size(); ++i) {
        r.sensors.push_back(Sensor(sensors[i], Child(sensors_path, i), r.radius_m));
      }
    }
    return r;
  }

  World Document(const Json& root) const {
    ExpectObject(root, "/", "a world object {\"name\", \"walls\", \"start\", ...}");
    CheckKeys(root, "/", {"name", "description", "walls", "obstacles", "floor", "start", "robot"});
    World world;
    world.name = String(Require(root, "/", "name", "a name string"), "/name", "a name string");
    if (world.name.empty()) Fail("/name", "expected a non-empty name, got \"\"");
    Optional(root, "/", "description", world.description, [&](const Json& x, const std::string& p) {
      return String(x, p, "a description string");
    });
    const Json& walls = Require(root, "/", "walls", "an array of walls");
    if (!walls.is_array()) Fail("/walls", "expected an array of walls, got " + Describe(walls));
    for (std::size_t i = 0; i < walls.size(); ++i)
      world.walls.push_back(Wall(walls[i], Child("/walls", i)));
    if (root.contains("obstacles")) {
      const Json& obstacles = root["obstacles"];
      if (!obstacles.is_array())
        Fail("/obstacles", "expected an array of obstacles, got " + Describe(obstacles));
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
  std::string file_;
};

// Finds where the value at a JSON pointer (as the Reader spells it: raw keys, "/" for the
// root) starts in text that nlohmann has already accepted, by a small recursive scan.
class PointerLocator {
 public:
  PointerLocator(const std::string& text, const std::string& target)
      : text_(text), target_(target) {}

  std::optional<std::size_t> Find() {
    Value("/");
    return found_;
  }

 private:
  void Space() {
    while (i_ < text_.size() && std::isspace(static_cast<unsigned char>(text_[i_]))) ++i_;
  }
  std::string String() {  // at the opening quote; returns the decoded text (\uXXXX kept raw)
    std::string out;
    for (++i_; i_ < text_.size() && text_[i_] != '"'; ++i_) {
      if (text_[i_] == '\\' && i_ + 1 < text_.size()) {
        ++i_;
        const char c = text_[i_];
        out += c == 'n'   ? '\n'
               : c == 't' ? '\t'
               : c == 'r' ? '\r'
               : c == 'b' ? '\b'
               : c == 'f' ? '\f'
                          : c;
        if (c == 'u') out += "u";
      } else {
        out += text_[i_];
      }
    }
    ++i_;  // closing quote
    return out;
  }
  static std::string Child(const std::string& path, const std::string& key) {
    return (path == "/" ? "" : path) + "/" + key;
  }
  void Value(const std::string& path) {
    Space();
    if (i_ >= text_.size() || found_) return;
    if (path == target_) {
      found_ = i_;
      return;
    }
    const char c = text_[i_];
    if (c == '{') {
      ++i_;
      for (;;) {
        Space();
        if (i_ >= text_.size() || text_[i_] == '}') break;
        if (text_[i_] == ',') {
          ++i_;
          continue;
        }
        const std::string key = String();
        Space();
        ++i_;  // ':'
        Value(Child(path, key));
        if (found_) return;
      }
      ++i_;
    } else if (c == '[') {
      ++i_;
      for (std::size_t index = 0;; ++index) {
        Space();
        if (i_ >= text_.size() || text_[i_] == ']') break;
        if (text_[i_] == ',') ++i_;
        Space();
        if (i_ >= text_.size() || text_[i_] == ']') break;
        Value(Child(path, std::to_string(index)));
        if (found_) return;
      }
      ++i_;
    } else if (c == '"') {
      String();
    } else {
      while (i_ < text_.size() && !std::strchr(",]} \t\r\n", text_[i_])) ++i_;
    }
  }

  const std::string& text_;
  const std::string& target_;
  std::size_t i_{0};
  std::optional<std::size_t> found_;
};

// "FILE: /path: message" → "FILE: /path: message (line L, column C)" when /path is found.
std::string WithLocation(const std::string& message, const std::string& text,
                         const std::string& source_name) {
  const std::string prefix = source_name + ": /";
  if (message.rfind(prefix, 0) != 0) return message;
  const std::size_t path_begin = source_name.size() + 2;
  const std::size_t path_end = message.find(": ", path_begin);
  if (path_end == std::string::npos) return message;
  const std::string path = message.substr(path_begin, path_end - path_begin);
  const std::optional<std::size_t> at = PointerLocator(text, path).Find();
  if (!at) return message;
  const auto [line, column] = LineColumn(text, *at);
  return message + " (line " + std::to_string(line) + ", column " + std::to_string(column) + ")";
}

Json ParseJson(const std::string& text, const std::string& source_name) {
  Json root;
  TrackingSax sax(root);
  const bool ok = Json::sax_parse(text, &sax, Json::input_format_t::json, /*strict=*/true);
  if (!ok && !sax.duplicate_path().empty()) {
    throw WorldError(source_name + ": " + sax.duplicate_path() +
                     ": expected each key once per object, got \"" + sax.duplicate_key() +
                     "\" twice");
  }
  if (!ok) {
    const auto [line, column] =
        LineColumn(text, sax.error_position() == 0 ? 0 : sax.error_position() - 1);
    std::string message =
        source_name + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
    if (sax.error_id() == 406) {  // out_of_range.406: a number that overflows a double
      message += sax.error_path() + ": expected a finite number, got " + sax.error_token();
    } else {
      message += "JSON syntax error near " + sax.error_path() + ": " + sax.error_message();
    }
    throw WorldError(message);
  }
  return root;
}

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

World ParseWorld(const std::string& json_text, const std::string& source_name) {
  const Json root = ParseJson(json_text, source_name);
  try {
    World world = Reader(source_name).Document(root);
    ValidateWorldGeometry(world);
    return world;
  } catch (const WorldError& e) {
    throw WorldError(WithLocation(e.what(), json_text, source_name));
  }
}

World LoadWorld(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw WorldError(path + ": expected a world file, got a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw WorldError(path + ": cannot open the world file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw WorldError(path + ": cannot read the world file");
  return ParseWorld(text.str(), path);
}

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
  // when they differ from DefaultSensors), so written files follow future default changes.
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
  if (!SameSensors(r.sensors, DefaultSensors(r.radius_m))) {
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
