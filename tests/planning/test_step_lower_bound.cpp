// The step lower bound (step_lower_bound.hpp) and the exact A* (astar_position_bin = astar_yaw_bin
// = 0, w = 1) against an exhaustive breadth-first search over the stances of the catalogue.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <unordered_map>
#include <vector>

#include "plan_checker.hpp"
#include "test_helpers.hpp"
#include "wos/core/angles.hpp"
#include "wos/planning/astar_planner.hpp"
#include "wos/planning/step_lower_bound.hpp"

using namespace wos;
using namespace wos::planning;

namespace {

// Every stance reachable from the start within `maxDepth` steps, with its successors, found by
// applying every primitive of U with the A*'s checks (R1, R2, Procedure 2, B); stances merged only
// when every coordinate rounds to the same 1e-6.
struct Exhaustive {
  struct State {
    Footstep swing, support;
    int depth = 0;
    std::vector<int> next;
    int remaining = -1;  // fewest steps to G within the explored graph (-1: unknown)
  };
  std::vector<State> states;

  Exhaustive(const FeasibilityChecker& ck, const PlannerParameters& p, const PlanningProblem& prob,
             int maxDepth) {
    using Key = std::array<long long, 6>;
    struct Hash {
      std::size_t operator()(const Key& k) const {
        std::size_t h = 0;
        for (long long v : k) h = h * 1000003u ^ std::hash<long long>()(v);
        return h;
      }
    };
    std::unordered_map<Key, int, Hash> index;
    const auto key = [](const Footstep& a, const Footstep& b) {
      const auto q = [](double v) { return std::llround(v * 1e6); };
      return Key{q(a.position.x()), q(a.position.y()), q(wrapAngle(a.theta)),
                 q(b.position.x()), q(b.position.y()), q(wrapAngle(b.theta))};
    };
    states.push_back({prob.start.swing, prob.start.support, 0, {}, -1});
    index.emplace(key(prob.start.swing, prob.start.support), 0);
    for (std::size_t i = 0; i < states.size(); ++i) {
      if (states[i].depth >= maxDepth || prob.goal.contains(states[i].support.xy())) continue;
      const Footstep swg = states[i].swing, sup = states[i].support;
      const int depth = states[i].depth;
      for (const Primitive& u : p.catalogue.forSupport(sup.foot)) {
        Footstep cand = PrimitiveCatalogue::apply(sup, u);
        const auto z = ck.footstepHeight(cand.xy(), cand.theta);
        if (!z) continue;
        cand.position.z() = *z;
        if (!ck.kinematicallyAdmissible(cand, sup) || !ck.swingApex(swg, cand) ||
            !ck.bodyCollisionFree(sup, cand))
          continue;
        const auto [it, fresh] = index.emplace(key(sup, cand), static_cast<int>(states.size()));
        if (fresh) states.push_back({sup, cand, depth + 1, {}, -1});
        states[i].next.push_back(it->second);
      }
    }
    // Fewest steps to G: exact for a stance of depth d whenever it is <= maxDepth - d (every
    // stance of such a path has depth < maxDepth until the last, so it was expanded).
    for (State& s : states)
      if (prob.goal.contains(s.support.xy())) s.remaining = 0;
    for (int round = 0; round < maxDepth; ++round)
      for (State& s : states)
        for (int t : s.next) {
          const int r = states[static_cast<std::size_t>(t)].remaining;
          if (r >= 0 && (s.remaining < 0 || r + 1 < s.remaining)) s.remaining = r + 1;
        }
  }
};

// A small world of stairs: a 0.08 m step up across the floor, a pit before it and a wall.
Scenario smallStairs() {
  Scenario s = ptest::flatScenario(2.0, 1.6, 1.15);
  s.name = "small stairs";
  s.goal.radius = 0.25;
  s.patches.push_back({Vec2(1.0, 0.8), Vec2(0.3, 1.6), 0.0, 0.08, "step"});
  s.patches.push_back({Vec2(0.75, 0.55), Vec2(0.1, 0.5), 0.0, -0.5, "pit"});
  s.patches.push_back({Vec2(0.75, 1.3), Vec2(0.1, 0.3), 0.0, 1.2, "wall"});
  return s;
}

constexpr int kDepth = 5;  // the exhaustive search's depth

// The small world, its checker (steps criterion, the paper's parameters) and its exhaustive
// search, built once for every test of this file.
struct SmallWorld {
  PlanningProblem prob = PlanningProblem::fromScenario(smallStairs());
  PlannerParameters params;
  std::shared_ptr<const FeasibilityChecker> checker =
      std::make_shared<FeasibilityChecker>(prob.map, params, prob.foot);
  Exhaustive search{*checker, params, prob, kDepth};
};

const SmallWorld& smallWorld() {
  static const SmallWorld w;
  return w;
}

}  // namespace

