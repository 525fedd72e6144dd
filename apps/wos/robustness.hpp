#pragma once
/// @file robustness.hpp
/// The parts of `wos bench robustness` that need no simulation: its sweeps and their points, the
/// runs of a (sharded) campaign, the bisection on a push's impulse, and the Markdown tables and
/// the impulse plot rebuilt from the JSON records of any number of shards.

#include <cstddef>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "bench_common.hpp"
#include "wos/core/types.hpp"
#include "wos/pipeline/walk_loop.hpp"

namespace wos::cli {

/// The sweeps, in the order a campaign runs them: friction, contact, model-error, sensing,
/// variants, push.
const std::vector<std::string>& robustnessSweeps();

/// "a,b,..." (or "all") -> those sweeps in robustnessSweeps() order, each once; throws InputError
/// naming --sweep and the value for an unknown name or an empty list.
std::vector<std::string> parseSweeps(const std::string& text);

/// One point of a walk sweep (every sweep but push): a change of the default loop options.
struct SweepPoint {
  std::string label;                                      ///< e.g. "mu=0.6"
  nlohmann::json parameters;                              ///< the swept values, for the record
  std::function<void(pipeline::WalkLoopOptions&)> apply;  ///< sets them on the loop's options
};

/// The points of walk sweep `sweep` (not push); throws std::invalid_argument for another name.
std::vector<SweepPoint> sweepPoints(const std::string& sweep);

/// One push of the push sweep: a horizontal direction in the frame of the pushed step's support
/// sole (x forward, y to the left) and a phase of the single support at which the push begins.
struct PushCase {
  std::string direction;     ///< "+x" (forward), "-x" (backward), "+y" (left), "-y" (right)
  Vec2 unit = Vec2::Zero();  ///< that direction as a unit vector in the support sole's frame
  double phase = 0.5;        ///< the push begins this share into the single support [-]
};

/// The 12 push cases: the 4 directions at each of the phases 0.25, 0.5 and 0.75.
const std::vector<PushCase>& pushCases();

/// Number of points (sweep points or push cases) of `sweep`.
std::size_t pointCount(const std::string& sweep);

/// One run of a campaign: a sweep point on a plan (a whole bisection for the push sweep).
struct RobustnessRun {
  std::size_t index = 0;  ///< position in the whole campaign, before sharding
  std::string sweep;      ///< the sweep
  std::size_t point = 0;  ///< index into sweepPoints(sweep) or pushCases()
  std::size_t plan = 0;   ///< index into the sweep's list of plans
};

/// The runs of `sweeps`, sweep by sweep, plan by plan (planCounts[s] plans for sweeps[s]), point
/// by point, numbered in that order; only those `shard` holds are returned.
std::vector<RobustnessRun> campaignRuns(const std::vector<std::string>& sweeps,
                                        const std::vector<std::size_t>& planCounts,
                                        const Shard& shard);

/// The step of `plan` (index into plan.steps) a push sweep pushes: on a plan whose footsteps
/// all lie at one height, step `nth` (1-based; the last if the plan is shorter); otherwise the
/// first step from the nth on that lands more than 1 cm higher or lower than it lifts off (the
/// last step if none). Throws std::invalid_argument for a plan without steps.
std::size_t pushStep(const FootstepPlan& plan, std::size_t nth);

/// The outcome of a bisection on a push's impulse.
struct ImpulseBisection {
  double survived = 0.0;       ///< the largest impulse found survived [N s]
  double firstFall = -1.0;     ///< the least impulse tried above it that fell [N s] (< 0: none)
  bool censored = false;       ///< the largest impulse of the range was survived
  bool fallsUnpushed = false;  ///< even the unpushed walk falls
  std::vector<std::pair<double, bool>> trials;  ///< (impulse [N s], survived), in order
};

/// How far [m] the point `dcm` (world x, y) lies behind the farthest point of a sole rectangle
/// in the horizontal direction `unit` (world, unit length): max over the rectangle's corners of
/// unit . corner, minus unit . dcm (negative when the point is beyond it). The rectangle is
/// centred at `soleCentre`, turned by `yaw` [rad], with half sizes `halfLength` along its x and
/// `halfWidth` along its y [m].
double supportMargin(const Vec2& dcm, const Vec2& soleCentre, double yaw, double halfLength,
                     double halfWidth, const Vec2& unit);

/// The largest impulse [N s] of a push of constant force lasting `duration` [s] that a linear
/// inverted pendulum of `mass` [kg] and natural frequency `omega` [1/s] can take while its ZMP
/// stays within a support `margin` [m] beyond its divergent component of motion (DCM) along
/// the push: the DCM obeys xi' = omega (xi - z) + F / (m omega), so with the ZMP z held at that
/// farthest point the DCM ends the push on it when
/// F T = m omega^2 margin T e^(omega T) / (e^(omega T) - 1) (m omega margin for a short push).
/// No step that widens the support in that direction, no angular momentum about the CoM and a
/// constant CoM height are assumed: a bound for the ankle strategy alone. 0 for margin <= 0.
/// Throws std::invalid_argument unless mass, omega and duration are finite and > 0 and margin
/// is finite.
double lipmPushBound(double margin, double mass, double omega, double duration);

/// The largest impulse in [0, maxImpulse] on the grid k * resolution that `survives`, by
/// bisection: maxImpulse first (survived: censored, done), then midpoints of [survived, fell]
/// until they are one grid step apart; 0 is tried only if nothing above it was survived. A
/// non-monotone `survives` gives one such boundary, not necessarily the least. Throws
/// std::invalid_argument unless 0 < resolution <= maxImpulse (both finite).
ImpulseBisection bisectImpulse(double maxImpulse, double resolution,
                               const std::function<bool(double)>& survives);

/// The Markdown of a campaign's records (any order, from any shards: sorted by "run_index";
/// records of another kind are ignored): per walk sweep a summary table by point and a table of
/// every walk; for the push sweep the survived impulse by plan, direction and phase, then every
/// bisection. Throws nlohmann::json::exception for a record missing a field.
std::string robustnessTables(std::vector<nlohmann::json> records);

/// Writes the plot of the push records' survived impulses (one panel per plan, one line per
/// direction over the phase, issue 13's 15 N s target) to `path` (PNG or SVG); returns false and
/// writes nothing if there is no push record.
bool drawImpulsePlot(const std::vector<nlohmann::json>& records, const std::string& path);

}  // namespace wos::cli
