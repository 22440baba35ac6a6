#include "Dynamics/Torques.h"

#include "Common/Error.h"
#include "Common/Units.h"

#include <algorithm>
#include <cmath>

namespace fik {

namespace {

const Eigen::Vector3d& gravityVector()
{
  static const Eigen::Vector3d g(0.0, -kStandardGravity, 0.0);
  return g;
}

/// The part of the body a DOF moves relative to the root: the subtree of `c`, or everything
/// else (`complement`), moving with the signed axis sigma * a.
struct Side
{
  int c = 0;
  bool complement = false;
  double sigma = 1.0;
  bool empty = false;
};

Side sideOf(const Model& m, const Data& d, int dof)
{
  Side s;
  s.c = m.joints()[static_cast<size_t>(m.dofs()[static_cast<size_t>(dof)].joint)].child;
  if (!d.root.floating() && m.isAncestorOrSelf(s.c, d.root.segment)) {
    s.complement = true;
    s.sigma = -1.0;
    s.empty = s.c == m.rootSegment(); // nothing lies outside the whole tree
  }
  return s;
}

bool contains(const Model& m, const Side& s, int segment)
{
  return !s.empty && (m.isAncestorOrSelf(s.c, segment) != s.complement);
}

/// Mass and mass moment (sum m p, world) of a side, and of the intersection of two sides.
struct Sums
{
  double m = 0.0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Sums operator-(const Sums& o) const { return { m - o.m, h - o.h }; }
  Sums operator+(const Sums& o) const { return { m + o.m, h + o.h }; }
};

Sums subtreeSums(const Data& d, int c)
{
  return { d.subtreeMass[static_cast<size_t>(c)], d.subtreeMoment[static_cast<size_t>(c)] };
}

Sums sideSums(const Data& d, const Side& s)
{
  if (s.empty)
    return {};
  const Sums sub = subtreeSums(d, s.c);
  return s.complement ? subtreeSums(d, 0) - sub : sub;
}

Sums intersectionSums(const Model& m, const Data& d, const Side& a, const Side& b)
{
  if (a.empty || b.empty)
    return {};
  Sums both; // sub(a.c) ∩ sub(b.c)
  if (m.isAncestorOrSelf(a.c, b.c))
    both = subtreeSums(d, b.c);
  else if (m.isAncestorOrSelf(b.c, a.c))
    both = subtreeSums(d, a.c);
  const Sums sa = subtreeSums(d, a.c), sb = subtreeSums(d, b.c), all = subtreeSums(d, 0);
  if (!a.complement && !b.complement)
    return both;
  if (!a.complement && b.complement)
    return sa - both;
  if (a.complement && !b.complement)
    return sb - both;
  return all - sa - sb + both;
}

struct WorldLoad
{
  int segment;
  Eigen::Vector3d p, F;
};

std::vector<WorldLoad> worldLoads(const Data& d, const std::vector<ExternalLoad>& loads)
{
  std::vector<WorldLoad> out;
  for (const ExternalLoad& l : loads)
    out.push_back({ l.segment, worldPoint(d, l.segment, l.point), l.force });
  return out;
}

/// Signed unit axis (rotation or translation) of a DOF.
Eigen::Vector3d omegaOf(const Data& d, int dof, const Side& s)
{
  return s.sigma * d.axis[static_cast<size_t>(dof)];
}

/// u_l = sum over S_l of (p - c_l) x F, and the force sum F_S.
void moments(const Model& m,
             const Data& d,
             const std::vector<WorldLoad>& loads,
             const Side& s,
             const Eigen::Vector3d& c,
             Eigen::Vector3d& u,
             Eigen::Vector3d& F)
{
  const Sums sums = sideSums(d, s);
  const Eigen::Vector3d& g = gravityVector();
  u = (sums.h - sums.m * c).cross(g);
  F = sums.m * g;
  for (const WorldLoad& l : loads)
    if (contains(m, s, l.segment)) {
      u += (l.p - c).cross(l.F);
      F += l.F;
    }
}

} // namespace

ExternalLoad massAtSite(const Model& model, const std::string& site, double kg)
{
  if (!std::isfinite(kg) || kg < 0)
    throw Error("a held mass must be finite and >= 0 kg");
  const Site& s = model.sites()[static_cast<size_t>(model.siteIndex(site))];
  ExternalLoad l;
  l.name = std::to_string(kg) + " kg at " + site;
  l.segment = s.segment;
  l.point = s.position;
  l.force = kg * gravityVector();
  return l;
}

void loadTorques(const Model& model,
                 const Data& data,
                 const std::vector<ExternalLoad>& loads,
                 Eigen::VectorXd& tau)
{
  const std::vector<WorldLoad> wl = worldLoads(data, loads);
  tau.setZero(model.numDofs());
  Eigen::Vector3d u, F;
  for (int l = 0; l < model.numDofs(); ++l) {
    const Side s = sideOf(model, data, l);
    if (s.empty)
      continue;
    const Eigen::Vector3d w = omegaOf(data, l, s);
    moments(model, data, wl, s, data.centre[static_cast<size_t>(l)], u, F);
    tau[l] =
      model.dofs()[static_cast<size_t>(l)].type == DofType::Prismatic ? -w.dot(F) : -w.dot(u);
  }
}

void loadTorqueGradient(const Model& model,
                        const Data& data,
                        const std::vector<ExternalLoad>& loads,
                        int l,
                        Eigen::VectorXd& grad)
{
  const std::vector<WorldLoad> wl = worldLoads(data, loads);
  const int n = model.numDofs();
  grad.setZero(n);
  const Side sl = sideOf(model, data, l);
  if (sl.empty)
    return;
  const auto& dofs = model.dofs();
  const bool prismaticL = dofs[static_cast<size_t>(l)].type == DofType::Prismatic;
  const Eigen::Vector3d wlAxis = omegaOf(data, l, sl);
  const Eigen::Vector3d cl = data.centre[static_cast<size_t>(l)];
  const int jointL = dofs[static_cast<size_t>(l)].joint;
  const int childL = model.joints()[static_cast<size_t>(jointL)].child;
  Eigen::Vector3d u, FS;
  moments(model, data, wl, sl, cl, u, FS);
  const Eigen::Vector3d& g = gravityVector();

  for (int j = 0; j < n; ++j) {
    const Side sj = sideOf(model, data, j);
    if (sj.empty)
      continue;
    const bool prismaticJ = dofs[static_cast<size_t>(j)].type == DofType::Prismatic;
    const Eigen::Vector3d wj = omegaOf(data, j, sj);
    const Eigen::Vector3d cj = data.centre[static_cast<size_t>(j)];
    // Does DOF j move l's axis frame and l's centre? Another joint: l's joint lies wholly on
    // one side of j. The same joint: the frames after j are on j's child side.
    bool movesFrame;
    if (dofs[static_cast<size_t>(j)].joint != jointL)
      movesFrame = contains(model, sj, childL);
    else
      movesFrame = (j < l) == (sj.sigma > 0);
    // Points of S_l that DOF j moves: A = S_l ∩ S_j.
    const Sums A = intersectionSums(model, data, sl, sj);
    Eigen::Vector3d dAxis = Eigen::Vector3d::Zero(); // d omega_l / d q_j
    Eigen::Vector3d du = Eigen::Vector3d::Zero();    // d u_l / d q_j
    if (prismaticJ) {
      // Translation: points and the centre shift by wj; axes do not turn.
      Eigen::Vector3d FA = A.m * g;
      for (const WorldLoad& ld : wl)
        if (contains(model, sl, ld.segment) && contains(model, sj, ld.segment))
          FA += ld.F;
      du = wj.cross(FA - (movesFrame ? FS : Eigen::Vector3d::Zero()));
    } else {
      if (movesFrame)
        dAxis = wj.cross(wlAxis);
      du = (wj.cross(A.h - A.m * cj)).cross(g);
      for (const WorldLoad& ld : wl)
        if (contains(model, sl, ld.segment) && contains(model, sj, ld.segment))
          du += (wj.cross(ld.p - cj)).cross(ld.F);
      if (movesFrame)
        du -= (wj.cross(cl - cj)).cross(FS);
    }
    grad[j] = prismaticL ? -dAxis.dot(FS) : -(dAxis.dot(u) + wlAxis.dot(du));
  }
}

// ---- passive ---------------------------------------------------------------------------------

double rienerAnkle(double phiA, double phiK)
{
  return std::exp(2.1016 - 0.0843 * phiA - 0.0176 * phiK) -
         std::exp(-7.9763 + 0.1949 * phiA + 0.0008 * phiK) - 1.792;
}

double rienerKnee(double phiA, double phiK, double phiH)
{
  return std::exp(1.800 - 0.0460 * phiA - 0.0352 * phiK + 0.0217 * phiH) -
         std::exp(-3.971 - 0.0004 * phiA + 0.0495 * phiK - 0.0128 * phiH) - 4.820 +
         std::exp(2.220 - 0.150 * phiK);
}

double rienerHip(double phiK, double phiH)
{
  return std::exp(1.4655 - 0.0034 * phiK - 0.0750 * phiH) -
         std::exp(1.3403 - 0.0226 * phiK + 0.0305 * phiH) + 8.072;
}

PassiveTorques::PassiveTorques(const Model& model)
  : model_(model), entries_(static_cast<size_t>(model.numDofs()))
{
  for (int k = Model::kBaseDofs; k < model.numDofs(); ++k) {
    const Dof& d = model.dofs()[static_cast<size_t>(k)];
    Entry& e = entries_[static_cast<size_t>(k)];
    e.kind = Kind::Limits;
    e.A = kPassiveStiffnessFraction * 0.5 * (d.positive.strength.peak + d.negative.strength.peak);
    for (const char* side : { "l_", "r_" }) {
      const std::string s = side;
      const int hip = model.findDof(s + "hip_flexion"), knee = model.findDof(s + "knee_flexion"),
                ankle = model.findDof(s + "ankle_dorsiflexion");
      if (hip < 0 || knee < 0 || ankle < 0)
        continue;
      if (k == hip || k == knee || k == ankle) {
        e.kind = k == hip ? Kind::Hip : k == knee ? Kind::Knee : Kind::Ankle;
        e.hip = hip;
        e.knee = knee;
        e.ankle = ankle;
      }
    }
  }
}

std::string PassiveTorques::modelOf(int dof) const
{
  switch (entries_[static_cast<size_t>(dof)].kind) {
    case Kind::None:
      return "none";
    case Kind::Limits:
      return "limits";
    case Kind::Hip:
      return "riener-hip";
    case Kind::Knee:
      return "riener-knee";
    case Kind::Ankle:
      return "riener-ankle";
  }
  return "?";
}

void PassiveTorques::torques(const Eigen::VectorXd& q, Eigen::VectorXd& tau) const
{
  tau.setZero(model_.numDofs());
  for (int k = Model::kBaseDofs; k < model_.numDofs(); ++k) {
    const Entry& e = entries_[static_cast<size_t>(k)];
    const Dof& d = model_.dofs()[static_cast<size_t>(k)];
    switch (e.kind) {
      case Kind::None:
        break;
      case Kind::Limits:
        tau[k] = e.A * (std::exp(-(q[k] - d.lower) / kPassiveDecay) -
                        std::exp(-(d.upper - q[k]) / kPassiveDecay));
        break;
      case Kind::Hip:
        tau[k] = rienerHip(q[e.knee] * kRadToDeg, q[e.hip] * kRadToDeg);
        break;
      case Kind::Knee:
        tau[k] = rienerKnee(-q[e.ankle] * kRadToDeg, q[e.knee] * kRadToDeg, q[e.hip] * kRadToDeg);
        break;
      case Kind::Ankle: // model: dorsiflexion positive; Riener: plantarflexion and its moment
        tau[k] = -rienerAnkle(-q[e.ankle] * kRadToDeg, q[e.knee] * kRadToDeg);
        break;
    }
  }
}

void PassiveTorques::gradient(const Eigen::VectorXd& q, Eigen::MatrixXd& G) const
{
  const int n = model_.numDofs();
  G.setZero(n, n);
  for (int k = Model::kBaseDofs; k < n; ++k) {
    const Entry& e = entries_[static_cast<size_t>(k)];
    const Dof& d = model_.dofs()[static_cast<size_t>(k)];
    const double A = q[e.ankle >= 0 ? e.ankle : 0] * -kRadToDeg; // phiA
    const double K = q[e.knee >= 0 ? e.knee : 0] * kRadToDeg;
    const double H = q[e.hip >= 0 ? e.hip : 0] * kRadToDeg;
    switch (e.kind) {
      case Kind::None:
        break;
      case Kind::Limits:
        G(k, k) = -e.A / kPassiveDecay *
                  (std::exp(-(q[k] - d.lower) / kPassiveDecay) +
                   std::exp(-(d.upper - q[k]) / kPassiveDecay));
        break;
      case Kind::Hip: {
        const double e1 = std::exp(1.4655 - 0.0034 * K - 0.0750 * H);
        const double e2 = std::exp(1.3403 - 0.0226 * K + 0.0305 * H);
        G(k, e.hip) = (-0.0750 * e1 - 0.0305 * e2) * kRadToDeg;
        G(k, e.knee) = (-0.0034 * e1 + 0.0226 * e2) * kRadToDeg;
        break;
      }
      case Kind::Knee: {
        const double e1 = std::exp(1.800 - 0.0460 * A - 0.0352 * K + 0.0217 * H);
        const double e2 = std::exp(-3.971 - 0.0004 * A + 0.0495 * K - 0.0128 * H);
        const double e3 = std::exp(2.220 - 0.150 * K);
        const double dA = -0.0460 * e1 + 0.0004 * e2; // d/d phiA
        G(k, e.ankle) = -dA * kRadToDeg;              // phiA = -q_ankle
        G(k, e.knee) = (-0.0352 * e1 - 0.0495 * e2 - 0.150 * e3) * kRadToDeg;
        G(k, e.hip) = (0.0217 * e1 + 0.0128 * e2) * kRadToDeg;
        break;
      }
      case Kind::Ankle: {
        const double e1 = std::exp(2.1016 - 0.0843 * A - 0.0176 * K);
        const double e2 = std::exp(-7.9763 + 0.1949 * A + 0.0008 * K);
        const double dA = -0.0843 * e1 - 0.1949 * e2; // dM_A/dphiA
        const double dK = -0.0176 * e1 - 0.0008 * e2; // dM_A/dphiK
        // tau = -M_A(-q_a, q_k): d/dq_a = +dA, d/dq_k = -dK.
        G(k, e.ankle) = dA * kRadToDeg;
        G(k, e.knee) = -dK * kRadToDeg;
        break;
      }
    }
  }
}

// ---- joint loads -----------------------------------------------------------------------------

std::vector<double> supportShares(const Model& model,
                                  const Data& data,
                                  const std::vector<int>& supports)
{
  (void)model;
  std::vector<double> w(supports.size(), supports.empty() ? 0.0 : 1.0 / supports.size());
  if (supports.size() == 2) {
    const Eigen::Vector3d a = data.pose[static_cast<size_t>(supports[0])].translation();
    const Eigen::Vector3d b = data.pose[static_cast<size_t>(supports[1])].translation();
    const Eigen::Vector2d A(a.x(), a.z()), B(b.x(), b.z()), C(data.com.x(), data.com.z());
    const double len2 = (B - A).squaredNorm();
    const double t = len2 > 1e-12 ? std::min(1.0, std::max(0.0, (C - A).dot(B - A) / len2)) : 0.5;
    w = { 1.0 - t, t };
  }
  return w;
}

std::vector<ExternalLoad> supportReactions(const Model& model,
                                           const Data& data,
                                           const std::vector<int>& supports,
                                           const std::vector<ExternalLoad>& loads,
                                           std::vector<double>* sharesOut)
{
  std::vector<ExternalLoad> out;
  if (supports.empty())
    return out;
  // Total weight and the horizontal position of its line of action (body and loads).
  double W = model.totalMass() * kStandardGravity;
  Eigen::Vector2d c = W * Eigen::Vector2d(data.com.x(), data.com.z());
  for (const ExternalLoad& l : loads) {
    const Eigen::Vector3d p = worldPoint(data, l.segment, l.point);
    W += -l.force.y();
    c += -l.force.y() * Eigen::Vector2d(p.x(), p.z());
  }
  c /= W;
  Data withLoads = data;
  withLoads.com = Eigen::Vector3d(c.x(), data.com.y(), c.y());
  const std::vector<double> w = supportShares(model, withLoads, supports);
  if (sharesOut)
    *sharesOut = w;
  // Centres of pressure: the supports' origins shifted by one common offset so that the
  // vertical reactions' resultant passes through the weight's line of action.
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < supports.size(); ++i) {
    const Eigen::Vector3d p = data.pose[static_cast<size_t>(supports[i])].translation();
    mean += w[i] * Eigen::Vector2d(p.x(), p.z());
  }
  const Eigen::Vector2d delta = c - mean;
  for (size_t i = 1; i < supports.size(); ++i) {
    const Eigen::Isometry3d& T = data.pose[static_cast<size_t>(supports[i])];
    const Eigen::Vector3d cop = T.translation() + Eigen::Vector3d(delta.x(), 0, delta.y());
    ExternalLoad r;
    r.name = "reaction on " + model.segments()[static_cast<size_t>(supports[i])].name;
    r.segment = supports[i];
    r.point = T.inverse() * cop;
    r.force = Eigen::Vector3d(0, w[i] * W, 0);
    out.push_back(r);
  }
  return out;
}

