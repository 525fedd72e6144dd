// Unit and integration tests of the planning module (fast; the statistical runs are in
// test_planning_slow.cpp, label "slow").
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <set>

#include "plan_checker.hpp"
#include "test_helpers.hpp"
#include "wos/core/angles.hpp"
#include "wos/core/error.hpp"
#include "wos/planning/astar_planner.hpp"
#include "wos/planning/benchmark.hpp"
#include "wos/planning/feasibility.hpp"
#include "wos/planning/footstep_planner.hpp"
#include "wos/planning/plan_io.hpp"
#include "wos/planning/reachable_region.hpp"
#include "wos/planning/selection_index.hpp"
#include "wos_test_temp.hpp"

using namespace wos;
using namespace wos::planning;

namespace {

PlanningProblem problemOf(const Scenario& s) {
  return PlanningProblem::fromScenario(s);
}

// A map with random boxes of random heights (some walls, some holes) for checker comparisons.
Scenario randomBoxes(unsigned seed) {
  Scenario s = ptest::flatScenario(3.0, 3.0, 2.5);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 25; ++i) {
    const double hts[] = {0.04, 0.08, 0.16, 0.3, 1.0};
    Patch p{Vec2(0.2 + 2.6 * u(rng), 0.2 + 2.6 * u(rng)),
            Vec2(0.05 + 0.5 * u(rng), 0.05 + 0.5 * u(rng)), u(rng) * kPi, hts[i % 5], ""};
    s.patches.push_back(p);
  }
  return s;
}

}  // namespace

// ---------------------------------------------------------------- catalogue and parameters

TEST(PrimitiveCatalogue, PaperDefaultIsMirroredAndSatisfiesR2) {
  const PrimitiveCatalogue u;
  ASSERT_EQ(u.forSupport(Foot::Right).size(), 20u);
  ASSERT_EQ(u.forSupport(Foot::Left).size(), 20u);
  const PlannerParameters p;
  const FeasibilityChecker ck(
      std::make_shared<ElevationMap>(buildElevationMap(ptest::flatScenario(3, 3, 2))), p,
      FootGeometry{});
  for (Foot sup : {Foot::Left, Foot::Right}) {
    const Footstep s{sup, Vec3(1.5, 1.5, 0), 0.7};
    for (std::size_t i = 0; i < u.forSupport(sup).size(); ++i) {
      const Primitive& a = u.forSupport(sup)[i];
      const Primitive& b = u.forSupport(other(sup))[i];
      EXPECT_EQ(a.forward, b.forward);
      EXPECT_EQ(a.lateral, -b.lateral);
      EXPECT_EQ(a.yaw, -b.yaw);
      const Footstep f = PrimitiveCatalogue::apply(s, a);
      EXPECT_EQ(f.foot, other(sup));
      EXPECT_TRUE(ck.kinematicallyAdmissible(f, s)) << "primitive " << i;  // Sec. 3.2.3
    }
  }
  // Right support: the left foot lands to the left (+y in the support frame).
  const Footstep f = PrimitiveCatalogue::apply({Foot::Right, Vec3(0, 0, 0), 0}, {0.1, 0.2, 0.4});
  EXPECT_NEAR(f.position.x(), 0.1, 1e-12);
  EXPECT_NEAR(f.position.y(), 0.2, 1e-12);
  EXPECT_NEAR(f.theta, 0.4, 1e-12);
  EXPECT_NEAR(u.longestPrimitive(), std::hypot(0.2, 0.3), 1e-12);
}

TEST(PlannerParameters, ScaledForARobotOfAnotherSize) {
  const PlannerParameters p;
  const PlannerParameters same = scaledForRobot(p, 1.0);
  EXPECT_EQ(same.scalars(), p.scalars());
  const PlannerParameters half = scaledForRobot(p, 0.5);
  EXPECT_DOUBLE_EQ(half.kinematics.dxPlus, 0.5 * p.kinematics.dxPlus);
  EXPECT_DOUBLE_EQ(half.kinematics.dzMinus, 0.5 * p.kinematics.dzMinus);
  EXPECT_DOUBLE_EQ(half.kinematics.ell, 0.5 * p.kinematics.ell);
  EXPECT_DOUBLE_EQ(half.body.rB, 0.5 * p.body.rB);
  EXPECT_DOUBLE_EQ(half.swing.hMax, 0.5 * p.swing.hMax);
  EXPECT_DOUBLE_EQ(half.singleSupportDuration, std::sqrt(0.5) * p.singleSupportDuration);
  EXPECT_DOUBLE_EQ(half.kinematics.dthetaPlus, p.kinematics.dthetaPlus);
  EXPECT_DOUBLE_EQ(half.footprintMargin, p.footprintMargin);
  EXPECT_DOUBLE_EQ(half.heightTolerance, p.heightTolerance);
  ASSERT_EQ(half.catalogue.forwardValues().size(), p.catalogue.forwardValues().size());
  for (std::size_t i = 0; i < p.catalogue.forwardValues().size(); ++i)
    EXPECT_DOUBLE_EQ(half.catalogue.forwardValues()[i], 0.5 * p.catalogue.forwardValues()[i]);
  EXPECT_EQ(half.catalogue.yawValues(), p.catalogue.yawValues());
  EXPECT_NO_THROW(half.validate("test"));
  EXPECT_THROW(scaledForRobot(p, 0.0), std::invalid_argument);
  EXPECT_THROW(scaledForRobot(p, std::nan("")), std::invalid_argument);
}

