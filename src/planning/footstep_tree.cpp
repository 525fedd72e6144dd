#include "wos/planning/footstep_tree.hpp"

// nanoflann 1.4 copies partly built sub-indices in its dynamic adaptor; GCC 12 warns about it.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <nanoflann.hpp>
#pragma GCC diagnostic pop

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "wos/core/angles.hpp"
#include "wos/planning/selection_index.hpp"

namespace wos::planning {
namespace {

// Immutable indexed points ("slots"): D coordinates searched by the k-d tree, one extra angle used
// by the metric only, and the owning vertex (kNoVertex once the slot is dead).
template <int D>
struct SlotSet {
  std::vector<std::array<double, D>> p;
  std::vector<double> yaw;
  std::vector<VertexId> owner;
  double k = 0.0;  // angular weight of the metric [m/rad]
  std::size_t dead = 0;

  std::size_t kdtree_get_point_count() const { return p.size(); }
  double kdtree_get_pt(std::size_t i, std::size_t d) const { return p[i][d]; }
  template <class B>
  bool kdtree_get_bbox(B&) const {
    return false;
  }
};

// gamma^2 (Eq. 4). Query: [x, y, z, theta] (the k-d tree reads the first three).
struct GammaMetric {
  using ElementType = double;
  using DistanceType = double;
  const SlotSet<3>& s;
  explicit GammaMetric(const SlotSet<3>& data) : s(data) {}
  double evalMetric(const double* a, std::uint32_t i, std::size_t) const {
    const double dx = a[0] - s.p[i][0], dy = a[1] - s.p[i][1], dz = a[2] - s.p[i][2];
    const double g = std::sqrt(dx * dx + dy * dy + dz * dz) +
                     (s.k != 0 ? s.k * std::abs(angleDiff(a[3], s.yaw[i])) : 0.0);
    return g * g;
  }
  template <class U, class V>
  double accum_dist(const U a, const V b, std::size_t) const {
    return (a - b) * (a - b);
  }
};

template <class Metric, int D>
using DynamicIndex =
    nanoflann::KDTreeSingleIndexDynamicAdaptor<Metric, SlotSet<D>, D, std::uint32_t>;

constexpr std::size_t kMaxPoints = std::size_t{1} << 26;

template <class Metric, int D>
struct Index {
  SlotSet<D> slots;
  std::unique_ptr<DynamicIndex<Metric, D>> tree;

  explicit Index(double k) {
    slots.k = k;
    tree = std::make_unique<DynamicIndex<Metric, D>>(
        D, slots, nanoflann::KDTreeSingleIndexAdaptorParams(16), kMaxPoints);
  }
  std::int32_t add(const std::array<double, D>& p, double yaw, VertexId owner) {
    const auto i = static_cast<std::uint32_t>(slots.p.size());
    slots.p.push_back(p);
    slots.yaw.push_back(yaw);
    slots.owner.push_back(owner);
    tree->addPoints(i, i);
    return static_cast<std::int32_t>(i);
  }
  void remove(std::int32_t slot) {
    slots.owner[static_cast<std::size_t>(slot)] = kNoVertex;
    ++slots.dead;
    tree->removePoint(static_cast<std::size_t>(slot));
  }
  std::size_t live() const { return slots.p.size() - slots.dead; }
  std::size_t bytes() const {
    std::size_t b = slots.p.capacity() * sizeof(std::array<double, D>) +
                    slots.yaw.capacity() * sizeof(double) +
                    slots.owner.capacity() * sizeof(VertexId) +
                    slots.p.capacity() * (sizeof(int) + sizeof(std::uint32_t));  // treeIndex, vAcc
    for (const auto& sub : tree->getAllIndices()) b += sub.pool.usedMemory + sub.pool.wastedMemory;
    return b;
  }
};

// The selection slots: (m_xy, sagittal yaw) of each selectable vertex, searched under mu by the
// branch-and-bound k-d tree of SelectionIndex (exact; its node bound includes the angular term).
struct SelectionSet {
  SlotSet<2> slots;
  SelectionIndex index;

