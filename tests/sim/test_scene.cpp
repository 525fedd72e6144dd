#include <fmt/format.h>
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <memory>
#include <random>
#include <tuple>
#include <vector>

#include "sim_test_util.hpp"
#include "wos/core/error.hpp"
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

// The world of `s` as a terrain-map scenario: its rasterised map with unknown cells over
// `unknown` and holes over `hole`, no patches, no ground.
Scenario asTerrainMap(const Scenario& s, const OrientedRect& unknown, const OrientedRect& hole) {
  auto map = std::make_shared<ElevationMap>(buildElevationMap(s));
  map->forEachMapCellIn(unknown, [&](const CellIndex& c) {
    map->set(c, ElevationMap::kUnknown);
    return true;
  });
  map->forEachMapCellIn(hole, [&](const CellIndex& c) {
    map->set(c, ElevationMap::kHole);
    return true;
  });
  Scenario t = s;
  t.patches.clear();
  t.ground.reset();
  t.terrain = TerrainMap{"in-memory.json", map};
  return t;
}

// Trial `trial`'s map for the terrain box tests: blocks of 3 x 2 cells of one random level (so
// that boxes merge), some unknown or holes.
ElevationMap blockMap(int trial) {
  std::uniform_int_distribution<int> level(0, 5);
  ElevationMap map(Bounds{Vec2(-0.3, -0.2), Vec2(0.5, 0.4)}, 0.02);
  for (int ix = 0; ix < map.cellsX(); ++ix)
    for (int iy = 0; iy < map.cellsY(); ++iy) {
      std::seed_seq seed{trial, ix / 3, iy / 2};
      std::mt19937 cell(seed);
      const int l = level(cell);
      map.set({ix, iy}, l == 0   ? ElevationMap::kUnknown
                        : l == 1 ? ElevationMap::kHole
                                 : 0.04f * static_cast<float>(l));
    }
  return map;
}

TEST(TerrainBoxes, CoverEveryGroundCellOnceAtItsHeightAndNothingElse) {
  for (int trial = 0; trial < 20; ++trial) {
    const ElevationMap map = blockMap(trial);
    const std::vector<TerrainBox> boxes = terrainBoxes(map, 1000000);
    Eigen::MatrixXi cover = Eigen::MatrixXi::Zero(map.cellsX(), map.cellsY());
    for (const TerrainBox& b : boxes) {
      ASSERT_LT(b.ix0, b.ix1);
      ASSERT_LT(b.iy0, b.iy1);
      for (int ix = b.ix0; ix < b.ix1; ++ix)
        for (int iy = b.iy0; iy < b.iy1; ++iy) {
          ++cover(ix, iy);
          EXPECT_EQ(map.at({ix, iy}), b.height);
        }
    }
    int ground = 0;
    for (int ix = 0; ix < map.cellsX(); ++ix)
      for (int iy = 0; iy < map.cellsY(); ++iy) {
        const bool isGround = ElevationMap::isGround(map.at({ix, iy}));
        EXPECT_EQ(cover(ix, iy), isGround ? 1 : 0) << ix << " " << iy;
        ground += isGround;
      }
    // Merged: fewer boxes than blocks of ground.
    EXPECT_LT(boxes.size(), static_cast<std::size_t>(ground) / 6 + 1);
    // The limit: one box more than allowed says "too many".
    EXPECT_EQ(terrainBoxes(map, 3).size(), 4u);
  }
}

