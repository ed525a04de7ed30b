#include "engine/simulation.h"

#include <box2d/box2d.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/angle.h"
#include "core/random.h"
#include "engine/convex_pieces.h"
#include "engine/ir_sensor.h"
#include "engine/wheel.h"

// Box2D 2.4 times every b2World::Step for its b2Profile (b2World::GetProfile, which irslam
// never reads) with b2Timer, i.e. about ten gettimeofday calls per physics step: 12 % of the
// loop's CPU in the largest shipped apartment (perf, `bench/loop_profile
// apartments/r2v_07343bab_complex scenario 3 dense vacuum`). These definitions take the place
// of the shared library's (ELF symbol interposition: the executable's definition of an
// exported symbol wins, as an executable's malloc does), so the timers cost nothing and the
// profile reads zero. Nothing the simulation computes depends on them.
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const { return 0.0f; }

namespace irslam::engine {
namespace {

constexpr double kGravity_m_s2 = 9.81;
// Caster position on the chassis, as a fraction of the radius behind the centre.
constexpr double kCasterBehind = 0.7;

// Fixture user data: what a fixture belongs to, packed as kind | (index << 2).
enum class FixtureKind : std::uintptr_t { kRobot = 1, kWall = 2, kObstacle = 3 };

std::uintptr_t Tag(FixtureKind kind, int index) {
  return static_cast<std::uintptr_t>(kind) | (static_cast<std::uintptr_t>(index) << 2);
}
FixtureKind KindOf(b2Fixture* f) {
  return static_cast<FixtureKind>(f->GetUserData().pointer & 3u);
}
int IndexOf(b2Fixture* f) { return static_cast<int>(f->GetUserData().pointer >> 2); }

b2Vec2 ToB2(Vec2 v) { return {static_cast<float>(v.x), static_cast<float>(v.y)}; }
Vec2 FromB2(const b2Vec2& v) { return {v.x, v.y}; }

// Even–odd point-in-polygon test.
bool InsidePolygon(const std::vector<Vec2>& poly, Vec2 p) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 a = poly[i], b = poly[j];
    if ((a.y > p.y) != (b.y > p.y) && p.x < (b.x - a.x) * (p.y - a.y) / (b.y - a.y) + a.x) {
      inside = !inside;
    }
  }
  return inside;
}

// Nearest hit along a ray, skipping the robot. Box2D reports fixtures in no fixed order:
// returning the fraction clips the ray so the last report is the closest.
class ClosestHitCallback : public b2RayCastCallback {
 public:
  float ReportFixture(b2Fixture* fixture, const b2Vec2& point, const b2Vec2& /*normal*/,
                      float fraction) override {
    if (KindOf(fixture) == FixtureKind::kRobot) return -1.0f;
    if (!hit_ || fraction < hit_->fraction) {
      RayHit h;
      h.fraction = fraction;
      h.point = FromB2(point);
      if (KindOf(fixture) == FixtureKind::kObstacle) {
        h.obstacle = IndexOf(fixture);
        h.circle = fixture->GetShape()->GetType() == b2Shape::e_circle;
      }
      hit_ = h;
    }
    return fraction;
  }
  const std::optional<RayHit>& hit() const { return hit_; }

 private:
  std::optional<RayHit> hit_;
};

class Box2dRayCaster : public RayCaster {
 public:
  explicit Box2dRayCaster(const b2World& world) : world_(world) {}
  std::optional<RayHit> CastRay(Vec2 from, Vec2 to) const override {
    ClosestHitCallback callback;
    world_.RayCast(&callback, ToB2(from), ToB2(to));
    return callback.hit();
  }

 private:
  const b2World& world_;
};

WheelDef MakeWheelDef(const worlds::RobotDef& robot, double radius_error) {
  WheelDef w;
  w.radius_m = robot.wheel_radius_m * (1.0 + radius_error);
  w.nominal_radius_m = robot.wheel_radius_m;
  w.inertia_kg_m2 = robot.wheel_inertia_kg_m2;
  w.torque_limit_n_m = robot.motor_torque_limit_n_m;
  w.encoder_counts_per_rev = robot.encoder_counts_per_rev;
  return w;
}