TEST(PlannerParameters, DocsTableIsTheGeneratedOne) {
  // docs/planner.md's key table is parameterTableMarkdown(), as `wos plan --list-parameters`
  // prints it: a key added, renamed or re-defaulted in the code without the docs fails here.
  std::ifstream in(std::string(WOS_SOURCE_DIR) + "/docs/planner.md");
  ASSERT_TRUE(in.good());
  const std::string docs((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(docs.find(parameterTableMarkdown()), std::string::npos)
      << "docs/planner.md's parameter table differs from `wos plan --list-parameters`";
  // One row per key, each key once, in scalars()' order; every key settable by its name.
  const auto& keys = parameterKeys();
  const auto scalars = PlannerParameters{}.scalars();
  ASSERT_EQ(keys.size(), scalars.size());
  std::set<std::string> names;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    EXPECT_EQ(keys[i].name, scalars[i].first);
    EXPECT_TRUE(names.insert(keys[i].name).second) << keys[i].name;
    PlannerParameters p;
    p.set(keys[i].name, "0.015625");
    EXPECT_EQ(keys[i].ref(p), 0.015625) << keys[i].name;
  }
  // The groups are the struct's: setting a key moves its member there.
  PlannerParameters p;
  p.set("dx_plus", "0.3");
  p.set("h_max", "0.2");
  p.set("r_b", "0.2");
  p.set("k_mu", "2");
  p.set("astar_weight", "3");
  EXPECT_EQ(p.kinematics.dxPlus, 0.3);
  EXPECT_EQ(p.swing.hMax, 0.2);
  EXPECT_EQ(p.body.rB, 0.2);
  EXPECT_EQ(p.rrt.kMu, 2.0);
  EXPECT_EQ(p.astar.weight, 3.0);
}

TEST(PlannerParameters, YamlSetAndErrors) {
  const PlannerParameters p = parsePlannerParameters(
      "k_mu: 0.5\nr_neigh: 0.3\ncatalogue: {forward: [0, 0.1], lateral: [0.25], yaw: [0]}\n",
      "p.yaml");
  EXPECT_EQ(p.rrt.kMu, 0.5);
  EXPECT_EQ(p.rrt.rNeigh, 0.3);
  EXPECT_EQ(p.catalogue.forSupport(Foot::Left).size(), 2u);
  EXPECT_EQ(p.swing.hMax, 0.24);  // untouched default
  EXPECT_THROW(parsePlannerParameters("k_muu: 1\n", "p.yaml"), InputError);
  EXPECT_THROW(parsePlannerParameters("h_max: 0.01\n", "p.yaml"), InputError);  // < h_min
  EXPECT_THROW(parsePlannerParameters("dh: .nan\n", "p.yaml"), InputError);
  PlannerParameters q;
  q.set("z_b", "0.35");
  EXPECT_EQ(q.body.zB, 0.35);
  EXPECT_THROW(q.set("z_b", "abc"), InputError);
  EXPECT_THROW(q.set("nope", "1"), InputError);
  try {
    parsePlannerParameters("r_b: -1\n", "p.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("r_b"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("p.yaml"), std::string::npos);
  }
  EXPECT_EQ(parseCriterion("height"), Criterion::Height);
  EXPECT_THROW(parseCriterion("fast"), InputError);
}

TEST(PlannerStatus, OneNamePerStatusAndSetupSaysReady) {
  // One status for off-line and on-line planning: every value has its own name.
  const std::vector<PlannerStatus> all{
      PlannerStatus::Ready,         PlannerStatus::ExactSolution, PlannerStatus::Frontier,
      PlannerStatus::KeptValidPart, PlannerStatus::NoPlan,        PlannerStatus::Timeout,
      PlannerStatus::Exhausted,     PlannerStatus::MemoryLimit,   PlannerStatus::InvalidStart,
      PlannerStatus::InvalidGoal,   PlannerStatus::NotSetUp};
  std::set<std::string> names;
  for (PlannerStatus s : all) {
    const std::string n = toString(s);
    EXPECT_NE(n, "unknown");
    EXPECT_TRUE(names.insert(n).second) << n;
    EXPECT_EQ(readyToSolve(s), s == PlannerStatus::Ready || s == PlannerStatus::ExactSolution);
    EXPECT_EQ(hasPlan(s), s == PlannerStatus::ExactSolution || s == PlannerStatus::Frontier ||
                              s == PlannerStatus::KeptValidPart);
  }
  // A valid problem is reported valid by setup() (not as a Timeout), by both planners; a solve()
  // that ends without a plan is a Timeout.
  const PlanningProblem prob = problemOf(ptest::flatScenario(4, 3, 3.2));
  FootstepPlanner rrt({}, 1);
  EXPECT_EQ(rrt.setup(prob), PlannerStatus::Ready);
  EXPECT_EQ(rrt.solve(iterationBudget(1)), PlannerStatus::Timeout);
  AStarFootstepPlanner astar{PlannerParameters{}};
  EXPECT_EQ(astar.setup(prob), PlannerStatus::Ready);
  // The start already in G: setup() has the solution.
  PlanningProblem there = prob;
  there.goal.center = prob.start.support.xy();
  there.goal.radius = 0.3;
  EXPECT_EQ(rrt.setup(there), PlannerStatus::ExactSolution);
  EXPECT_TRUE(readyToSolve(rrt.setup(there)));
}

TEST(Termination, Composition) {
  PlannerProgress p;
  p.iterations = 10;
  p.elapsedSeconds = 0.5;
  EXPECT_TRUE(iterationBudget(10)(p));
  EXPECT_FALSE(iterationBudget(11)(p));
  EXPECT_FALSE(timeBudget(1.0)(p));
  EXPECT_TRUE((timeBudget(1.0) || iterationBudget(5))(p));
  EXPECT_FALSE((timeBudget(1.0) && iterationBudget(5))(p));
  EXPECT_FALSE(costReached(3)(p));  // no plan yet
  p.bestCostFn = [] { return 2.0; };
  EXPECT_TRUE(costReached(3)(p));
  std::atomic<bool> flag{false};
  const auto c = cancelled(flag);
  EXPECT_FALSE(c(p));
  flag = true;
  EXPECT_TRUE(c(p));
}

// ---------------------------------------------------------------- feasibility vs brute force

TEST(Feasibility, R1MatchesBruteForceOnRandomMaps) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    for (double margin : {0.0, 0.015}) {
      const Scenario s = randomBoxes(seed);
      auto map = std::make_shared<ElevationMap>(buildElevationMap(s));
      PlannerParameters p;
      p.footprintMargin = margin;
      const FeasibilityChecker ck(map, p, s.foot);
      std::mt19937 rng(seed * 7);
      std::uniform_real_distribution<double> u(-0.2, 3.2), a(-kPi, kPi);
      int accepted = 0;
      for (int i = 0; i < 3000; ++i) {
        const Vec2 xy(u(rng), u(rng));
        const double yaw = a(rng);
        const auto z = ck.footstepHeight(xy, yaw);
        const auto cells = ptest::cellsUnderRect(
            *map, {xy, yaw, s.foot.length + 2 * margin, s.foot.width + 2 * margin});
        bool flat = !cells.empty();
        const float z0 = flat ? map->at(cells[0]) : ElevationMap::kUnknown;
        for (const auto& c : cells) {
          const float zc = map->at(c);
          if (!std::isfinite(zc) || std::abs(zc - z0) > 1e-4) flat = false;
        }
        ASSERT_EQ(z.has_value(), flat)
            << "seed " << seed << " at " << xy.transpose() << " yaw " << yaw;
        if (z) {
          EXPECT_NEAR(*z, z0, 1e-6);
          ++accepted;
        }
      }
      EXPECT_GT(accepted, 300);
    }
  }
}

TEST(Feasibility, BodyCylinderMatchesBruteForce) {
  const Scenario s = randomBoxes(4);
  auto map = std::make_shared<ElevationMap>(buildElevationMap(s));
  const PlannerParameters p;
  const FeasibilityChecker ck(map, p, s.foot);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 3.0);
  int free = 0;
  for (int i = 0; i < 2000; ++i) {
    const Footstep a{Foot::Left, Vec3(u(rng), u(rng), 0.0), 0},
        b{Foot::Right, Vec3(u(rng), u(rng), 0.0), 0};
    const Vec2 m = 0.5 * (a.xy() + b.xy());
    bool ok = true;
    for (const auto& c : ptest::cellsUnderDisc(*map, m, p.body.rB))
      ok = ok && map->at(c) < p.body.zB;
    ASSERT_EQ(ck.bodyCollisionFree(a, b), ok) << m.transpose();
    free += ok;
  }
  EXPECT_GT(free, 100);
}