TEST(TerrainBoxes, OverlapsReachOnlyUnderGroundAtLeastAsHigh) {
  for (int trial = 0; trial < 20; ++trial) {
    const ElevationMap map = blockMap(trial);
    int grown = 0;
    for (const TerrainBox& b : terrainBoxes(map, 1000000)) {
      const TerrainBox g = overlappedTerrainBox(map, b, 2);
      // It holds the box, reaches at most 2 cells beyond it on each side, and only over ground
      // of at least its height (so the world's surface, the highest top over each cell, is the
      // map's); never over a hole, an unknown or a lower cell, nor out of the map.
      ASSERT_LE(g.ix0, b.ix0);
      ASSERT_GE(g.ix1, b.ix1);
      ASSERT_LE(g.iy0, b.iy0);
      ASSERT_GE(g.iy1, b.iy1);
      ASSERT_LE(b.ix0 - g.ix0, 2);
      ASSERT_LE(g.ix1 - b.ix1, 2);
      ASSERT_LE(b.iy0 - g.iy0, 2);
      ASSERT_LE(g.iy1 - b.iy1, 2);
      ASSERT_GE(g.ix0, 0);
      ASSERT_GE(g.iy0, 0);
      ASSERT_LE(g.ix1, map.cellsX());
      ASSERT_LE(g.iy1, map.cellsY());
      EXPECT_EQ(g.height, b.height);
      // The box is the whole rectangle g: its sides and its corners.
      for (int ix = g.ix0; ix < g.ix1; ++ix)
        for (int iy = g.iy0; iy < g.iy1; ++iy) {
          if (ix >= b.ix0 && ix < b.ix1 && iy >= b.iy0 && iy < b.iy1) continue;  // its own cells
          const float z = map.at({ix, iy});
          ASSERT_TRUE(ElevationMap::isGround(z)) << ix << " " << iy;
          ASSERT_GE(z, b.height) << ix << " " << iy;
        }
      // And it reaches as far as that allows: one cell more on a side that did not reach 2
      // would take in a cell that is not ground of at least its height (or leave the map).
      const auto blocked = [&](int ix, int iy) {
        if (ix < 0 || iy < 0 || ix >= map.cellsX() || iy >= map.cellsY()) return true;
        const float z = map.at({ix, iy});
        return !ElevationMap::isGround(z) || z < b.height;
      };
      const auto anyBlockedColumn = [&](int ix) {
        for (int iy = b.iy0; iy < b.iy1; ++iy)
          if (blocked(ix, iy)) return true;
        return false;
      };
      const auto anyBlockedRow = [&](int iy) {  // across the grown columns
        for (int ix = g.ix0; ix < g.ix1; ++ix)
          if (blocked(ix, iy)) return true;
        return false;
      };
      if (b.ix0 - g.ix0 < 2) {
        EXPECT_TRUE(anyBlockedColumn(g.ix0 - 1));
      }
      if (g.ix1 - b.ix1 < 2) {
        EXPECT_TRUE(anyBlockedColumn(g.ix1));
      }
      if (b.iy0 - g.iy0 < 2) {
        EXPECT_TRUE(anyBlockedRow(g.iy0 - 1));
      }
      if (g.iy1 - b.iy1 < 2) {
        EXPECT_TRUE(anyBlockedRow(g.iy1));
      }
      grown += g.ix0 != b.ix0 || g.ix1 != b.ix1 || g.iy0 != b.iy0 || g.iy1 != b.iy1;
    }
    EXPECT_GT(grown, 0);
    // Zero cells: the box itself.
    const TerrainBox b = terrainBoxes(map, 1000000).front();
    const TerrainBox g = overlappedTerrainBox(map, b, 0);
    EXPECT_EQ(std::tie(g.ix0, g.iy0, g.ix1, g.iy1), std::tie(b.ix0, b.iy0, b.ix1, b.iy1));
  }
}

