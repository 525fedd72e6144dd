#pragma once
/// @file gait_params.hpp
/// Parameters of the 3D IS-MPC gait generator (paper Sec. 3.3; values of Sec. 3.5) and the ZMP
/// velocity bound of Proposition 2 (Eqs. 20-22).

#include <string>

#include "wos/core/types.hpp"

namespace wos::gait {

/// Every parameter of the gait generator, SI units.
struct GaitParams {
  double eta = 3.6;  ///< eta of the model Eq. (10) [1/s]; g / eta^2 is the CoM height over the ZMP
  double delta = 0.01;   ///< control step delta, the sampling of the prediction model [s]
  int horizon = 100;     ///< C: control-horizon length in steps (T_c = C delta = 1 s)
  double beta = 1000.0;  ///< beta: weight of the ZMP-to-box-centre term of the cost [1/s^2]
  Vec3 boxSize{0.05, 0.05, 0.05};  ///< d~ = (d~_x, d~_y, d~_z): moving-box size, Eq. (19) [m]
  FootGeometry footprint;          ///< sole size: d_x = length, d_y = width of Eq. (21) [m]
  double zmpVelocityLimit = 0.0;   ///< v_max of Eq. (16) [m/s]; <= 0: the bound of Prop. 2
  double initialHold = 0.5;        ///< the box rests at the initial stance midpoint this long [s]
  double initialShift = 0.4;       ///< then slides to the first support foot in this time [s]
  double settleDuration = 3.0;  ///< finished() this long after the box reaches the final stance [s]
  int planCapacity = 512;       ///< footsteps reserved so that replacePlan() allocates nothing
  int maxSolverIterations = 0;  ///< QP active-set changes per solve; 0: the solver's default

  /// An empty string if the parameters are usable, else what is wrong.
  std::string validate() const;
};

/// v_x^max and v_y^max of Eq. (21) and their minimum, Eq. (20) [m/s].
struct ZmpVelocityBound {
  double vx = 0.0;    ///< from the construction of Fig. 11 in the x-z plane (foot length) [m/s]
  double vy = 0.0;    ///< the same in the y-z plane (foot width) [m/s]
  double vmax = 0.0;  ///< min(vx, vy), the largest v_max Proposition 2 allows [m/s]
};

/// Proposition 2: the largest ZMP velocity bound for which the moving box of size d~ stays inside
/// the support pyramid of a single-support footprint (d_x, d_y), with box height d_z = d~_z:
///   v^max_{x,y} = eta (g/eta^2 - d_{x,y} s_{x,y}) / (1 + s_{x,y}),  s = d_z / (d_{x,y} -
///   d~_{x,y}).
/// Non-positive values mean no velocity makes the box safe (box too large or too tall).
ZmpVelocityBound proposition2Bound(const GaitParams& p);

/// The v_max in use: p.zmpVelocityLimit if positive, else proposition2Bound(p).vmax [m/s].
double zmpVelocityLimit(const GaitParams& p);

}  // namespace wos::gait
