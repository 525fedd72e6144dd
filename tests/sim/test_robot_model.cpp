// Robot models as users have them (issue 14, sim::loadRobotModel): meshes in a folder beside
// the model, parts in <include>d files, MuJoCo >= 2.3's implicit limits and actuatorfrcrange,
// loaded from anywhere; and bad models named with their file.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "sim_test_util.hpp"
#include "wos/core/data_directory.hpp"
#include "wos/core/error.hpp"
#include "wos/sim/replay_model.hpp"
#include "wos/sim/robot_model.hpp"
#include "wos/sim/simulation.hpp"
#include "wos_test_temp.hpp"

using namespace wos;
using namespace wos::sim;
namespace fs = std::filesystem;

namespace {

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void replace(std::string& text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
}

// hrp4like.xml rewritten as a newer model would come: meshdir and autolimits in the compiler, no
// `limited` anywhere (MuJoCo >= 2.3.3 infers it), the actuators in an included file, a visual
// head mesh in meshes/, actuatorfrcrange on NECK_Y. Returns the model's path.
fs::path userModel(const fs::path& dir) {
  fs::remove_all(dir);
  fs::create_directories(dir / "meshes");
  fs::create_directories(dir / "parts");
  std::ofstream(dir / "meshes" / "head.obj") << "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\n"
                                                "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  std::string xml = slurp(defaultRobotModelPath());
  replace(xml, "<compiler angle=\"radian\" inertiafromgeom=\"false\"/>",
          "<compiler angle=\"radian\" inertiafromgeom=\"false\" meshdir=\"meshes\" "
          "autolimits=\"true\"/>\n  <asset><mesh name=\"head_mesh\" file=\"head.obj\"/></asset>");
  replace(xml, "<joint limited=\"true\" damping=\"0.2\" armature=\"0\"/>",
          "<joint damping=\"0.2\" armature=\"0\"/>");
  replace(xml, "<motor ctrllimited=\"true\"/>", "");
  replace(xml, "<geom name=\"head\" type=\"sphere\" size=\"0.09\" pos=\"0.01 0 0.0\"/>",
          "<geom name=\"head\" type=\"sphere\" size=\"0.09\" pos=\"0.01 0 0.0\"/>\n"
          "<geom type=\"mesh\" mesh=\"head_mesh\" contype=\"0\" conaffinity=\"0\"/>");
  replace(xml, "range=\"-1.22173 1.22173\"/>",
          "range=\"-1.22173 1.22173\" actuatorfrcrange=\"-12.4 12.4\"/>");
  const std::size_t a = xml.find("  <actuator>"), b = xml.find("</actuator>");
  EXPECT_NE(a, std::string::npos);
  const std::string actuators = xml.substr(a, b + 11 - a);
  xml.replace(a, b + 11 - a, "  <include file=\"parts/actuators.xml\"/>");
  std::ofstream(dir / "parts" / "actuators.xml") << "<mujoco>\n" << actuators << "\n</mujoco>\n";
  std::ofstream(dir / "robot.xml") << xml;
  return dir / "robot.xml";
}

}  // namespace

TEST(RobotModel, TheBundledModelComesThroughVerbatim) {
  RobotModelNotes notes;
  EXPECT_EQ(loadRobotModel(defaultRobotModelPath(), &notes), slurp(defaultRobotModelPath()));
  EXPECT_TRUE(notes.conversions.empty());
}

TEST(RobotModel, AUsersModelWithMeshesIncludesAndNewerLimitsCompilesAsTheBundledOne) {
  const fs::path dir = test::tempDir("wos_test_robot_model") / "user";
  const fs::path model = userModel(dir);
  // From another working directory: the mesh and the include are found beside the model.
  RobotModelNotes notes;
  const std::string xml =
      test::fromAnotherDirectory([&] { return loadRobotModel(model.string(), &notes); });
  EXPECT_GE(notes.conversions.size(), 3u);
  EXPECT_NO_THROW(checkRobotModel(xml, model.string()));

  const Scenario flat = wos::sim::testing::flatScenario();
  Simulation user(flat, xml), bundled(flat, wos::sim::testing::robotXml());
  const mjModel* u = user.model();
  const mjModel* r = bundled.model();
  ASSERT_EQ(u->nq, r->nq);
  ASSERT_EQ(u->njnt, r->njnt);
  ASSERT_EQ(u->nu, r->nu);
  EXPECT_EQ(u->nmesh, 1);
  for (int j = 0; j < r->njnt; ++j) {
    EXPECT_EQ(u->jnt_limited[j], r->jnt_limited[j]) << mj_id2name(r, mjOBJ_JOINT, j);
    EXPECT_EQ(u->jnt_range[2 * j], r->jnt_range[2 * j]);
    EXPECT_EQ(u->jnt_range[2 * j + 1], r->jnt_range[2 * j + 1]);
  }
  for (int a = 0; a < r->nu; ++a) {
    EXPECT_EQ(u->actuator_ctrlrange[2 * a], r->actuator_ctrlrange[2 * a]);
    EXPECT_EQ(u->actuator_ctrlrange[2 * a + 1], r->actuator_ctrlrange[2 * a + 1]);
  }
  EXPECT_EQ(user.torqueLimits(), bundled.torqueLimits());
  // NECK_Y's actuatorfrcrange is now its motor's forcerange.
  // (Simulation then enforces it itself, with the ctrlrange: the smaller of the two.)
  const ModelPtr compiled = loadModelFromXml(xml, "user.xml");
  const int neck = mj_name2id(compiled.get(), mjOBJ_ACTUATOR, "NECK_Y");
  ASSERT_GE(neck, 0);
  EXPECT_EQ(compiled->actuator_forcelimited[neck], 1);
  EXPECT_EQ(compiled->actuator_forcerange[2 * neck + 1], 12.4);
  for (int b = 0; b < r->nbody; ++b) EXPECT_EQ(u->body_mass[b], r->body_mass[b]);
  // The replay sees the mesh.
  EXPECT_EQ(replayModel(user).meshes.size(), 1u);
}