// The support body disc (r_s, z_s) about the landing: Corridor seed 5's geometry, a 1.2 m wall
// 0.19 m beside the landing foot of a 0.3 m wide stance, which the midpoint cylinder (r_b 0.32)
// misses; a 0.5 m crate there is below the arms (z_s 0.55) and does not count; r_s 0 is the paper.
TEST(Feasibility, SupportBodyDiscCatchesAWallBesideTheLanding) {
  for (const double height : {1.2, 0.5}) {
    Scenario s = ptest::flatScenario(3.0, 3.0, 2.5);
    // Wall face at y = 1.5 - 0.15 - 0.19 = 1.16 m (the landing b at y = 1.35).
    s.patches.push_back({Vec2(1.5, 1.06), Vec2(2.0, 0.2), 0.0, height, "wall"});
    auto map = std::make_shared<ElevationMap>(buildElevationMap(s));
    PlannerParameters p;
    p.body.rB = 0.32;
    const Footstep a{Foot::Left, Vec3(1.5, 1.65, 0.0), 0}, b{Foot::Right, Vec3(1.5, 1.35, 0.0), 0};
    EXPECT_TRUE(FeasibilityChecker(map, p, s.foot).bodyCollisionFree(a, b)) << height;
    p.body.rS = 0.22;
    EXPECT_EQ(FeasibilityChecker(map, p, s.foot).bodyCollisionFree(a, b), height < p.body.zS)
        << height;
    // The disc is about the landing b only: a is the previous step's landing.
    EXPECT_TRUE(FeasibilityChecker(map, p, s.foot)
                    .bodyCollisionFree(Footstep{Foot::Right, Vec3(1.5, 1.45, 0.0), 0},
                                       Footstep{Foot::Left, Vec3(1.5, 1.75, 0.0), 0}))
        << height;
  }
}

TEST(Feasibility, SupportBodyDiscMatchesBruteForce) {
  Scenario s = randomBoxes(6);
  for (Patch& patch : s.patches)
    if (patch.height > 0.5) patch.height = 1.2;
  auto map = std::make_shared<ElevationMap>(buildElevationMap(s));
  PlannerParameters p;
  p.body.rB = 0.25;
  p.body.rS = 0.22;
  const FeasibilityChecker ck(map, p, s.foot);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 3.0);
  int free = 0, caughtByDisc = 0;
  for (int i = 0; i < 2000; ++i) {
    const Footstep a{Foot::Left, Vec3(u(rng), u(rng), 0.0), 0},
        b{Foot::Right, Vec3(u(rng), u(rng), 0.0), 0};
    bool mid = true, disc = true;
    for (const auto& c : ptest::cellsUnderDisc(*map, 0.5 * (a.xy() + b.xy()), p.body.rB))
      mid = mid && map->at(c) < p.body.zB;
    for (const auto& c : ptest::cellsUnderDisc(*map, b.xy(), p.body.rS))
      disc = disc && map->at(c) < p.body.zS;
    ASSERT_EQ(ck.bodyCollisionFree(a, b), mid && disc) << b.xy().transpose();
    free += mid && disc;
    caughtByDisc += mid && !disc;
  }
  EXPECT_GT(free, 100);
  EXPECT_GT(caughtByDisc, 10);
}

// Procedure 2 written naively: try h = h_min, h_min + dh, ... and test the same conservative
// interval condition with brute-force cells. The poses come from SwingTrajectory::atPhase only
// (the interval's mid pose and its half-travel from the poses at its ends).
static std::optional<double> naiveApex(const ElevationMap& map, const PlannerParameters& p,
                                       const FootGeometry& g, const Footstep& a,
                                       const Footstep& b) {
  const double L = g.length + 2 * p.footprintMargin, W = g.width + 2 * p.footprintMargin;
  const double rc = 0.5 * std::hypot(L, W);
  const double dth = angleDiff(b.theta, a.theta);
  const double travel = (b.xy() - a.xy()).norm() + rc * std::abs(dth);
  const int n = std::max(2, static_cast<int>(std::ceil(SwingTrajectory::kMaxProgressRate * travel /
                                                       map.resolution())));
  SwingTrajectory t;
  t.from = a;
  t.to = b;
  std::vector<double> H(n);
  for (int k = 0; k < n; ++k) {
    const SwingSample q0 = t.atPhase(double(k) / n), q1 = t.atPhase(double(k + 1) / n);
    const Vec2 p0 = q0.position.head<2>(), p1 = q1.position.head<2>();
    const double turn = angleDiff(q1.theta, q0.theta);
    const double e = 0.5 * ((p1 - p0).norm() + rc * std::abs(turn));
    const OrientedRect r{0.5 * (p0 + p1), q0.theta + 0.5 * turn, L + 2 * e, W + 2 * e};
    H[k] = -INFINITY;
    for (const auto& c : ptest::cellsUnderRect(map, r)) {
      const float z = map.at(c);
      H[k] = std::isnan(z) ? INFINITY : std::max(H[k], double(z));
    }
  }
  for (int i = 0; p.swing.hMin + i * p.swing.dh <= p.swing.hMax + 1e-9; ++i) {
    t.apexHeight = p.swing.hMin + i * p.swing.dh;
    bool ok = true;
    for (int k = 0; k < n && ok; ++k) {
      const double z0 = t.atPhase(double(k) / n).position.z(),
                   z1 = t.atPhase(double(k + 1) / n).position.z();
      ok = H[k] <= std::min(z0, z1) + 1e-6;
    }
    if (ok) return t.apexHeight;
  }
  return std::nullopt;
}

TEST(Feasibility, SwingEngineIsProcedure2) {
  const Scenario s = ptest::stairsScenario();
  auto map = std::make_shared<ElevationMap>(buildElevationMap(s));
  PlannerParameters p;
  const FeasibilityChecker ck(map, p, s.foot);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0.5, 3.3), uy(0.3, 2.7), a(-0.5, 0.5), d(-0.3, 0.3);
  int found = 0, raised = 0, compared = 0;
  for (int i = 0; i < 3000 && compared < 400; ++i) {
    const Vec2 xa(ux(rng), uy(rng));
    const double ya = a(rng);
    const Vec2 xb = xa + Vec2(0.1 + 0.35 * std::abs(d(rng)), d(rng));
    const double yb = ya + d(rng);
    const auto za = ck.footstepHeight(xa, ya), zb = ck.footstepHeight(xb, yb);
    if (!za || !zb) continue;
    const Footstep fa{Foot::Left, Vec3(xa.x(), xa.y(), *za), ya};
    const Footstep fb{Foot::Left, Vec3(xb.x(), xb.y(), *zb), yb};
    const auto h = ck.swingApex(fa, fb);
    const auto hn = naiveApex(*map, p, s.foot, fa, fb);
    ++compared;
    ASSERT_EQ(h.has_value(), hn.has_value()) << xa.transpose() << " -> " << xb.transpose();
    if (h) {
      EXPECT_NEAR(*h, *hn, 1e-9);
      ++found;
      raised += *h > p.swing.hMin + 1e-9;
    }
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(found, 50);
  EXPECT_GT(raised, 0);  // some swings need more than h_min (steps, rod)
  // Over the rod (0.05 m high at x = 1.0): the apex must grow above h_min.
  const Footstep ra{Foot::Left, Vec3(0.8, 0.6, 0), 0}, rb{Foot::Left, Vec3(1.2, 0.6, 0), 0};
  const auto rh = ck.swingApex(ra, rb);
  ASSERT_TRUE(rh);
  EXPECT_GT(*rh, p.swing.hMin);
  EXPECT_EQ(rh, naiveApex(*map, p, s.foot, ra, rb));
}

TEST(Feasibility, UnknownCellsAndMapBorder) {
  Scenario s = ptest::flatScenario(2, 2, 1.5);
  auto map = std::make_shared<ElevationMap>(buildElevationMap(s));
  map->set({50, 50}, ElevationMap::kUnknown);
  const PlannerParameters p;
  const FeasibilityChecker ck(map, p, s.foot);
  EXPECT_TRUE(ck.footstepHeight(Vec2(0.5, 0.5), 0.0));
  EXPECT_FALSE(ck.footstepHeight(map->center({50, 50}), 0.3));  // an unknown cell under the sole
  EXPECT_FALSE(ck.footstepHeight(Vec2(0.05, 1.0), 0.0));        // sticks out of the map
  const Footstep a{Foot::Left, Vec3(0.75, 1.0, 0), 0}, b{Foot::Left, Vec3(1.25, 1.0, 0), 0};
  EXPECT_FALSE(ck.swingApex(a, b));  // the swing passes over the unknown cell
  EXPECT_FALSE(ck.bodyCollisionFree(a, b));
}

