#include "wos/planning/footstep_planner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "wos/core/angles.hpp"

namespace wos::planning {

std::string toString(PlannerStatus s) {
  switch (s) {
    case PlannerStatus::Ready:
      return "ready";
    case PlannerStatus::ExactSolution:
      return "exact_solution";
    case PlannerStatus::Frontier:
      return "frontier";
    case PlannerStatus::KeptValidPart:
      return "kept_valid_part";
    case PlannerStatus::NoPlan:
      return "no_plan";
    case PlannerStatus::Timeout:
      return "timeout";
    case PlannerStatus::Exhausted:
      return "exhausted";
    case PlannerStatus::MemoryLimit:
      return "memory_limit";
    case PlannerStatus::InvalidStart:
      return "invalid_start";
    case PlannerStatus::InvalidGoal:
      return "invalid_goal";
    case PlannerStatus::NotSetUp:
      return "not_set_up";
  }
  return "unknown";
}

PlanningProblem PlanningProblem::fromScenario(const Scenario& s) {
  return fromScenario(s, std::make_shared<const ElevationMap>(buildElevationMap(s)));
}

PlanningProblem PlanningProblem::fromScenario(const Scenario& s,
                                              std::shared_ptr<const ElevationMap> map) {
  PlanningProblem p;
  p.start = initialStance(s, *map);
  p.map = std::move(map);
  p.goal = s.goal;
  p.foot = s.foot;
  return p;
}

void PlannerBase::beginSetup(const PlanningProblem& problem,
                             std::shared_ptr<const FeasibilityChecker> checker,
                             const PlannerParameters& params, UnknownCells unknown,
                             double supportTolerance) {
  ready_ = false;
  problem_ = problem;
  checker_ = checker ? std::move(checker)
                     : std::make_shared<FeasibilityChecker>(problem.map, params, problem.foot,
                                                            unknown, supportTolerance);
  stats_ = {};
  stats_.precomputeSeconds = checker_->precomputeSeconds();
  // A start footstep whose height the problem leaves unknown (NaN: PlanningProblem::fromScenario
  // found no single height under it to 0.1 mm, as on a fused, noisy map) takes the height R1 finds
  // with this planner's height_tolerance; if R1 finds none, checkProblem refuses it.
  for (Footstep* f : {&problem_.start.swing, &problem_.start.support})
    if (!std::isfinite(f->position.z()))
      if (const auto z = checker_->footstepHeight(f->xy(), f->theta)) f->position.z() = *z;
}

PlannerStatus PlannerBase::checkProblem(const PlanningProblem& problem,
                                        const FeasibilityChecker& checker) {
  const Stance& s = problem.start;
  if (s.swing.foot == s.support.foot) {
    message_ = "the initial stance has the same foot twice";
    return PlannerStatus::InvalidStart;
  }
  for (const Footstep* f : {&s.swing, &s.support}) {
    const auto z = checker.footstepHeight(f->xy(), f->theta);
    // Written so that a NaN height fails too.
    if (!z || !(std::abs(*z - f->position.z()) <= checker.parameters().heightTolerance)) {
      message_ = std::string("the initial ") + (f == &s.swing ? "swing" : "support") +
                 " foot violates R1 (footprint not on one patch at its height, margin " +
                 std::to_string(checker.parameters().footprintMargin) + " m)";
      return PlannerStatus::InvalidStart;
    }
  }
  if (!checker.kinematicallyAdmissible(s.support, s.swing)) {  // R2, Eqs. (1)-(3)
    message_ =
        "the initial stance violates R2 (Eqs. 1-3): the support foot's pose relative to the "
        "swing foot (dz " +
        std::to_string(s.support.position.z() - s.swing.position.z()) + " m) is beyond the limits";
    return PlannerStatus::InvalidStart;
  }
  if (!(problem.goal.radius > 0) || !problem.map->bounds().contains(problem.goal.center)) {
    message_ = "the goal region lies off the map or has no positive radius";
    return PlannerStatus::InvalidGoal;
  }
  message_.clear();
  return PlannerStatus::Ready;
}

FootstepPlanner::FootstepPlanner(PlannerParameters params, std::uint64_t seed)
    : params_(std::move(params)), rng_(seed), tree_(params_.rrt.kMu, params_.rrt.kGamma) {
  params_.validate();
}

PlannerStatus FootstepPlanner::setup(const PlanningProblem& problem,
                                     std::shared_ptr<const FeasibilityChecker> checker) {
  // The swing's vertical phases may pass the cells under its own lift-off and landing soles up
  // to the tolerance R1 accepted them with (on-line z-bar, off-line height_tolerance: on a
  // fused, noisy map the cells under a sole differ by millimetres).
  beginSetup(problem, std::move(checker), params_,
             sensed_ ? UnknownCells::Ignored : UnknownCells::Blocking,
             sensed_ ? sensed_->heightTolerance : params_.heightTolerance);
  goalVertices_.clear();
  bestDirty_ = true;
  const PlanningProblem& p = problem_;  // the problem with the start's heights filled in
  const PlannerStatus st = checkProblem(p, *checker_);
  if (st != PlannerStatus::Ready) return st;
  tree_ = FootstepTree(params_.rrt.kMu, params_.rrt.kGamma);
  tree_.reset(p.start);  // Algorithm 1, lines 1-2
  if (p.goal.contains(p.start.support.xy())) goalVertices_.push_back(tree_.root());
  region_ = sensed_ ? ReachableRegion() : ReachableRegion(*checker_, p.start);
  stats_.precomputeSeconds += region_.seconds();
  sampleCells_.clear();
  if (params_.rrt.sampleReachable != 0 && region_.valid())
    sampleCells_ = region_.cellsIn(p.sampling());
  goalUnreachable_ = goalVertices_.empty() && !region_.mayReach(p.goal);
  ready_ = true;
  return goalVertices_.empty() ? PlannerStatus::Ready : PlannerStatus::ExactSolution;
}

void FootstepPlanner::adopt(const PlanningProblem& problem, FootstepTree tree,
                            std::shared_ptr<const FeasibilityChecker> checker) {
  beginSetup(problem, std::move(checker), params_,
             sensed_ ? UnknownCells::Ignored : UnknownCells::Blocking,
             sensed_ ? sensed_->heightTolerance : params_.heightTolerance);
  message_.clear();
  tree_ = std::move(tree);
  region_ = ReachableRegion();
  sampleCells_.clear();
  goalUnreachable_ = false;
  collectGoalVertices();
  ready_ = true;
}

void FootstepPlanner::collectGoalVertices() {
  // V_goal: every live vertex of known height whose support foot lies in G.
  goalVertices_.clear();
  for (std::size_t i = 0; i < tree_.idCount(); ++i) {
    const Vertex& x = tree_.vertex(static_cast<VertexId>(i));
    if (x.alive && x.heightKnown && problem_.goal.contains(x.support.xy()))
      goalVertices_.push_back(static_cast<VertexId>(i));
  }
  bestDirty_ = true;
}

bool FootstepPlanner::landingHeight(Footstep& f, const Footstep& swing, bool& known) const {
  if (!sensed_) {  // R1 of Sec. 3.2.1
    known = true;
    const auto z = checker_->footstepHeight(f.xy(), f.theta);
    if (!z) return false;
    f.position.z() = *z;
    return true;
  }
  // DetermineFootstepHeight and R1 of Sec. 4.3; an unspecified z is conjectured to be z_swg.
  const SensedHeight h = checker_->sensedHeight(f.xy(), f.theta, swing.position.z(), *sensed_);
  known = h.known;
  f.position.z() = h.z;
  return h.feasible;
}

std::optional<double> FootstepPlanner::stepApex(VertexId parent, const Footstep& to) const {
  const FeasibilityChecker& ck = *checker_;
  const Footstep& support = tree_.vertex(parent).support;
  if (!ck.kinematicallyAdmissible(to, support)) return std::nullopt;  // R2
  // f_swg of parent is read only now: most steps fail R2, and it is another vertex's record.
  const auto h = ck.swingApex(tree_.swingOf(parent), to);             // R3 (i)
  if (!h || !ck.bodyCollisionFree(support, to)) return std::nullopt;  // R3 (ii)
  return h;
}

TreeUpdate FootstepPlanner::updateTree(int maxDepth) {
  TreeUpdate u;
  if (!ready_) return u;
  const FeasibilityChecker& ck = *checker_;
  std::vector<std::pair<VertexId, int>> stack;  // (vertex, depth): pre-order
  for (VertexId c : tree_.children(tree_.root())) stack.emplace_back(c, 1);
  std::vector<VertexId> deepest;  // kept at depth kappa-bar with their unchecked subtrees
  while (!stack.empty()) {
    const auto [v, d] = stack.back();
    stack.pop_back();
    ++u.visited;
    const VertexId p = tree_.vertex(v).parent;
    // UpdateVertex: f_swg of v is its parent's support by construction (relocated implicitly).
    const Footstep supParent = tree_.vertex(p).support;
    const Footstep swgParent = tree_.swingOf(p);
    Footstep f = tree_.vertex(v).support;
    bool known = true;
    std::optional<double> h;
    if (landingHeight(f, supParent, known)) h = stepApex(p, f);
    if (!h) {  // R1, R2 or R3 violated: RemoveSubtree
      u.removed += tree_.removeSubtree(v);
      continue;
    }
    if (f.position.z() != tree_.vertex(v).support.position.z() ||
        known != tree_.vertex(v).heightKnown)
      tree_.setSupportHeight(v, f.position.z(), known);
    tree_.setEdge(v, ck.edgeCost(swgParent, f), *h);  // UpdateEdge with phi^parent
    u.checked.push_back(v);
    if (!known) {  // a vertex of unspecified height cannot be a parent
      for (VertexId c : tree_.children(v)) u.removed += tree_.removeSubtree(c);
      continue;
    }
    if (d >= maxDepth) {
      deepest.push_back(v);
      continue;
    }
    for (VertexId c : tree_.children(v)) stack.emplace_back(c, d + 1);
  }
  // Below kappa-bar vertices stay as they are; their swing feet may have moved in z, so their
  // edge costs (Eqs. 6-7 depend on z) are recomputed to keep c(v) = sum of l.
  for (VertexId v : deepest)
    tree_.preorder(v, [&](VertexId w) {
      if (w == v) return;
      const Vertex& x = tree_.vertex(w);
      tree_.setEdge(w, ck.edgeCost(tree_.swingOf(x.parent), x.support), x.apexHeight);
    });
  tree_.propagateCosts(tree_.root());
  collectGoalVertices();
  stats_.removed += u.removed;
  return u;
}

std::vector<VertexId> FootstepPlanner::frontierVertices() const {
  std::vector<VertexId> out;
  for (std::size_t i = 0; i < tree_.idCount(); ++i) {
    const Vertex& x = tree_.vertex(static_cast<VertexId>(i));
    if (x.alive && !x.heightKnown && x.parent != kNoVertex) out.push_back(x.parent);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

Vec2 FootstepPlanner::samplePoint() {
  if (params_.rrt.goalBias > 0 && uniform01() < params_.rrt.goalBias) {
    const double r = problem_.goal.radius * std::sqrt(uniform01());
    const double a = 2 * kPi * uniform01();
    return problem_.goal.center + r * Vec2(std::cos(a), std::sin(a));
  }
  // Path bias draws nothing before a plan exists: until then the samples are the paper's.
  const VertexId best = params_.rrt.pathBias > 0 ? bestGoalVertex() : kNoVertex;
  if (best != kNoVertex && uniform01() < params_.rrt.pathBias) {
    // A vertex of the branch to v*, uniformly: its depth, then that many parents up.
    const int d = tree_.depth(best);
    const auto up = std::min(d, static_cast<int>(uniform01() * (d + 1)));
    VertexId u = best;
    for (int i = 0; i < up; ++i) u = tree_.vertex(u).parent;
    // Box-Muller: two independent N(0, sigma^2) offsets.
    const double r = params_.rrt.pathBiasSigma * std::sqrt(-2 * std::log1p(-uniform01()));
    const double a = 2 * kPi * uniform01();
    return tree_.vertex(u).support.xy() + r * Vec2(std::cos(a), std::sin(a));
  }
  if (!sampleCells_.empty()) {  // sample_reachable: uniform over the reachable cells
    const auto n = sampleCells_.size();
    const auto i = std::min(n - 1, static_cast<std::size_t>(uniform01() * static_cast<double>(n)));
    const Vec2 lo = region_.cellCorner(sampleCells_[i]);
    const double r = region_.resolution();
    return {lo.x() + r * uniform01(), lo.y() + r * uniform01()};
  }
  const Bounds b = problem_.sampling();
  return {b.min.x() + (b.max.x() - b.min.x()) * uniform01(),
          b.min.y() + (b.max.y() - b.min.y()) * uniform01()};
}

VertexId FootstepPlanner::iterate() {
  // Procedure 1 (ExpandTree), one iteration.
  ++stats_.iterations;
  const Vec2 pRand = samplePoint();
  const VertexId near = selectVertex(pRand);
  if (near == kNoVertex) return kNoVertex;
  Footstep cand;
  bool candKnown = true;
  const std::optional<double> hNear = generateCandidate(near, pRand, cand, candKnown);
  if (!hNear) return kNoVertex;
  const FeasibilityChecker& ck = *checker_;
  if (!candKnown) {
    // A frontier vertex (Sec. 4.3): never a parent, so neither ChooseParent (its z is conjectured
    // from its parent) nor ReWire from it; never in V_goal.
    ++stats_.added;
    return tree_.addVertex(near, cand, ck.edgeCost(tree_.swingOf(near), cand), *hNear, false);
  }
  const ParentChoice parent = chooseParent(near, cand, *hNear);
  // v^new = (f_sup^min, f_sup^cand): its swing foot is v^min's support by construction.
  const VertexId vNew = tree_.addVertex(parent.vertex, cand, parent.edgeCost, parent.apex);
  ++stats_.added;
  if (problem_.goal.contains(cand.xy())) {  // cand's height is known here
    goalVertices_.push_back(vNew);
    bestDirty_ = true;
  }
  reWire(vNew, cand);
  return vNew;
}

VertexId FootstepPlanner::selectVertex(const Vec2& pRand) const {
  // Selecting a vertex for expansion (Sec. 3.2.3): v^near, the vertex nearest to p_rand under
  // mu (Eq. 5), by the k-d tree.
  return tree_.nearest(pRand);
}

std::optional<double> FootstepPlanner::generateCandidate(VertexId near, const Vec2& pRand,
                                                         Footstep& cand, bool& candKnown) {
  // Generating a candidate vertex: a primitive of the subset of id(v^near) -- uniformly random
  // (the paper), or with probability primitive_greedy the one whose new stance is closest to
  // p_rand under mu; with primitive_attempts > 1 the next ones in that order (random order
  // without repetition, or increasing mu) until one passes R1-R3.
  const FeasibilityChecker& ck = *checker_;
  const Footstep supNear = tree_.vertex(near).support;
  const Footstep swgNear = tree_.swingOf(near);
  const auto& prims = params_.catalogue.forSupport(supNear.foot);
  const std::size_t attempts =
      std::min(prims.size(), static_cast<std::size_t>(params_.rrt.primitiveAttempts));
  const bool greedy = params_.rrt.primitiveGreedy > 0 && uniform01() < params_.rrt.primitiveGreedy;
  order_.resize(prims.size());
  for (std::size_t i = 0; i < prims.size(); ++i) order_[i] = i;
  if (greedy) {
    scores_.resize(prims.size());
    for (std::size_t i = 0; i < prims.size(); ++i) {
      const Footstep f = PrimitiveCatalogue::apply(supNear, prims[i]);
      scores_[i] = FootstepTree::muOfStance(supNear, f, pRand, params_.rrt.kMu);
    }
    std::stable_sort(order_.begin(), order_.end(),
                     [&](std::size_t a, std::size_t b) { return scores_[a] < scores_[b]; });
  }
  candKnown = true;
  const bool adjust = params_.adjustment.enabled != 0;
  std::optional<double> hNear;
  for (std::size_t j = 0; j < attempts && !hNear; ++j) {
    if (!greedy) {  // partial Fisher-Yates: order_[j] uniform among the untried ones
      const std::size_t left = prims.size() - j;
      const auto k =
          std::min(left - 1, static_cast<std::size_t>(uniform01() * static_cast<double>(left)));
      std::swap(order_[j], order_[j + k]);
    }
    cand = PrimitiveCatalogue::apply(supNear, prims[order_[j]]);
    if (!landingHeight(cand, supNear, candKnown)) {  // R1 (on-line: DetermineFootstepHeight)
      // With foothold_adjust: the footstep moved onto the level under most of its sole (on a
      // sensed map, at a known height: a vertex of unspecified height is never adjusted).
      std::optional<Footstep> moved;
      if (adjust)
        moved = sensed_ ? ck.adjustFoothold(cand, supNear, *sensed_, supNear.position.z())
                        : ck.adjustFoothold(cand, supNear);
      if (!moved) {
        ++stats_.rejectedR1;
        continue;
      }
      cand = *moved;
      candKnown = true;
      ++stats_.adjusted;
      // B first for an adjusted footstep (R2 holds by construction; many are beside a wall's
      // foot, where B fails): the verdict of the checks below, without Procedure 2's sweep.
      if (!ck.bodyCollisionFree(supNear, cand)) {
        ++stats_.rejectedBody;
        continue;
      }
    }
    if (!ck.kinematicallyAdmissible(cand, supNear)) {  // R2 (Eq. 2 is the one U cannot ensure)
      ++stats_.rejectedR2;
      continue;
    }
    const auto h = ck.swingApex(swgNear, cand);  // R3 (i), Procedure 2
    if (!h) {
      ++stats_.rejectedSwing;
      continue;
    }
    if (!ck.bodyCollisionFree(supNear, cand)) {  // R3 (ii)
      ++stats_.rejectedBody;
      continue;
    }
    hNear = h;
  }
  return hNear;
}

FootstepPlanner::ParentChoice FootstepPlanner::chooseParent(VertexId near, const Footstep& cand,
                                                            double apexNear) {
  // ChooseParent (Procedure 3). The cost test comes first (it is cheap); candidates are tried in
  // order of cost, which yields exactly the procedure's v^min (ties: first in N's order).
  // N is gathered unsorted (kept in neighbours_ for ReWire); only the subsets that pass the cost
  // tests are ordered (by id, as the sorted N of Procedures 3-4 would visit them).
  const FeasibilityChecker& ck = *checker_;
  const Footstep supNear = tree_.vertex(near).support;
  tree_.neighboursUnsorted(cand, supNear.foot, params_.rrt.rNeigh, neighbours_);
  const double lNear = ck.edgeCost(tree_.swingOf(near), cand);
  VertexId vMin = near;
  double lMin = lNear, hMin = apexNear;
  const double cNear = tree_.vertex(near).cost + lNear;
  candidates_.clear();
  const double candTerm = ck.landingTerm(cand);  // l_3 of cand: the same for every neighbour
  // l >= lLow for every neighbour, so c(v) + lLow >= c^near rejects v from the compact cost
  // array alone (the same verdict as the full test; most neighbours fail it).
  const double lLow = ck.edgeCostLowerBound(candTerm);
  // Without the height term l = lLow for every parent, bit for bit, and off-line every vertex
  // has a known height: the test needs the compact costs only.
  const bool flatCost = params_.weights.height == 0 && tree_.unknownHeightCount() == 0;
  for (VertexId v : neighbours_) {
    const double cv = tree_.costOf(v);
    if (cv + lLow >= cNear) continue;
    if (flatCost) {
      if (v != near) candidates_.push_back({cv + lLow, lLow, v});
      continue;
    }
    const Vertex& x = tree_.vertex(v);
    if (v == near || !x.heightKnown) continue;
    const double l = ck.edgeCost(tree_.swingOf(v), cand, candTerm);
    if (x.cost + l < cNear) candidates_.push_back({x.cost + l, l, v});
  }
  // By cost, ties by id: the order of a stable sort of the id-sorted N. A heap yields them in
  // that order; usually the first passes, so sorting all of them would be wasted.
  const auto later = [](const Candidate& a, const Candidate& b) {
    return a.cost > b.cost || (a.cost == b.cost && a.v > b.v);
  };
  std::make_heap(candidates_.begin(), candidates_.end(), later);
  while (!candidates_.empty()) {
    std::pop_heap(candidates_.begin(), candidates_.end(), later);
    const Candidate c = candidates_.back();
    candidates_.pop_back();
    const auto h = stepApex(c.v, cand);
    if (!h) continue;
    vMin = c.v;
    lMin = c.edge;
    hMin = *h;
    ++stats_.betterParents;
    break;
  }
  return {vMin, lMin, hMin};
}

void FootstepPlanner::reWire(VertexId vNew, const Footstep& cand) {
  // ReWire (Procedure 4), over N (chooseParent's neighbours_) in id order. Until the first
  // rewire no cost changes, so only the neighbours passing the cost test then (sorted by id) are
  // visited; after a rewire costs may change (regenerated children's edges can cost more), so
  // the rest of N, in id order, is tested again in full: the same sequence of tests as a loop
  // over the id-sorted N.
  const FeasibilityChecker& ck = *checker_;
  const Footstep swgNew = tree_.swingOf(vNew);
  const double cNew = tree_.vertex(vNew).cost;
  const double cNewLow = cNew + ck.minEdgeCost();  // c^new + l <= c(v) needs c^new + min l < c(v)
  const auto passesCost = [&](VertexId v) {
    if (!(cNewLow < tree_.costOf(v))) return false;
    const Vertex& x = tree_.vertex(v);
    // A vertex of unspecified height keeps its parent: its conjectured z is its parent's.
    if (!x.alive || v == tree_.root() || !x.heightKnown) return false;
    return cNew + ck.edgeCost(swgNew, x.support) < x.cost;
  };
  rewireCandidates_.clear();
  // Every vertex of N is alive before the first rewire; with the steps criterion alone l is
  // min l for every v and (off-line) every height is known: the compact costs decide.
  const bool stepsOnly = params_.weights.height == 0 && !params_.weights.usesLandingTerm() &&
                         tree_.unknownHeightCount() == 0;
  for (VertexId v : neighbours_)
    if (stepsOnly ? v != tree_.root() && cNewLow < tree_.costOf(v) : passesCost(v))
      rewireCandidates_.push_back(v);
  if (rewireCandidates_.empty()) return;
  std::sort(rewireCandidates_.begin(), rewireCandidates_.end());
  bool rewired = false;
  for (std::size_t i = 0; i < rewireCandidates_.size(); ++i) {
    const VertexId v = rewireCandidates_[i];
    if (!passesCost(v)) continue;
    if (!rewireNeighbour(v, vNew, cand, swgNew)) continue;
    if (!rewired) {  // from now on, test every later neighbour (id > v) of N
      rewired = true;
      std::sort(neighbours_.begin(), neighbours_.end());
      rewireCandidates_.assign(std::upper_bound(neighbours_.begin(), neighbours_.end(), v),
                               neighbours_.end());
      i = static_cast<std::size_t>(-1);
    }
  }
}

bool FootstepPlanner::rewireNeighbour(VertexId v, VertexId vNew, const Footstep& cand,
                                      const Footstep& swgNew) {
  const FeasibilityChecker& ck = *checker_;
  const Vertex& x = tree_.vertex(v);
  const double l = ck.edgeCost(swgNew, x.support);
  const auto h = stepApex(vNew, x.support);  // cand is v^new's support, swgNew its f_swg
  if (!h) return false;
  // Ancestors of v^new cost no more than v^new (Sec. 3.2.3); this guards rounding only.
  if (tree_.isAncestorOrSelf(v, vNew)) return false;
  if (params_.rrt.rewireKeepsSubtrees != 0) {
    // Every child's step from the relocated swing foot (cand) must stay feasible, else no rewire.
    childApex_.clear();
    for (VertexId c = x.firstChild; c != kNoVertex; c = tree_.vertex(c).nextSibling) {
      const auto hc = ck.swingApex(cand, tree_.vertex(c).support);
      if (!hc) return false;
      childApex_.push_back(*hc);
    }
    tree_.reparent(v, vNew, l, *h);
    ++stats_.rewires;
    bestDirty_ = true;
    std::size_t k = 0;  // reparent keeps the child list and its order
    for (VertexId c = tree_.vertex(v).firstChild; c != kNoVertex; c = tree_.vertex(c).nextSibling)
      tree_.setEdge(c, ck.edgeCost(cand, tree_.vertex(c).support), childApex_[k++]);
    tree_.propagateCosts(v);
    return true;
  }
  tree_.reparent(v, vNew, l, *h);  // relocates v's swing foot to f_sup^new
  ++stats_.rewires;
  bestDirty_ = true;
  // The children's steps now start from the relocated swing foot: regenerate them.
  for (VertexId c = tree_.vertex(v).firstChild; c != kNoVertex;) {
    const VertexId next = tree_.vertex(c).nextSibling;
    const Footstep& sup = tree_.vertex(c).support;
    const auto hc = ck.swingApex(cand, sup);
    if (hc)
      tree_.setEdge(c, ck.edgeCost(cand, sup), *hc);
    else
      stats_.removed += tree_.removeSubtree(c);
    c = next;
  }
  tree_.propagateCosts(v);
  return true;
}

PlannerStatus FootstepPlanner::solve(const PlannerTerminationCondition& ptc) {
  return solve(ptc, std::chrono::steady_clock::now());
}

PlannerStatus FootstepPlanner::solve(const PlannerTerminationCondition& ptc,
                                     std::chrono::steady_clock::time_point since) {
  if (!ready_) {
    if (message_.empty()) message_ = "solve() before a successful setup()";
    return PlannerStatus::NotSetUp;
  }
  if (goalUnreachable_) {
    message_ =
        "the goal region is unreachable: no cell of G can hold a foot reachable from the start "
        "(reachability analysis: " +
        std::to_string(region_.reachedComponentCount()) + " of " +
        std::to_string(region_.componentCount()) +
        " patches of standable cells reachable; docs/planner.md)";
    return PlannerStatus::Exhausted;
  }
  const auto t0 = std::chrono::steady_clock::now();
  PlannerProgress progress;
  progress.bestCostFn = [this]() {
    const VertexId v = bestGoalVertex();
    return v == kNoVertex ? std::numeric_limits<double>::infinity() : tree_.vertex(v).cost;
  };
  const std::uint64_t startIterations = stats_.iterations;
  while (true) {
    progress.iterations = stats_.iterations - startIterations;
    progress.elapsedSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
    if (ptc(progress)) break;
    iterate();
    if (callback_) callback_(*this);
  }
  stats_.planningSeconds +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (bestGoalVertex() != kNoVertex) {
    message_.clear();
    return PlannerStatus::ExactSolution;
  }
  message_ = "no footstep reached the goal region within the budget (" +
             std::to_string(stats_.iterations) + " iterations, " + std::to_string(tree_.size()) +
             " vertices)";
  return PlannerStatus::Timeout;
}

VertexId FootstepPlanner::bestGoalVertex() const {
  if (!bestDirty_) return bestCache_;
  // Eq. (8); dead vertices are dropped from V_goal lazily.
  auto& goals = goalVertices_;
  std::erase_if(goals, [&](VertexId v) { return !tree_.vertex(v).alive; });
  VertexId best = kNoVertex;
  double c = std::numeric_limits<double>::infinity();
  for (VertexId v : goals)
    if (tree_.vertex(v).cost < c) c = tree_.vertex(v).cost, best = v;
  bestCache_ = best;
  bestDirty_ = false;
  return best;
}

FootstepPlan FootstepPlanner::planTo(VertexId v) const {
  std::vector<VertexId> branch;
  for (VertexId u = v; u != kNoVertex; u = tree_.vertex(u).parent) branch.push_back(u);
  std::reverse(branch.begin(), branch.end());
  FootstepPlan plan;
  plan.footsteps.push_back(tree_.swingOf(tree_.root()));  // f^1
  for (VertexId u : branch) plan.footsteps.push_back(tree_.vertex(u).support);
  for (std::size_t i = 1; i < branch.size(); ++i) {
    const VertexId u = branch[i];
    // Step phi^(i): the parent's swing foot goes to u's support foot.
    plan.steps.push_back(checker_->trajectory(tree_.swingOf(branch[i - 1]), tree_.vertex(u).support,
                                              tree_.vertex(u).apexHeight));
  }
  return plan;
}

std::optional<FootstepPlan> FootstepPlanner::bestPlan() const {
  if (!ready_) return std::nullopt;
  const VertexId v = bestGoalVertex();
  if (v == kNoVertex) return std::nullopt;
  return planTo(v);
}

PlannerStatistics FootstepPlanner::statistics() const {
  PlannerStatistics s = stats_;
  s.treeSize = tree_.size();
  if (ready_) {
    const VertexId v = bestGoalVertex();
    s.goalVertices = goalVertices_.size();
    s.bestCost = v == kNoVertex ? std::numeric_limits<double>::infinity() : tree_.vertex(v).cost;
    s.memory = tree_.memory();
  }
  return s;
}

std::string FootstepPlanner::validate(bool deep) const {
  if (!ready_) return {};
  std::string e = tree_.validate(1e-9);
  if (!e.empty()) return e;
  const FeasibilityChecker& ck = *checker_;
  for (std::size_t i = 1; i < tree_.idCount(); ++i) {
    const auto v = static_cast<VertexId>(i);
    const Vertex& x = tree_.vertex(v);
    if (!x.alive) continue;
    const Footstep& from = tree_.swingOf(x.parent);
    const double l = ck.edgeCost(from, x.support);
    if (std::abs(l - x.edgeCost) > 1e-12)
      return "vertex " + std::to_string(i) + ": stored edge cost differs from l(parent, v)";
    if (!deep) continue;
    const auto h = ck.swingApex(from, x.support);
    if (!h || *h != x.apexHeight)
      return "vertex " + std::to_string(i) + ": edge apex is stale (Procedure 2 gives another h)";
    if (!ck.kinematicallyAdmissible(x.support, tree_.vertex(x.parent).support) ||
        !ck.bodyCollisionFree(tree_.vertex(x.parent).support, x.support))
      return "vertex " + std::to_string(i) + ": stance violates R2 or B";
  }
  return {};
}

}  // namespace wos::planning
