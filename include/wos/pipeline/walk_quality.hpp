#pragma once
/// @file walk_quality.hpp
/// The strict definition of a good walk: what a skeptical reviewer of a humanoid walking result
/// measures on the physics, and the thresholds a walk must meet to count as a success. The monitor
/// is fed one WalkQualitySample per physics step (measured contact forces, sole poses, the torques
/// the motors actually applied and the joint speeds) and keeps, allocation-free:
///
/// - flights: intervals longer than `flightMinDuration` during which both feet carry less than
///   `flightForceFraction` of the weight while the plan has a foot in support;
/// - stance slip: for each stance of a foot (a maximal interval in which the plan has it in
///   support and its support contacts carry at least `loadedFraction` of the weight), the
///   horizontal path length of its sole centre; the median and the maximum over the stances;
/// - the peak vertical ground reaction on one foot, over the weight;
/// - the friction ratio at the support contacts (|F_t| / F_n of both feet's support contacts, at
///   the instants these carry at least half the weight): p50, p99 and max, from a fine histogram;
/// - riser and edge contacts (a foot pushed by a face that is not a tread): peak force and the
///   time with a force above `riserForceLimit`;
/// - the joint torque actually applied (servo and damping together) against each motor's limit:
///   the largest ratio and the time with a joint at its limit;
/// - the joint speed against each joint's limit: the largest ratio and the time above it.
///
/// `passed()` is true when every one of these is within WalkQualityThresholds.

#include <array>
#include <string>
#include <vector>

#include "wos/core/types.hpp"

namespace wos::pipeline {

/// The thresholds of a good walk (issue 13's targets) and the definitions' parameters.
struct WalkQualityThresholds {
  double flightForceFraction = 0.05;   ///< a foot "carries nothing" below this share of m g [-]
  double flightMinDuration = 0.02;     ///< a flight lasts longer than this [s]
  int maxFlights = 0;                  ///< flights allowed [-]
  double loadedFraction = 0.2;         ///< a supporting foot is loaded above this share of m g [-]
  double maxMedianSlip = 0.002;        ///< median stance slip path must stay below this [m]
  double maxSlip = 0.005;              ///< every stance's slip path must stay below this [m]
  double maxPeakNormalForce = 1.8;     ///< peak vertical force on a foot, over m g [-]
  double maxFrictionP99 = 0.25;        ///< 99th percentile of the support friction ratio [-]
  double riserForceLimit = 20.0;       ///< a riser or edge contact above this force counts [N]
  double maxRiserTime = 0.0;           ///< time allowed with such a contact [s]
  double maxTorqueRatio = 1.0 + 1e-6;  ///< |applied torque| / limit must not exceed this [-]
  double maxSpeedRatio = 1.0;          ///< |joint speed| / limit must not exceed this [-]
};

/// What the monitor reads at one physics step. Pointers refer to arrays of `joints` elements owned
/// by the caller (valid during add()).
struct WalkQualitySample {
  double dt = 0.0;                                 ///< physics step [s]
  std::array<bool, 2> plannedSupport{true, true};  ///< the plan has left (0) / right (1) in support
  std::array<double, 2> footForceZ{0.0, 0.0};      ///< vertical ground reaction on each foot [N]
  /// Normal force of each foot's support contacts (faces near horizontal) [N].
  std::array<double, 2> supportNormal{0.0, 0.0};
  std::array<Vec3, 2> solePosition{Vec3::Zero(), Vec3::Zero()};  ///< measured sole centres [m]
  /// Support friction ratio |sum F_t| / sum F_n of both feet's support contacts; negative when
  /// those contacts carry less than half the weight (no support to speak of) [-].
  double frictionRatio = -1.0;
  double riserForce = 0.0;                ///< force of the feet's non-support contacts [N]
  int joints = 0;                         ///< number of actuated joints
  const double* appliedTorque = nullptr;  ///< torque the motors applied (servo + damping) [N m]
  const double* torqueLimit = nullptr;    ///< motor torque limits [N m]
  const double* jointSpeed = nullptr;     ///< joint speeds [rad/s]
  const double* speedLimit = nullptr;     ///< joint speed limits [rad/s] (inf: none)
};

/// The figures of a walk under the strict definition.
struct WalkQuality {
  int flights = 0;                    ///< flights (see the file comment)
  double longestFlight = 0.0;         ///< the longest interval with both feet unloaded [s]
  int stances = 0;                    ///< loaded stances measured
  double medianSlip = 0.0;            ///< median over the stances of the slip path [m]
  double maxSlip = 0.0;               ///< largest stance slip path [m]
  double peakNormalForce = 0.0;       ///< peak vertical force on one foot over m g [-]
  double peakNormalForceTime = 0.0;   ///< when it happened: the sum of the samples' dt up to it [s]
  double frictionP50 = 0.0;           ///< median support friction ratio [-]
  double frictionP99 = 0.0;           ///< 99th percentile [-]
  double frictionMax = 0.0;           ///< maximum [-]
  double maxRiserForce = 0.0;         ///< peak riser or edge contact force [N]
  double riserTime = 0.0;             ///< time with such a contact above riserForceLimit [s]
  double maxTorqueRatio = 0.0;        ///< largest |applied torque| / limit [-]
  std::string maxTorqueJoint;         ///< the joint where it occurred
  double saturationTime = 0.0;        ///< time with at least one joint at its torque limit [s]
  double maxSpeedRatio = 0.0;         ///< largest |joint speed| / limit [-]
  std::string maxSpeedJoint;          ///< the joint where it occurred
  double overSpeedTime = 0.0;         ///< time with at least one joint above its speed limit [s]
  bool passed = false;                ///< every figure within the thresholds
  std::vector<std::string> failures;  ///< which thresholds were not met, in words
};

/// Accumulates WalkQuality over a run. Allocation-free in add() once constructed.
class WalkQualityMonitor {
 public:
  /// `weight` m g [N]; `jointNames` name the actuated joints (for the report); `maxStances`
  /// bounds the stances recorded (later ones are merged into the last).
  WalkQualityMonitor(double weight, std::vector<std::string> jointNames,
                     const WalkQualityThresholds& thresholds = {}, int maxStances = 4096);