namespace {
/// From the floating posture in d: the loads plus the reactions of supports[1..], and d
/// re-rooted at supports[0] (which takes the rest).
std::vector<ExternalLoad> rootAtSupports(const Model& model,
                                         Data& d,
                                         const Eigen::VectorXd& q,
                                         const std::vector<int>& supports,
                                         const std::vector<ExternalLoad>& loads,
                                         std::vector<double>* shares)
{
  std::vector<ExternalLoad> all = loads;
  for (const ExternalLoad& r : supportReactions(model, d, supports, loads, shares))
    all.push_back(r);
  forwardKinematics(model, d, q, fixSegment(d, supports[0]));
  return all;
}
} // namespace

JointLoads jointLoads(const Model& model,
                      const PassiveTorques& passive,
                      const Eigen::VectorXd& q,
                      const LoadCase& loadCase,
                      Data& d)
{
  const std::vector<int>& supports = loadCase.supports;
  const std::vector<ExternalLoad>& loads = loadCase.loads;
  JointLoads out;
  const int n = model.numDofs();
  forwardKinematics(model, d, q);
  out.load.setZero(n);
  if (supports.empty()) {
    loadTorques(model, d, loads, out.load);
  } else {
    // The first support is the root (it takes what the others do not); the others push back
    // with their share of the weight, vertically, at their centres of pressure.
    const std::vector<ExternalLoad> all =
      rootAtSupports(model, d, q, supports, loads, &out.supportShares);
    loadTorques(model, d, all, out.load);
    forwardKinematics(model, d, q); // leave d at the floating posture
  }
  passive.torques(q, out.passive);
  out.active = out.load - out.passive;
  const int nh = model.numHalfJoints();
  out.halfTorque.setZero(nh);
  out.halfStrength.setZero(nh);
  out.targetLoad.setZero(nh);
  for (int h = 0; h < nh; ++h) {
    const int k = Model::halfJointDof(h);
    const double a = out.active[k];
    const bool positive = Model::halfJointIsPositive(h);
    const double t = positive ? std::max(0.0, a) : std::max(0.0, -a);
    const double s = model.halfJoint(h).strength.at(q[k]);
    out.halfTorque[h] = t;
    out.halfStrength[h] = s;
    out.targetLoad[h] =
      t == 0.0 ? 0.0 : (s > 0.0 ? t / s : std::numeric_limits<double>::infinity());
  }
  return out;
}

} // namespace fik

