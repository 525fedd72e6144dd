#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <filesystem>

#include "sim_test_util.hpp"
#include "wos/sim/scene.hpp"
#include "wos/sim/simulation.hpp"

namespace wos::sim {
namespace {

TEST(Robot, MassAndHeightAreHrp4s) {
  const ModelPtr m = loadModelFromXml(testing::robotXml(), "hrp4like.xml");
  const RobotLayout layout(m.get(), RobotProfile{});
  double mass = 0.0;
  for (int b = layout.firstRobotBody; b < m->nbody; ++b) mass += m->body_mass[b];
  EXPECT_NEAR(mass, 38.05, 0.01);
  EXPECT_EQ(layout.jointCount, 24);
  EXPECT_EQ(m->nu, 24);
  // Standing height with straight legs: top of the head above the soles.
  DataPtr d = makeData(m.get());
  mj_forward(m.get(), d.get());
  const int head = mj_name2id(m.get(), mjOBJ_GEOM, "head");
  const int sole = mj_name2id(m.get(), mjOBJ_SITE, "r_sole");
  const double top = d->geom_xpos[3 * head + 2] + m->geom_size[3 * head];
  const double height = top - d->site_xpos[3 * sole + 2];
  EXPECT_NEAR(height, 1.5, 0.03);
}

TEST(Robot, HeavySolesChangeTheSimulatedRobotOnly) {
  SimulationOptions o;
  o.heavySoles = true;
  const Simulation sim(testing::flatScenario(), testing::robotXml(), o);
  const Simulation nominal(testing::flatScenario(), testing::robotXml());
  const mjModel* m = sim.model();
  const mjModel* c = sim.controllerModel();
  ASSERT_NE(m, c);
  for (const int g : {sim.layout().footGeoms[0].front(), sim.layout().footGeoms[1].front()}) {
    const int b = m->geom_bodyid[g];
    EXPECT_DOUBLE_EQ(m->body_mass[b], 1.0);
    for (int k = 0; k < 3; ++k) EXPECT_DOUBLE_EQ(m->body_inertia[3 * b + k], 1.0);
    // The controller's model is the nominal one.
    EXPECT_DOUBLE_EQ(c->body_mass[b], nominal.model()->body_mass[b]);
    EXPECT_NE(c->body_mass[b], 1.0);
  }
  for (int j = 0; j < sim.layout().jointCount; ++j) {
    EXPECT_EQ(m->dof_armature[6 + j], 0.0);
    EXPECT_DOUBLE_EQ(c->dof_armature[6 + j], nominal.model()->dof_armature[6 + j]);
  }
  // The weight is the simulated robot's: two 1.30 kg foot links now weigh 1 kg each.
  EXPECT_LT(sim.weight(), nominal.weight());
}

TEST(Robot, GeomsAreNamedForTheFallReport) {
  // A named geom by its name, a nameless one by its body's, an invalid index as such.
  const Simulation sim(testing::flatScenario(), testing::robotXml());
  const mjModel* m = sim.model();
  const int torso = mj_name2id(m, mjOBJ_GEOM, "torso");
  ASSERT_GE(torso, 0);
  EXPECT_EQ(sim.geomName(torso), "torso");
  int nameless = -1;
  for (int g = 0; g < m->ngeom && nameless < 0; ++g) {
    if (mj_id2name(m, mjOBJ_GEOM, g) == nullptr && m->geom_bodyid[g] == m->geom_bodyid[torso])
      nameless = g;
  }
  ASSERT_GE(nameless, 0);  // the torso body's capsules have no names
  EXPECT_EQ(sim.geomName(nameless), "a geom of torso");
  EXPECT_EQ(sim.geomName(-1), "geom -1");
  EXPECT_EQ(sim.geomName(m->ngeom), "geom " + std::to_string(m->ngeom));
}

TEST(Scene, EveryPatchIsASolidBoxDownToTheBottom) {
  const Scenario s = testing::flatScenario(0.3);
  const ModelPtr m = loadModelFromXml(sceneXml(s, testing::robotXml()));
  const double bottom = sceneBottom(s);
  EXPECT_DOUBLE_EQ(bottom, 0.3 - 0.5);
  for (std::size_t i = 0; i < s.patches.size(); ++i) {
    const int g = mj_name2id(m.get(), mjOBJ_GEOM, ("patch_" + std::to_string(i)).c_str());
    ASSERT_GE(g, 0);
    EXPECT_EQ(m->geom_type[g], mjGEOM_BOX);
    EXPECT_NEAR(m->geom_pos[3 * g + 2] + m->geom_size[3 * g + 2], s.patches[i].height, 1e-9);
    EXPECT_NEAR(m->geom_pos[3 * g + 2] - m->geom_size[3 * g + 2], bottom, 1e-9);
    EXPECT_NEAR(2 * m->geom_size[3 * g], s.patches[i].size.x(), 1e-9);
  }
  EXPECT_LT(mj_name2id(m.get(), mjOBJ_GEOM, "ground"), 0);  // no ground: holes elsewhere
}

TEST(Scene, GroundBoxWhenTheScenarioHasOne) {
  Scenario s = testing::flatScenario();
  s.ground = -0.2;
  const ModelPtr m = loadModelFromXml(sceneXml(s, testing::robotXml()));
  const int g = mj_name2id(m.get(), mjOBJ_GEOM, "ground");
  ASSERT_GE(g, 0);
  EXPECT_NEAR(m->geom_pos[3 * g + 2] + m->geom_size[3 * g + 2], -0.2, 1e-9);
  EXPECT_NEAR(m->geom_pos[3 * g + 2] - m->geom_size[3 * g + 2], -0.7, 1e-9);
}

TEST(Scene, AScenarioNameCannotInjectGeometry) {
  // The name goes into an XML comment of the scene: a "-->" in it must not close that comment.
  Scenario s = testing::flatScenario();
  const ModelPtr plain = loadModelFromXml(sceneXml(s, testing::robotXml()));
  s.name = "rod --> <geom name=\"injected\" type=\"box\" size=\"1 1 1\"/> <!-- ";
  const ModelPtr m = loadModelFromXml(sceneXml(s, testing::robotXml()));
  EXPECT_EQ(m->ngeom, plain->ngeom);
  EXPECT_LT(mj_name2id(m.get(), mjOBJ_GEOM, "injected"), 0);
}

TEST(Scene, TheWorldGoesIntoTheParsedTreeNotAfterAnyText) {
  // A commented-out <worldbody> before the real one (text insertion put the world into the
  // comment): the scene is the same as without it.
  const Scenario s = testing::flatScenario(0.3);
  std::string robot = testing::robotXml();
  const std::size_t at = robot.find("<mujoco");
  ASSERT_NE(at, std::string::npos);
  robot.insert(robot.find('>', at) + 1, "\n  <!-- <worldbody> an old note </worldbody> -->\n");
  const ModelPtr plain = loadModelFromXml(sceneXml(s, testing::robotXml()));
  const ModelPtr m = loadModelFromXml(sceneXml(s, robot));
  EXPECT_EQ(m->ngeom, plain->ngeom);
  EXPECT_GE(mj_name2id(m.get(), mjOBJ_GEOM, "patch_0"), 0);
  EXPECT_THROW(sceneXml(s, "<mujoco><worldbody>"), std::runtime_error);  // not well-formed
}

TEST(Scene, RejectsRobotWithoutWorldbody) {
  EXPECT_THROW(sceneXml(testing::flatScenario(), "<mujoco/>"), std::runtime_error);
}

TEST(Scene, LoadsEveryShippedScenario) {
  const std::filesystem::path dir = std::filesystem::path(dataDirectory()) / "scenarios";
  int loaded = 0;
  if (std::filesystem::exists(dir)) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() != ".yaml") continue;
      SCOPED_TRACE(entry.path().string());
      const Scenario s = loadScenario(entry.path().string());
      const Simulation sim(s, testing::robotXml());
      int patches = 0;
      for (int g = 0; g < sim.model()->ngeom; ++g) {
        const char* name = mj_id2name(sim.model(), mjOBJ_GEOM, g);
        if (name != nullptr && std::string(name).rfind("patch_", 0) == 0) ++patches;
      }
      EXPECT_EQ(patches, static_cast<int>(s.patches.size()));
      ++loaded;
    }
  }
  if (loaded == 0) GTEST_SKIP() << "no scenario files in " << dir;
}

}  // namespace
}  // namespace wos::sim
