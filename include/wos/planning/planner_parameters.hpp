#pragma once
/// @file planner_parameters.hpp
/// Every parameter of the off-line footstep planner (Sec. 3.2) and of the weighted A* baseline
/// (Sec. 5) in one struct, with the paper's values (Sec. 3.2.4) as defaults. Loadable from YAML
/// (docs/planner.md lists the keys) and overridable key by key (`wos plan --set key=value`).

#include <string>
#include <utility>
#include <vector>

#include "wos/planning/primitive_catalogue.hpp"

namespace wos::planning {

/// The optimality criteria of Sec. 3.2.2.
enum class Criterion {
  Steps,      ///< c_1: number of steps, edge cost l_1 = 1 (Eq. 5)
  Height,     ///< c_2: cumulative height variation of the swing foot, l_2 (Eq. 6)
  Clearance,  ///< c_3: cumulative inverse clearance of the landings, l_3 (Eq. 7)
};

/// "steps", "height" or "clearance".
std::string toString(Criterion c);
/// Parses "steps", "height" or "clearance"; throws InputError otherwise.
Criterion parseCriterion(const std::string& s);

/// Weights of the edge cost l = w1 l_1 + w2 l_2 + w3 l_3 (Sec. 3.2.2, "weighted combination").
struct EdgeCostWeights {
  double steps = 1.0;      ///< w1 on l_1 = 1 (Eq. 5) [1/step]
  double height = 0.0;     ///< w2 on l_2 = |z_sup^b - z_swg^a| (Eq. 6) [1/m]
  double clearance = 0.0;  ///< w3 on l_3 = 1 / sigma(f_sup^b) (Eq. 7) [m]
  /// w4 on l_4 = 1 / max(m(f_sup^b), min_margin), m the footprint's margin to the edges of its
  /// level (not in the paper; FeasibilityChecker::footholdMargin) [m]
  double margin = 0.0;
  /// True if the edge cost has a term of the landing alone (l_3 or l_4).
  bool usesLandingTerm() const { return clearance != 0 || margin != 0; }
  /// The weights that select one criterion alone.
  static EdgeCostWeights of(Criterion c);
};

/// R2, kinematic admissibility (Eqs. 1-3): the robot's reach from the swing foot to the next
/// support footstep, in the swing foot's frame.
struct KinematicLimits {
  double dxMinus = 0.08;  ///< Delta_x^- [m]
  double dxPlus = 0.24;   ///< Delta_x^+ [m]
  double dyMinus = 0.07;  ///< Delta_y^- [m]
  double dyPlus = 0.07;   ///< Delta_y^+ [m]
  double dzMinus = 0.16;  ///< Delta_z^- [m]
  double dzPlus = 0.16;   ///< Delta_z^+ [m]
  /// Delta_theta^- [rad]. The paper lists 0.3, which contradicts its own catalogue's 0.4 rad
  /// primitives ("all elements of U ... satisfy (1)-(3)"); 0.4 is the smallest consistent value.
  double dthetaMinus = 0.4;
  double dthetaPlus = 0.4;  ///< Delta_theta^+ [rad] (paper: 0.3, see dthetaMinus)
  double ell = 0.25;        ///< ell: nominal lateral distance between the feet (Eq. 1) [m]
};

/// The swing trajectory engine (Procedure 2): apex heights tried, and the collision sampling.
struct SwingEngineParameters {
  double hMin = 0.02;  ///< h_min: first apex height tried [m]
  double hMax = 0.24;  ///< h_max: last apex height tried [m]
  double dh = 0.02;    ///< Delta h: apex height increment [m]
  /// Largest travel of any point of the sole between two collision samples [cells] (not in the
  /// paper; 1 cell: the check is then conservative, see docs/planner.md).
  double sampleSpacing = 1.0;
};

/// R3 (ii): the body volume B about a stance, and the support body disc about a landing.
struct BodyVolume {
  double zB = 0.3;  ///< z_b: height of B's base above the stance midpoint [m]
  double hB = 1.2;  ///< h_b: height of B (irrelevant in a world of stairs, kept for the record) [m]
  double rB = 0.25;  ///< r_b: radius of B [m]
  /// r_s: radius of the support body disc [m], an extension of R3 (ii) (0: off, the paper's):
  /// every landing footstep also needs every cell within r_s of its centre lower than its own
  /// height + z_s, since in single support the torso stands over the support foot, not over the
  /// stance's midpoint (docs/planner.md, "The support body disc").
  double rS = 0.0;
  /// z_s: height of the support body disc's base above the landing [m]: the lowest point of the
  /// shoulders and arms (the HRP-4-like robot's hands hang 0.6 m above its soles when walking).
  double zS = 0.55;
};

/// Options of the RRT*-like planner (Algorithm 1): selection, neighbours, sampling, candidate
/// generation and rewiring (Sec. 3.2.2-3.2.3; the paper's choices unless noted).
struct RrtOptions {
  double kMu = 1.0;     ///< k_mu of the vertex-to-point metric mu [m/rad]
  double kGamma = 0.0;  ///< k_gamma of the footstep metric gamma (Eq. 4) [m/rad]
  /// r_neigh [m]; not given in the paper. Default: the radius enclosing the whole R2-admissible
  /// region (sqrt(dx+^2 + (ell+dy+)^2 + dz^2) = 0.431 m, rounded up), so every vertex that can be
  /// a parent or a child of a new vertex is considered (no larger value can change the result).
  double rNeigh = 0.44;
  double goalBias = 0.0;  ///< probability of sampling p_rand in G (not in the paper: 0)
  /// Probability that candidate generation takes the primitive of U whose new stance is closest
  /// to p_rand under mu (RRT's "extend towards the sample") instead of a uniformly random one
  /// (the paper: 0).
  double primitiveGreedy = 0.0;
  /// Primitives tried per iteration until one passes R1-R3: in order of mu to p_rand (greedy) or
  /// in random order without repetition (the paper: 1).
  double primitiveAttempts = 1.0;
  /// Probability that p_rand is drawn about the current best plan instead of uniformly once a
  /// plan exists (path-biased sampling as in RRT*-Smart; not in the paper: 0): a vertex of the
  /// branch to v* is picked uniformly and p_rand = its support's (x, y) plus isotropic Gaussian
  /// noise of standard deviation path_bias_sigma.
  double pathBias = 0.0;
  double pathBiasSigma = 0.3;  ///< standard deviation of path_bias's noise per axis [m]
  /// 0 (the paper, footnote 8): a rewire whose relocated swing foot breaks a child's step removes
  /// that child's subtree; 1: such a rewire is not made (the tree keeps every vertex; with
  /// path_bias the rewires cluster on the best branch, whose goal vertices would otherwise go).
  double rewireKeepsSubtrees = 0.0;
  /// 0 (the paper): p_rand uniform over the sampling region; 1: uniform over the cells of it a
  /// foot can possibly reach from the start (ReachableRegion; off-line maps only), so no sample
  /// falls in a closed room or on a wall's far side, where it only pulls the tree against the wall.
  double sampleReachable = 0.0;
};

/// Options of the weighted A* baseline (Sec. 5).
struct AStarOptions {
  double weight = 5.0;  ///< w of the heuristic (Table 4: 5)
  /// State discretisation for duplicate detection [m]; 0: exact (stances merged only when every
  /// coordinate rounds to the same multiple of 1e-6 m), so w = 1 returns the optimum over U.
  double positionBin = 0.02;
  /// State discretisation for duplicate detection [rad]; 0: exact (1e-6 rad), see positionBin.
  double yawBin = 0.05;
  double maxNodes = 2e7;  ///< memory cap: the search stops after generating this many nodes
  /// 0: h = (distance from the support foot to G) / (longest primitive) (Table 4's baseline);
  /// 1: h = the steps of StepLowerBound over U (step_lower_bound.hpp), admissible and consistent.
  /// Either is times the cheapest possible step's cost.
  double heuristic = 0.0;
};

/// Continuous foothold adjustment (issue 15; not in the paper, in the spirit of IHMC's "snap and
/// wiggle"): when a primitive's footstep fails R1 but most of its footprint lies on one level, a
/// small neighbourhood of its pose (x, y, theta), inside the R2 limits, is searched for the pose
/// whose footprint is all on that level with the largest margin to the level's edges, and that
/// pose is the candidate (docs/planner.md, "Foothold adjustment"); on a sensed map with the
/// on-line R1 (FeasibilityChecker::adjustFoothold's second overload).
struct FootholdAdjustment {
  double enabled = 0.0;        ///< 1: adjust footsteps that fail R1 (the paper: 0)
  double maxShift = 0.06;      ///< largest displacement of the footstep per axis [m]
  double maxRotation = 0.1;    ///< largest rotation of the footstep [rad]
  double targetMargin = 0.02;  ///< margin to the level's edges sought beyond R1 [m]
};

/// All planner parameters, in typed groups; SI units. Defaults: the paper's values (Sec. 3.2.4)
/// unless noted. Every scalar has a YAML key (parameterKeys(), docs/planner.md's table).
struct PlannerParameters {
  PrimitiveCatalogue catalogue;   ///< U (Sec. 3.2.4)
  KinematicLimits kinematics;     ///< R2 (Eqs. 1-3): the robot's reach
  SwingEngineParameters swing;    ///< Procedure 2
  BodyVolume body;                ///< R3 (ii)
  RrtOptions rrt;                 ///< Algorithm 1's options
  AStarOptions astar;             ///< the weighted A*'s options
  FootholdAdjustment adjustment;  ///< continuous foothold adjustment (not in the paper)

