#pragma once
/// @file footstep_tree.hpp
/// The tree T of the footstep planner (Sec. 3.2): each vertex v = (f_swg, f_sup) is a stance, each
/// edge a step. Only f_sup is stored per vertex: f_swg of a vertex is always the support foot of
/// its parent (the root stores its own), so relocating a swing foot when a vertex gets a new parent
/// (ChooseParent, ReWire, UpdateTree of Sec. 4.3) is implicit and cannot go stale.
///
/// The tree keeps two spatial indices right under every mutation (append only: a vertex whose
/// key changes gets a new slot and its old slot is deleted, so no indexed coordinate ever changes
/// under an index; dead slots are compacted away periodically):
/// - selection: the midpoint m_xy(v) and sagittal yaw of every vertex with a known support height,
///   in a SelectionIndex (a k-d tree over (x, y, yaw) whose node bound includes the angular term of
///   mu), searched exactly under the vertex-to-point metric mu (Sec. 3.2.3);
/// - neighbours: the support footstep of every vertex, one uniform (x, y) grid of 0.1 m cells per
///   foot, searched exactly under the footstep metric gamma (Eq. 4): the Euclidean distance to a
///   cell is a lower bound of gamma since its angular term is non-negative.
///
/// Designed for the on-line planner (Sec. 4.3): subtree extraction (InitializeTree), root
/// relocation, support height updates (unknown heights: frontier vertices, excluded from the
/// selection index), subtree removal, pre-order traversal.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "wos/core/types.hpp"

namespace wos::planning {

/// Index of a vertex in its tree (stable until the tree is rebuilt by extractSubtree).
using VertexId = std::int32_t;
/// No vertex.
inline constexpr VertexId kNoVertex = -1;

/// One vertex of T: the stance's support foot, the incoming edge and the tree links.
struct Vertex {
  Footstep support;                  ///< f_sup (its foot is the opposite of the identity id(v))
  double cost = 0.0;                 ///< c(v) = c(parent) + l(parent, v)
  double edgeCost = 0.0;             ///< l(parent, v) (0 at the root)
  double apexHeight = 0.0;           ///< apex h of the incoming edge's swing trajectory [m]
  VertexId parent = kNoVertex;       ///< parent vertex (kNoVertex at the root)
  VertexId firstChild = kNoVertex;   ///< first child
  VertexId nextSibling = kNoVertex;  ///< next child of the same parent
  std::int32_t selectionSlot = -1;   ///< slot in the selection index (-1: not indexed)
  std::int32_t neighbourSlot = -1;   ///< slot in the neighbour index of support.foot
  bool alive = true;                 ///< false once removed
  bool heightKnown = true;           ///< false: z of f_sup is unspecified (on-line frontier vertex)
};

/// Memory used by a tree.
struct TreeMemory {
  std::size_t vertexBytes = 0;    ///< vertex storage [B]
  std::size_t indexBytes = 0;     ///< k-d trees and their slots [B]
  std::size_t aliveVertices = 0;  ///< vertices in the tree
  /// Total bytes per vertex in the tree [B].
  double bytesPerVertex() const {
    return aliveVertices ? static_cast<double>(vertexBytes + indexBytes) / aliveVertices : 0.0;
  }
};

/// The tree T with its spatial indices.
class FootstepTree {
 public:
  /// An empty tree; call reset() to root it. kMu, kGamma: the metrics' angular weights [m/rad].
  explicit FootstepTree(double kMu = 1.0, double kGamma = 0.0);
  ~FootstepTree();
  /// Move only.
  FootstepTree(FootstepTree&&) noexcept;
  /// Move only.
  FootstepTree& operator=(FootstepTree&&) noexcept;

  /// Empties the tree and roots it at stance `root` (AddVertex(T, {}, v^ini, {}) of Algorithm 1).
  VertexId reset(const Stance& root);
  /// The root vertex.
  VertexId root() const { return 0; }
  /// AddVertex: a child of `parent` with support footstep `support` (its swing foot is the
  /// parent's support), incoming edge cost `edgeCost` and apex `apexHeight` [m].
  VertexId addVertex(VertexId parent, const Footstep& support, double edgeCost, double apexHeight,
                     bool heightKnown = true);
  /// Makes `v` a child of `newParent` (ReWire's UpdateVertex + UpdateEdge): the swing foot of v
  /// moves to newParent's support foot; c(v) is updated, not its descendants' (see
  /// propagateCosts).
  void reparent(VertexId v, VertexId newParent, double edgeCost, double apexHeight);
  /// UpdateEdge: replaces the incoming edge of v (cost, apex); c(v) is updated.
  void setEdge(VertexId v, double edgeCost, double apexHeight);
  /// Recomputes c() of every strict descendant of v from the stored edge costs.
  void propagateCosts(VertexId v);
  /// RemoveSubtree: removes v and all its descendants; returns how many were removed.
  std::size_t removeSubtree(VertexId v);
  /// ExtractSubtree (Procedure 5): a new, compact tree holding v's subtree with v as root
  /// (v's stance kept, costs re-based to 0 at v). With `oldToNew`, it receives for every id of
  /// this tree the id in the new one (kNoVertex outside the subtree).
  FootstepTree extractSubtree(VertexId v, std::vector<VertexId>* oldToNew = nullptr) const;
  /// UpdateVertex of the root (Procedure 5): the root stance becomes `s` (edges to its children
  /// are not re-checked here).
  void relocateRoot(const Stance& s);
  /// Sets z of v's support foot (on-line UpdateTree); `known` false marks it unspecified.
  void setSupportHeight(VertexId v, double z, bool known);