TEST(StepLowerBound, ReachBoundsEveryStepOfTheCatalogueAndOfR2) {
  const PlannerParameters p;
  const StepReach u = StepReach::ofCatalogue(p.catalogue);
  const StepReach r2 = StepReach::ofKinematics(p.kinematics);
  EXPECT_NEAR(u.one, std::hypot(0.2, 0.3), 1e-8);
  // Two steps of the same foot reach farther than one (the yaw of the first turns the second).
  EXPECT_GT(u.two, 0.4);
  EXPECT_LT(u.two, 2 * u.one);
  // U's primitives satisfy R2, so R2's reach is at least U's.
  EXPECT_GE(r2.one, u.one);
  EXPECT_GE(r2.two, u.two);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uni(0, 1);
  const KinematicLimits& k = p.kinematics;
  double best1 = 0, best2 = 0;
  for (int i = 0; i < 20000; ++i) {
    // Two primitives of U from a random support, and two random R2-admissible steps.
    Footstep a;
    a.foot = uni(rng) < 0.5 ? Foot::Left : Foot::Right;
    a.theta = 6.3 * uni(rng) - 3.15;
    const auto& ua = p.catalogue.forSupport(a.foot);
    const Footstep b = PrimitiveCatalogue::apply(a, ua[static_cast<std::size_t>(i) % ua.size()]);
    const auto& ub = p.catalogue.forSupport(b.foot);
    const Footstep c =
        PrimitiveCatalogue::apply(b, ub[static_cast<std::size_t>(i / 7) % ub.size()]);
    EXPECT_LE((b.xy() - a.xy()).norm(), u.one);
    EXPECT_LE((c.xy() - a.xy()).norm(), u.two);
    const auto r2Step = [&](const Footstep& from) {
      // Corners of R2's box are drawn often: the maxima lie there.
      const auto pick = [&](double lo, double hi) {
        const double t = uni(rng);
        return t < 0.3 ? lo : t > 0.7 ? hi : lo + (hi - lo) * uni(rng);
      };
      const double s = from.foot == Foot::Right ? 1.0 : -1.0;  // the left foot lands at +ell
      Primitive q{pick(-k.dxMinus, k.dxPlus), s * k.ell + pick(-k.dyMinus, k.dyPlus),
                  pick(-k.dthetaMinus, k.dthetaPlus)};
      return PrimitiveCatalogue::apply(from, q);
    };
    const Footstep b2 = r2Step(a), c2 = r2Step(b2);
    best1 = std::max(best1, (b2.xy() - a.xy()).norm());
    best2 = std::max(best2, (c2.xy() - a.xy()).norm());
  }
  EXPECT_LE(best1, r2.one);
  EXPECT_LE(best2, r2.two);
  EXPECT_GT(best2, r2.two - 0.01);  // and the bound is nearly attained
}

TEST(StepLowerBound, AdmissibleAndConsistentAgainstExhaustiveSearch) {
  const SmallWorld& w = smallWorld();
  const PlanningProblem& prob = w.prob;
  const ReachableRegion region(*w.checker, prob.start);
  ASSERT_TRUE(region.valid());
  const StepLowerBound lb(*w.checker, region, prob.goal,
                          StepReach::ofCatalogue(w.params.catalogue));
  ASSERT_TRUE(lb.valid());
  const Exhaustive& ex = w.search;
  const auto h = [&](const Exhaustive::State& s) {
    return lb.steps(s.swing, s.support, &s != &ex.states.front());
  };
  const int optimum = ex.states.front().remaining;
  ASSERT_GE(optimum, 3) << "the world should need a few steps";
  int checked = 0, tight = 0;
  for (const Exhaustive::State& s : ex.states) {
    const double hs = h(s);
    // Admissible wherever the true remaining steps are known.
    if (s.remaining >= 0 && s.remaining <= kDepth - s.depth) {
      ++checked;
      ASSERT_LE(hs, s.remaining) << "depth " << s.depth << " at " << s.support.xy().transpose();
      tight += hs == s.remaining;
    }
    // Consistent on every edge: h(s) <= 1 + h(t) (not into the start, whose h differs).
    for (int t : s.next) {
      if (t == 0) continue;
      const auto& T = ex.states[static_cast<std::size_t>(t)];
      ASSERT_LE(hs, 1 + h(T)) << "root " << (&s == &ex.states.front()) << " swg "
                              << s.swing.xy().transpose() << " sup " << s.support.xy().transpose()
                              << " -> " << T.support.xy().transpose() << " H1 "
                              << lb.hopsOne(s.support.xy()) << " " << lb.hopsOne(T.support.xy())
                              << " H2 " << lb.hopsTwo(s.swing.xy()) << " "
                              << lb.hopsTwo(s.support.xy()) << " " << lb.hopsTwo(T.support.xy())
                              << " z " << s.support.position.z() << " " << T.support.position.z()
                              << " Tswg " << T.swing.xy().transpose() << " hT " << h(T) << " t "
                              << t;
    }
  }
  EXPECT_GT(checked, 300);
  EXPECT_GT(tight, checked / 10);  // not a trivial bound
  EXPECT_GE(h(ex.states.front()), 2.0);
  std::cout << ex.states.size() << " stances, optimum " << optimum << ", h(start) "
            << h(ex.states.front()) << ", " << checked << " checked, " << tight << " tight\n";
}

