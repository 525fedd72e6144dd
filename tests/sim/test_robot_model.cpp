// Robot models as users have them (issue 14, sim::loadRobotModel): meshes in a folder beside
// the model, parts in <include>d files, MuJoCo >= 2.3's implicit limits and actuatorfrcrange,
// loaded from anywhere; and bad models named with their file.
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sim_test_util.hpp"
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
  std::string xml = slurp(defaultRobotPath());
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
  EXPECT_EQ(loadRobotModel(defaultRobotPath(), &notes), slurp(defaultRobotPath()));
  EXPECT_TRUE(notes.conversions.empty());
}

TEST(RobotModel, AUsersModelWithMeshesIncludesAndNewerLimitsCompilesAsTheBundledOne) {
  const fs::path dir = test::tempDir("wos_test_robot_model") / "user";
  const fs::path model = userModel(dir);
  // From another working directory: the mesh and the include are found beside the model.
  const fs::path before = fs::current_path();
  fs::current_path(fs::temp_directory_path());
  RobotModelNotes notes;
  const std::string xml = loadRobotModel(model.string(), &notes);
  fs::current_path(before);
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
  const int neck = mj_name2id(u, mjOBJ_ACTUATOR, "NECK_Y");
  ASSERT_GE(neck, 0);
  EXPECT_EQ(u->actuator_forcelimited[neck], 1);
  EXPECT_EQ(u->actuator_forcerange[2 * neck + 1], 12.4);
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