TEST(RobotModel, MissingFilesAndIncludeLoopsAreNamed) {
  const fs::path dir = test::tempDir("wos_test_robot_model") / "bad";
  const fs::path model = userModel(dir);
  fs::remove(dir / "meshes" / "head.obj");
  try {
    loadRobotModel(model.string());
    ADD_FAILURE() << "a missing mesh was not noticed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("head.obj"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("robot.xml"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "loop.xml") << "<mujoco><include file=\"loop.xml\"/></mujoco>\n";
  try {
    loadRobotModel((dir / "loop.xml").string());
    ADD_FAILURE() << "an include loop was not noticed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("includes itself"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "gone.xml") << "<mujoco><include file=\"nowhere.xml\"/></mujoco>\n";
  try {
    loadRobotModel((dir / "gone.xml").string());
    ADD_FAILURE() << "a missing include was not noticed";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nowhere.xml"), std::string::npos) << e.what();
  }
  std::ofstream(dir / "notxml.xml") << "<mujoco><worldbody></mujoco>\n";
  EXPECT_THROW(loadRobotModel((dir / "notxml.xml").string()), InputError);
}

namespace {

// hrp4like.xml with every <motor ... ctrlrange="-L L"/> rewritten by `edit(name, L)`.
std::string withMotors(const std::function<std::string(const std::string&, double)>& edit) {
  std::string xml = slurp(defaultRobotModelPath());
  const std::string tag = "<motor name=\"";
  for (std::size_t at = xml.find(tag); at != std::string::npos; at = xml.find(tag, at + 1)) {
    const std::size_t end = xml.find("/>", at) + 2;
    const std::string motor = xml.substr(at, end - at);
    const std::string name = motor.substr(tag.size(), motor.find('"', tag.size()) - tag.size());
    const std::size_t r = motor.find("ctrlrange=\"-") + 12;
    const double limit = std::stod(motor.substr(r, motor.find(' ', r) - r));
    xml.replace(at, end - at, edit(name, limit));
  }
  return xml;
}

}  // namespace

TEST(RobotModel, TorqueLimitsComeFromTheSourceTheProfileNames) {
  const Scenario flat = wos::sim::testing::flatScenario();
  const Simulation bundled(flat, wos::sim::testing::robotXml());
  // Geared motors: the limit is gear x ctrlrange.
  const std::string geared = withMotors([](const std::string& name, double limit) {
    return fmt::format("<motor name=\"{0}\" joint=\"{0}\" gear=\"100\" ctrlrange=\"{1} {2}\"/>",
                       name, -limit / 100.0, limit / 100.0);
  });
  const Simulation g(flat, geared);
  ASSERT_EQ(g.torqueLimits().size(), bundled.torqueLimits().size());
  for (Eigen::Index j = 0; j < g.torqueLimits().size(); ++j)
    EXPECT_NEAR(g.torqueLimits()(j), bundled.torqueLimits()(j), 1e-9) << j;
  EXPECT_EQ(g.model()->actuator_gear[0], 1.0);  // the servo writes joint torque
  // forcerange as the source, and the profile's own table.
  const std::string forced = withMotors([](const std::string& name, double limit) {
    return fmt::format(
        "<motor name=\"{0}\" joint=\"{0}\" ctrllimited=\"false\" forcelimited=\"true\" "
        "forcerange=\"{1} {2}\"/>",
        name, -0.5 * limit, 0.5 * limit);
  });
  RobotProfile byForce;
  byForce.torqueLimits = LimitSource::Forcerange;
  const Simulation f(flat, Robot(forced, byForce));
  EXPECT_TRUE(f.torqueLimits().isApprox(0.5 * bundled.torqueLimits()));
  RobotProfile byTable;
  byTable.torqueLimits = LimitSource::Profile;
  for (const std::string& j : bundled.layout().jointNames)
    byTable.torqueValues.emplace_back(j, 7.0);
  const Simulation t(flat, Robot(wos::sim::testing::robotXml(), byTable));
  EXPECT_TRUE((t.torqueLimits().array() == 7.0).all());
  // A table missing a joint, a forcerange source without forceranges, a position servo.
  byTable.torqueValues.pop_back();
  EXPECT_THROW(Simulation(flat, Robot(wos::sim::testing::robotXml(), byTable)), InputError);
  EXPECT_THROW(Simulation(flat, Robot(wos::sim::testing::robotXml(), byForce)), InputError);
  const std::string servo = withMotors([](const std::string& name, double limit) {
    return fmt::format("<position name=\"{0}\" joint=\"{0}\" kp=\"100\" ctrlrange=\"{1} {2}\"/>",
                       name, -limit, limit);
  });
  try {
    const Simulation s(flat, servo);
    ADD_FAILURE() << "a position servo was taken for a motor";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("only torque motors"), std::string::npos) << e.what();
    EXPECT_EQ(e.field(), "actuator 'R_HIP_Y'");
  }
}

TEST(RobotModel, ASoleIsDerivedFromAllItsFootGeoms) {
  // The left foot as a heel box and a toe box (0.125 + 0.125 m, 0.13 m wide).
  std::string xml = slurp(defaultRobotModelPath());
  const std::string left =
      "<geom name=\"l_foot\" class=\"foot\" type=\"box\" size=\"0.125 0.065 0.025\" "
      "pos=\"0 0.01 -0.068\"/>";
  const std::size_t at = xml.find(left);
  ASSERT_NE(at, std::string::npos);
  xml.replace(at, left.size(),
              "<geom name=\"l_heel\" class=\"foot\" type=\"box\" size=\"0.0625 0.065 0.025\" "
              "pos=\"-0.0625 0.01 -0.068\"/><geom name=\"l_toe\" class=\"foot\" type=\"box\" "
              "size=\"0.0625 0.06 0.025\" pos=\"0.0625 0.01 -0.068\"/>");
  RobotProfile p;
  p.feet[0].geoms = {"l_heel", "l_toe"};
  const Simulation sim(wos::sim::testing::flatScenario(), Robot(xml, p));
  EXPECT_EQ(sim.layout().sole[0].length, 0.25);
  EXPECT_EQ(sim.layout().sole[0].width, 0.13);
  EXPECT_EQ(sim.layout().footGeoms[0].size(), 2u);
  EXPECT_EQ(sim.layout().sole[1].length, 0.25);
  // Both count as the foot's contacts: standing on them is no fall.
  EXPECT_EQ(sim.layout().geomFoot[static_cast<std::size_t>(sim.layout().footGeoms[0][1])], 0);
  // A stated size wins.
  p.feet[0].size = std::array<double, 2>{0.2, 0.1};
  const Simulation sized(wos::sim::testing::flatScenario(), Robot(xml, p));
  EXPECT_EQ(sized.layout().sole[0].length, 0.2);
  EXPECT_EQ(sized.layout().commonSole().width, 0.1);
}

TEST(RobotModel, ImplausibleNumbersAreWarnedAboutNamingTheLink) {
  const std::string bundled = wos::sim::testing::robotXml();
  EXPECT_TRUE(checkRobotModel(Robot(bundled), "hrp4like.xml").empty());
  const auto edited = [&](const std::string& from, const std::string& to, bool all) {
    std::string xml = bundled;
    std::size_t at = xml.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    while (at != std::string::npos) {
      xml.replace(at, from.size(), to);
      at = all ? xml.find(from, at + to.size()) : std::string::npos;
    }
    return xml;
  };
  const auto joined = [](const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& w : v) s += w + "\n";
    return s;
  };
  // A 1 kg sole link with 1 kg m^2 (the published HRP-4 MJCF's sole frames).
  const std::string heavy = edited(
      "mass=\"1.30119\" fullinertia=\"0.00252412 0.00398445 0.00463106 6.23729e-05 0.000302371 "
      "-0.00012208\"",
      "mass=\"1\" diaginertia=\"1 1 1\"", false);
  const std::vector<std::string> h = checkRobotModel(Robot(heavy), "heavy.xml");
  ASSERT_EQ(h.size(), 1u) << joined(h);
  EXPECT_NE(h[0].find("link 'R_ANKLE_R_LINK'"), std::string::npos) << h[0];
  // No armature anywhere: the light distal joints are named (the ankle rolls among them).
  std::string bare = bundled;
  for (std::size_t at = bare.find(" armature=\""); at != std::string::npos;
       at = bare.find(" armature=\"", at + 1))
    bare.replace(at, bare.find('"', at + 11) + 1 - at, " armature=\"0\"");
  const std::string a = joined(checkRobotModel(Robot(bare), "bare.xml"));
  EXPECT_NE(a.find("joint 'R_ANKLE_R': no armature"), std::string::npos) << a;
  EXPECT_NE(a.find("joint 'L_ANKLE_R': no armature"), std::string::npos) << a;
  EXPECT_EQ(a.find("joint 'R_KNEE_P'"), std::string::npos) << a;  // heavy enough beyond it
  // Only the feet collide.
  const std::string ghost = edited("<geom group=\"1\" contype=\"2\" conaffinity=\"1\"",
                                   "<geom group=\"1\" contype=\"0\" conaffinity=\"0\"", false);
  const std::string g = joined(checkRobotModel(Robot(ghost), "ghost.xml"));
  EXPECT_NE(g.find("no collision geometry but the feet"), std::string::npos) << g;
}