// ---------------------------------------------------------------- tree

// The swing shape's property the interval test of Procedure 2 relies on: for every h >= 0,
// z(tau) = base(tau) + h bump(tau) is non-decreasing on [0, 1/2] and non-increasing on [1/2, 1]
// (so its minimum over an interval is at an end), and it equals SwingTrajectory::atPhase.
TEST(Feasibility, SwingShapeIsUnimodalAndLinearInApex) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uz(-0.2, 0.2), uh(0.0, 0.3);
  for (int trial = 0; trial < 200; ++trial) {
    const double za = uz(rng), zb = uz(rng), h = uh(rng);
    SwingTrajectory t;
    t.from = {Foot::Left, Vec3(0, 0, za), 0};
    t.to = {Foot::Left, Vec3(0.3, 0.1, zb), 0.2};
    t.apexHeight = h;
    double prev = za;
    for (int k = 1; k <= 400; ++k) {
      const double tau = k / 400.0;
      const double z = SwingTrajectory::base(tau, za, zb) + h * SwingTrajectory::bump(tau);
      ASSERT_NEAR(z, t.atPhase(tau).position.z(), 1e-12);
      if (tau <= 0.5)
        ASSERT_GE(z, prev - 1e-12) << "tau " << tau;
      else
        ASSERT_LE(z, prev + 1e-12) << "tau " << tau;
      prev = z;
    }
    ASSERT_NEAR(prev, zb, 1e-12);
  }
}

// ---------------------------------------------------------------- selection index

TEST(SelectionIndex, ExactUnderMuWithInsertionsAndRemovals) {
  for (const double kMu : {0.0, 0.3, 1.0, 3.0}) {
    SelectionIndex idx(kMu);
    std::mt19937 rng(17);
    std::uniform_real_distribution<double> u(-4, 4), a(-4, 4), unit(0, 1);
    struct P {
      double x, y, yaw;
      bool live;
    };
    std::vector<P> pts;
    for (int it = 0; it < 2500; ++it) {
      if (!pts.empty() && unit(rng) < 0.25) {
        const auto s = static_cast<std::size_t>(rng() % pts.size());
        if (pts[s].live) idx.remove(static_cast<std::int32_t>(s)), pts[s].live = false;
      } else {
        // Clustered points (as a tree's vertices are), some exactly duplicated.
        const double x = unit(rng) < 0.1 && !pts.empty() ? pts.back().x : 0.3 * u(rng) + (it % 7);
        const double y = unit(rng) < 0.1 && !pts.empty() ? pts.back().y : 0.3 * u(rng);
        pts.push_back({x, y, a(rng), true});
        idx.insert(static_cast<std::int32_t>(pts.size() - 1), x, y, pts.back().yaw);
      }
      if (it % 97 == 0) {
        ASSERT_EQ(idx.validate(), "") << "iteration " << it;
      }
      const Vec2 p(u(rng) + 3, 2 * u(rng));
      double best = INFINITY;
      for (const P& q : pts)
        if (q.live) best = std::min(best, idx.mu(q.x, q.y, q.yaw, p));
      double got = 0;
      const std::int32_t s = idx.nearest(p, &got);
      if (std::isinf(best)) {
        ASSERT_EQ(s, SelectionIndex::kNoSlot);
        continue;
      }
      ASSERT_GE(s, 0);
      ASSERT_TRUE(pts[static_cast<std::size_t>(s)].live);
      ASSERT_NEAR(got, best, 1e-12) << "k_mu " << kMu << " iteration " << it;  // yaw is wrapped
    }
    ASSERT_EQ(idx.validate(), "");
    EXPECT_THROW(idx.insert(0, 0, 0, 0), std::logic_error);  // a slot is inserted once
  }
}

TEST(FootstepTree, RandomMutationsKeepInvariants) {
  FootstepTree t(1.0, 0.1);
  t.reset({{Foot::Right, Vec3(0, -0.1, 0), 0}, {Foot::Left, Vec3(0, 0.1, 0), 0}});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3), a(-kPi, kPi);
  std::vector<VertexId> alive{0};
  for (int it = 0; it < 3000; ++it) {
    const int op = static_cast<int>(rng() % 10);
    const VertexId v = alive[rng() % alive.size()];
    if (op < 6 || alive.size() < 5) {
      const Footstep f{other(t.vertex(v).support.foot), Vec3(u(rng), u(rng), 0.01 * (rng() % 5)),
                       a(rng)};
      alive.push_back(t.addVertex(v, f, 1.0, 0.02));
    } else if (op < 9) {
      // Reparent w under a vertex of the other support foot that is not its descendant.
      const VertexId w = alive[rng() % alive.size()];
      if (w == 0 || t.isAncestorOrSelf(w, v) ||
          t.vertex(v).support.foot == t.vertex(w).support.foot)
        continue;
      t.reparent(w, v, 0.5, 0.04);
      t.propagateCosts(w);
    } else if (v != 0) {
      t.removeSubtree(v);
      std::erase_if(alive, [&](VertexId x) { return !t.vertex(x).alive; });
    }
    if (it % 50 == 0) {
      ASSERT_EQ(t.validate(1e-9, 8), "") << "after op " << it;
    }
  }
  ASSERT_EQ(t.validate(1e-9, 32), "");
  // Exact nearest under mu, and neighbours under gamma, against exhaustive search.
  for (int k = 0; k < 200; ++k) {
    const Vec2 p(u(rng), u(rng));
    const VertexId a1 = t.nearest(p), b1 = t.nearestBruteForce(p);
    EXPECT_NEAR(t.mu(a1, p), t.mu(b1, p), 1e-12);
    const Footstep f{Foot::Left, Vec3(u(rng), u(rng), 0), a(rng)};
    std::vector<VertexId> n;
    t.neighbours(f, Foot::Right, 0.8, n);
    EXPECT_EQ(n, t.neighboursBruteForce(f, Foot::Right, 0.8));
  }
  // Subtree extraction keeps the subtree's shape and re-bases costs at the new root.
  VertexId deep = 0;
  for (VertexId v : alive)
    if (t.vertex(v).alive && t.depth(v) > t.depth(deep)) deep = v;
  const VertexId top = t.vertex(deep).parent;
  std::size_t n = 0;
  t.preorder(top, [&](VertexId) { ++n; });
  FootstepTree e = t.extractSubtree(top);
  EXPECT_EQ(e.size(), n);
  EXPECT_EQ(e.validate(1e-9, 8), "");
  EXPECT_EQ(e.stance(0).swing.position, t.stance(top).swing.position);
  // Root relocation and unknown heights.
  e.relocateRoot({{other(e.vertex(0).support.foot), Vec3(9, 9, 0), 0}, e.vertex(0).support});
  EXPECT_EQ(e.validate(1e-9, 8), "");
  if (e.size() > 1) {
    const VertexId c = e.children(0).front();
    if (e.vertex(c).firstChild == kNoVertex) {
      e.setSupportHeight(c, 0.0, false);
      EXPECT_EQ(e.validate(1e-9, 8), "");
      EXPECT_NE(e.nearestBruteForce(e.vertex(c).support.xy()), c);
    }
  }
  EXPECT_GT(t.memory().bytesPerVertex(), 50);
}

