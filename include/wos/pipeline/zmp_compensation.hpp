#pragma once
/// @file zmp_compensation.hpp
/// A dynamics-consistent CoM reference: the multi-body ZMP of a planned whole-body motion and the
/// CoM correction that brings it back onto the gait generator's ZMP.
///
/// IS-MPC (paper Eq. (10)) plans the CoM p_c of a point mass over the ZMP p_z:
/// p_c_ddot = eta^2 (p_c - p_z) (horizontally). The robot is not a point mass: the swing leg and
/// the torso's counter-motion carry an angular momentum L about the CoM, and the ground reaction
/// then acts at the multi-body ZMP (Newton-Euler about the CoM, the ground at height z_z):
///   p_mb,x = p_c,x - h p_c,x_ddot / (g + p_c,z_ddot) - L_y_dot / (m (g + p_c,z_ddot)),
///   p_mb,y = p_c,y - h p_c,y_ddot / (g + p_c,z_ddot) + L_x_dot / (m (g + p_c,z_ddot)),
/// with h = p_c,z - z_z. With the error e = p_mb - p_z of the motion the controller would execute,
/// a CoM correction dc whose point-mass ZMP is -e, dc - dc_ddot / eta^2 = -e, cancels it to first
/// order; the bounded (anticipative) solution of that unstable equation is the two-sided
/// exponential filter dc(t) = -(eta / 2) int exp(-eta |t - s|) e(s) ds.

#include <vector>

#include "wos/core/types.hpp"

namespace wos::pipeline {

/// One sample of a planned whole-body motion, every delta.
struct MotionSample {
  Vec3 com = Vec3::Zero();              ///< p_c of the whole-body motion [m]
  Vec3 angularMomentum = Vec3::Zero();  ///< L about p_c [kg m^2/s]
  Vec3 zmpReference = Vec3::Zero();     ///< p_z of the gait generator (z: the ground) [m]
};

/// The multi-body ZMP (horizontal; see the file comment) of every sample, from central
/// differences of p_c and L over the sampling period `delta` [s]; the first and last samples
/// repeat their neighbours'. `mass` [kg], `gravity` g > 0 [m/s^2].
std::vector<Vec2> multibodyZmp(const std::vector<MotionSample>& motion, double delta, double mass,
                               double gravity = 9.81);

/// The bounded solution dc (every sample) of dc - dc_ddot / eta^2 = -e for the samples e of a
/// horizontal ZMP error, every `delta` [s], zero outside the samples; `eta` [1/s].
std::vector<Vec2> zmpCancellingComShift(const std::vector<Vec2>& error, double delta, double eta);

}  // namespace wos::pipeline
