#include "wos/pipeline/walk_quality.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace wos::pipeline {

namespace {

// A torque within this relative distance of its limit counts as saturated [-].
constexpr double kSaturationTolerance = 1e-6;

// The q-quantile of a histogram of `bins` bins of width `width` holding `n` samples: the upper
// edge of the bin where the cumulative count reaches q n.
double histogramQuantile(const std::vector<long>& h, long n, double q, double width) {
  if (n <= 0) return 0.0;
  const double target = q * static_cast<double>(n);
  long cumulative = 0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    cumulative += h[i];
    if (static_cast<double>(cumulative) >= target) return static_cast<double>(i + 1) * width;
  }
  return static_cast<double>(h.size()) * width;
}

}  // namespace

WalkQualityMonitor::WalkQualityMonitor(double weight, std::vector<std::string> jointNames,
                                       const WalkQualityThresholds& thresholds, int maxStances)
    : weight_(weight),
      jointNames_(std::move(jointNames)),
      thresholds_(thresholds),
      maxStances_(static_cast<std::size_t>(std::max(1, maxStances))),
      frictionHistogram_(kFrictionBins, 0) {
  if (!(weight > 0.0)) throw std::invalid_argument("WalkQualityMonitor: the weight must be > 0");
  stanceSlips_.reserve(maxStances_);
}

void WalkQualityMonitor::closeStance(std::size_t foot) {
  if (!stanceOpen_[foot]) return;
  stanceOpen_[foot] = false;
  if (stanceSlips_.size() < maxStances_) {
    stanceSlips_.push_back(stancePath_[foot]);
  } else {
    stanceSlips_.back() = std::max(stanceSlips_.back(), stancePath_[foot]);
  }
  stancePath_[foot] = 0.0;
}

void WalkQualityMonitor::add(const WalkQualitySample& s) {
  const double dt = s.dt;
  elapsed_ += dt;  // the sample is the state at the end of its physics step
  // Flights: both feet nearly unloaded while the plan has a foot in support.
  const bool anySupport = s.plannedSupport[0] || s.plannedSupport[1];
  const double unloaded = thresholds_.flightForceFraction * weight_;
  const bool airborne = anySupport && s.footForceZ[0] < unloaded && s.footForceZ[1] < unloaded;
  if (airborne) {
    unloadedTime_ += dt;
    longestFlight_ = std::max(longestFlight_, unloadedTime_);
    if (!inFlight_ && unloadedTime_ > thresholds_.flightMinDuration + 1e-12) {
      inFlight_ = true;
      ++flights_;
    }
  } else {
    unloadedTime_ = 0.0;
    inFlight_ = false;
  }
  // Stance slip: the sole centre's horizontal path while the foot supports and is loaded.
  const double loaded = thresholds_.loadedFraction * weight_;
  for (std::size_t i = 0; i < 2; ++i) {
    if (s.footForceZ[i] > peakForce_) {
      peakForce_ = s.footForceZ[i];
      peakForceTime_ = elapsed_;
    }
    const bool stance = s.plannedSupport[i] && s.supportNormal[i] >= loaded;
    if (stance) {
      if (stanceOpen_[i]) {
        stancePath_[i] += (s.solePosition[i] - lastSole_[i]).head<2>().norm();
      } else {
        stanceOpen_[i] = true;
        stancePath_[i] = 0.0;
      }
      lastSole_[i] = s.solePosition[i];
    } else {
      closeStance(i);
    }
  }
  // Friction at the support contacts.
  if (s.frictionRatio >= 0.0 && std::isfinite(s.frictionRatio)) {
    const double width = kFrictionRange / kFrictionBins;
    const auto bin = std::min<long>(kFrictionBins - 1, static_cast<long>(s.frictionRatio / width));
    ++frictionHistogram_[static_cast<std::size_t>(bin)];
    ++frictionSamples_;
    frictionMax_ = std::max(frictionMax_, s.frictionRatio);
  }
  // Risers and edges.
  maxRiser_ = std::max(maxRiser_, s.riserForce);
  if (s.riserForce > thresholds_.riserForceLimit) riserTime_ += dt;
  // Actuators.
  bool saturated = false, overSpeed = false;
  lastTorqueRatio_ = 0.0;
  lastSpeedRatio_ = 0.0;
  for (int j = 0; j < s.joints; ++j) {
    if (s.appliedTorque != nullptr && s.torqueLimit != nullptr && s.torqueLimit[j] > 0.0) {
      const double r = std::abs(s.appliedTorque[j]) / s.torqueLimit[j];
      lastTorqueRatio_ = std::max(lastTorqueRatio_, r);
      if (r > maxTorqueRatio_) {
        maxTorqueRatio_ = r;
        maxTorqueJoint_ = j;
      }
      if (r >= 1.0 - kSaturationTolerance) saturated = true;
    }
    if (s.jointSpeed != nullptr && s.speedLimit != nullptr && s.speedLimit[j] > 0.0 &&
        std::isfinite(s.speedLimit[j])) {
      const double r = std::abs(s.jointSpeed[j]) / s.speedLimit[j];
      lastSpeedRatio_ = std::max(lastSpeedRatio_, r);
      if (r > maxSpeedRatio_) {
        maxSpeedRatio_ = r;
        maxSpeedJoint_ = j;
      }
      if (r > 1.0) overSpeed = true;
    }
  }
  if (saturated) saturationTime_ += dt;
  if (overSpeed) overSpeedTime_ += dt;
}