TEST(RobotModel, ServoGainsAreDerivedByDynamicSimilarityUnlessStated) {
  const Scenario flat = wos::sim::testing::flatScenario();
  const Simulation bundled(flat, wos::sim::testing::robotXml());
  RobotProfile derived;
  derived.servoGains.reset();
  // hrp4like itself: its own gains (m h = m0 h0).
  const Simulation same(flat, Robot(wos::sim::testing::robotXml(), derived));
  EXPECT_NEAR(same.nominalComHeight(), ServoGains::kHrp4likeComHeight, 1e-12);
  for (Eigen::Index j = 0; j < same.servoGains().kp.size(); ++j) {
    EXPECT_NEAR(same.servoGains().kp(j), bundled.servoGains().kp(j), 1e-9) << j;
    EXPECT_NEAR(same.servoGains().kd(j), bundled.servoGains().kd(j), 1e-9) << j;
  }
  // Every link twice as heavy (mass and inertia): stiffness and damping x2.
  std::string heavy = wos::sim::testing::robotXml();
  for (const std::string attr : {" mass=\"", " fullinertia=\""}) {
    for (std::size_t at = heavy.find(attr); at != std::string::npos;
         at = heavy.find(attr, at + 1)) {
      const std::size_t from = at + attr.size(), to = heavy.find('"', from);
      std::istringstream in(heavy.substr(from, to - from));
      std::string doubled;
      for (double x; in >> x;) {
        if (!doubled.empty()) doubled += ' ';
        doubled += fmt::format("{:.17g}", 2 * x);
      }
      heavy.replace(from, to - from, doubled);
    }
  }
  const Simulation twice(flat, Robot(heavy, derived));
  EXPECT_NEAR(twice.mass(), 2 * ServoGains::kHrp4likeMass, 1e-9);
  EXPECT_NEAR(twice.nominalComHeight(), ServoGains::kHrp4likeComHeight, 1e-12);
  for (Eigen::Index j = 0; j < twice.servoGains().kp.size(); ++j) {
    EXPECT_NEAR(twice.servoGains().kp(j), 2 * bundled.servoGains().kp(j), 1e-6) << j;
    EXPECT_NEAR(twice.servoGains().kd(j), 2 * bundled.servoGains().kd(j), 1e-6) << j;
  }
  // Stated gains are used as they are.
  RobotProfile stated;
  stated.servoGains = ServoGainSet{{100.0, 5.0}, {200.0, 6.0}, {300.0, 7.0}};
  const Simulation given(flat, Robot(heavy, stated));
  const int knee = 3, chest = 12, neck = 14;
  ASSERT_EQ(given.layout().jointNames[knee], "R_KNEE_P");
  ASSERT_EQ(given.layout().jointNames[chest], "CHEST_P");
  ASSERT_EQ(given.layout().jointNames[neck], "NECK_Y");
  EXPECT_EQ(given.servoGains().kp(knee), 100.0);
  EXPECT_EQ(given.servoGains().kd(chest), 6.0);
  EXPECT_EQ(given.servoGains().kp(neck), 300.0);
}

