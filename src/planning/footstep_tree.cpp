#include "wos/planning/footstep_tree.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wos/core/angles.hpp"
#include "wos/planning/selection_index.hpp"

namespace wos::planning {
namespace {

// Immutable indexed points ("slots"): D coordinates searched by the index, one extra angle used
// by the metric only, and the owning vertex (kNoVertex once the slot is dead).
template <int D>
struct SlotSet {
  std::vector<std::array<double, D>> p;
  std::vector<double> yaw;
  std::vector<VertexId> owner;
  double k = 0.0;  // angular weight of the metric [m/rad]
  std::size_t dead = 0;
};

constexpr std::size_t kMaxPoints = std::size_t{1} << 26;

// The neighbour index of one support foot: the slots (x, y, z; theta) in a uniform grid over
// (x, y) of kCell cells, each cell holding copies of its slots' coordinates (so a query reads
// contiguous memory). The grid grows (by whole blocks of cells) to cover every point inserted.
// A query visits the cells whose rectangle is within r of the query in (x, y) and tests the
// squared Euclidean distance in (x, y, z): gamma >= the Euclidean distance (its angular term is
// non-negative), so nothing with gamma <= r is skipped; gamma itself is tested by the caller.
struct NeighbourIndex {
  static constexpr double kCell = 0.1;       // cell side [m]
  static constexpr std::int64_t kGrow = 16;  // cells added beyond a point outside the grid
  struct Entry {
    double x, y, z;
    std::int32_t slot;
  };
  SlotSet<3> slots;
  std::vector<std::vector<Entry>> cells;  // row-major, nx_ x ny_
  std::int64_t ix0 = 0, iy0 = 0, nx = 0, ny = 0;