// ---------------------------------------------------------------- RRT* planner

namespace {

// Runs `iterations` more iterations of `planner`, validating the tree after every one (the k-d
// trees every 250th); "" or the first violation, with its iteration.
std::string solveValidatingEachIteration(FootstepPlanner& planner, std::uint64_t iterations) {
  std::uint64_t n = 0;
  std::string problem;
  planner.setIterationCallback([&](const FootstepPlanner& pl) {
    if (!problem.empty()) return;
    ++n;
    problem = pl.validate(n % 250 == 0);
    if (!problem.empty()) problem = "iteration " + std::to_string(n) + ": " + problem;
  });
  planner.solve(iterationBudget(iterations));
  planner.setIterationCallback({});
  return problem;
}

// The planner's best plan passes the independent R1-R3 checker, ends in G, and costs what the
// planner reports.
void expectCheckedPlan(const FootstepPlanner& planner, const Scenario& s,
                       const PlanningProblem& prob, const PlannerParameters& p) {
  const auto plan = planner.bestPlan();
  ASSERT_TRUE(plan);
  const auto bad = ptest::checkPlan(*prob.map, p, prob.foot, *plan);
  EXPECT_TRUE(bad.empty()) << bad.front();
  EXPECT_TRUE(s.goal.contains(plan->footsteps.back().xy()));
  EXPECT_NEAR(ptest::planCost(*prob.map, p, *plan), planner.statistics().bestCost, 1e-6);
  EXPECT_EQ(plan->footsteps[0].position, prob.start.swing.position);
  EXPECT_EQ(plan->footsteps[1].position, prob.start.support.position);
}

}  // namespace

TEST(FootstepPlanner, InvariantsAfterEveryIterationAndCheckedPlan) {
  for (Criterion crit : {Criterion::Steps, Criterion::Height, Criterion::Clearance}) {
    const Scenario s = ptest::stairsScenario();
    const PlanningProblem prob = problemOf(s);
    PlannerParameters p;
    p.setCriterion(crit);
    FootstepPlanner planner(p, 5);
    ASSERT_EQ(planner.setup(prob), PlannerStatus::Ready);
    ASSERT_EQ(solveValidatingEachIteration(planner, 3000), "");
    ASSERT_EQ(planner.validate(true), "");
    const auto st = planner.statistics();
    if (crit != Criterion::Height) {  // on flat ground every l_2 is 0: nothing to improve
      EXPECT_GT(st.rewires, 0u);
      EXPECT_GT(st.betterParents, 0u);
    }
    // Run on until a plan exists, then check every footstep independently.
    const auto status = planner.solve(solutionFound() || iterationBudget(200000));
    ASSERT_EQ(status, PlannerStatus::ExactSolution) << toString(crit);
    planner.solve(iterationBudget(5000));
    expectCheckedPlan(planner, s, prob, p);
  }
}

TEST(FootstepPlanner, PathBiasKeepsInvariantsAndCheckedPlans) {
  // path_bias draws p_rand about the best branch once a plan exists: the tree stays sound after
  // every iteration, the plan passes the independent checker, and before the first plan the run
  // is the paper's (same seed: same tree as with path_bias = 0).
  for (Criterion crit : {Criterion::Steps, Criterion::Clearance}) {
    const Scenario s = ptest::stairsScenario();
    const PlanningProblem prob = problemOf(s);
    PlannerParameters paper;
    paper.setCriterion(crit);
    PlannerParameters p = paper;
    p.rrt.pathBias = 0.6;
    p.rrt.pathBiasSigma = 0.2;
    p.rrt.rewireKeepsSubtrees = 1;
    FootstepPlanner reference(paper, 7), planner(p, 7);
    ASSERT_EQ(reference.setup(prob), PlannerStatus::Ready);
    ASSERT_EQ(planner.setup(prob), PlannerStatus::Ready);
    ASSERT_EQ(reference.solve(solutionFound() || iterationBudget(200000)),
              PlannerStatus::ExactSolution);
    ASSERT_EQ(planner.solve(solutionFound() || iterationBudget(200000)),
              PlannerStatus::ExactSolution);
    EXPECT_EQ(planner.statistics().iterations, reference.statistics().iterations);
    EXPECT_EQ(planner.statistics().treeSize, reference.statistics().treeSize);
    EXPECT_EQ(planner.statistics().bestCost, reference.statistics().bestCost);
    const double before = planner.statistics().bestCost;
    ASSERT_EQ(solveValidatingEachIteration(planner, 3000), "");
    ASSERT_EQ(planner.validate(true), "");
    EXPECT_LE(planner.statistics().bestCost, before);  // no rewire removes a vertex
    EXPECT_EQ(planner.statistics().removed, 0u);
    expectCheckedPlan(planner, s, prob, p);
  }
}

TEST(FootstepPlanner, SameSeedSamePlan) {
  const PlanningProblem prob = problemOf(ptest::stairsScenario());
  const auto run = [&](std::uint64_t seed) {
    FootstepPlanner p({}, seed);
    p.setup(prob);
    p.solve(iterationBudget(6000));
    const auto s = p.statistics();
    std::vector<double> sig{double(s.treeSize), double(s.rewires), s.bestCost};
    if (auto plan = p.bestPlan())
      for (const auto& f : plan->footsteps)
        sig.insert(sig.end(), {f.position.x(), f.position.y(), f.theta});
    return sig;
  };
  EXPECT_EQ(run(42), run(42));
  EXPECT_NE(run(42), run(43));
}

TEST(FootstepPlanner, UnreachableGoalIsReportedAtOnce) {
  // The robot stands on a 0.5 m x 0.42 m island surrounded by holes; the goal lies on another
  // island 1.85 m away, beyond any step: the reachability analysis proves it at setup.
  Scenario s = ptest::flatScenario(4, 3, 3.2);
  s.patches.clear();
  s.patches.push_back({Vec2(0.5, 1.5), Vec2(0.5, 0.42), 0.0, 0.0, "island"});
  s.patches.push_back({Vec2(3.2, 1.5), Vec2(1.2, 1.2), 0.0, 0.0, "goal island"});
  const PlanningProblem prob = problemOf(s);
  FootstepPlanner p({}, 1);
  ASSERT_EQ(p.setup(prob), PlannerStatus::Ready);
  ASSERT_TRUE(p.reachableRegion().valid());
  EXPECT_FALSE(p.reachableRegion().mayReach(prob.goal));
  EXPECT_EQ(p.solve(iterationBudget(3000)), PlannerStatus::Exhausted);
  EXPECT_EQ(p.statistics().iterations, 0u);
  EXPECT_FALSE(p.bestPlan());
  EXPECT_NE(p.message().find("unreachable"), std::string::npos) << p.message();
}