namespace {

// Roll, pitch, yaw (URDF's fixed-axis x-y-z) of the MuJoCo quaternion q (w, x, y, z).
std::string rpyOf(const double* q) {
  const Eigen::Quaterniond r(q[0], q[1], q[2], q[3]);
  const Eigen::Matrix3d m = r.toRotationMatrix();
  const double pitch = std::asin(std::clamp(-m(2, 0), -1.0, 1.0));
  const double roll = std::atan2(m(2, 1), m(2, 2));
  const double yaw = std::atan2(m(1, 0), m(0, 0));
  return fmt::format("{:.17g} {:.17g} {:.17g}", roll, pitch, yaw);
}

// A binary STL cube of half side h [m], 12 triangles (the format MuJoCo 2.2.2 reads).
void writeCube(const fs::path& file, float h) {
  std::ofstream stl(file, std::ios::binary);
  const char header[80] = "wos test head";
  stl.write(header, 80);
  const std::uint32_t count = 12;
  stl.write(reinterpret_cast<const char*>(&count), 4);
  const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                           {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& f : faces)
    for (const auto& tri : {std::array<int, 3>{f[0], f[1], f[2]}, {f[0], f[2], f[3]}}) {
      float facet[12] = {0, 0, 0};
      for (int k = 0; k < 3; ++k) {
        const int v = tri[static_cast<std::size_t>(k)];
        facet[3 + 3 * k] = (v & 4) ? h : -h;
        facet[4 + 3 * k] = (v & 2) ? h : -h;
        facet[5 + 3 * k] = (v & 1) ? h : -h;
      }
      stl.write(reinterpret_cast<const char*>(facet), sizeof facet);
      const std::uint16_t attributes = 0;
      stl.write(reinterpret_cast<const char*>(&attributes), 2);
    }
}

std::string numbers3(const double* v) {
  return fmt::format("{:.17g}, {:.17g}, {:.17g}", v[0], v[1], v[2]);
}

// A bundled robot (`name`: hrp4like or g1like) written as a URDF, as a ROS description package
// would hold it (urdf/ and meshes/ in `dir`), from its compiled model: links with their
// inertials, collision boxes, capsules as cylinders, spheres as spheres but the head, an STL
// cube in meshes/ referred to by package://; joints with the robot's effort limits and, where it
// has them, velocity limits. No sites, no camera, no armature: the profile written beside it (the
// bundled one's, its path returned) adds the frames and the depth camera.
fs::path urdfPackage(const std::string& name, const fs::path& dir) {
  const Robot bundled = readRobot(wos::dataDirectory() + "/robots/" + name + ".yaml");
  const Simulation sim(wos::sim::testing::flatScenario(), bundled);
  const mjModel* m = sim.model();
  fs::create_directories(dir / "urdf");
  fs::create_directories(dir / "meshes");
  const int head = mj_name2id(m, mjOBJ_GEOM, "head");
  EXPECT_GE(head, 0);
  EXPECT_EQ(m->geom_type[head], mjGEOM_SPHERE);
  writeCube(dir / "meshes" / "head.stl", static_cast<float>(m->geom_size[3 * head]));
  const int root = sim.layout().rootBody;
  std::ostringstream u;
  u << "<?xml version=\"1.0\"?>\n<robot name=\"" << name << "\">\n";
  for (int b = root; b < m->nbody; ++b) {
    u << "  <link name=\"" << mj_id2name(m, mjOBJ_BODY, b) << "\">\n";
    u << fmt::format(
        "    <inertial><origin xyz=\"{:.17g} {:.17g} {:.17g}\" rpy=\"{}\"/><mass "
        "value=\"{:.17g}\"/><inertia ixx=\"{:.17g}\" iyy=\"{:.17g}\" izz=\"{:.17g}\" ixy=\"0\" "
        "ixz=\"0\" iyz=\"0\"/></inertial>\n",
        m->body_ipos[3 * b], m->body_ipos[3 * b + 1], m->body_ipos[3 * b + 2],
        rpyOf(m->body_iquat + 4 * b), m->body_mass[b], m->body_inertia[3 * b],
        m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2]);
    for (int g = 0; g < m->ngeom; ++g) {
      if (m->geom_bodyid[g] != b) continue;
      const char* geomName = mj_id2name(m, mjOBJ_GEOM, g);
      const double* s = m->geom_size + 3 * g;
      std::string shape;
      switch (m->geom_type[g]) {
        case mjGEOM_BOX:
          shape =
              fmt::format("<box size=\"{:.17g} {:.17g} {:.17g}\"/>", 2 * s[0], 2 * s[1], 2 * s[2]);
          break;
        case mjGEOM_CAPSULE:
          shape = fmt::format("<cylinder radius=\"{:.17g}\" length=\"{:.17g}\"/>", s[0], 2 * s[1]);
          break;
        case mjGEOM_SPHERE:
          shape = g == head
                      ? "<mesh filename=\"package://" + name + "_description/meshes/head.stl\"/>"
                      : fmt::format("<sphere radius=\"{:.17g}\"/>", s[0]);
          break;
        default:
          ADD_FAILURE() << "geom type " << m->geom_type[g];
          break;
      }
      u << fmt::format(
          "    <collision{}><origin xyz=\"{:.17g} {:.17g} {:.17g}\" rpy=\"{}\"/><geometry>{}"
          "</geometry></collision>\n",
          geomName != nullptr ? fmt::format(" name=\"{}\"", geomName) : std::string(),
          m->geom_pos[3 * g], m->geom_pos[3 * g + 1], m->geom_pos[3 * g + 2],
          rpyOf(m->geom_quat + 4 * g), shape);
    }
    u << "  </link>\n";
  }
  for (int j = 0; j < sim.layout().jointCount; ++j) {
    const int jid = j + 1, b = m->jnt_bodyid[jid];
    const double speed = sim.speedLimits()(j);
    u << fmt::format(
        "  <joint name=\"{}\" type=\"revolute\"><parent link=\"{}\"/><child link=\"{}\"/>"
        "<origin xyz=\"{:.17g} {:.17g} {:.17g}\" rpy=\"{}\"/><axis xyz=\"{:.17g} {:.17g} "
        "{:.17g}\"/><limit lower=\"{:.17g}\" upper=\"{:.17g}\" effort=\"{:.17g}\"{}/></joint>\n",
        sim.layout().jointNames[static_cast<std::size_t>(j)],
        mj_id2name(m, mjOBJ_BODY, m->body_parentid[b]), mj_id2name(m, mjOBJ_BODY, b),
        m->body_pos[3 * b], m->body_pos[3 * b + 1], m->body_pos[3 * b + 2],
        rpyOf(m->body_quat + 4 * b), m->jnt_axis[3 * jid], m->jnt_axis[3 * jid + 1],
        m->jnt_axis[3 * jid + 2], m->jnt_range[2 * jid], m->jnt_range[2 * jid + 1],
        sim.torqueLimits()(j),
        std::isfinite(speed) ? fmt::format(" velocity=\"{:.17g}\"", speed) : std::string());
  }
  u << "</robot>\n";
  std::ofstream(dir / "urdf" / (name + ".urdf")) << u.str();
  // The profile: the bundled one's names, the frames as sites on the links, the camera added.
  const RobotProfile& p = bundled.profile;
  std::string sites = "sites:\n";
  for (const std::string& site : {p.feet[0].sole, p.feet[1].sole, p.pelvis, p.torso, p.head}) {
    const int s = mj_name2id(m, mjOBJ_SITE, site.c_str());
    sites +=
        fmt::format("  {}: {{body: {}, pos: [{}]}}\n", site,
                    mj_id2name(m, mjOBJ_BODY, m->site_bodyid[s]), numbers3(m->site_pos + 3 * s));
  }
  const int c = mj_name2id(m, mjOBJ_CAMERA, p.camera.c_str());
  EXPECT_GE(c, 0);
  const std::string camera = fmt::format(
      "camera: {{name: {}, body: {}, pos: [{}], quat: [{:.17g}, {}], vertical_fov: {:.17g}}}",
      p.camera, mj_id2name(m, mjOBJ_BODY, m->cam_bodyid[c]), numbers3(m->cam_pos + 3 * c),
      m->cam_quat[4 * c], numbers3(m->cam_quat + 4 * c + 1),
      m->cam_fovy[c] * 3.14159265358979323846 / 180.0);
  std::string profile = slurp(wos::dataDirectory() + "/robots/" + name + ".yaml");
  replace(profile, "model: " + name + ".xml", "model: urdf/" + name + ".urdf\n" + sites);
  replace(profile, "camera: " + p.camera, camera);
  const fs::path out = dir / (name + "-urdf.yaml");
  std::ofstream(out) << profile;
  return out;
}

}  // namespace