// Why the boxes overlap: a sole landing (from 5 mm) 1 mm across the seam between two boxes of one
// height meets the edge of the box it barely touches, and MuJoCo's box-box collision gives that
// contact a horizontal normal (a sideways force, a "riser contact" of the walk's quality); with the
// box reaching 4 cm under its neighbour (overlappedTerrainBox's 2 cells) the contacts are vertical.
// With the walk's impratio of 10 (measured: 2.4 kN, against none with the overlap; with MuJoCo's
// default impratio 1 this case shows none either way).
TEST(Scene, ASeamBetweenBoxesOfOneHeightIsAnEdgeUnlessTheyOverlap) {
  const auto sideways = [](double overlap) {
    // Box A: x in [-1, overlap], box B: x in [-overlap, 1], tops at z = 0; the sole (HRP-4's,
    // 19 kg) lands on B with 1 mm of its heel over A.
    const std::string xml = fmt::format(
        R"(<mujoco><option timestep="0.002" impratio="10"/><worldbody>
           <geom type="box" size="{0} 0.5 0.25" pos="{1} 0 -0.25"/>
           <geom type="box" size="{0} 0.5 0.25" pos="{2} 0 -0.25"/>
           <body pos="0.124 0 0.03"><freejoint/>
           <geom type="box" size="0.125 0.065 0.025" mass="19"/></body>
           </worldbody></mujoco>)",
        0.5 * (1 + overlap), 0.5 * (-1 + overlap), 0.5 * (1 - overlap));
    const ModelPtr m = loadModelFromXml(xml);
    DataPtr d = makeData(m.get());
    double worst = 0.0;  // the largest force of a contact whose normal is not within 25 deg of z
    for (int k = 0; k < 1000; ++k) {
      mj_step(m.get(), d.get());
      for (int i = 0; i < d->ncon; ++i) {
        if (std::abs(d->contact[i].frame[2]) > std::cos(25.0 * M_PI / 180.0)) continue;
        mjtNum f[6];
        mj_contactForce(m.get(), d.get(), i, f);
        worst = std::max(worst, std::abs(f[0]));
      }
    }
    return worst;
  };
  EXPECT_GT(sideways(0.0), 20.0);  // a riser contact by the walk's threshold
  EXPECT_EQ(sideways(0.04), 0.0);
}

TEST(Scene, ATerrainMapIsBoxesWhoseTopsAreItsCells) {
  // The flat world's floor at 0.1 m and its 0.08 m step, a strip of unknown cells and a hole.
  const Scenario box = testing::flatScenario(0.1);
  const Scenario s = asTerrainMap(box, OrientedRect{Vec2(-1.0, 1.0), 0.0, 0.4, 0.4},
                                  OrientedRect{Vec2(-1.0, -1.0), 0.0, 0.4, 0.6});
  const ElevationMap& map = *s.terrain->map;
  EXPECT_NEAR(sceneBottom(s), 0.1 - 0.5, 1e-6);  // the map holds float heights
  const Simulation sim(s, testing::robotXml());
  const Simulation boxWorld(box, testing::robotXml());
  const int patch = mj_name2id(boxWorld.model(), mjOBJ_GEOM, "patch_0");
  ASSERT_GE(patch, 0);
  const mjModel* m = sim.model();
  int terrain = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    const char* name = mj_id2name(m, mjOBJ_GEOM, g);
    if (name == nullptr || std::string(name).rfind("terrain_", 0) != 0) continue;
    ++terrain;
    EXPECT_EQ(m->geom_type[g], mjGEOM_BOX);
    EXPECT_EQ(m->geom_group[g], 0);
    EXPECT_NEAR(m->geom_pos[3 * g + 2] - m->geom_size[3 * g + 2], sceneBottom(s), 1e-9);
    // The contact parameters of a patch box of the box world.
    for (int k = 0; k < 3; ++k)
      EXPECT_EQ(m->geom_friction[3 * g + k], boxWorld.model()->geom_friction[3 * patch + k]);
    for (int k = 0; k < mjNREF; ++k)
      EXPECT_EQ(m->geom_solref[mjNREF * g + k], boxWorld.model()->geom_solref[mjNREF * patch + k]);
    for (int k = 0; k < mjNIMP; ++k)
      EXPECT_EQ(m->geom_solimp[mjNIMP * g + k], boxWorld.model()->geom_solimp[mjNIMP * patch + k]);
  }
  EXPECT_GT(terrain, 0);
  EXPECT_LT(terrain, 12);  // a handful of rectangles, not one per cell
  // A ray down onto every cell, near its centre and near each of its corners, meets the map's
  // height (risers are vertical at the cell borders); none meets anything over holes and unknown
  // cells.
  const mjtNum down[3] = {0, 0, -1};
  const mjtByte world[mjNGROUP] = {1, 0, 0, 0, 0, 0};
  const double r = map.resolution();
  int holes = 0, unknown = 0;
  for (int ix = 0; ix < map.cellsX(); ++ix)
    for (int iy = 0; iy < map.cellsY(); ++iy) {
      const float z = map.at({ix, iy});
      holes += ElevationMap::isHole(z);
      unknown += ElevationMap::isUnknown(z);
      for (const Vec2& offset : {Vec2(0, 0), Vec2(-0.49, -0.49), Vec2(0.49, 0.49)}) {
        const Vec2 p = map.center({ix, iy}) + r * offset;
        const mjtNum from[3] = {p.x(), p.y(), 3.0};
        int geom = -1;
        const double d = mj_ray(m, sim.data(), from, down, world, 1, -1, &geom);
        if (ElevationMap::isGround(z)) {
          ASSERT_GE(d, 0.0) << p.transpose();
          EXPECT_NEAR(3.0 - d, z, 1e-6) << p.transpose();
        } else {
          EXPECT_EQ(geom, -1) << p.transpose();
        }
      }
    }
  EXPECT_GT(holes, 0);
  EXPECT_GT(unknown, 0);
}