TEST(FootstepPlanner, UnreachableGoalBeyondTheAnalysisTimesOut) {
  // The same islands 0.6 m apart: one foot could span the gap, but the other would have to stand
  // in it, so no plan exists; the (single-foot) analysis cannot prove it and the planner runs
  // out its budget, while A* expands every stance and proves it.
  Scenario s = ptest::flatScenario(4, 3, 3.2);
  s.patches.clear();
  s.patches.push_back({Vec2(0.5, 1.5), Vec2(0.5, 0.42), 0.0, 0.0, "island"});
  s.patches.push_back({Vec2(1.95, 1.5), Vec2(1.2, 1.2), 0.0, 0.0, "goal island"});
  s.goal = {Vec2(2.2, 1.5), 0.5};
  const PlanningProblem prob = problemOf(s);
  FootstepPlanner p({}, 1);
  ASSERT_EQ(p.setup(prob), PlannerStatus::Ready);
  EXPECT_TRUE(p.reachableRegion().mayReach(prob.goal));
  EXPECT_EQ(p.solve(iterationBudget(3000)), PlannerStatus::Timeout);
  EXPECT_FALSE(p.bestPlan());
  EXPECT_FALSE(p.message().empty());
  AStarFootstepPlanner a;
  a.setup(prob);
  // An expansion budget (not wall time): the island has 133,736 distinct stances.
  EXPECT_EQ(a.solve(iterationBudget(2000000)), PlannerStatus::Exhausted);
  EXPECT_GT(a.statistics().iterations, 100000u);
  EXPECT_FALSE(a.bestPlan());
}

// ---------------------------------------------------------------- reachable region

namespace {

// Every live vertex's support foot (and the root's swing foot) lies in the planner's region.
std::string verticesOutsideRegion(const FootstepPlanner& p) {
  const ReachableRegion& r = p.reachableRegion();
  if (!r.mayReach(p.tree().swingOf(p.tree().root()).xy())) return "the root's swing foot";
  for (std::size_t i = 0; i < p.tree().idCount(); ++i) {
    const Vertex& v = p.tree().vertex(static_cast<VertexId>(i));
    if (v.alive && !r.mayReach(v.support.xy()))
      return "vertex " + std::to_string(i) + " at (" + std::to_string(v.support.position.x()) +
             ", " + std::to_string(v.support.position.y()) + ")";
  }
  return "";
}

}  // namespace

TEST(ReachableRegion, HoldsEveryVertexThePaperSamplingCreates) {
  // Soundness: the planner with the paper's sampling (over the whole map) never creates a footstep
  // outside the region, on the scenario files (exact and enlarged sole) and on random boxes of
  // 0.04-1 m (low ones are stepped over, high ones are not).
  for (const char* name : {"rod", "ditch", "corridor", "maze", "spacious"})
    for (double margin : {0.0, 0.01}) {
      const Scenario s = loadScenario(ptest::scenarioPath(name));
      const PlanningProblem prob = problemOf(s);
      PlannerParameters par;
      par.footprintMargin = margin;
      FootstepPlanner p(par, 3);
      ASSERT_EQ(p.setup(prob), PlannerStatus::Ready) << name;
      ASSERT_TRUE(p.reachableRegion().valid()) << name;
      EXPECT_TRUE(p.reachableRegion().mayReach(prob.goal)) << name;
      p.solve(iterationBudget(6000));
      EXPECT_EQ(verticesOutsideRegion(p), "") << name << ", margin " << margin;
    }
  for (unsigned seed = 1; seed <= 12; ++seed) {
    const Scenario s = randomBoxes(seed);
    const PlanningProblem prob = problemOf(s);
    FootstepPlanner p({}, seed);
    if (p.setup(prob) != PlannerStatus::Ready) continue;  // the start stands on a box
    if (!p.reachableRegion().mayReach(prob.goal)) {
      EXPECT_EQ(p.solve(iterationBudget(10)), PlannerStatus::Exhausted);
      continue;
    }
    p.solve(iterationBudget(8000));
    EXPECT_EQ(verticesOutsideRegion(p), "") << "random boxes " << seed;
  }
}

TEST(ReachableRegion, SeparatesWhatStepsCanAndCannotCross) {
  const auto regionOf = [](const Scenario& s) {
    const PlanningProblem prob = PlanningProblem::fromScenario(s);
    const FeasibilityChecker ck(prob.map, PlannerParameters{}, prob.foot);
    return ReachableRegion(ck, prob.start);
  };
  const Vec2 far(3.2, 1.5);  // beyond the obstacle at x = 2
  Scenario s = ptest::flatScenario(4, 3, 3.2);
  EXPECT_TRUE(regionOf(s).mayReach(far));
  const auto across = [&](double thickness, double height) {
    Scenario t = s;
    t.patches.push_back({Vec2(2.0, 1.5), Vec2(thickness, 3.0), 0.0, height, "obstacle"});
    return regionOf(t).mayReach(far);
  };
  EXPECT_TRUE(across(0.04, 0.05));  // a rod: stepped over
  EXPECT_TRUE(across(0.3, 0.16));   // a tread: stepped onto
  EXPECT_FALSE(across(0.04, 0.5));  // a thin wall above z + h_max: never swung over
  EXPECT_FALSE(across(0.04, 1.2));  // a wall
  const auto overDitch = [&](double width) {
    Scenario t = s;
    t.ground.reset();
    t.patches.clear();  // two floors with a ditch (holes) between them
    const double w = 2.0 - width / 2;
    t.patches.push_back({Vec2(w / 2, 1.5), Vec2(w, 3.0), 0.0, 0.0, "west floor"});
    t.patches.push_back({Vec2(4.0 - w / 2, 1.5), Vec2(w, 3.0), 0.0, 0.0, "east floor"});
    return regionOf(t).mayReach(far);
  };
  EXPECT_TRUE(overDitch(0.3));     // stepped over
  EXPECT_FALSE(overDitch(1.0));    // beyond two R2 reaches
  EXPECT_FALSE(across(0.5, 0.4));  // a 0.4 m block: beyond two Delta_z^+ (R2, Eq. 2)
  // A gap narrower than the sole in a wall: no foot fits through.
  Scenario g = s;
  g.patches.push_back({Vec2(2.0, 0.74), Vec2(0.2, 1.48), 0.0, 1.2, "wall south"});
  g.patches.push_back({Vec2(2.0, 2.26), Vec2(0.2, 1.48), 0.0, 1.2, "wall north"});
  EXPECT_FALSE(regionOf(g).mayReach(far));  // a 4 cm gap
  g.patches.back().center.y() += 0.2;
  EXPECT_TRUE(regionOf(g).mayReach(far));  // a 24 cm gap
}

TEST(ReachableRegion, CorridorsClosedRoomsAreOutside) {
  const Scenario s = loadScenario(ptest::scenarioPath("corridor"));
  const PlanningProblem prob = problemOf(s);
  const FeasibilityChecker ck(prob.map, PlannerParameters{}, prob.foot);
  const ReachableRegion r(ck, prob.start);
  ASSERT_TRUE(r.valid());
  EXPECT_TRUE(r.mayReach(prob.start.support.xy()));
  EXPECT_TRUE(r.mayReach(prob.goal));
  EXPECT_TRUE(r.mayReach(Vec2(4.0, 2.45)));  // the staircase's top tread
  EXPECT_FALSE(r.mayReach(Vec2(1.0, 4.5)));  // the room west of the long wall
  EXPECT_FALSE(r.mayReach(Vec2(5.5, 8.0)));  // the dark room behind the crates
  EXPECT_FALSE(r.mayReach(Vec2(3.6, 6.5)));  // on a crate
  const double area = static_cast<double>(r.cells().size()) * 0.02 * 0.02;
  EXPECT_GT(area, 25.0);
  EXPECT_LT(area, 40.0);  // of the 68 m^2 map
}

