#include "wos/core/robot_profile.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include <Eigen/Geometry>

#include "wos/core/error.hpp"
#include "wos/core/yaml_reader.hpp"

namespace wos {

namespace fs = std::filesystem;

std::string toString(LimitSource s) {
  switch (s) {
    case LimitSource::Ctrlrange:
      return "ctrlrange";
    case LimitSource::Forcerange:
      return "forcerange";
    case LimitSource::Numeric:
      return "numeric";
    case LimitSource::Profile:
      return "profile";
    case LimitSource::None:
      return "none";
  }
  return "?";
}

namespace {

struct RoleField {
  const char* key;                // the key under joints:
  JointPair RobotProfile::*pair;  // the member it fills
};

constexpr RoleField kPairRoles[] = {
    {"hip_yaw", &RobotProfile::hipYaw},
    {"hip_roll", &RobotProfile::hipRoll},
    {"hip_pitch", &RobotProfile::hipPitch},
    {"knee", &RobotProfile::knee},
    {"ankle_pitch", &RobotProfile::anklePitch},
    {"ankle_roll", &RobotProfile::ankleRoll},
    {"shoulder_roll", &RobotProfile::shoulderRoll},
};

// Bounds of the profile's numbers: far beyond any humanoid, so that a typo (1e308) is named
// instead of making the planner or the simulation blow up.
constexpr double kMaxLength = 1.0;               // a sole's side [m]
constexpr double kMaxDistance = 10.0;            // a site's offset, a body radius [m]
constexpr double kMaxAngle = 6.283185307179586;  // a posture angle [rad]
constexpr double kMaxStiffness = 1e6;            // kp [N m/rad]
constexpr double kMaxDamping = 1e5;              // kd [N m s/rad]
constexpr double kMaxTorque = 1e5;               // a torque limit [N m]
constexpr double kMaxSpeed = 1e3;                // a speed limit [rad/s]
constexpr double kMaxDirection = 1e6;            // a quaternion's or an axis's component [-]

std::string fmtNumber(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", x);
  return buf;
}

std::string name(YamlMap& m, const std::string& key) {
  std::string s = m.string(key);
  if (s.empty()) m.fail(key, "expected a name", "''");
  return s;
}

JointPair pairOf(YamlMap& m, const std::string& key) {
  const std::vector<std::string> v = m.stringList(key);
  if (v.size() != 2) m.fail(key, "expected [left, right]", std::to_string(v.size()) + " names");
  return {v[0], v[1]};
}

FootProfile footOf(YamlMap m) {
  FootProfile f;
  f.geoms = m.stringList("geoms");
  f.sole = name(m, "sole");
  if (m.has("size")) {
    const std::vector<double> s = m.numbers("size", 2);
    if (!(s[0] > 0.0 && s[0] <= kMaxLength) || !(s[1] > 0.0 && s[1] <= kMaxLength))
      m.fail("size", "expected [length, width], both > 0 and at most 1 [m]",
             fmtNumber(s[0]) + ", " + fmtNumber(s[1]));
    f.size = std::array<double, 2>{s[0], s[1]};
  }
  m.finish();
  return f;
}

// A position in a body's frame [m], each coordinate within +-10 m.
std::array<double, 3> offsetOf(YamlMap& m, const std::string& key) {
  const std::vector<double> v = m.numbers(key, 3);
  for (const double x : v)
    if (!(std::abs(x) <= kMaxDistance)) m.fail(key, "expected offsets within +-10 m", fmtNumber(x));
  return {v[0], v[1], v[2]};
}

// A unit quaternion (w, x, y, z) from four numbers, normalised.
std::array<double, 4> quaternionOf(YamlMap& m, const std::string& key) {
  const std::vector<double> v = m.numbers(key, 4);
  for (const double x : v)  // (1e308 squared is inf: the normalised quaternion would be 0)
    if (!(std::abs(x) <= kMaxDirection))
      m.fail(key, "expected quaternion components within +-1e6", fmtNumber(x));
  const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
  if (!(n > 1e-9)) m.fail(key, "expected a non-zero quaternion (w, x, y, z)", "0");
  return {v[0] / n, v[1] / n, v[2] / n, v[3] / n};
}

// The quaternion (w, x, y, z) of the frame whose x and y axes are given (MJCF's xyaxes: six
// numbers, y made orthogonal to x, z = x cross y).
std::array<double, 4> quaternionOfAxes(YamlMap& m, const std::string& key) {
  const std::vector<double> v = m.numbers(key, 6);
  for (const double c : v)
    if (!(std::abs(c) <= kMaxDirection))
      m.fail(key, "expected axes with components within +-1e6", fmtNumber(c));
  Eigen::Vector3d x(v[0], v[1], v[2]), y(v[3], v[4], v[5]);
  if (!(x.norm() > 1e-9)) m.fail(key, "expected a non-zero x axis", "0");
  x.normalize();
  y -= x.dot(y) * x;
  if (!(y.norm() > 1e-9)) m.fail(key, "expected a y axis not parallel to x");
  y.normalize();
  Eigen::Matrix3d r;
  r << x, y, x.cross(y);
  const Eigen::Quaterniond q(r);
  return {q.w(), q.x(), q.y(), q.z()};
}

// Every key of `m` with its number, each in (low, high] (`positive`) or [-high, high].
std::vector<std::pair<std::string, double>> namedNumbers(YamlMap m, bool positive, double high,
                                                         const char* unit) {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& k : m.keys()) {
    const double v = m.number(k);
    if (positive && !(v > 0.0 && v <= high))
      m.fail(k, "expected a value in (0, " + fmtNumber(high) + "] " + unit, fmtNumber(v));
    if (!positive && !(std::abs(v) <= high))
      m.fail(k, "expected a value in [-" + fmtNumber(high) + ", " + fmtNumber(high) + "] " + unit,
             fmtNumber(v));
    out.emplace_back(k, v);
  }
  m.finish();
  return out;
}

LimitSource sourceOf(YamlMap& m, const std::string& key, LimitSource fallback,
                     const std::vector<LimitSource>& allowed) {
  if (!m.has(key)) return fallback;
  const std::string s = m.string(key);
  std::string options;
  for (const LimitSource a : allowed) {
    if (toString(a) == s) return a;
    options += (options.empty() ? "" : ", ") + toString(a);
  }
  m.fail(key, "expected one of " + options, "'" + s + "'");
}

}  // namespace