TEST(Scene, ATerrainMapOfTooManyBoxesIsAnInputErrorNamingIt) {
  Scenario s = asTerrainMap(testing::flatScenario(0.0), {}, {});
  auto map = std::make_shared<ElevationMap>(*s.terrain->map);
  for (int ix = 0; ix < map->cellsX(); ++ix)  // a chequerboard of two heights
    for (int iy = 0; iy < map->cellsY(); ++iy) map->set({ix, iy}, 0.01f * ((ix + iy) % 2));
  s.terrain->map = map;
  SceneOptions o;
  o.maxTerrainBoxes = 1000;
  try {
    (void)sceneXml(s, testing::robotXml(), o);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "in-memory.json");
    EXPECT_NE(std::string(e.what()).find("more than 1000 boxes"), std::string::npos) << e.what();
  }
}

// Why the terrain map is boxes and not a MuJoCo height field (docs/simulation.md "Worlds from
// maps"): MuJoCo 2.2's convex-hfield collision keeps the first 50 contacts (mjMAXCONPAIR) in its
// scan of the grid, row by row along y, so a sole over a fine grid gets them all along one edge
// and rolls over. A 0.25 x 0.13 m box of 19 kg (the sole, half the robot) dropped flat onto a
// flat hfield of 0.02 m vertex spacing ends up on its side; on terrain boxes it lies flat. If a
// MuJoCo update makes this test fail, the height field may be reconsidered.
TEST(Scene, AMujocoHeightFieldRollsASoleOverWhereABoxDoesNot) {
  const auto drop = [](bool hfield) {
    const std::string ground =
        hfield ? R"(<asset><hfield name="hf" nrow="101" ncol="101" size="1 1 0.5 0.5"/></asset>
                   <worldbody><geom type="hfield" hfield="hf"/>)"
               : R"(<worldbody><geom type="box" size="1 1 0.25" pos="0 0 -0.15"/>)";
    const std::string xml = "<mujoco><option timestep=\"0.001\"/>" + ground +
                            R"(<body pos="0.013 0.007 0.2"><freejoint/>
                               <geom type="box" size="0.125 0.065 0.025" mass="19"/></body>
                               </worldbody></mujoco>)";
    const ModelPtr m = loadModelFromXml(xml);
    for (int i = 0; i < m->nhfielddata; ++i) m->hfield_data[i] = 0.2f;  // the top at z = 0.1
    DataPtr d = makeData(m.get());
    for (int k = 0; k < 2000; ++k) mj_step(m.get(), d.get());
    // The box's z axis (third column of its rotation) against the world's.
    return std::pair{d->ncon, d->xmat[9 * 1 + 8]};
  };
  const auto [boxContacts, boxUp] = drop(false);
  EXPECT_GT(boxContacts, 0);
  EXPECT_GT(boxUp, 0.999);  // flat
  const auto [hfieldContacts, hfieldUp] = drop(true);
  EXPECT_EQ(hfieldContacts, 50);  // mjMAXCONPAIR: truncated
  EXPECT_LT(hfieldUp, 0.9);       // tilted by more than 25 degrees
}

}  // namespace
}  // namespace wos::sim