TEST(FootstepPlanner, SampleReachableKeepsInvariantsAndCheckedPlans) {
  const Scenario s = ptest::stairsScenario();
  const PlanningProblem prob = problemOf(s);
  PlannerParameters p;
  p.rrt.sampleReachable = 1;
  const auto run = [&](std::uint64_t seed, std::uint64_t its) {
    FootstepPlanner pl(p, seed);
    EXPECT_EQ(pl.setup(prob), PlannerStatus::Ready);
    pl.solve(iterationBudget(its));
    return pl.statistics();
  };
  EXPECT_EQ(run(9, 4000).treeSize, run(9, 4000).treeSize);
  EXPECT_EQ(run(9, 4000).rewires, run(9, 4000).rewires);
  FootstepPlanner planner(p, 9);
  ASSERT_EQ(planner.setup(prob), PlannerStatus::Ready);
  ASSERT_EQ(solveValidatingEachIteration(planner, 3000), "");
  ASSERT_EQ(planner.solve(solutionFound() || iterationBudget(200000)),
            PlannerStatus::ExactSolution);
  ASSERT_EQ(planner.validate(true), "");
  expectCheckedPlan(planner, s, prob, p);
  EXPECT_EQ(verticesOutsideRegion(planner), "");
}

TEST(FootstepPlanner, InvalidStartAndGoal) {
  Scenario s = ptest::flatScenario(3, 3, 2.0);
  PlanningProblem prob = problemOf(s);
  prob.start.swing.position.x() = 0.02;  // off the map edge: R1 fails
  FootstepPlanner p;
  EXPECT_EQ(p.setup(prob), PlannerStatus::InvalidStart);
  EXPECT_EQ(p.solve(iterationBudget(10)), PlannerStatus::NotSetUp);
  prob = problemOf(s);
  prob.goal.center = Vec2(10, 10);
  EXPECT_EQ(p.setup(prob), PlannerStatus::InvalidGoal);
}

// A fused, noisy map (as `wos walk --online` saves and `wos import cloud` makes): the floor's cells
// differ by up to 3 mm. PlanningProblem::fromScenario finds no single height under a start foot
// to 0.1 mm and leaves it NaN; the planner takes it from R1 with its own height_tolerance, or
// refuses the start. Before, the NaN passed the start checks and every candidate then failed the
// body volume (a NaN top) or the swing (the noise above the lift-off sole): a silent "no plan".
TEST(FootstepPlanner, ANoisyMapsStartTakesItsHeightFromR1OrIsRefused) {
  const Scenario s = ptest::flatScenario(3.0, 2.0, 2.4);
  auto map = std::make_shared<ElevationMap>(buildElevationMap(s));
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> noise(-0.0015f, 0.0015f);
  for (int ix = 0; ix < map->cellsX(); ++ix)
    for (int iy = 0; iy < map->cellsY(); ++iy) map->set({ix, iy}, noise(rng));
  const PlanningProblem prob = PlanningProblem::fromScenario(s, map);
  ASSERT_TRUE(std::isnan(prob.start.swing.position.z()));
  ASSERT_TRUE(std::isnan(prob.start.support.position.z()));
  {
    FootstepPlanner exact;  // height_tolerance 1e-4: no footprint of one height anywhere
    EXPECT_EQ(exact.setup(prob), PlannerStatus::InvalidStart);
    EXPECT_NE(exact.message().find("violates R1"), std::string::npos) << exact.message();
  }
  PlannerParameters params;
  params.heightTolerance = 0.005;
  FootstepPlanner p(params, 2);
  ASSERT_EQ(p.setup(prob), PlannerStatus::Ready) << p.message();
  ASSERT_EQ(p.solve(solutionFound() || iterationBudget(50000)), PlannerStatus::ExactSolution);
  const FootstepPlan plan = *p.bestPlan();
  ASSERT_GE(plan.footsteps.size(), 4u);
  for (const Footstep& f : plan.footsteps) {
    ASSERT_TRUE(std::isfinite(f.position.z()));
    EXPECT_LE(std::abs(f.position.z()), 0.0015 + 1e-6);
  }
  AStarFootstepPlanner a(params);
  EXPECT_EQ(a.setup(prob), PlannerStatus::Ready) << a.message();
}

// ---------------------------------------------------------------- weighted A*

// Fewest steps on an open flat map by exhaustive breadth-first search over exact primitive
// sequences (every step is feasible there, so only the geometry matters).
static int bfsFewestSteps(const Stance& start, const GoalRegion& g, int maxDepth) {
  const PrimitiveCatalogue u;
  std::vector<Footstep> frontier{start.support};
  for (int d = 1; d <= maxDepth; ++d) {
    std::vector<Footstep> next;
    for (const Footstep& s : frontier)
      for (const Primitive& p : u.forSupport(s.foot)) {
        const Footstep f = PrimitiveCatalogue::apply(s, p);
        if (g.contains(f.xy())) return d;
        next.push_back(f);
      }
    frontier.swap(next);
  }
  return -1;
}

TEST(AStar, FindsTheKnownOptimumOnAnOpenMap) {
  Scenario s = ptest::flatScenario(3.0, 3.0, 1.45);
  s.goal.radius = 0.2;
  const PlanningProblem prob = problemOf(s);
  const int best = bfsFewestSteps(prob.start, prob.goal, 5);
  ASSERT_GT(best, 2);
  PlannerParameters p;
  p.astar.weight = 1.0;
  p.astar.positionBin = 0.005;
  p.astar.yawBin = 0.01;
  AStarFootstepPlanner a(p);
  ASSERT_EQ(a.setup(prob), PlannerStatus::Ready);
  ASSERT_EQ(a.solve(timeBudget(60)), PlannerStatus::ExactSolution);
  const auto plan = a.bestPlan();
  ASSERT_TRUE(plan);
  EXPECT_EQ(static_cast<int>(plan->stepCount()), best);
  EXPECT_EQ(a.statistics().bestCost, best);
  EXPECT_TRUE(ptest::checkPlan(*prob.map, p, prob.foot, *plan).empty());
  // A weight > 1 may only lengthen the plan.
  p.astar.weight = 5.0;
  AStarFootstepPlanner w(p);
  w.setup(prob);
  ASSERT_EQ(w.solve(timeBudget(60)), PlannerStatus::ExactSolution);
  EXPECT_GE(static_cast<int>(w.bestPlan()->stepCount()), best);
}

TEST(AStar, StairsPlanPassesTheChecker) {
  const PlanningProblem prob = problemOf(ptest::stairsScenario());
  for (double margin : {0.0, 0.01}) {
    PlannerParameters p;
    p.footprintMargin = margin;
    AStarFootstepPlanner a(p);
    a.setup(prob);
    ASSERT_EQ(a.solve(timeBudget(60)), PlannerStatus::ExactSolution) << margin;
    const auto bad = ptest::checkPlan(*prob.map, p, prob.foot, *a.bestPlan());
    EXPECT_TRUE(bad.empty()) << bad.front();
    // The plan climbs: some footstep stands on the 0.16 m tread.
    bool top = false;
    const FootstepPlan plan = *a.bestPlan();
    for (const auto& f : plan.footsteps) top = top || std::abs(f.position.z() - 0.16) < 1e-6;
    EXPECT_TRUE(top);
  }
}

// ---------------------------------------------------------------- JSON

