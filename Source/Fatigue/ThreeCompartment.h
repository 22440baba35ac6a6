// FatigueIK: the three-compartment fatigue model with rest recovery (3CC-r), per half-joint.
//
// Xia & Frey-Law (2008), J. Biomech. 41:3046; rest recovery factor r: Looft, Herkert &
// Frey-Law (2018), J. Biomech. 77:16; joint-specific F and R: Frey-Law, Looft & Heitsman (2012),
// J. Biomech. 45:1803. States are fractions of the motor-unit pool: active MA, fatigued MF,
// resting MR, MA + MF + MR = 1. TL is the target load (fraction of the current strength).
//
//   dMA/dt =  C - F MA,   dMF/dt = F MA - R_eff MF,   dMR/dt = -C + R_eff MF
//   C = LD (TL - MA)   if MA < TL and MR > TL - MA
//     = LD MR          if MA < TL and MR <= TL - MA
//     = LR (TL - MA)   if MA >= TL
//   R_eff = r R while resting (MA >= TL), else R.
//
// Within each of the three regimes the system is linear with constant input (for a constant
// TL; affine in time for a TL ramp), so it is integrated exactly (closed-form 2x2 matrix
// exponential); the regime boundaries are located by bisection. The result does not depend on the
// caller's time step (up to the 1 ms resolution of the boundaries) and the states stay in [0, 1]
// with sum 1.
#pragma once

#include <string>
#include <vector>

namespace fik {

/// The 3CC-r parameters of one joint group (see fatigueParameters), rates and gains in 1/s, with
/// their citation. The defaults are the "general" set.
struct FatigueParameters
{
  std::string group;  ///< joint group, e.g. "shoulder"
  double F = 0.0097;  ///< fatigue rate (1/s)
  double R = 0.00091; ///< recovery rate (1/s)
  double LD = 10.0;   ///< development gain (1/s)
  double LR = 10.0;   ///< relaxation gain (1/s)
  double r = 15.0;    ///< rest recovery multiplier (3CC-r)
  std::string source;
};

/// Published parameters for a joint group: shoulder, elbow, ankle (Frey-Law et al. 2012),
/// knee (secondary source), and general (trunk, neck, hip, hand/wrist...). Unknown group names
/// throw fik::Error listing the known ones.
FatigueParameters fatigueParameters(const std::string& group);
/// The groups fatigueParameters knows.
std::vector<std::string> fatigueGroups();

/// The 3CC-r state of one half-joint: the fractions of its motor-unit pool that are active (MA),
/// fatigued (MF) and resting (MR), summing to 1. The default is the rested state.
struct FatigueState
{
  double MA = 0.0;                                    ///< active
  double MF = 0.0;                                    ///< fatigued
  double MR = 1.0;                                    ///< resting
  double residualCapacity() const { return MA + MR; } ///< RC = 1 - MF
};

/// Advances the state by dt seconds at a constant target load TL (>= 0; values above 1 are
/// allowed: the pool cannot deliver them and recruits everything that rests).
void advance(FatigueState& s, double TL, double dt, const FatigueParameters& p);

/// Advances the state by dt seconds while the target load changes linearly from TL0 to TL1
/// (the load along a posture moving at a constant speed over a step): exact within each regime
/// (the input is affine in time), the regime boundaries located as for a constant load.
void advance(FatigueState& s, double TL0, double TL1, double dt, const FatigueParameters& p);

/// The largest target load a half-joint can hold indefinitely: the load whose steady state
/// (MA = LD TL / (LD + F), MF = F MA / R) keeps the residual capacity at TL, 1 / (1 + F LD /
/// (R (LD + F))); about 0.085 for the shoulder. enduranceTime is infinite below it.
double sustainableLoad(const FatigueParameters& p);

/// Endurance time (s) of a sustained contraction at TL in (0, 1] from the rested state: the
/// time when the residual capacity falls below TL. Returns +infinity when it never does
/// (within `horizon` seconds).
double enduranceTime(double TL, const FatigueParameters& p, double horizon = 86400.0);

} // namespace fik