namespace fik {

void torqueGradients(const Model& model,
                     const PassiveTorques& passive,
                     const Eigen::VectorXd& q,
                     const LoadCase& loadCase,
                     int dof,
                     Data& d,
                     Eigen::VectorXd& loadGrad,
                     Eigen::VectorXd& passiveGrad)
{
  const std::vector<int>& supports = loadCase.supports;
  const std::vector<ExternalLoad>& loads = loadCase.loads;
  forwardKinematics(model, d, q);
  const std::vector<ExternalLoad> all =
    supports.empty() ? loads : rootAtSupports(model, d, q, supports, loads, nullptr);
  loadTorqueGradient(model, d, all, dof, loadGrad);
  Eigen::MatrixXd G;
  passive.gradient(q, G);
  passiveGrad = G.row(dof).transpose();
}

void activeTorqueGradient(const Model& model,
                          const PassiveTorques& passive,
                          const Eigen::VectorXd& q,
                          const LoadCase& loadCase,
                          int dof,
                          Data& d,
                          Eigen::VectorXd& grad)
{
  Eigen::VectorXd passiveGrad;
  torqueGradients(model, passive, q, loadCase, dof, d, grad, passiveGrad);
  grad -= passiveGrad;
}

} // namespace fik

namespace fik {

double effortGradient(const Model& model,
                      const PassiveTorques& passive,
                      const Eigen::VectorXd& q,
                      const LoadCase& loadCase,
                      Data& d,
                      Eigen::VectorXd& grad,
                      JointLoads* loadsOut)
{
  const int n = model.numDofs();
  const JointLoads jl = jointLoads(model, passive, q, loadCase, d);
  // dE/d active_k for each DOF (the loaded half-joint of k), and the strength terms.
  Eigen::VectorXd w = Eigen::VectorXd::Zero(n);
  grad.setZero(n);
  double E = 0.0, top = 0.0;
  for (int h = 0; h < model.numHalfJoints(); ++h)
    if (std::isfinite(jl.targetLoad[h]))
      top = std::max(top, jl.targetLoad[h]);
  for (int h = 0; h < model.numHalfJoints(); ++h) {
    const double tl = jl.targetLoad[h];
    if (!(tl > 0) || !std::isfinite(tl))
      continue;
    E += tl * tl;
    if (tl < kEffortGradientFloor * top)
      continue; // weighted by 2 TL, it adds little to the gradient, and each row costs O(n)
    const int k = Model::halfJointDof(h);
    const double s = jl.halfStrength[h];
    const double sign = Model::halfJointIsPositive(h) ? 1.0 : -1.0;
    w[k] += 2.0 * tl * sign / s;
    const Strength& st = model.halfJoint(h).strength;
    const double dq = 1e-4;
    const double ds = (st.at(q[k] + dq) - st.at(q[k] - dq)) / (2 * dq);
    grad[k] += -2.0 * tl * tl * ds / s;
  }
  forwardKinematics(model, d, q);
  const std::vector<ExternalLoad> all =
    loadCase.supports.empty()
      ? loadCase.loads
      : rootAtSupports(model, d, q, loadCase.supports, loadCase.loads, nullptr);
  Eigen::VectorXd g;
  for (int k = 0; k < n; ++k) {
    if (w[k] == 0.0)
      continue;
    loadTorqueGradient(model, d, all, k, g);
    grad += w[k] * g;
  }
  Eigen::MatrixXd G;
  passive.gradient(q, G);
  grad -= G.transpose() * w;
  forwardKinematics(model, d, q); // leave d at the floating posture
  if (loadsOut)
    *loadsOut = jl;
  return E;
}

} // namespace fik