  explicit NeighbourIndex(double k) { slots.k = k; }
  static std::int64_t cellOf(double v) { return static_cast<std::int64_t>(std::floor(v / kCell)); }
  void cover(std::int64_t ix, std::int64_t iy) {
    if (nx > 0 && ix >= ix0 && ix < ix0 + nx && iy >= iy0 && iy < iy0 + ny) return;
    const std::int64_t ax = nx > 0 ? std::min(ix0, ix - kGrow) : ix - kGrow;
    const std::int64_t ay = ny > 0 ? std::min(iy0, iy - kGrow) : iy - kGrow;
    const std::int64_t bx = nx > 0 ? std::max(ix0 + nx, ix + kGrow + 1) : ix + kGrow + 1;
    const std::int64_t by = ny > 0 ? std::max(iy0 + ny, iy + kGrow + 1) : iy + kGrow + 1;
    std::vector<std::vector<Entry>> grown(static_cast<std::size_t>((bx - ax) * (by - ay)));
    for (std::int64_t j = 0; j < ny; ++j)
      for (std::int64_t i = 0; i < nx; ++i)
        grown[static_cast<std::size_t>((iy0 + j - ay) * (bx - ax) + (ix0 + i - ax))] =
            std::move(cells[static_cast<std::size_t>(j * nx + i)]);
    cells = std::move(grown);
    ix0 = ax, iy0 = ay, nx = bx - ax, ny = by - ay;
  }
  std::int32_t add(const std::array<double, 3>& p, double yaw, VertexId owner) {
    const auto i = static_cast<std::int32_t>(slots.p.size());
    if (slots.p.size() >= kMaxPoints) throw std::length_error("FootstepTree: too many slots");
    slots.p.push_back(p);
    slots.yaw.push_back(yaw);
    slots.owner.push_back(owner);
    const std::int64_t cx = cellOf(p[0]), cy = cellOf(p[1]);
    cover(cx, cy);
    cells[static_cast<std::size_t>((cy - iy0) * nx + (cx - ix0))].push_back({p[0], p[1], p[2], i});
    return i;
  }
  void remove(std::int32_t slot) {  // lazy: the entry stays until the index is rebuilt
    slots.owner[static_cast<std::size_t>(slot)] = kNoVertex;
    ++slots.dead;
  }
  // f(VertexId, squared distance) for every live slot within Euclidean distance r (with slack)
  // of q.
  template <class F>
  void forEachWithin(const Vec3& q, double r, F&& f) const {
    if (nx == 0) return;
    const double rr = r * r * (1 + 1e-12) + 1e-18;
    const std::int64_t i0 = std::max(ix0, cellOf(q.x() - r) - 1);
    const std::int64_t i1 = std::min(ix0 + nx - 1, cellOf(q.x() + r) + 1);
    const std::int64_t j0 = std::max(iy0, cellOf(q.y() - r) - 1);
    const std::int64_t j1 = std::min(iy0 + ny - 1, cellOf(q.y() + r) + 1);
    for (std::int64_t j = j0; j <= j1; ++j) {
      const double y0 = static_cast<double>(j) * kCell;
      const double ey = std::max({y0 - q.y(), 0.0, q.y() - (y0 + kCell)});
      if (ey * ey > rr * (1 + 1e-9)) continue;
      for (std::int64_t i = i0; i <= i1; ++i) {
        const double x0 = static_cast<double>(i) * kCell;
        const double ex = std::max({x0 - q.x(), 0.0, q.x() - (x0 + kCell)});
        if (ex * ex + ey * ey > rr * (1 + 1e-9)) continue;
        for (const Entry& e : cells[static_cast<std::size_t>((j - iy0) * nx + (i - ix0))]) {
          const double dx = e.x - q.x(), dy = e.y - q.y(), dz = e.z - q.z();
          if (dx * dx + dy * dy + dz * dz > rr) continue;
          const VertexId v = slots.owner[static_cast<std::size_t>(e.slot)];
          if (v != kNoVertex) f(v, dx * dx + dy * dy + dz * dz);
        }
      }
    }
  }
  std::size_t live() const { return slots.p.size() - slots.dead; }
  std::size_t bytes() const {
    std::size_t b =
        slots.p.capacity() * sizeof(std::array<double, 3>) + slots.yaw.capacity() * sizeof(double) +
        slots.owner.capacity() * sizeof(VertexId) + cells.capacity() * sizeof(std::vector<Entry>);
    for (const auto& c : cells) b += c.capacity() * sizeof(Entry);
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
  std::array<NeighbourIndex, 2> neighbours;  // [Left], [Right] support foot
  Indices(double kMu, double kGamma)
      : selection(kMu), neighbours{NeighbourIndex(kGamma), NeighbourIndex(kGamma)} {}
  NeighbourIndex& of(Foot f) { return neighbours[f == Foot::Left ? 0 : 1]; }
  const NeighbourIndex& of(Foot f) const { return neighbours[f == Foot::Left ? 0 : 1]; }
};

FootstepTree::FootstepTree(double kMu, double kGamma)
    : kMu_(kMu), kGamma_(kGamma), idx_(std::make_unique<Indices>(kMu, kGamma)) {}
FootstepTree::~FootstepTree() = default;
FootstepTree::FootstepTree(FootstepTree&&) noexcept = default;
FootstepTree& FootstepTree::operator=(FootstepTree&&) noexcept = default;

VertexId FootstepTree::reset(const Stance& root) {
  vertices_.clear();
  costs_.clear();
  idx_ = std::make_unique<Indices>(kMu_, kGamma_);
  rootSwing_ = root.swing;
  Vertex v;
  v.support = root.support;
  vertices_.push_back(v);
  costs_.push_back(v.cost);
  alive_ = 1;
  unknown_ = 0;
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
  costs_.push_back(v.cost);
  vertices_[static_cast<std::size_t>(parent)].firstChild = id;
  ++alive_;
  if (!heightKnown) ++unknown_;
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
  costs_[static_cast<std::size_t>(v)] = x.cost;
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
  costs_[static_cast<std::size_t>(v)] = x.cost;
}

void FootstepTree::propagateCosts(VertexId v) {
  preorder(v, [&](VertexId u) {
    const double c = vertex(u).cost;
    for (VertexId ch = vertex(u).firstChild; ch != kNoVertex; ch = vertex(ch).nextSibling) {
      Vertex& x = vertices_[static_cast<std::size_t>(ch)];
      x.cost = c + x.edgeCost;
      costs_[static_cast<std::size_t>(ch)] = x.cost;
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
    if (!x.heightKnown) --unknown_;
    x.alive = false;
    x.firstChild = x.nextSibling = kNoVertex;
    x.parent = kNoVertex;
  }
  alive_ -= doomed.size();
  maybeCompact();
  return doomed.size();
}

FootstepTree FootstepTree::extractSubtree(VertexId v, std::vector<VertexId>* oldToNew) const {
  FootstepTree t(kMu_, kGamma_);
  t.reset(stance(v));
  if (!vertex(v).heightKnown) {
    t.unindexVertex(0);
    t.vertices_[0].heightKnown = false;
    t.indexVertex(0);
    t.unknown_ = 1;
  }
  if (oldToNew) {
    oldToNew->assign(vertices_.size(), kNoVertex);
    (*oldToNew)[static_cast<std::size_t>(v)] = 0;
  }
  std::vector<std::pair<VertexId, VertexId>> stack{{v, 0}};  // (old, new)
  while (!stack.empty()) {
    const auto [o, n] = stack.back();
    stack.pop_back();
    std::vector<VertexId> kids = children(o);
    std::reverse(kids.begin(), kids.end());  // keep the child order
    for (VertexId c : kids) {
      const Vertex& x = vertex(c);
      const VertexId nc = t.addVertex(n, x.support, x.edgeCost, x.apexHeight, x.heightKnown);
      if (oldToNew) (*oldToNew)[static_cast<std::size_t>(c)] = nc;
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
  if (x.heightKnown != known) known ? --unknown_ : ++unknown_;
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
  neighboursUnsorted(f, supportFoot, r, out);
  std::sort(out.begin(), out.end());
}

void FootstepTree::neighboursUnsorted(const Footstep& f, Foot supportFoot, double r,
                                      std::vector<VertexId>& out) const {
  out.clear();
  // With k_gamma = 0, gamma is the distance: well inside the radius (relative margin 1e-9, far
  // beyond rounding) it needs no exact evaluation; near the boundary gamma decides as always.
  const double inside = kGamma_ == 0 ? r * r * (1 - 1e-9) : -1.0;
  idx_->of(supportFoot).forEachWithin(f.position, r, [&](VertexId v, double d2) {
    if (d2 < inside || gamma(f, vertex(v).support) <= r) out.push_back(v);
  });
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
      if (costs_[i] != x.cost) return at(i) + "compact cost copy differs from the vertex's cost";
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
  std::size_t unknown = 0;
  for (const Vertex& x : vertices_) unknown += x.alive && !x.heightKnown;
  if (unknown != unknown_)
    return "unknown-height count " + std::to_string(unknown_) + " != " + std::to_string(unknown);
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
  m.vertexBytes = vertices_.capacity() * sizeof(Vertex) + costs_.capacity() * sizeof(double);
  m.indexBytes =
      idx_->selection.bytes() + idx_->neighbours[0].bytes() + idx_->neighbours[1].bytes();
  m.aliveVertices = alive_;
  return m;
}

}  // namespace wos::planning