  /// Adds one physics step.
  void add(const WalkQualitySample& s);
  /// The figures so far (allocates: call after the run).
  WalkQuality result() const;
  /// The thresholds.
  const WalkQualityThresholds& thresholds() const { return thresholds_; }
  /// The largest |applied torque| / limit of the last sample added [-].
  double lastTorqueRatio() const { return lastTorqueRatio_; }
  /// The largest |joint speed| / speed limit of the last sample added [-].
  double lastSpeedRatio() const { return lastSpeedRatio_; }

  /// Bins of the friction histogram over [0, kFrictionRange).
  static constexpr int kFrictionBins = 4000;
  /// Upper end of the histogram; larger ratios fall into the last bin [-].
  static constexpr double kFrictionRange = 2.0;

 private:
  void closeStance(std::size_t foot);

  double weight_;
  std::vector<std::string> jointNames_;
  WalkQualityThresholds thresholds_;
  // Flights.
  double unloadedTime_ = 0.0;
  bool inFlight_ = false;
  int flights_ = 0;
  double longestFlight_ = 0.0;
  // Stances: per foot, whether one is open, its path so far and the last sole position.
  std::array<bool, 2> stanceOpen_{false, false};
  std::array<double, 2> stancePath_{0.0, 0.0};
  std::array<Vec3, 2> lastSole_{Vec3::Zero(), Vec3::Zero()};
  std::vector<double> stanceSlips_;  // reserved at construction
  std::size_t maxStances_;
  double peakForce_ = 0.0;
  double peakForceTime_ = 0.0;
  double elapsed_ = 0.0;  // time of the current sample since the first [s]
  // Friction.
  std::vector<long> frictionHistogram_;
  long frictionSamples_ = 0;
  double frictionMax_ = 0.0;
  // Risers.
  double maxRiser_ = 0.0, riserTime_ = 0.0;
  // Actuators.
  double maxTorqueRatio_ = 0.0, saturationTime_ = 0.0;
  int maxTorqueJoint_ = -1;
  double maxSpeedRatio_ = 0.0, overSpeedTime_ = 0.0;
  int maxSpeedJoint_ = -1;
  double lastTorqueRatio_ = 0.0, lastSpeedRatio_ = 0.0;  // of the last sample
};

}  // namespace wos::pipeline