WalkQuality WalkQualityMonitor::result() const {
  WalkQuality q;
  const WalkQualityThresholds& t = thresholds_;
  q.flights = flights_;
  q.longestFlight = longestFlight_;
  std::vector<double> slips = stanceSlips_;
  for (std::size_t i = 0; i < 2; ++i) {
    if (stanceOpen_[i]) slips.push_back(stancePath_[i]);
  }
  q.stances = static_cast<int>(slips.size());
  if (!slips.empty()) {
    std::sort(slips.begin(), slips.end());
    const std::size_t n = slips.size();
    q.medianSlip = n % 2 == 1 ? slips[n / 2] : 0.5 * (slips[n / 2 - 1] + slips[n / 2]);
    q.maxSlip = slips.back();
  }
  q.peakNormalForce = peakForce_ / weight_;
  q.peakNormalForceTime = peakForceTime_;
  const double width = kFrictionRange / kFrictionBins;
  q.frictionP50 = histogramQuantile(frictionHistogram_, frictionSamples_, 0.5, width);
  q.frictionP99 = histogramQuantile(frictionHistogram_, frictionSamples_, 0.99, width);
  q.frictionMax = frictionMax_;
  q.maxRiserForce = maxRiser_;
  q.riserTime = riserTime_;
  q.maxTorqueRatio = maxTorqueRatio_;
  q.saturationTime = saturationTime_;
  q.maxSpeedRatio = maxSpeedRatio_;
  q.overSpeedTime = overSpeedTime_;
  const auto name = [this](int j) {
    return j >= 0 && static_cast<std::size_t>(j) < jointNames_.size()
               ? jointNames_[static_cast<std::size_t>(j)]
               : std::string();
  };
  q.maxTorqueJoint = name(maxTorqueJoint_);
  q.maxSpeedJoint = name(maxSpeedJoint_);
  if (q.flights > t.maxFlights) {
    q.failures.push_back(
        fmt::format("{} flight(s) (longest {:.3f} s)", q.flights, q.longestFlight));
  }
  if (q.medianSlip >= t.maxMedianSlip) {
    q.failures.push_back(fmt::format("median stance slip {:.1f} mm", 1e3 * q.medianSlip));
  }
  if (q.maxSlip >= t.maxSlip) {
    q.failures.push_back(fmt::format("stance slip up to {:.1f} mm", 1e3 * q.maxSlip));
  }
  if (q.peakNormalForce >= t.maxPeakNormalForce) {
    q.failures.push_back(fmt::format("peak foot force {:.2f} x weight", q.peakNormalForce));
  }
  if (q.frictionP99 >= t.maxFrictionP99) {
    q.failures.push_back(fmt::format("friction ratio p99 {:.3f}", q.frictionP99));
  }
  if (q.riserTime > t.maxRiserTime) {
    q.failures.push_back(
        fmt::format("riser/edge contact over {:.0f} N for {:.3f} s (peak {:.0f} N)",
                    t.riserForceLimit, q.riserTime, q.maxRiserForce));
  }
  if (q.maxTorqueRatio > t.maxTorqueRatio) {
    q.failures.push_back(
        fmt::format("applied torque {:.2f} x limit ({})", q.maxTorqueRatio, q.maxTorqueJoint));
  }
  if (q.maxSpeedRatio > t.maxSpeedRatio) {
    q.failures.push_back(
        fmt::format("joint speed {:.2f} x limit ({})", q.maxSpeedRatio, q.maxSpeedJoint));
  }
  q.passed = q.failures.empty();
  return q;
}

}  // namespace wos::pipeline