// Whole number of `fine` periods per `coarse` period, or throws.
int WholeRatio(double fine_hz, double coarse_hz, const std::string& what) {
  if (!(fine_hz > 0.0) || !(coarse_hz > 0.0) || !std::isfinite(fine_hz) ||
      !std::isfinite(coarse_hz)) {
    throw std::invalid_argument("simulation: " + what + ": rates must be positive and finite");
  }
  const double ratio = fine_hz / coarse_hz;
  const double rounded = std::round(ratio);
  if (rounded < 1.0 || std::abs(ratio - rounded) > 1e-9 * ratio) {
    throw std::invalid_argument("simulation: " + what + ": expected a whole ratio, got " +
                                std::to_string(fine_hz) + " / " + std::to_string(coarse_hz));
  }
  return static_cast<int>(rounded);
}

worlds::World WithSensors(worlds::World world) {
  if (world.robot.sensors.empty()) world.robot.sensors = worlds::DefaultSensors(world.robot.radius_m);
  return world;
}

}  // namespace

struct Simulation::Impl {
  Impl(const worlds::World& w, const SimulationDef& d)
      : world(WithSensors(w)),
        def(d),
        true_map(worlds::ComputeTrueMap(world)),
        b2world(b2Vec2(0.0f, 0.0f)),
        left(MakeWheelDef(world.robot, d.wheel_radius_error_left)),
        right(MakeWheelDef(world.robot, d.wheel_radius_error_right)),
        noise(d.seed, "ir_noise"),
        dropout(d.seed, "ir_dropout") {
    const worlds::RobotDef& robot = world.robot;
    if (!(robot.radius_m > 0.0) || !(robot.mass_kg > 0.0) || !(robot.wheel_base_m > 0.0) ||
        !(robot.wheel_radius_m > 0.0) || !(robot.wheel_inertia_kg_m2 > 0.0) ||
        !(robot.caster_weight_fraction >= 0.0 && robot.caster_weight_fraction < 1.0)) {
      throw std::invalid_argument("simulation: robot: sizes, mass and inertia must be positive");
    }
    if (!(def.wheel_radius_error_left > -1.0) || !(def.wheel_radius_error_right > -1.0)) {
      throw std::invalid_argument("simulation: wheel_radius_error: expected a value above -1");
    }
    steps_per_frame = WholeRatio(def.physics_rate_hz, robot.encoder_rate_hz,
                                 "physics_rate_hz / robot.encoder_rate_hz");
    frames_per_scan = WholeRatio(robot.encoder_rate_hz, robot.sensor_rate_hz,
                                 "robot.encoder_rate_hz / robot.sensor_rate_hz");
    dt_s = 1.0 / def.physics_rate_hz;
    for (const auto& s : robot.sensors) sensors.emplace_back(s);
    BuildStatics();
    BuildRobot(def.start.value_or(world.start));
    UpdateTruth();
  }

  void BuildStatics() {
    b2BodyDef body_def;
    body_def.type = b2_staticBody;
    ground = b2world.CreateBody(&body_def);
    auto add_polygon = [&](const ConvexPolygon& piece, std::uintptr_t tag) {
      b2Vec2 vs[b2_maxPolygonVertices];
      for (std::size_t i = 0; i < piece.size(); ++i) vs[i] = ToB2(piece[i]);
      b2PolygonShape shape;
      shape.Set(vs, static_cast<int32>(piece.size()));
      b2FixtureDef fd;
      fd.shape = &shape;
      fd.friction = static_cast<float>(def.wall_friction);
      fd.userData.pointer = tag;
      ground->CreateFixture(&fd);
    };
    for (std::size_t w = 0; w < world.walls.size(); ++w) {
      for (const auto& piece : WallPieces(world.walls[w])) {
        add_polygon(piece, Tag(FixtureKind::kWall, static_cast<int>(w)));
      }
    }
    for (std::size_t o = 0; o < world.obstacles.size(); ++o) {
      const auto& obstacle = world.obstacles[o];
      const std::uintptr_t tag = Tag(FixtureKind::kObstacle, static_cast<int>(o));
      if (obstacle.is_circle()) {
        b2CircleShape shape;
        shape.m_p = ToB2(*obstacle.circle_center);
        shape.m_radius = static_cast<float>(obstacle.circle_radius_m);
        b2FixtureDef fd;
        fd.shape = &shape;
        fd.friction = static_cast<float>(def.wall_friction);
        fd.userData.pointer = tag;
        ground->CreateFixture(&fd);
      } else {
        for (const auto& piece : DecomposeSimplePolygon(obstacle.polygon)) add_polygon(piece, tag);
      }
    }
  }