std::vector<std::pair<std::string, std::string>> RobotProfile::namedJoints() const {
  std::vector<std::pair<std::string, std::string>> out;
  for (const RoleField& r : kPairRoles)
    for (int side = 0; side < 2; ++side)
      if (!(this->*r.pair)[side].empty())
        out.emplace_back(std::string("joints.") + r.key + "[" + std::to_string(side) + "]",
                         (this->*r.pair)[side]);
  for (std::size_t i = 0; i < waist.size(); ++i)
    out.emplace_back("joints.waist[" + std::to_string(i) + "]", waist[i]);
  if (!neckYaw.empty()) out.emplace_back("joints.neck_yaw", neckYaw);
  if (!neckPitch.empty()) out.emplace_back("joints.neck_pitch", neckPitch);
  return out;
}

std::string RobotProfile::fieldNaming(const std::string& n) const {
  if (n == baseBody) return "base.body";
  if (n == baseJoint) return "base.joint";
  for (int side = 0; side < 2; ++side) {
    const std::string foot = side == 0 ? "feet.left" : "feet.right";
    if (feet[side].sole == n) return foot + ".sole";
    for (std::size_t g = 0; g < feet[side].geoms.size(); ++g)
      if (feet[side].geoms[g] == n) return foot + ".geoms[" + std::to_string(g) + "]";
  }
  if (n == pelvis) return "frames.pelvis";
  if (n == torso) return "frames.torso";
  if (n == head) return "frames.head";
  if (n == camera) return "camera";
  for (const auto& [field, joint] : namedJoints())
    if (joint == n) return field;
  for (const auto& [joint, value] : nominalPosture)
    if (joint == n) return "nominal_posture." + joint;
  for (const ProfileSite& s : sites)
    if (s.body == n) return "sites." + s.name + ".body";
  return "";
}