TEST(RobotModel, AUrdfWithMeshesInItsPackageIsReadThroughAProfile) {
  const fs::path dir = test::tempDir("wos_test_robot_model") / "hrp4like_description";
  fs::remove_all(dir);
  const fs::path profile = urdfPackage("hrp4like", dir);
  const Robot robot = test::fromAnotherDirectory([&] { return readRobot(profile.string()); });
  const Scenario flat = wos::sim::testing::flatScenario();
  const Simulation urdf(flat, robot), bundled(flat, wos::sim::testing::robotXml());
  EXPECT_EQ(urdf.layout().jointNames, bundled.layout().jointNames);
  EXPECT_NEAR(urdf.mass(), bundled.mass(), 1e-9);
  for (Eigen::Index j = 0; j < urdf.torqueLimits().size(); ++j) {
    EXPECT_EQ(urdf.torqueLimits()(j), bundled.torqueLimits()(j)) << j;
    EXPECT_EQ(urdf.speedLimits()(j), bundled.speedLimits()(j)) << j;
  }
  EXPECT_EQ(urdf.layout().sole[0].length, 0.25);
  EXPECT_EQ(urdf.layout().sole[1].width, 0.13);
  EXPECT_EQ(urdf.model()->nmesh, 1);
  for (const control::Frame f :
       {control::Frame::LeftSole, control::Frame::Pelvis, control::Frame::Head})
    EXPECT_LT((urdf.framePosition(f) - urdf.basePosition() -
               (bundled.framePosition(f) - bundled.basePosition()))
                  .norm(),
              1e-9);  // (the URDF's root link stands at the origin, hrp4like's at 0.8 m)
  // No armature in a URDF: the sanity check says so.
  bool armatureWarned = false;
  for (const std::string& w : robot.warnings)
    armatureWarned |= w.find("no armature") != std::string::npos;
  EXPECT_TRUE(armatureWarned);
  // A mesh the package does not hold, a mesh MuJoCo 2.2.2 cannot read, a prismatic joint.
  const fs::path urdfFile = dir / "urdf" / "hrp4like.urdf";
  const std::string good = slurp(urdfFile);
  const auto refusedWith = [&](const std::string& from, const std::string& to,
                               const std::string& expected) {
    std::string text = good;
    const std::size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    std::ofstream(urdfFile) << text;
    try {
      (void)readRobot(profile.string());
      ADD_FAILURE() << "no error for " << to;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file(), urdfFile.string()) << e.what();
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  };
  refusedWith("meshes/head.stl", "meshes/face.stl", "no such mesh file");
  fs::copy_file(dir / "meshes" / "head.stl", dir / "meshes" / "head.dae");
  refusedWith("meshes/head.stl", "meshes/head.dae", "STL and OBJ meshes only");
  refusedWith("name=\"NECK_Y\" type=\"revolute\"", "name=\"NECK_Y\" type=\"prismatic\"",
              "only revolute and continuous");
  // A joint without an effort limit: its motor has no ctrlrange, named by its actuator.
  {
    std::string text = good;
    const std::size_t at = text.find("effort=", text.find("name=\"NECK_P\""));
    text.replace(at, text.find(' ', at) - at, "effort=\"0\"");
    std::ofstream(urdfFile) << text;
    try {
      (void)readRobot(profile.string());
      ADD_FAILURE() << "no error for a joint without an effort limit";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "actuator 'NECK_P'") << e.what();
      EXPECT_NE(std::string(e.what()).find("ctrlrange"), std::string::npos) << e.what();
    }
  }
  std::ofstream(urdfFile) << good;
}