  /// A vertex.
  const Vertex& vertex(VertexId v) const { return vertices_[static_cast<std::size_t>(v)]; }
  /// c(v), the same value as vertex(v).cost, from a compact array (8 B per vertex): scans over
  /// many neighbours read it without touching the whole Vertex.
  double costOf(VertexId v) const { return costs_[static_cast<std::size_t>(v)]; }
  /// f_swg of v: its parent's support foot (the root's own swing foot at the root).
  const Footstep& swingOf(VertexId v) const {
    const Vertex& x = vertex(v);
    return x.parent == kNoVertex ? rootSwing_ : vertex(x.parent).support;
  }
  /// The stance (f_swg, f_sup) of v.
  Stance stance(VertexId v) const { return {swingOf(v), vertex(v).support}; }
  /// The identity id(v): the foot of f_swg (Sec. 3.2.2).
  Foot identity(VertexId v) const { return other(vertex(v).support.foot); }
  /// True if `a` is v or one of v's ancestors.
  bool isAncestorOrSelf(VertexId a, VertexId v) const;
  /// Depth of v (root: 0).
  int depth(VertexId v) const;
  /// Number of vertices in the tree.
  std::size_t size() const { return alive_; }
  /// Number of vertices whose support height is unspecified (V_fron is empty iff this is 0).
  std::size_t unknownHeightCount() const { return unknown_; }
  /// Number of vertex ids ever handed out (alive or not).
  std::size_t idCount() const { return vertices_.size(); }
  /// The children of v, most recent first.
  std::vector<VertexId> children(VertexId v) const;
  /// Pre-order traversal of v's subtree: f(VertexId) for v and every descendant.
  template <class F>
  void preorder(VertexId v, F&& f) const;

  /// NearestVertex (Sec. 3.2.3): the vertex minimising mu(v, p) among vertices with a known
  /// support height; kNoVertex if there is none. Exact.
  VertexId nearest(const Vec2& p) const;
  /// The same by exhaustive search (for tests and validate()).
  VertexId nearestBruteForce(const Vec2& p) const;
  /// Neighbors (Sec. 3.2.2): vertices whose support foot is `supportFoot` with
  /// gamma(f, f_sup) <= r, sorted by id. Exact.
  void neighbours(const Footstep& f, Foot supportFoot, double r, std::vector<VertexId>& out) const;
  /// The same set as neighbours() in no particular order (saves the sort when the caller orders
  /// a subset itself).
  void neighboursUnsorted(const Footstep& f, Foot supportFoot, double r,
                          std::vector<VertexId>& out) const;
  /// The same by exhaustive search.
  std::vector<VertexId> neighboursBruteForce(const Footstep& f, Foot supportFoot, double r) const;
  /// mu(v, p) = ||m_xy(v) - p|| + k_mu |psi(v, p)| [m].
  double mu(VertexId v, const Vec2& p) const;
  /// mu of the stance (swing, support) to p with angular weight kMu: the same formula as mu(v, p)
  /// for a stance that is not (yet) a vertex [m].
  static double muOfStance(const Footstep& swing, const Footstep& support, const Vec2& p,
                           double kMu);
  /// gamma(f, f') = ||p_f - p_f'|| + k_gamma |theta_f - theta_f'| (Eq. 4) [m].
  double gamma(const Footstep& a, const Footstep& b) const;

  /// Checks every invariant: links, no cycles, costs equal sums of edge costs (within `costTol`),
  /// identities alternate, every index slot matches its vertex and the k-d searches agree with
  /// exhaustive ones on probe points. Returns "" if sound, else the first problem found.
  std::string validate(double costTol = 1e-9, int probes = 4) const;
  /// Memory used.
  TreeMemory memory() const;

 private:
  struct Indices;
  void indexVertex(VertexId v);
  void unindexVertex(VertexId v);
  void unlinkFromParent(VertexId v);
  void maybeCompact();

  double kMu_, kGamma_;
  Footstep rootSwing_;
  std::vector<Vertex> vertices_;
  std::vector<double> costs_;  // costs_[v] == vertices_[v].cost, kept in step by every writer
  std::size_t alive_ = 0;
  std::size_t unknown_ = 0;  // alive vertices with heightKnown == false
  std::unique_ptr<Indices> idx_;
};

template <class F>
void FootstepTree::preorder(VertexId v, F&& f) const {
  std::vector<VertexId> stack{v};
  while (!stack.empty()) {
    const VertexId u = stack.back();
    stack.pop_back();
    f(u);
    for (VertexId c = vertex(u).firstChild; c != kNoVertex; c = vertex(c).nextSibling)
      stack.push_back(c);
  }
}

}  // namespace wos::planning