bool isRobotProfilePath(const std::string& path) {
  const std::string ext = fs::path(path).extension().string();
  return ext == ".yaml" || ext == ".yml";
}

RobotProfile readRobotProfile(const std::string& path) {
  return parseRobotProfile(readTextFile(path), path);
}

RobotProfile parseRobotProfile(const std::string& text, const std::string& path) {
  const YAML::Node root = parseYaml(text, path);
  YamlMap m(root, path, "");
  RobotProfile p;
  p.file = path;

  const std::string model = name(m, "model");
  fs::path modelPath(model);
  if (modelPath.is_relative()) modelPath = fs::absolute(fs::path(path)).parent_path() / modelPath;
  std::error_code ec;
  if (!fs::is_regular_file(modelPath, ec))
    m.fail("model", "no such model file (" + modelPath.lexically_normal().string() + ")",
           "'" + model + "'");
  p.model = modelPath.lexically_normal().string();
  const std::string ext = modelPath.extension().string();
  if (ext != ".xml" && ext != ".mjcf" && ext != ".urdf")
    m.fail("model", "expected an MJCF (.xml) or URDF (.urdf) model", "'" + model + "'");

  if (m.has("sites")) {
    YamlMap sites = m.map("sites");
    for (const std::string& key : sites.keys()) {
      YamlMap one = sites.map(key);
      ProfileSite site;
      site.name = key;
      site.body = name(one, "body");
      if (one.has("pos")) site.pos = offsetOf(one, "pos");
      if (one.has("quat")) site.quat = quaternionOf(one, "quat");
      one.finish();
      p.sites.push_back(site);
    }
    sites.finish();
  }
  if (m.has("base")) {
    YamlMap b = m.map("base");
    p.baseBody = name(b, "body");
    p.baseJoint = name(b, "joint");
    b.finish();
  }
  {
    YamlMap f = m.map("feet");
    p.feet[0] = footOf(f.map("left"));
    p.feet[1] = footOf(f.map("right"));
    f.finish();
  }
  {
    YamlMap f = m.map("frames");
    p.pelvis = name(f, "pelvis");
    p.torso = name(f, "torso");
    p.head = name(f, "head");
    f.finish();
  }
  if (m.has("camera") && m.node("camera").IsMap()) {
    YamlMap c = m.map("camera");
    ProfileCamera cam;
    cam.name = name(c, "name");
    cam.body = name(c, "body");
    if (c.has("pos")) cam.pos = offsetOf(c, "pos");
    if (c.has("quat") && c.has("xyaxes"))
      c.fail("xyaxes", "give the orientation as quat or as xyaxes, not both");
    if (c.has("quat")) cam.quat = quaternionOf(c, "quat");
    if (c.has("xyaxes")) cam.quat = quaternionOfAxes(c, "xyaxes");
    if (c.has("vertical_fov")) {
      cam.verticalFov = c.number("vertical_fov");
      if (!(cam.verticalFov > 0.0 && cam.verticalFov < 3.1))
        c.fail("vertical_fov", "expected a field of view in (0, 3.1) [rad]",
               fmtNumber(cam.verticalFov));
    }
    c.finish();
    p.camera = cam.name;
    p.addedCamera = cam;
  } else {
    p.camera = m.has("camera") ? name(m, "camera") : p.head;
  }
  {
    YamlMap j = m.map("joints");
    for (const RoleField& r : kPairRoles) {
      if (std::string(r.key) == "shoulder_roll") {
        p.shoulderRoll = j.has(r.key) ? pairOf(j, r.key) : JointPair{};
      } else {
        p.*r.pair = pairOf(j, r.key);
      }
    }
    p.waist = j.has("waist") ? j.stringList("waist", true) : std::vector<std::string>{};
    p.neckYaw = j.string("neck_yaw", "");
    p.neckPitch = j.string("neck_pitch", "");
    j.finish();
  }
  // A joint in two roles is a mistake of the profile, not a robot.
  {
    std::set<std::string> seen;
    for (const auto& [field, joint] : p.namedJoints())
      if (!seen.insert(joint).second)
        throw InputError(path, field, "joint already has another role", "'" + joint + "'");
  }
  p.nominalPosture = m.has("nominal_posture")
                         ? namedNumbers(m.map("nominal_posture"), false, kMaxAngle, "[rad]")
                         : std::vector<std::pair<std::string, double>>{};
  p.servoGains.reset();  // derived unless stated
  if (m.has("servo_gains")) {
    YamlMap g = m.map("servo_gains");
    ServoGainSet set;
    for (auto [key, out] : {std::pair<const char*, std::array<double, 2>*>{"legs", &set.legs},
                            {"waist", &set.waist},
                            {"other", &set.other}}) {
      const std::vector<double> v = g.numbers(key, 2);
      if (!(v[0] > 0.0 && v[0] <= kMaxStiffness) || !(v[1] >= 0.0 && v[1] <= kMaxDamping))
        g.fail(key, "expected [kp > 0 N m/rad, kd >= 0 N m s/rad], at most 1e6 and 1e5",
               fmtNumber(v[0]) + ", " + fmtNumber(v[1]));
      *out = {v[0], v[1]};
    }
    g.finish();
    p.servoGains = set;
  }
  if (m.has("limits")) {
    YamlMap l = m.map("limits");
    p.torqueLimits =
        sourceOf(l, "torque", LimitSource::Ctrlrange,
                 {LimitSource::Ctrlrange, LimitSource::Forcerange, LimitSource::Profile});
    p.speedLimits = sourceOf(l, "speed", LimitSource::Numeric,
                             {LimitSource::Numeric, LimitSource::Profile, LimitSource::None});
    if (l.has("torque_values"))
      p.torqueValues = namedNumbers(l.map("torque_values"), true, kMaxTorque, "[N m]");
    if (l.has("speed_values"))
      p.speedValues = namedNumbers(l.map("speed_values"), true, kMaxSpeed, "[rad/s]");
    if (p.torqueLimits == LimitSource::Profile && p.torqueValues.empty())
      l.fail("torque_values", "needed with torque: profile (joint: limit [N m])");
    if (p.speedLimits == LimitSource::Profile && p.speedValues.empty())
      l.fail("speed_values", "needed with speed: profile (joint: limit [rad/s])");
    l.finish();
  }
  if (m.has("planner")) {
    const YAML::Node planner = m.node("planner");
    if (!planner.IsMap())
      m.fail("planner", "expected a mapping of planner keys", describe(planner));
    p.plannerYaml = YAML::Dump(planner);
  }
  if (m.has("body")) {
    YamlMap b = m.map("body");
    if (b.has("radius")) {
      const double r = b.number("radius");
      if (!(r > 0.0 && r <= kMaxDistance))
        b.fail("radius", "expected r_b > 0 [m], at most 10", fmtNumber(r));
      p.bodyRadius = r;
    }
    if (b.has("support_radius")) {
      const double r = b.number("support_radius");
      if (!(r >= 0.0 && r <= kMaxDistance))
        b.fail("support_radius", "expected r_s >= 0 [m], at most 10", fmtNumber(r));
      p.supportBodyRadius = r;
    }
    b.finish();
  }
  m.finish();
  return p;
}

}  // namespace wos