TEST(AStar, ExactStatesWithTheStepBoundReturnTheExhaustiveOptimum) {
  const SmallWorld& w = smallWorld();
  const PlanningProblem& prob = w.prob;
  const auto& ck = w.checker;
  PlannerParameters p = ptest::exactStateAStar(w.params);
  const int optimum = w.search.states.front().remaining;
  ASSERT_GT(optimum, 0);
  for (double heuristic : {0.0, 1.0}) {
    p.astar.heuristic = heuristic;
    AStarFootstepPlanner a(p);
    ASSERT_EQ(a.setup(prob, ck), PlannerStatus::Ready);
    EXPECT_LE(a.costLowerBound(), optimum);
    ASSERT_EQ(a.solve(timeBudget(60)), PlannerStatus::ExactSolution);
    const auto plan = a.bestPlan();
    ASSERT_TRUE(plan);
    EXPECT_EQ(static_cast<int>(plan->stepCount()), optimum) << heuristic;
    EXPECT_EQ(a.costLowerBound(), optimum);
    EXPECT_TRUE(ptest::checkPlan(*prob.map, p, prob.foot, *plan).empty());
    std::cout << "heuristic " << heuristic << ": " << a.statistics().iterations << " expansions, "
              << a.statistics().treeSize << " nodes\n";
  }
}

TEST(AStar, CostLowerBoundIsProvenWhenStoppedEarly) {
  const SmallWorld& w = smallWorld();
  const PlanningProblem& prob = w.prob;
  const auto& ck = w.checker;
  PlannerParameters p = ptest::exactStateAStar(w.params);
  const int optimum = w.search.states.front().remaining;
  ASSERT_GT(optimum, 0);
  double last = 0.0;
  for (std::uint64_t n : {1, 10, 100, 1000}) {
    AStarFootstepPlanner a(p);
    a.setup(prob, ck);
    a.solve(iterationBudget(n));
    const double lb = a.costLowerBound();
    EXPECT_LE(lb, optimum) << n;
    EXPECT_GE(lb, last) << n;  // the least f on the open list only grows (h is consistent)
    last = lb;
  }
  // With bins (merged stances) the open list proves nothing: only h of the start is reported.
  p.astar.positionBin = 0.02;
  p.astar.yawBin = 0.05;
  AStarFootstepPlanner b(p);
  b.setup(prob, ck);
  b.solve(iterationBudget(1000));
  const StepLowerBound& lb = b.stepLowerBound();
  EXPECT_EQ(b.costLowerBound(), lb.steps(prob.start.swing, prob.start.support, false));
}

TEST(AStar, ExhaustedExactSearchProvesThereIsNoPlan) {
  Scenario s = smallStairs();
  // A wall across the floor, 0.5 m thick (longer than any step) and 1.2 m tall, in front of G.
  s.patches.push_back({Vec2(0.95, 0.8), Vec2(0.5, 1.6), 0.0, 1.2, "wall across"});
  const PlanningProblem prob = PlanningProblem::fromScenario(s);
  const PlannerParameters p = ptest::exactStateAStar(PlannerParameters{});
  AStarFootstepPlanner a(p);
  ASSERT_EQ(a.setup(prob), PlannerStatus::Ready);
  // The step bound sees no way to G: h of the start is +inf and nothing is expanded.
  EXPECT_EQ(a.solve(timeBudget(10)), PlannerStatus::Exhausted);
  EXPECT_TRUE(std::isinf(a.costLowerBound()));
  EXPECT_FALSE(a.bestPlan());
}