  void BuildRobot(const Pose2& pose) {
    const worlds::RobotDef& r = world.robot;
    b2BodyDef body_def;
    body_def.type = b2_dynamicBody;
    body_def.position = b2Vec2(static_cast<float>(pose.x), static_cast<float>(pose.y));
    body_def.angle = static_cast<float>(pose.theta_rad);
    body_def.allowSleep = false;
    robot_body = b2world.CreateBody(&body_def);
    b2CircleShape shape;
    shape.m_radius = static_cast<float>(r.radius_m);
    b2FixtureDef fd;
    fd.shape = &shape;
    fd.density = static_cast<float>(r.mass_kg / (kPi * r.radius_m * r.radius_m));
    fd.friction = static_cast<float>(def.wall_friction);
    fd.restitution = 0.0f;
    fd.userData.pointer = Tag(FixtureKind::kRobot, 0);
    robot_body->CreateFixture(&fd);
  }

  double FrictionAt(Vec2 p) const {
    double mu = world.floor.friction;
    for (const auto& patch : world.floor.patches) {
      if (patch.polygon.size() >= 3 && InsidePolygon(patch.polygon, p)) mu = patch.friction;
    }
    return mu;
  }

  // One Box2D step with the wheel and caster forces applied. Returns true if a wheel slipped.
  bool PhysicsStep(const WheelCommand& command) {
    const worlds::RobotDef& r = world.robot;
    const double mass = robot_body->GetMass();
    const double inertia = robot_body->GetInertia();
    const double half_base = 0.5 * r.wheel_base_m;
    const double weight = mass * kGravity_m_s2;
    const double wheel_normal = weight * (1.0 - r.caster_weight_fraction) / 2.0;
    // Effective mass at a wheel for a longitudinal force: 1/m + (b/2)²/I.
    const double mass_long = 1.0 / (1.0 / mass + half_base * half_base / inertia);
    const b2Vec2 forward = robot_body->GetWorldVector(b2Vec2(1.0f, 0.0f));
    const b2Vec2 lateral = robot_body->GetWorldVector(b2Vec2(0.0f, 1.0f));
    bool slipping = false;
    auto drive = [&](Wheel& wheel, double command_m_s, double y_m) {
      const b2Vec2 p = robot_body->GetWorldPoint(b2Vec2(0.0f, static_cast<float>(y_m)));
      const b2Vec2 v = robot_body->GetLinearVelocityFromWorldPoint(p);
      WheelContact contact;
      contact.v_long_m_s = b2Dot(v, forward);
      contact.v_lat_m_s = b2Dot(v, lateral);
      contact.normal_n = wheel_normal;
      contact.friction = FrictionAt(FromB2(p));
      contact.mass_long_kg = mass_long;
      contact.mass_lat_kg = 0.5 * mass;
      const WheelForce f = wheel.Step(command_m_s, contact, dt_s);
      slipping = slipping || f.slipping;
      const b2Vec2 force = static_cast<float>(f.long_n) * forward + static_cast<float>(f.lat_n) * lateral;
      robot_body->ApplyForce(force, p, true);
    };
    drive(left, command.left_m_s, half_base);
    drive(right, command.right_m_s, -half_base);

    // Caster rolling resistance F = −c·N_c·v̂ (linear below 1 cm/s so rest stays rest).
    const double caster_normal = weight * r.caster_weight_fraction;
    if (caster_normal > 0.0 && def.caster_rolling_coefficient > 0.0) {
      const b2Vec2 p = robot_body->GetWorldPoint(
          b2Vec2(static_cast<float>(-kCasterBehind * r.radius_m), 0.0f));
      const b2Vec2 v = robot_body->GetLinearVelocityFromWorldPoint(p);
      const double speed = v.Length();
      const double scale = def.caster_rolling_coefficient * caster_normal / std::max(speed, 0.01);
      robot_body->ApplyForce(static_cast<float>(-scale) * v, p, true);
    }

    const b2Vec2 before = robot_body->GetPosition();
    b2world.Step(static_cast<float>(dt_s), def.velocity_iterations, def.position_iterations);
    distance_m += (robot_body->GetPosition() - before).Length();
    ++physics_steps;
    return slipping;
  }