  explicit SelectionSet(double k) : index(k) { slots.k = k; }
  std::int32_t add(const std::array<double, 2>& p, double yaw, VertexId owner) {
    const auto i = static_cast<std::int32_t>(slots.p.size());
    slots.p.push_back(p);
    slots.yaw.push_back(yaw);
    slots.owner.push_back(owner);
    index.insert(i, p[0], p[1], yaw);
    return i;
  }
  void remove(std::int32_t slot) {
    slots.owner[static_cast<std::size_t>(slot)] = kNoVertex;
    ++slots.dead;
    index.remove(slot);
  }
  std::size_t live() const { return slots.p.size() - slots.dead; }
  std::size_t bytes() const {
    return slots.p.capacity() * sizeof(std::array<double, 2>) +
           slots.yaw.capacity() * sizeof(double) + slots.owner.capacity() * sizeof(VertexId) +
           index.bytes();
  }
};

std::array<double, 2> selectionKey(const Footstep& swg, const Footstep& sup, double& yaw) {
  yaw = meanAngle(swg.theta, sup.theta);  // the robot's sagittal axis
  return {0.5 * (swg.position.x() + sup.position.x()), 0.5 * (swg.position.y() + sup.position.y())};
}

}  // namespace

struct FootstepTree::Indices {
  SelectionSet selection;
  std::array<Index<GammaMetric, 3>, 2> neighbours;  // [Left], [Right] support foot
  Indices(double kMu, double kGamma)
      : selection(kMu), neighbours{Index<GammaMetric, 3>(kGamma), Index<GammaMetric, 3>(kGamma)} {}
  Index<GammaMetric, 3>& of(Foot f) { return neighbours[f == Foot::Left ? 0 : 1]; }
  const Index<GammaMetric, 3>& of(Foot f) const { return neighbours[f == Foot::Left ? 0 : 1]; }
};

FootstepTree::FootstepTree(double kMu, double kGamma)
    : kMu_(kMu), kGamma_(kGamma), idx_(std::make_unique<Indices>(kMu, kGamma)) {}
FootstepTree::~FootstepTree() = default;
FootstepTree::FootstepTree(FootstepTree&&) noexcept = default;
FootstepTree& FootstepTree::operator=(FootstepTree&&) noexcept = default;

VertexId FootstepTree::reset(const Stance& root) {
  vertices_.clear();
  idx_ = std::make_unique<Indices>(kMu_, kGamma_);
  rootSwing_ = root.swing;
  Vertex v;
  v.support = root.support;
  vertices_.push_back(v);
  alive_ = 1;
  indexVertex(0);
  return 0;
}

void FootstepTree::indexVertex(VertexId v) {
  Vertex& x = vertices_[static_cast<std::size_t>(v)];
  if (x.heightKnown) {
    double yaw = 0;
    const auto key = selectionKey(swingOf(v), x.support, yaw);
    x.selectionSlot = idx_->selection.add(key, yaw, v);
  }
  const Vec3& p = x.support.position;
  x.neighbourSlot = idx_->of(x.support.foot).add({p.x(), p.y(), p.z()}, x.support.theta, v);
}

void FootstepTree::unindexVertex(VertexId v) {
  Vertex& x = vertices_[static_cast<std::size_t>(v)];
  if (x.selectionSlot >= 0) idx_->selection.remove(x.selectionSlot);
  if (x.neighbourSlot >= 0) idx_->of(x.support.foot).remove(x.neighbourSlot);
  x.selectionSlot = x.neighbourSlot = -1;
}

void FootstepTree::maybeCompact() {
  const auto needs = [](std::size_t dead, std::size_t live) { return dead > 4096 && dead > live; };
  bool rebuild = needs(idx_->selection.slots.dead, idx_->selection.live());
  for (const auto& n : idx_->neighbours) rebuild = rebuild || needs(n.slots.dead, n.live());
  if (!rebuild) return;
  idx_ = std::make_unique<Indices>(kMu_, kGamma_);
  for (std::size_t i = 0; i < vertices_.size(); ++i)
    if (vertices_[i].alive) indexVertex(static_cast<VertexId>(i));
}

VertexId FootstepTree::addVertex(VertexId parent, const Footstep& support, double edgeCost,
                                 double apexHeight, bool heightKnown) {
  const auto id = static_cast<VertexId>(vertices_.size());
  Vertex v;
  v.support = support;
  v.parent = parent;
  v.edgeCost = edgeCost;
  v.cost = vertex(parent).cost + edgeCost;
  v.apexHeight = apexHeight;
  v.heightKnown = heightKnown;
  v.nextSibling = vertex(parent).firstChild;
  vertices_.push_back(v);
  vertices_[static_cast<std::size_t>(parent)].firstChild = id;
  ++alive_;
  indexVertex(id);
  return id;
}

void FootstepTree::unlinkFromParent(VertexId v) {
  const VertexId p = vertex(v).parent;
  if (p == kNoVertex) return;
  VertexId* link = &vertices_[static_cast<std::size_t>(p)].firstChild;
  while (*link != v) link = &vertices_[static_cast<std::size_t>(*link)].nextSibling;
  *link = vertex(v).nextSibling;
  vertices_[static_cast<std::size_t>(v)].nextSibling = kNoVertex;
}

void FootstepTree::reparent(VertexId v, VertexId newParent, double edgeCost, double apexHeight) {
  Vertex& x = vertices_[static_cast<std::size_t>(v)];
  if (x.selectionSlot >= 0) {
    idx_->selection.remove(x.selectionSlot);
    x.selectionSlot = -1;
  }
  unlinkFromParent(v);
  x.parent = newParent;
  x.nextSibling = vertex(newParent).firstChild;
  vertices_[static_cast<std::size_t>(newParent)].firstChild = v;
  x.edgeCost = edgeCost;
  x.apexHeight = apexHeight;
  x.cost = vertex(newParent).cost + edgeCost;
  if (x.heightKnown) {  // the swing foot moved: the midpoint and sagittal yaw changed
    double yaw = 0;
    const auto key = selectionKey(swingOf(v), x.support, yaw);
    x.selectionSlot = idx_->selection.add(key, yaw, v);
  }
  maybeCompact();
}

void FootstepTree::setEdge(VertexId v, double edgeCost, double apexHeight) {
  Vertex& x = vertices_[static_cast<std::size_t>(v)];
  x.edgeCost = edgeCost;
  x.apexHeight = apexHeight;
  x.cost = (x.parent == kNoVertex ? 0.0 : vertex(x.parent).cost) + edgeCost;
}

void FootstepTree::propagateCosts(VertexId v) {
  preorder(v, [&](VertexId u) {
    const double c = vertex(u).cost;
    for (VertexId ch = vertex(u).firstChild; ch != kNoVertex; ch = vertex(ch).nextSibling) {
      Vertex& x = vertices_[static_cast<std::size_t>(ch)];
      x.cost = c + x.edgeCost;
    }
  });
}

std::size_t FootstepTree::removeSubtree(VertexId v) {
  unlinkFromParent(v);
  std::vector<VertexId> doomed;
  preorder(v, [&](VertexId u) { doomed.push_back(u); });
  for (VertexId u : doomed) {
    unindexVertex(u);
    Vertex& x = vertices_[static_cast<std::size_t>(u)];
    x.alive = false;
    x.firstChild = x.nextSibling = kNoVertex;
    x.parent = kNoVertex;
  }
  alive_ -= doomed.size();
  maybeCompact();
  return doomed.size();
}

FootstepTree FootstepTree::extractSubtree(VertexId v) const {
  FootstepTree t(kMu_, kGamma_);
  t.reset(stance(v));
  t.vertices_[0].heightKnown = vertex(v).heightKnown;
  std::vector<std::pair<VertexId, VertexId>> stack{{v, 0}};  // (old, new)
  while (!stack.empty()) {
    const auto [o, n] = stack.back();
    stack.pop_back();
    std::vector<VertexId> kids = children(o);
    std::reverse(kids.begin(), kids.end());  // keep the child order
    for (VertexId c : kids) {
      const Vertex& x = vertex(c);
      const VertexId nc = t.addVertex(n, x.support, x.edgeCost, x.apexHeight, x.heightKnown);
      stack.emplace_back(c, nc);
    }
  }
  return t;
}

void FootstepTree::relocateRoot(const Stance& s) {
  unindexVertex(0);
  rootSwing_ = s.swing;
  vertices_[0].support = s.support;
  indexVertex(0);
  // The children's swing foot is the root's support: their selection keys changed.
  for (VertexId c : children(0)) {
    Vertex& x = vertices_[static_cast<std::size_t>(c)];
    if (x.selectionSlot >= 0) idx_->selection.remove(x.selectionSlot);
    x.selectionSlot = -1;
    if (x.heightKnown) {
      double yaw = 0;
      const auto key = selectionKey(swingOf(c), x.support, yaw);
      x.selectionSlot = idx_->selection.add(key, yaw, c);
    }
  }
}

void FootstepTree::setSupportHeight(VertexId v, double z, bool known) {
  unindexVertex(v);
  Vertex& x = vertices_[static_cast<std::size_t>(v)];
  x.support.position.z() = z;
  x.heightKnown = known;
  indexVertex(v);
}

bool FootstepTree::isAncestorOrSelf(VertexId a, VertexId v) const {
  for (VertexId u = v; u != kNoVertex; u = vertex(u).parent)
    if (u == a) return true;
  return false;
}

int FootstepTree::depth(VertexId v) const {
  int d = 0;
  for (VertexId u = vertex(v).parent; u != kNoVertex; u = vertex(u).parent) ++d;
  return d;
}

std::vector<VertexId> FootstepTree::children(VertexId v) const {
  std::vector<VertexId> out;
  for (VertexId c = vertex(v).firstChild; c != kNoVertex; c = vertex(c).nextSibling)
    out.push_back(c);
  return out;
}

double FootstepTree::mu(VertexId v, const Vec2& p) const {
  return muOfStance(swingOf(v), vertex(v).support, p, kMu_);
}

double FootstepTree::muOfStance(const Footstep& swing, const Footstep& support, const Vec2& p,
                                double kMu) {
  double yaw = 0;
  const auto m = selectionKey(swing, support, yaw);
  const double dx = p.x() - m[0], dy = p.y() - m[1];
  const double d = std::hypot(dx, dy);
  const double psi = d > 0 ? std::abs(angleDiff(std::atan2(dy, dx), yaw)) : 0.0;
  return d + kMu * psi;
}

double FootstepTree::gamma(const Footstep& a, const Footstep& b) const {
  return (a.position - b.position).norm() +
         (kGamma_ != 0 ? kGamma_ * std::abs(angleDiff(a.theta, b.theta)) : 0.0);
}

VertexId FootstepTree::nearest(const Vec2& p) const {
  const std::int32_t slot = idx_->selection.index.nearest(p);
  return slot < 0 ? kNoVertex : idx_->selection.slots.owner[static_cast<std::size_t>(slot)];
}

VertexId FootstepTree::nearestBruteForce(const Vec2& p) const {
  VertexId best = kNoVertex;
  double bestMu = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const Vertex& x = vertices_[i];
    if (!x.alive || !x.heightKnown) continue;
    const double m = mu(static_cast<VertexId>(i), p);
    if (m < bestMu) bestMu = m, best = static_cast<VertexId>(i);
  }
  return best;
}

