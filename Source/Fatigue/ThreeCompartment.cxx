#include "Fatigue/ThreeCompartment.h"

#include "Common/Error.h"
#include "Common/JsonReader.h"

#include <Eigen/Core>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

namespace fik {

FatigueParameters fatigueParameters(const std::string& group)
{
  const char* fl2012 = "Frey-Law, Looft & Heitsman (2012) J. Biomech. 45:1803";
  FatigueParameters p;
  p.group = group;
  if (group == "shoulder") {
    p.F = 0.01820;
    p.R = 0.00168;
    p.source = fl2012;
  } else if (group == "elbow") {
    p.F = 0.00912;
    p.R = 0.00094;
    p.source = fl2012;
  } else if (group == "ankle") {
    p.F = 0.00589;
    p.R = 0.00058;
    p.source = fl2012;
  } else if (group == "knee" || group == "trunk" || group == "hand") {
    // Frey-Law et al. (2012) Table 2 as transcribed by MyoSuite (docs/source/
    // fatigue_validation.rst); not checked against the paper. The brief's secondary source
    // gives knee R = 0.00175 instead of 0.00149.
    const bool knee = group == "knee", trunk = group == "trunk";
    p.F = knee ? 0.01500 : trunk ? 0.00755 : 0.00980;
    p.R = knee ? 0.00149 : trunk ? 0.00075 : 0.00064;
    p.source = std::string(fl2012) + " Table 2 (secondary transcription, unverified)";
  } else if (group == "general" || group == "neck" || group == "hip") {
    p.F = 0.00970;
    p.R = 0.00091;
    p.source = std::string(fl2012) + " 'general' (secondary transcription), used for the " + group +
               " group";
  } else {
    std::string known;
    for (const auto& g : fatigueGroups())
      known += (known.empty() ? "" : ", ") + g;
    throw Error("unknown fatigue group '" + group + "' (known: " + known + ")");
  }
  p.source += "; LD = LR = 10/s (Xia & Frey-Law 2008); r = 15 (Looft et al. 2018)";
  return p;
}

std::vector<std::string> fatigueGroups()
{
  return { "shoulder", "elbow", "knee", "ankle", "trunk", "neck", "hip", "hand", "general" };
}

namespace {

enum class Regime
{
  Develop,
  Saturated,
  Rest
};

Regime regimeOf(const FatigueState& s, double TL)
{
  if (s.MA >= TL)
    return Regime::Rest;
  return s.MR > TL - s.MA ? Regime::Develop : Regime::Saturated;
}

/// exp(A t) for a 2x2 matrix, closed form (Cayley-Hamilton).
Eigen::Matrix2d expm2(const Eigen::Matrix2d& A, double t)
{
  const double s = 0.5 * A.trace();
  const double det = A.determinant();
  const double disc = s * s - det;
  const Eigen::Matrix2d B = A - s * Eigen::Matrix2d::Identity();
  double c, k; // exp(At) = e^{st} (c I + k B)
  if (disc > 1e-300) {
    const double d = std::sqrt(disc);
    c = std::cosh(d * t);
    k = std::sinh(d * t) / d;
  } else if (disc < -1e-300) {
    const double w = std::sqrt(-disc);
    c = std::cos(w * t);
    k = std::sin(w * t) / w;
  } else {
    c = 1.0;
    k = t;
  }
  return std::exp(s * t) * (c * Eigen::Matrix2d::Identity() + k * B);
}

/// Exact solution over h in one regime, the target load going linearly from TL at the start
/// at `rate` per second. Unknowns x = (MA, MF); MR = 1 - MA - MF. With x' = A x + b0 + b1 t,
/// x(t) = p0 + p1 t + exp(A t) (x0 - p0), p1 = -A^-1 b1, p0 = A^-1 (p1 - b0).
FatigueState exactStep(const FatigueState& s,
                       double TL,
                       double rate,
                       double h,
                       Regime g,
                       const FatigueParameters& p)
{
  Eigen::Matrix2d A;
  Eigen::Vector2d b, b1 = Eigen::Vector2d::Zero();
  switch (g) {
    case Regime::Develop: // C = LD (TL - MA), R_eff = R
      A << -p.LD - p.F, 0.0, p.F, -p.R;
      b << p.LD * TL, 0.0;
      b1 << p.LD * rate, 0.0;
      break;
    case Regime::Saturated: // C = LD MR = LD (1 - MA - MF)
      A << -p.LD - p.F, -p.LD, p.F, -p.R;
      b << p.LD, 0.0;
      break;
    case Regime::Rest: // C = LR (TL - MA), R_eff = r R
      A << -p.LR - p.F, 0.0, p.F, -p.r * p.R;
      b << p.LR * TL, 0.0;
      b1 << p.LR * rate, 0.0;
      break;
  }
  const Eigen::Vector2d x0(s.MA, s.MF);
  const auto lu = A.partialPivLu(); // A is invertible
  Eigen::Vector2d x;
  if (b1.isZero()) {
    const Eigen::Vector2d xs = -lu.solve(b); // fixed point
    x = xs + expm2(A, h) * (x0 - xs);
  } else {
    const Eigen::Vector2d p1 = -lu.solve(b1);
    const Eigen::Vector2d p0 = lu.solve(p1 - b);
    x = p0 + p1 * h + expm2(A, h) * (x0 - p0);
  }
  FatigueState out;
  out.MA = std::min(std::max(x[0], 0.0), 1.0);
  out.MF = std::min(std::max(x[1], 0.0), 1.0 - out.MA);
  out.MR = std::max(0.0, 1.0 - out.MA - out.MF);
  return out;
}

/// Advances over h, splitting it where the regime changes (bisection to `resolution`); the
/// target load starts at TL and changes at `rate` per second.
void advanceSplit(FatigueState& s,
                  double TL,
                  double rate,
                  double h,
                  const FatigueParameters& p,
                  double resolution,
                  int depth)
{
  const Regime g = regimeOf(s, TL);
  const FatigueState end = exactStep(s, TL, rate, h, g, p);
  // Accept when the regime still holds at the end (the boundary functions are monotone
  // along these trajectories), or when the interval is already at the resolution.
  if (regimeOf(end, TL + rate * h) == g || h <= resolution || depth > 60) {
    s = end;
    return;
  }
  // Find the switching time by bisection, step to it, continue in the new regime.
  double lo = 0.0, hi = h;
  while (hi - lo > resolution) {
    const double mid = 0.5 * (lo + hi);
    if (regimeOf(exactStep(s, TL, rate, mid, g, p), TL + rate * mid) == g)
      lo = mid;
    else
      hi = mid;
  }
  s = exactStep(s, TL, rate, hi, g, p);
  if (h - hi > 0)
    advanceSplit(s, TL + rate * hi, rate, h - hi, p, resolution, depth + 1);
}

} // namespace

void advance(FatigueState& s, double TL, double dt, const FatigueParameters& p)
{
  advance(s, TL, TL, dt, p);
}

void advance(FatigueState& s, double TL0, double TL1, double dt, const FatigueParameters& p)
{
  if (!(dt >= 0) || !std::isfinite(dt))
    throw Error("fatigue time step must be finite and >= 0");
  // +inf is allowed: a load on a half-joint of zero strength (the pool is simply saturated).
  if (!(TL0 >= 0) || !(TL1 >= 0))
    throw Error("target load must be >= 0");
  // A changing load that is not finite at one end is held at its start (a ramp needs both).
  const bool ramp = TL0 != TL1 && std::isfinite(TL0) && std::isfinite(TL1) && dt > 0;
  const double rate = ramp ? (TL1 - TL0) / dt : 0.0;
  // The boundary search resolution: 1 ms, the dt-independence the model promises.
  // Long steps are taken in pieces of at most 60 s (0.25 s while the load changes) so that a
  // regime visited only briefly inside one piece (the boundary functions are monotone within
  // a regime, not across regimes) is not stepped over.
  const double piece = ramp ? 0.25 : 60.0;
  double left = dt, TL = TL0;
  while (left > 0) {
    const double h = std::min(left, piece);
    advanceSplit(s, TL, rate, h, p, 1e-3, 0);
    left -= h;
    TL = left > 0 ? TL + rate * h : TL1;
  }
}

double sustainableLoad(const FatigueParameters& p)
{
  return 1.0 / (1.0 + p.F * p.LD / (p.R * (p.LD + p.F)));
}

double enduranceTime(double TL, const FatigueParameters& p, double horizon)
{
  if (!(TL > 0) || TL > 1 || !std::isfinite(TL))
    throw Error("load fraction must be in (0, 1], got " + JsonReader::fmt(TL));
  // Failure (RC = MA + MR < TL) is exactly the switch into the saturated regime. Under a
  // constant load the state tends to the developing regime's fixed point; if that point is in
  // the regime and keeps RC >= TL, MF rises monotonically towards it and never fails.
  const double MA = p.LD * TL / (p.LD + p.F), MF = p.F * MA / p.R;
  if (1.0 - MF >= TL && 1.0 - MA - MF > TL - MA)
    return std::numeric_limits<double>::infinity();
  // Otherwise bracket the failure by doubling, then bisect (advance() is exact).
  FatigueState s;
  double t = 0.0, h = 1.0;
  for (;;) {
    FatigueState next = s;
    advance(next, TL, h, p);
    if (next.residualCapacity() < TL)
      break;
    s = next;
    t += h;
    h *= 2.0;
    if (t > horizon)
      return std::numeric_limits<double>::infinity();
  }
  double lo = 0.0, hi = h;
  while (hi - lo > 1e-4 * std::max(1.0, t)) {
    const double mid = 0.5 * (lo + hi);
    FatigueState m = s;
    advance(m, TL, mid, p);
    (m.residualCapacity() < TL ? hi : lo) = mid;
  }
  return t + hi;
}

} // namespace fik