namespace {

// The compiled pose of camera `name` in its body, and its fovy, of `m`.
struct CameraMount {
  std::string body;
  std::array<double, 3> pos{};
  std::array<double, 4> quat{};
  double fovy = 0;
};
CameraMount cameraMount(const mjModel* m, const std::string& name) {
  const int c = mj_name2id(m, mjOBJ_CAMERA, name.c_str());
  if (c < 0) return {};
  CameraMount out;
  out.body = mj_id2name(m, mjOBJ_BODY, m->cam_bodyid[c]);
  for (int k = 0; k < 3; ++k) out.pos[static_cast<std::size_t>(k)] = m->cam_pos[3 * c + k];
  for (int k = 0; k < 4; ++k) out.quat[static_cast<std::size_t>(k)] = m->cam_quat[4 * c + k];
  out.fovy = m->cam_fovy[c];
  return out;
}

}  // namespace

// Issue 14's test of the second robot as users have models: g1like as a ROS-style URDF package
// (meshes in a subfolder, package:// names) and as an MJCF split into <include>d files, each
// read through a profile written beside it, from another working directory.
TEST(RobotModel, TheSecondRobotAsAUrdfPackageIsReadThroughAProfileFromElsewhere) {
  const fs::path dir = test::tempDir("wos_test_robot_model") / "g1like_description";
  fs::remove_all(dir);
  const fs::path profile = urdfPackage("g1like", dir);
  const Robot robot = test::fromAnotherDirectory([&] { return readRobot(profile.string()); });
  const Robot bundledRobot = readRobot(wos::dataDirectory() + "/robots/g1like.yaml");
  const Scenario flat = wos::sim::testing::flatScenario();
  const Simulation urdf(flat, robot), bundled(flat, bundledRobot);
  EXPECT_EQ(urdf.layout().jointNames, bundled.layout().jointNames);
  EXPECT_EQ(urdf.layout().jointCount, 29);
  EXPECT_NEAR(urdf.mass(), bundled.mass(), 1e-9);
  EXPECT_EQ(urdf.model()->nmesh, 1);
  for (Eigen::Index j = 0; j < urdf.torqueLimits().size(); ++j) {
    EXPECT_EQ(urdf.torqueLimits()(j), bundled.torqueLimits()(j)) << j;
    EXPECT_FALSE(std::isfinite(urdf.speedLimits()(j))) << j;  // g1like has none
  }
  EXPECT_EQ(urdf.layout().sole[0].length, 0.18);
  EXPECT_EQ(urdf.layout().sole[1].width, 0.072);
  for (const control::Frame f :
       {control::Frame::LeftSole, control::Frame::RightSole, control::Frame::Pelvis,
        control::Frame::Torso, control::Frame::Head})
    EXPECT_LT((urdf.framePosition(f) - urdf.basePosition() -
               (bundled.framePosition(f) - bundled.basePosition()))
                  .norm(),
              1e-9);
  // The profile's camera is where the bundled model's <camera> is, with its field of view.
  const CameraMount a = cameraMount(urdf.model(), "head_camera");
  const CameraMount b = cameraMount(bundled.model(), "head_camera");
  EXPECT_EQ(a.body, "torso_link");
  EXPECT_EQ(a.body, b.body);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_NEAR(a.pos[k], b.pos[k], 1e-12) << k;
  for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(a.quat[k], b.quat[k], 1e-9) << k;
  EXPECT_NEAR(a.fovy, b.fovy, 1e-9);
  // A camera body the model does not have is named with the profile's field.
  std::string text = slurp(profile);
  replace(text, "camera: {name: head_camera, body: torso_link,",
          "camera: {name: head_camera, body: torso,");
  std::ofstream(dir / "nocamera.yaml") << text;
  try {
    (void)readRobot((dir / "nocamera.yaml").string());
    ADD_FAILURE() << "no error for a camera on a missing body";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), (dir / "nocamera.yaml").string());
    EXPECT_EQ(e.field(), "camera.body") << e.what();
    EXPECT_EQ(e.value(), "'torso'") << e.what();
  }
}