  // R1 and the map.
  double footprintMargin = 0.0;   ///< enlargement of the sole on every side for R1 and R3 [m]
  double heightTolerance = 1e-4;  ///< two cells are "at the same height" within this [m]

  // Cost.
  EdgeCostWeights weights;     ///< edge cost weights (default: steps)
  double minClearance = 0.01;  ///< sigma is clamped to at least this in l_3 [m]
  double minMargin = 0.01;     ///< the foothold margin is clamped to at least this in l_4 [m]
  double maxMargin = 0.1;      ///< the foothold margin is measured up to this [m]

  // Timing written into the plan (Sec. 3.3 defaults).
  double singleSupportDuration = 0.6;  ///< T_ss [s]
  double doubleSupportDuration = 0.4;  ///< T_ds [s]

  /// Sets the criterion's weights.
  void setCriterion(Criterion c) { weights = EdgeCostWeights::of(c); }
  /// Checks ranges; throws InputError naming `source` and the key.
  void validate(const std::string& source = "parameters") const;
  /// Sets one parameter by its YAML key from text ("k_mu", "0.5"); throws InputError.
  void set(const std::string& key, const std::string& value, const std::string& source = "--set");
  /// Every scalar key with its current value, in a fixed order (for JSON output and docs).
  std::vector<std::pair<std::string, double>> scalars() const;
};

/// One scalar parameter's YAML key, as the key table lists it.
struct ParameterKey {
  const char* group;                   ///< the PlannerParameters group: "rrt", "swing", ...
  const char* name;                    ///< the YAML key (`--set name=value`)
  double& (*ref)(PlannerParameters&);  ///< the member it sets
  double max;                          ///< the largest value accepted (in the key's unit)
  const char* paper;                   ///< the paper's value ("-" if it has none)
  const char* meaning;                 ///< what it is, with its unit
};

/// Every scalar key, grouped as PlannerParameters is, in a fixed order (that of scalars()).
const std::vector<ParameterKey>& parameterKeys();

/// The Markdown table of every key (group, key, default, the paper's value, meaning), generated
/// from parameterKeys() and the defaults; docs/planner.md holds it, and `wos plan
/// --list-parameters` prints it.
std::string parameterTableMarkdown();

/// The parameters of `p` that differ from the defaults (the paper's), as "key=value, ..." in the
/// order of scalars(); the criterion's weights are left out (a benchmark names its criterion), a
/// catalogue other than the paper's is "catalogue=custom". "" for the paper's parameters.
std::string nonDefaultParameters(const PlannerParameters& p);

/// `p` for a robot geometrically similar to HRP-4 at `lengthScale` times its size (docs/robot.md,
/// "Planner and gait for another robot"): every length of the robot's reach, swing and body
/// (the R2 limits dx, dy, dz, ell; h_min, h_max, dh; B's z_b, h_b, r_b and the disc's r_s, z_s;
/// the catalogue's forward and lateral primitives; r_neigh, path_bias_sigma,
/// astar_position_bin, foothold_max_shift) times lengthScale, the step durations t_ss, t_ds times
/// its square root (Froude similarity); angles, the map's tolerances, the footprint margin
/// (positioning error) and every weight unchanged. Throws std::invalid_argument unless lengthScale
/// > 0.
PlannerParameters scaledForRobot(const PlannerParameters& p, double lengthScale);

/// Reads parameters from YAML text: a mapping of the keys of PlannerParameters::scalars() plus
/// `catalogue: {forward: [...], lateral: [...], yaw: [...]}`; an unknown key is an error. Keys
/// absent keep the values of `base`.
PlannerParameters parsePlannerParameters(const std::string& yamlText, const std::string& source,
                                         PlannerParameters base = {});
/// Reads parameters from a YAML file (see parsePlannerParameters).
PlannerParameters loadPlannerParameters(const std::string& path, PlannerParameters base = {});

}  // namespace wos::planning
