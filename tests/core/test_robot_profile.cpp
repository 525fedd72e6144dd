#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "wos/core/data_directory.hpp"
#include "wos/core/error.hpp"
#include "wos/core/robot_profile.hpp"
#include "wos_test_temp.hpp"

using namespace wos;
namespace fs = std::filesystem;

namespace {

// The bundled profile's text with each edit's `from` replaced by its `to`, written as NAME beside a
// copy of the model (so that `model:` resolves), and its path.
std::string variant(const std::string& name,
                    const std::vector<std::pair<std::string, std::string>>& edits) {
  const fs::path dir = test::tempDir("wos_test_robot_profile");
  fs::copy_file(dataDirectory() + "/robots/hrp4like.xml", dir / "hrp4like.xml",
                fs::copy_options::overwrite_existing);
  std::ifstream in(dataDirectory() + "/robots/hrp4like.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& [from, to] : edits) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  const fs::path file = dir / name;
  std::ofstream(file) << text;
  return file.string();
}

struct Caught {
  std::string file, field, value, message;
};

Caught errorOf(const std::string& path) {
  try {
    (void)readRobotProfile(path);
  } catch (const InputError& e) {
    return {e.file(), e.field(), e.value(), e.what()};
  }
  return {"", "", "", "<no error>"};
}

}  // namespace

TEST(RobotProfile, TheBundledProfileDescribesTheBuiltInNaming) {
  const std::string path = dataDirectory() + "/robots/hrp4like.yaml";
  const RobotProfile p = readRobotProfile(path);
  const RobotProfile builtIn;
  EXPECT_EQ(p.file, path);
  EXPECT_EQ(fs::path(p.model),
            fs::path(dataDirectory() + "/robots/hrp4like.xml").lexically_normal());
  EXPECT_EQ(p.baseBody, builtIn.baseBody);
  EXPECT_EQ(p.baseJoint, builtIn.baseJoint);
  for (int side = 0; side < 2; ++side) {
    EXPECT_EQ(p.feet[side].geoms, builtIn.feet[side].geoms);
    EXPECT_EQ(p.feet[side].sole, builtIn.feet[side].sole);
    EXPECT_FALSE(p.feet[side].size.has_value());
  }
  EXPECT_EQ(p.pelvis, builtIn.pelvis);
  EXPECT_EQ(p.torso, builtIn.torso);
  EXPECT_EQ(p.head, builtIn.head);
  EXPECT_EQ(p.camera, builtIn.camera);
  EXPECT_EQ(p.namedJoints(), builtIn.namedJoints());
  EXPECT_EQ(p.nominalPosture, builtIn.nominalPosture);
  EXPECT_EQ(p.torqueLimits, LimitSource::Ctrlrange);
  EXPECT_EQ(p.speedLimits, LimitSource::Numeric);
  ASSERT_TRUE(p.bodyRadius && p.supportBodyRadius);
  EXPECT_DOUBLE_EQ(*p.bodyRadius, 0.32);
  EXPECT_DOUBLE_EQ(*p.supportBodyRadius, 0.25);
  EXPECT_TRUE(p.plannerYaml.empty());
  ASSERT_TRUE(p.servoGains.has_value());  // stated in the file: hrp4like's own
  EXPECT_EQ(p.servoGains->legs, builtIn.servoGains->legs);
  EXPECT_EQ(p.servoGains->waist, builtIn.servoGains->waist);
  EXPECT_EQ(p.servoGains->other, builtIn.servoGains->other);
  EXPECT_EQ(p.fieldNaming("L_KNEE_P"), "joints.knee[0]");
  EXPECT_EQ(p.fieldNaming("r_foot"), "feet.right.geoms[0]");
}

TEST(RobotProfile, OptionalPartsAreRead) {
  const std::string path =
      variant("extras.yaml",
              {{"  torque: ctrlrange", "  torque: profile\n  torque_values: {L_KNEE_P: 97.0}"},
               {"  speed: numeric", "  speed: none"},
               {"\nbody:", "\nplanner: {r_b: 0.3, dx_plus: 0.25}\nbody:"}});
  EXPECT_NE(errorOf(variant("hugetorque.yaml", {{"  torque: ctrlrange",
                                                 "  torque: profile\n  torque_values: "
                                                 "{L_KNEE_P: 1e308}"}}))
                .message.find("(0, 100000] [N m]"),
            std::string::npos);
  const RobotProfile p = readRobotProfile(variant("plain.yaml", {}));
  EXPECT_EQ(p.torqueLimits, LimitSource::Ctrlrange);
  // Without servo_gains: derived (no value).
  const RobotProfile d =
      readRobotProfile(variant("nogains.yaml", {{"servo_gains:", "#servo_gains:"},
                                                {"  legs: [3000, 150]", ""},
                                                {"  waist: [1500, 60]", ""},
                                                {"  other: [1000, 30]", ""}}));
  EXPECT_FALSE(d.servoGains.has_value());
  const RobotProfile q = readRobotProfile(path);
  EXPECT_EQ(q.torqueLimits, LimitSource::Profile);
  EXPECT_EQ(q.speedLimits, LimitSource::None);
  ASSERT_EQ(q.torqueValues.size(), 1u);
  EXPECT_EQ(q.torqueValues[0].first, "L_KNEE_P");
  EXPECT_DOUBLE_EQ(q.torqueValues[0].second, 97.0);
  EXPECT_NE(q.plannerYaml.find("dx_plus"), std::string::npos);
  const RobotProfile r = readRobotProfile(
      variant("size.yaml",
              {{"left: {geoms: [l_foot], sole: l_sole_center}",
                "left: {geoms: [l_foot, l_foot_toe], sole: l_sole_center, size: [0.24, 0.12]}"}}));
  ASSERT_TRUE(r.feet[0].size.has_value());
  EXPECT_DOUBLE_EQ((*r.feet[0].size)[0], 0.24);
  EXPECT_EQ(r.feet[0].geoms.size(), 2u);
  // A camera the profile adds, its orientation as MJCF's xyaxes (looking along the body's +x,
  // image x along -y: the camera's -z is the body's +x) or as a quaternion.
  EXPECT_FALSE(q.addedCamera.has_value());
  const RobotProfile c = readRobotProfile(
      variant("camera.yaml", {{"camera: head_camera",
                               "camera: {name: eye, body: NECK_P_LINK, pos: [0.09, "
                               "0, 0.05], xyaxes: [0, -1, 0, 0, 0, 1], "
                               "vertical_fov: 1.0}"}}));
  ASSERT_TRUE(c.addedCamera.has_value());
  EXPECT_EQ(c.camera, "eye");
  EXPECT_EQ(c.addedCamera->body, "NECK_P_LINK");
  EXPECT_DOUBLE_EQ(c.addedCamera->pos[0], 0.09);
  EXPECT_DOUBLE_EQ(c.addedCamera->verticalFov, 1.0);
  // x = -y_body, y = z_body, z = x cross y = -x_body: the rotation (w, x, y, z) = (0.5, 0.5, -0.5,
  // -0.5).
  const std::array<double, 4> expected{0.5, 0.5, -0.5, -0.5};
  for (std::size_t i = 0; i < 4; ++i)
    EXPECT_NEAR(std::abs(c.addedCamera->quat[i]), std::abs(expected[i]), 1e-12) << i;
  EXPECT_NEAR(c.addedCamera->quat[0] * c.addedCamera->quat[1], 0.25, 1e-12);
  EXPECT_NEAR(c.addedCamera->quat[0] * c.addedCamera->quat[2], -0.25, 1e-12);
  EXPECT_NEAR(c.addedCamera->quat[0] * c.addedCamera->quat[3], -0.25, 1e-12);
  EXPECT_EQ(c.fieldNaming("eye"), "camera");
}

TEST(RobotProfile, MistakesNameTheFileTheFieldAndTheValue) {
  struct Case {
    const char* from;
    const char* to;
    const char* field;
    const char* value;
    const char* problem;
  };
  const Case cases[] = {
      {"model: hrp4like.xml", "model: nowhere/robot.xml", "model", "'nowhere/robot.xml'",
       "no such model file"},
      {"model: hrp4like.xml", "model: hrp4like.urdf", "model", "'hrp4like.urdf'", "no such"},
      {"knee: [L_KNEE_P, R_KNEE_P]", "knee: [L_KNEE_P]", "joints.knee", "1 names", "[left, right]"},
      {"knee: [L_KNEE_P, R_KNEE_P]", "knee: [L_KNEE_P, L_KNEE_P]", "joints.knee[1]", "'L_KNEE_P'",
       "another role"},
      {"knee: [L_KNEE_P, R_KNEE_P]", "kne: [L_KNEE_P, R_KNEE_P]", "joints.kne", "", "did you mean"},
      {"L_HIP_P: -0.4", "L_HIP_P: .nan", "nominal_posture.L_HIP_P", "", "NaN"},
      {"torque: ctrlrange", "torque: gearbox", "limits.torque", "'gearbox'", "one of"},
      {"torque: ctrlrange", "torque: profile", "limits.torque_values", "", "needed"},
      {"speed: numeric", "speed: profile", "limits.speed_values", "", "needed"},
      {"radius: 0.32", "radius: -1", "body.radius", "", "r_b > 0"},
      {"left: {geoms: [l_foot], sole: l_sole_center}", "left: {geoms: [], sole: l_sole_center}",
       "feet.left.geoms", "", "non-empty"},
      {"left: {geoms: [l_foot], sole: l_sole_center}",
       "left: {geoms: [l_foot], sole: l_sole_center, size: [0.25, 0]}", "feet.left.size", "",
       "both > 0"},
      {"camera: head_camera", "camera: head_camera\nwheels: 4", "wheels", "", "unknown field"},
      {"legs: [3000, 150]", "legs: [0, 150]", "servo_gains.legs", "", "kp > 0"},
      {"legs: [3000, 150]", "legs: [3000]", "servo_gains.legs", "", "list of 2 numbers"},
      {"legs: [3000, 150]", "legs: [1e308, 150]", "servo_gains.legs", "", "at most 1e6"},
      {"radius: 0.32", "radius: 1e308", "body.radius", "", "at most 10"},
      {"L_HIP_P: -0.4", "L_HIP_P: 1e308", "nominal_posture.L_HIP_P", "", "[rad]"},
      {"left: {geoms: [l_foot], sole: l_sole_center}",
       "left: {geoms: [l_foot], sole: l_sole_center, size: [1e308, 0.13]}", "feet.left.size", "",
       "at most 1"},
      {"camera: head_camera", "camera: {body: NECK_P_LINK}", "camera.name", "", "missing"},
      {"camera: head_camera", "camera: {name: eye, body: NECK_P_LINK, vertical_fov: 0}",
       "camera.vertical_fov", "0", "(0, 3.1) [rad]"},
      {"camera: head_camera",
       "camera: {name: eye, body: NECK_P_LINK, quat: [1, 0, 0, 0], xyaxes: [1, 0, 0, 0, 1, 0]}",
       "camera.xyaxes", "", "not both"},
      {"camera: head_camera", "camera: {name: eye, body: NECK_P_LINK, xyaxes: [1, 0, 0, 2, 0, 0]}",
       "camera.xyaxes", "", "not parallel"},
      {"camera: head_camera", "camera: {name: eye, body: NECK_P_LINK, pos: [0, 0, 1e9]}",
       "camera.pos", "1e+09", "within +-10 m"},
      {"camera: head_camera",
       "camera: {name: eye, body: NECK_P_LINK, xyaxes: [1e308, 0, 0, 0, 1e308, 0]}",
       "camera.xyaxes", "", "axes"},
      {"camera: head_camera", "camera: {name: eye, body: NECK_P_LINK, quat: [1e308, 1e308, 0, 0]}",
       "camera.quat", "", "quaternion"},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string path = variant("bad" + std::to_string(k++) + ".yaml", {{c.from, c.to}});
    const Caught e = errorOf(path);
    EXPECT_EQ(e.file, path) << e.message;
    EXPECT_EQ(e.field, c.field) << e.message;
    if (*c.value != '\0') {
      EXPECT_EQ(e.value, c.value) << e.message;
    }
    EXPECT_NE(e.message.find(c.problem), std::string::npos) << e.message;
  }
  EXPECT_NE(errorOf("/nonexistent/robot.yaml").message.find("cannot open"), std::string::npos);
  EXPECT_TRUE(isRobotProfilePath("a/b.yaml"));
  EXPECT_TRUE(isRobotProfilePath("b.yml"));
  EXPECT_FALSE(isRobotProfilePath("b.xml"));
}