TEST(RobotModel, TheSecondRobotAsAnMjcfWithIncludesCompilesToTheBundledModel) {
  // g1like.xml with its defaults and its actuators in files of parts/, the
  // profile one folder up, read from another working directory.
  const fs::path dir = test::tempDir("wos_test_robot_model") / "g1like_includes";
  fs::remove_all(dir);
  fs::create_directories(dir / "model" / "parts");
  std::string xml = slurp(wos::dataDirectory() + "/robots/g1like.xml");
  const auto cut = [&](const std::string& begin, const std::string& end, const std::string& file) {
    const std::size_t a = xml.find(begin);
    const std::size_t b = xml.find(end, a);
    ASSERT_NE(a, std::string::npos) << begin;
    ASSERT_NE(b, std::string::npos) << end;
    const std::string part = xml.substr(a, b + end.size() - a);
    xml.replace(a, b + end.size() - a, "<include file=\"parts/" + file + "\"/>");
    std::ofstream(dir / "model" / "parts" / file) << "<mujoco>\n" << part << "\n</mujoco>\n";
  };
  cut("<default>", "<motor ctrllimited=\"true\"/>\n  </default>", "defaults.xml");
  cut("<actuator>", "</actuator>", "actuators.xml");
  std::ofstream(dir / "model" / "g1like.xml") << xml;
  std::string profile = slurp(wos::dataDirectory() + "/robots/g1like.yaml");
  replace(profile, "model: g1like.xml", "model: model/g1like.xml");
  std::ofstream(dir / "g1like.yaml") << profile;

  const Robot robot =
      test::fromAnotherDirectory([&] { return readRobot((dir / "g1like.yaml").string()); });
  const Robot bundledRobot = readRobot(wos::dataDirectory() + "/robots/g1like.yaml");
  const Scenario flat = wos::sim::testing::flatScenario();
  const Simulation split(flat, robot), bundled(flat, bundledRobot);
  const mjModel* s = split.model();
  const mjModel* r = bundled.model();
  // The same model: sizes, and every body, joint, geom and actuator number.
  ASSERT_EQ(s->nbody, r->nbody);
  ASSERT_EQ(s->njnt, r->njnt);
  ASSERT_EQ(s->ngeom, r->ngeom);
  ASSERT_EQ(s->nu, r->nu);
  const auto same = [](const double* x, const double* y, int n, const char* what) {
    for (int i = 0; i < n; ++i) EXPECT_EQ(x[i], y[i]) << what << "[" << i << "]";
  };
  same(s->body_pos, r->body_pos, 3 * r->nbody, "body_pos");
  same(s->body_quat, r->body_quat, 4 * r->nbody, "body_quat");
  same(s->body_mass, r->body_mass, r->nbody, "body_mass");
  same(s->body_inertia, r->body_inertia, 3 * r->nbody, "body_inertia");
  same(s->jnt_range, r->jnt_range, 2 * r->njnt, "jnt_range");
  same(s->dof_armature, r->dof_armature, r->nv, "dof_armature");
  same(s->dof_damping, r->dof_damping, r->nv, "dof_damping");
  same(s->geom_size, r->geom_size, 3 * r->ngeom, "geom_size");
  same(s->geom_pos, r->geom_pos, 3 * r->ngeom, "geom_pos");
  same(s->geom_friction, r->geom_friction, 3 * r->ngeom, "geom_friction");
  same(s->actuator_ctrlrange, r->actuator_ctrlrange, 2 * r->nu, "actuator_ctrlrange");
  for (int g = 0; g < r->ngeom; ++g) {
    EXPECT_EQ(s->geom_contype[g], r->geom_contype[g]) << g;
    EXPECT_EQ(s->geom_conaffinity[g], r->geom_conaffinity[g]) << g;
  }
  EXPECT_EQ(split.servoGains().kp(3), bundled.servoGains().kp(3));
  EXPECT_EQ(split.layout().sole[0].length, bundled.layout().sole[0].length);
}