void FootstepTree::neighbours(const Footstep& f, Foot supportFoot, double r,
                              std::vector<VertexId>& out) const {
  out.clear();
  const auto& index = idx_->of(supportFoot);
  std::vector<std::pair<std::uint32_t, double>> hits;
  const double rr = r * r * (1 + 1e-12) + 1e-18;
  nanoflann::RadiusResultSet<double, std::uint32_t> rs(rr, hits);
  const double q[4] = {f.position.x(), f.position.y(), f.position.z(), f.theta};
  index.tree->findNeighbors(rs, q, nanoflann::SearchParams());
  for (const auto& [slot, d2] : hits) {
    const VertexId v = index.slots.owner[slot];
    if (v != kNoVertex && gamma(f, vertex(v).support) <= r) out.push_back(v);
  }
  std::sort(out.begin(), out.end());
}

std::vector<VertexId> FootstepTree::neighboursBruteForce(const Footstep& f, Foot supportFoot,
                                                         double r) const {
  std::vector<VertexId> out;
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const Vertex& x = vertices_[i];
    if (x.alive && x.support.foot == supportFoot && gamma(f, x.support) <= r)
      out.push_back(static_cast<VertexId>(i));
  }
  return out;
}

std::string FootstepTree::validate(double costTol, int probes) const {
  const auto at = [](std::size_t i) { return "vertex " + std::to_string(i) + ": "; };
  if (vertices_.empty()) return "empty tree";
  const Vertex& r = vertices_[0];
  if (!r.alive || r.parent != kNoVertex) return "root is not alive or has a parent";
  if (r.cost != 0.0) return "root cost is not 0";
  if (rootSwing_.foot == r.support.foot) return "root stance has one foot twice";
  std::size_t alive = 0, childLinks = 0, selection = 0, neigh[2] = {0, 0};
  for (std::size_t i = 0; i < vertices_.size(); ++i) {
    const Vertex& x = vertices_[i];
    if (!x.alive) {
      if (x.selectionSlot >= 0 || x.neighbourSlot >= 0) return at(i) + "dead but indexed";
      continue;
    }
    ++alive;
    const auto v = static_cast<VertexId>(i);
    for (VertexId c = x.firstChild; c != kNoVertex; c = vertex(c).nextSibling) {
      if (c < 0 || static_cast<std::size_t>(c) >= vertices_.size()) return at(i) + "bad child id";
      if (!vertex(c).alive) return at(i) + "has a dead child";
      if (vertex(c).parent != v) return at(i) + "child's parent link differs";
      if (++childLinks > vertices_.size()) return at(i) + "child list loops";
    }
    if (i != 0) {
      if (x.parent == kNoVertex || !vertex(x.parent).alive) return at(i) + "orphan";
      // No cycle: the root is reached within idCount() steps.
      std::size_t steps = 0;
      VertexId u = v;
      while (u != 0 && u != kNoVertex && steps <= vertices_.size()) u = vertex(u).parent, ++steps;
      if (u != 0) return at(i) + "not connected to the root (cycle)";
      const double expect = vertex(x.parent).cost + x.edgeCost;
      if (!(std::abs(x.cost - expect) <= costTol * std::max(1.0, std::abs(expect))))
        return at(i) + "cost " + std::to_string(x.cost) + " != parent cost + edge cost " +
               std::to_string(expect);
      if (!(x.edgeCost >= 0)) return at(i) + "negative edge cost";
      if (x.support.foot == vertex(x.parent).support.foot)
        return at(i) + "identity does not alternate with the parent";
      if (!x.heightKnown && x.firstChild != kNoVertex)
        return at(i) + "a vertex of unknown height has children";
    }
    // Index slots hold this vertex with its current keys.
    if (x.heightKnown) {
      if (x.selectionSlot < 0) return at(i) + "not in the selection index";
      const auto& s = idx_->selection.slots;
      const auto k = static_cast<std::size_t>(x.selectionSlot);
      double yaw = 0;
      const auto key = selectionKey(swingOf(v), x.support, yaw);
      if (s.owner[k] != v || s.p[k] != key || s.yaw[k] != yaw)
        return at(i) + "stale selection slot";
      ++selection;
    } else if (x.selectionSlot >= 0) {
      return at(i) + "unknown height but selectable";
    }
    const auto& ns = idx_->of(x.support.foot).slots;
    if (x.neighbourSlot < 0) return at(i) + "not in the neighbour index";
    const auto k = static_cast<std::size_t>(x.neighbourSlot);
    const Vec3& p = x.support.position;
    if (ns.owner[k] != v || ns.p[k] != std::array<double, 3>{p.x(), p.y(), p.z()} ||
        ns.yaw[k] != x.support.theta)
      return at(i) + "stale neighbour slot";
    ++neigh[x.support.foot == Foot::Left ? 0 : 1];
  }
  if (alive != alive_)
    return "alive count " + std::to_string(alive_) + " != " + std::to_string(alive);
  if (childLinks != alive - 1) return "child links do not match the vertex count";
  if (idx_->selection.live() != selection || idx_->selection.index.size() != selection)
    return "selection index holds stale slots";
  if (std::string e = idx_->selection.index.validate(); !e.empty()) return "selection index: " + e;
  if (idx_->neighbours[0].live() != neigh[0] || idx_->neighbours[1].live() != neigh[1])
    return "neighbour index holds stale slots";
  // Searches agree with exhaustive ones on probe points spread over the tree's extent.
  Vec2 lo = r.support.xy(), hi = lo;
  for (const Vertex& x : vertices_)
    if (x.alive) lo = lo.cwiseMin(x.support.xy()), hi = hi.cwiseMax(x.support.xy());
  std::uint64_t lcg = 0x9E3779B97F4A7C15ull ^ vertices_.size();
  const auto next = [&]() {
    lcg = lcg * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(lcg >> 11) * 0x1.0p-53;
  };
  std::vector<VertexId> nn;
  for (int k = 0; k < probes; ++k) {
    const Vec2 p(lo.x() - 1 + (hi.x() - lo.x() + 2) * next(),
                 lo.y() - 1 + (hi.y() - lo.y() + 2) * next());
    const VertexId a = nearest(p), b = nearestBruteForce(p);
    if ((a == kNoVertex) != (b == kNoVertex)) return "nearest: index and brute force disagree";
    if (a != kNoVertex && std::abs(mu(a, p) - mu(b, p)) > 1e-9)
      return "nearest under mu is not exact";
    const std::size_t pick =
        static_cast<std::size_t>(next() * static_cast<double>(vertices_.size()));
    const Vertex& y = vertices_[std::min(pick, vertices_.size() - 1)];
    if (!y.alive) continue;
    neighbours(y.support, other(y.support.foot), 0.44, nn);
    if (nn != neighboursBruteForce(y.support, other(y.support.foot), 0.44))
      return "neighbour search is not exact";
  }
  return {};
}

TreeMemory FootstepTree::memory() const {
  TreeMemory m;
  m.vertexBytes = vertices_.capacity() * sizeof(Vertex);
  m.indexBytes =
      idx_->selection.bytes() + idx_->neighbours[0].bytes() + idx_->neighbours[1].bytes();
  m.aliveVertices = alive_;
  return m;
}

}  // namespace wos::planning