TEST(Benchmark, TablesAggregateRunsPerCellAndParameterSet) {
  const auto rec = [](const std::string& scn, bool ok, double cost, std::uint64_t its,
                      const std::string& params) {
    BenchmarkRecord r;
    r.scenario = scn;
    r.budgetSeconds = 1;
    r.success = ok;
    r.cost = cost;
    r.iterations = its;
    r.treeSize = its / 2;
    r.planningSeconds = 1.0;
    r.bytesPerVertex = 300;
    r.parameters = params;
    return r;
  };
  std::vector<BenchmarkRecord> rs = {rec("rod", true, 20, 1000, ""), rec("rod", true, 16, 3000, ""),
                                     rec("rod", false, 0, 500, ""), rec("maze", false, 0, 800, ""),
                                     rec("rod", true, 15, 2000, "sample_reachable=1")};
  // JSON round trip.
  for (const auto& r : rs) {
    const BenchmarkRecord b = BenchmarkRecord::fromJson(r.toJson());
    EXPECT_EQ(b.parameters, r.parameters);
    EXPECT_EQ(b.success, r.success);
    EXPECT_EQ(b.iterations, r.iterations);
  }
  const std::string md = markdownTables(rs);
  // Costs and iterations over the successes, the rate over all runs (4500 iterations in 3 s).
  EXPECT_NE(
      md.find("| *rod* | 1 | 18.000 | 16.000 | 20.000 | 2000.0 | 1000.0 | 2/3 | 1500 | 300 |"),
      std::string::npos)
      << md;
  EXPECT_NE(md.find("| *maze* | 1 | Fail | - | - | (800.0) | - | 0/1 |"), std::string::npos) << md;
  // Another parameter set: a table of its own, named.
  EXPECT_NE(md.find("criterion: steps** (parameters: sample_reachable=1)"), std::string::npos);
  EXPECT_NE(md.find("| *rod* | 1 | 15.000 | 15.000 | 15.000 | 2000.0 | 1000.0 | 1/1 |"),
            std::string::npos);
  PlannerParameters p;
  EXPECT_EQ(nonDefaultParameters(p), "");
  p.setCriterion(Criterion::Clearance);
  EXPECT_EQ(nonDefaultParameters(p), "");  // the criterion's weights are not listed
  p.rrt.sampleReachable = 1;
  p.rrt.pathBias = 0.6;
  EXPECT_EQ(nonDefaultParameters(p), "path_bias=0.6, sample_reachable=1");
}

TEST(PlanIo, JsonHasTheDocumentedFields) {
  const Scenario s = ptest::stairsScenario();
  const PlanningProblem prob = problemOf(s);
  FootstepPlanner p({}, 9);
  p.setup(prob);
  const auto st = p.solve(solutionFound() || iterationBudget(200000));
  ASSERT_EQ(st, PlannerStatus::ExactSolution);
  PlanRunInfo info;
  info.criterion = Criterion::Steps;
  info.seed = 9;
  info.scenario = "stairs";
  info.parameters = p.parameters();
  info.foot = prob.foot;
  const nlohmann::json j = planToJson(p, st, info, false);
  for (const char* k :
       {"success", "cost", "iterations", "tree_size", "planning_time_s", "criterion", "seed",
        "footprint", "parameters", "footsteps", "steps", "status"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_TRUE(j["success"].get<bool>());
  const auto plan = p.bestPlan();
  ASSERT_EQ(j["footsteps"].size(), plan->footsteps.size());
  ASSERT_EQ(j["steps"].size(), plan->steps.size());
  EXPECT_EQ(j["footsteps"][0]["foot"], "R");
  EXPECT_EQ(j["footsteps"][1]["t"].get<double>(), 1.0);  // t_s^2 = T_s^1
  EXPECT_GT(j["steps"][0]["points"].size(), 2u);
  EXPECT_EQ(j["footprint"]["length"].get<double>(), 0.25);
  const FootstepPlan back = planFromJson(j);
  ASSERT_EQ(back.footsteps.size(), plan->footsteps.size());
  EXPECT_NEAR(back.footsteps.back().position.x(), plan->footsteps.back().position.x(), 1e-12);
  EXPECT_EQ(back.validate(), "");
}

// Property (issue 16): a plan written as `wos plan` writes it (planToJson, dump(1)) and read back
// from the file (loadPlanFile) is the same plan, to the last bit, for plans of several seeds,
// scenarios and both planners; and writing the read plan again gives the same JSON.
// (The stream line below names a run without a plan, which fails the count at the end.)
TEST(PlanIo, APlanWrittenAndReadBackIsTheSamePlan) {
  const std::filesystem::path file = test::tempFile("wos_test_plan_io", "plan.json");
  int plans = 0;
  for (const Scenario& s : {ptest::flatScenario(4, 3, 3.2), ptest::stairsScenario()})
    for (const std::uint64_t seed : {1u, 2u, 3u, 4u}) {
      const PlanningProblem prob = problemOf(s);
      std::unique_ptr<PlannerBase> planner;
      if (seed == 4)
        planner = std::make_unique<AStarFootstepPlanner>();
      else
        planner = std::make_unique<FootstepPlanner>(PlannerParameters{}, seed);
      const PlannerStatus set = planner->setup(prob);
      const PlannerStatus st = planner->solve(solutionFound() || iterationBudget(100000));
      const auto plan = planner->bestPlan();
      if (!plan) {
        std::cout << s.name << " seed " << seed << ": no plan " << toString(set) << " "
                  << toString(st) << " " << planner->message() << "\n";
        continue;
      }
      PlanRunInfo info;
      info.scenario = s.name;
      info.seed = seed;
      info.parameters = PlannerParameters{};  // both planners run with the defaults
      info.foot = prob.foot;
      std::ofstream(file) << planToJson(*planner, st, info, false).dump(1) << "\n";
      nlohmann::json document;
      const FootstepPlan back = loadPlanFile(file.string(), &document);
      ++plans;
      ASSERT_EQ(back.footsteps.size(), plan->footsteps.size());
      ASSERT_EQ(back.steps.size(), plan->steps.size());
      for (std::size_t k = 0; k < plan->footsteps.size(); ++k) {
        const Footstep &a = plan->footsteps[k], &b = back.footsteps[k];
        EXPECT_EQ(a.foot, b.foot) << s.name << " seed " << seed << " footstep " << k;
        EXPECT_EQ(a.position, b.position) << s.name << " seed " << seed << " footstep " << k;
        EXPECT_EQ(a.theta, b.theta) << s.name << " seed " << seed << " footstep " << k;
      }
      for (std::size_t k = 0; k < plan->steps.size(); ++k) {
        const SwingTrajectory &a = plan->steps[k], &b = back.steps[k];
        EXPECT_EQ(a.from.position, b.from.position) << "step " << k;
        EXPECT_EQ(a.to.position, b.to.position) << "step " << k;
        EXPECT_EQ(a.from.theta, b.from.theta) << "step " << k;
        EXPECT_EQ(a.to.theta, b.to.theta) << "step " << k;
        EXPECT_EQ(a.to.foot, b.to.foot) << "step " << k;
        EXPECT_EQ(a.apexHeight, b.apexHeight) << "step " << k;
        EXPECT_EQ(a.singleSupportDuration, b.singleSupportDuration) << "step " << k;
        EXPECT_EQ(a.doubleSupportDuration, b.doubleSupportDuration) << "step " << k;
        for (const double tau : {0.0, 0.3, 0.5, 1.0})
          EXPECT_EQ(a.atPhase(tau).position, b.atPhase(tau).position) << "step " << k;
      }
      EXPECT_EQ(footstepsToJson(back), document["footsteps"]);
      EXPECT_EQ(stepsToJson(back, info.samplesPerStep), document["steps"]);
    }
  EXPECT_EQ(plans, 8);  // every run found a plan: the property was tried on all of them
  std::filesystem::remove(file);
}