  // Front-half and any contact with solid geometry.
  void SenseContacts(bool* front, bool* any) const {
    *front = false;
    *any = false;
    const b2Vec2 centre = robot_body->GetPosition();
    const b2Vec2 forward = robot_body->GetWorldVector(b2Vec2(1.0f, 0.0f));
    for (const b2ContactEdge* edge = robot_body->GetContactList(); edge; edge = edge->next) {
      const b2Contact* c = edge->contact;
      if (!c->IsTouching()) continue;
      *any = true;
      b2WorldManifold manifold;
      c->GetWorldManifold(&manifold);
      for (int32 i = 0; i < c->GetManifold()->pointCount; ++i) {
        if (b2Dot(manifold.points[i] - centre, forward) > 0.0f) *front = true;
      }
    }
  }

  void UpdateTruth() {
    const b2Vec2 p = robot_body->GetPosition();
    truth.time_s = time_s();
    truth.pose = {p.x, p.y, WrapAngle(robot_body->GetAngle())};
    truth.velocity_m_s = FromB2(robot_body->GetLinearVelocity());
    truth.omega_rad_s = robot_body->GetAngularVelocity();
    truth.wheel_angle_left_rad = left.angle_rad();
    truth.wheel_angle_right_rad = right.angle_rad();
    bool front = false;
    SenseContacts(&front, &truth.in_contact);
    bumper = front;
  }

  SensorFrame Step(const WheelCommand& command) {
    bool slipping = false;
    for (int i = 0; i < steps_per_frame; ++i) slipping = PhysicsStep(command) || slipping;
    ++frames;
    const bool was_bumped = bumper;
    UpdateTruth();
    truth.wheel_slipping = slipping;
    truth.beams.clear();
    if (bumper && !was_bumped) ++bumps;

    SensorFrame frame;
    frame.time_s = truth.time_s;
    frame.ticks_left = left.TakeTicks();
    frame.ticks_right = right.TakeTicks();
    frame.bumper = bumper;
    if (frames % frames_per_scan == 0) {
      const Box2dRayCaster caster(b2world);
      for (const IrSensor& sensor : sensors) {
        const IrTruth t = sensor.Trace(truth.pose, caster);
        frame.ranges.push_back(sensor.Read(t, noise, dropout));
        BeamTruth beam;
        beam.hit = t.hit;
        beam.true_range_m = t.range_m;
        beam.point = t.point;
        beam.obstacle = t.obstacle;
        beam.clutter = t.circle;
        if (t.hit && !t.circle) beam.true_wall = worlds::NearestTrueWall(true_map, t.point);
        truth.beams.push_back(beam);
      }
    }
    return frame;
  }

  void Reset(const Pose2& pose) {
    robot_body->SetTransform(b2Vec2(static_cast<float>(pose.x), static_cast<float>(pose.y)),
                             static_cast<float>(pose.theta_rad));
    robot_body->SetLinearVelocity(b2Vec2(0.0f, 0.0f));
    robot_body->SetAngularVelocity(0.0f);
    left.Stop();
    right.Stop();
    UpdateTruth();
  }

  double time_s() const { return static_cast<double>(physics_steps) / def.physics_rate_hz; }

  worlds::World world;
  SimulationDef def;
  worlds::TrueMap true_map;
  b2World b2world;
  b2Body* ground{nullptr};
  b2Body* robot_body{nullptr};
  Wheel left, right;
  std::vector<IrSensor> sensors;
  RandomStream noise, dropout;
  int steps_per_frame{2};
  int frames_per_scan{5};
  double dt_s{0.005};
  std::int64_t physics_steps{0};
  std::int64_t frames{0};
  double distance_m{0.0};
  int bumps{0};
  bool bumper{false};
  TruthFrame truth;
};

Simulation::Simulation(const worlds::World& world, const SimulationDef& def)
    : impl_(std::make_unique<Impl>(world, def)) {}
Simulation::~Simulation() = default;

SensorFrame Simulation::Step(const WheelCommand& command) { return impl_->Step(command); }
void Simulation::Reset(const Pose2& world_from_robot) { impl_->Reset(world_from_robot); }
const TruthFrame& Simulation::truth() const { return impl_->truth; }
const worlds::TrueMap& Simulation::true_map() const { return impl_->true_map; }
const worlds::World& Simulation::world() const { return impl_->world; }
std::int64_t Simulation::physics_steps() const { return impl_->physics_steps; }
std::int64_t Simulation::frames() const { return impl_->frames; }
double Simulation::time_s() const { return impl_->time_s(); }
double Simulation::distance_m() const { return impl_->distance_m; }
int Simulation::bumps() const { return impl_->bumps; }
double Simulation::FrictionAt(Vec2 p) const { return impl_->FrictionAt(p); }

}  // namespace irslam::engine
