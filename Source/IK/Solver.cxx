#include "IK/Solver.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

namespace fik {

std::string toString(StopReason r)
{
  switch (r) {
    case StopReason::Converged:
      return "converged";
    case StopReason::Stalled:
      return "stalled";
    case StopReason::IterationCap:
      return "iteration_cap";
    case StopReason::Infeasible:
      return "infeasible";
  }
  return "?";
}

bool SolveReport::allTasksMet() const
{
  return std::all_of(tasks.begin(), tasks.end(), [](const TaskReport& t) { return t.met; });
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> p)
{
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3)
    return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0)
      --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0)
      --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

namespace {
/// Outward unit normal and offset of each edge of a counter-clockwise hull: inside is
/// n . p <= d for every edge.
void hullEdges(const std::vector<Eigen::Vector2d>& hull,
               std::vector<Eigen::Vector2d>& normals,
               std::vector<double>& offsets)
{
  normals.clear();
  offsets.clear();
  for (size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d& a = hull[i];
    const Eigen::Vector2d& b = hull[(i + 1) % hull.size()];
    const Eigen::Vector2d e = b - a;
    if (e.norm() < 1e-12)
      continue;
    const Eigen::Vector2d n = Eigen::Vector2d(e.y(), -e.x()).normalized();
    normals.push_back(n);
    offsets.push_back(n.dot(a));
  }
}
} // namespace

bool insideConvexPolygon(const std::vector<Eigen::Vector2d>& polygon,
                         const Eigen::Vector2d& p,
                         double margin)
{
  const std::vector<Eigen::Vector2d> hull = convexHull(polygon);
  if (hull.size() < 3)
    return false;
  std::vector<Eigen::Vector2d> n;
  std::vector<double> d;
  hullEdges(hull, n, d);
  for (size_t i = 0; i < n.size(); ++i)
    if (n[i].dot(p) > d[i] - margin)
      return false;
  return true;
}

struct IKSolver::Row
{
  Eigen::RowVectorXd c; ///< over the active DOFs (empty for a bound)
  double r;             ///< c dq (=|<=) r
  bool equality;
  /// What it is, for the report (names are made only for the active ones): a user constraint
  /// (index into IKProblem::constraints), a DOF's upper/lower limit (DOF index), a support
  /// (segment), a balance edge (edge index).
  enum Kind
  {
    User,
    Upper,
    Lower,
    Support,
    Balance
  } kind;
  int index;
  int bound = -1; ///< a joint-limit row: c = sign * e_bound
  double sign = 0.0;
  double norm = 1.0; ///< |c|

  double dot(const Eigen::VectorXd& x) const { return bound >= 0 ? sign * x[bound] : c.dot(x); }
};

namespace {

/// The null space left by the working set and the levels above, kept as an orthonormal basis W
/// of what they took: P = I - W W^T. Applying P costs O(n k) instead of O(n^2), and taking
/// directions out of it is appending columns (every new direction lies in the current null
/// space, so the columns stay orthonormal).
struct NullSpace
{
  Eigen::MatrixXd W;
  Eigen::Index k = 0;
  explicit NullSpace(Eigen::Index n = 0) : W(n, n) {}
  /// Back to the whole space of n DOFs (keeps the storage).
  void reset(Eigen::Index n)
  {
    if (W.rows() != n)
      W.resize(n, n);
    k = 0;
    allTaken = false;
  }
  Eigen::Index dim() const { return W.rows(); }
  bool full() const { return k >= W.rows(); }
  /// P x
  Eigen::VectorXd apply(const Eigen::VectorXd& x) const
  {
    if (k == 0)
      return x;
    if (allTaken)
      return Eigen::VectorXd::Zero(x.size());
    return x - W.leftCols(k) * (W.leftCols(k).transpose() * x);
  }
  /// Removes the unit direction u (already in the null space).
  void take(const Eigen::VectorXd& u)
  {
    if (k < W.cols())
      W.col(k++) = u;
  }
  /// Nothing is left (a posture task on every DOF took the rest); W's columns stay as they
  /// were, P is zero.
  void takeAll()
  {
    allTaken = true;
    k = W.rows();
  }
  bool allTaken = false;
};

/// Cholesky factor G = L L^T (G's first m rows and columns, padded by the identity beyond
/// them), Linv = L^-1, and trace(G^-1) = |L^-1|_F^2 over those rows: its inverse bounds G's
/// smallest eigenvalue from below. Infinity when G is not numerically positive definite.
template<typename M>
double choleskyTraceInverse(const M& G, Eigen::Index m, Eigen::LLT<M>& llt, M& Linv)
{
  llt.compute(G);
  if (llt.info() != Eigen::Success)
    return std::numeric_limits<double>::infinity();
  Linv.setIdentity(G.rows(), G.cols());
  llt.matrixL().solveInPlace(Linv);
  return Linv.topLeftCorner(m, m).squaredNorm();
}

/// Numerically filtered damped least-squares increment of one level in the null space P
/// (increment()), and then the projector update with the undamped pseudo-inverse (project(),
/// from the same decomposition), see Solver.h. Holds its working matrices, so that the
/// active-set loop, which solves a level again after each row it adds, allocates nothing.
struct LevelSolver
{
  Eigen::MatrixXd Jh, JW, G, U, Jn, Wn;
  std::vector<Eigen::Index> nz;
  Eigen::VectorXd s2, Ue, coef, tmp, Ju;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig3;
  Eigen::LLT<Eigen::Matrix3d> llt3;
  Eigen::Matrix3d Linv3;
  Eigen::Vector3d y3;
  /// The level is well conditioned: no damping applies, and the Cholesky factor G = L L^T of
  /// a level of up to three rows stands for the eigen-decomposition (Linv3 = L^-1).
  bool wellConditioned = false;

  /// Decomposition of the Gram matrix G = Jh Jh^T. When every singular value of Jh certainly
  /// lies above the damping threshold, the damped and the plain pseudo-inverse agree and a
  /// Cholesky factor does (levels of up to three rows, the position, gaze and CoM tasks of a
  /// reach): the smallest eigenvalue of G is at least 1 / trace(G^-1) = 1 / |L^-1|_F^2, the
  /// increment is Jh^T L^-T L^-1 e, and the rows of L^-1 Jh are an orthonormal basis of the
  /// level's row space for the projector. Otherwise, the eigen-decomposition
  /// G = U diag(s2) U^T; levels of up to three rows use the fixed-size solver, with G padded
  /// by zeros: the padding only adds zero eigenvalues, which the rank test leaves out.
  void decompose(const SolverOptions& o)
  {
    const Eigen::Index m = Jh.rows();
    decomposed = true;
    wellConditioned = false;
    if (m <= 3) {
      // Padded by the identity: L = diag(L_m, I), L^-1 = diag(L_m^-1, I), exactly.
      Eigen::Matrix3d G3 = Eigen::Matrix3d::Identity();
      if (m == 3) { // a position: the fixed-size product
        const Eigen::Map<const Eigen::Matrix<double, 3, Eigen::Dynamic>> J3(
          Jh.data(), 3, Jh.cols());
        G3.noalias() = J3.lazyProduct(J3.transpose());
      } else {
        G3.topLeftCorner(m, m).noalias() = Jh.lazyProduct(Jh.transpose());
      }
      const double traceInv = choleskyTraceInverse(G3, m, llt3, Linv3);
      // Above the damping threshold and the rank tolerance both (a caller may turn the
      // damping off: the rank test still applies then).
      const double eps = std::max(o.dampingThreshold, o.rankTolerance);
      if (std::isfinite(traceInv) && traceInv * eps * eps * (1.0 + 1e-9) < 1.0) {
        wellConditioned = true;
        return;
      }
      G3.bottomRightCorner(3 - m, 3 - m).setZero(); // the padding, by zeros now
      eig3.compute(G3);
      s2 = eig3.eigenvalues();
      U = eig3.eigenvectors().topRows(m);
    } else {
      G.noalias() = Jh.lazyProduct(Jh.transpose());
      eig.compute(G);
      s2 = eig.eigenvalues();
      U = eig.eigenvectors();
    }
  }
  enum
  {
    None,
    Identity,
    General
  } kind = None;
  bool decomposed = false;

  /// Starts a level: Jh = J P for the current P.
  void start(const Eigen::MatrixXd& J, bool identity, const NullSpace& P)
  {
    decomposed = false;
    kind = P.full() ? None : identity ? Identity : General;
    if (kind != General)
      return;
    Jh = J;
    if (P.k > 0) {
      // J W over the DOFs the level moves only (a gaze moves the spine and neck, the CoM task
      // the legs and pelvis): coefficient-wise products, small matrices.
      nz.clear();
      for (Eigen::Index j = 0; j < J.cols(); ++j)
        if (J.col(j).squaredNorm() > 0)
          nz.push_back(j);
      const Eigen::Index nn = static_cast<Eigen::Index>(nz.size());
      if (nn == 0) {
        return; // J = 0: so is J P
      } else if (nn < J.cols()) {
        Jn.resize(J.rows(), nn);
        Wn.resize(nn, P.k);
        for (Eigen::Index i = 0; i < nn; ++i) {
          Jn.col(i) = J.col(nz[static_cast<size_t>(i)]);
          Wn.row(i) = P.W.row(nz[static_cast<size_t>(i)]).head(P.k);
        }
        JW.noalias() = Jn.lazyProduct(Wn);
      } else {
        JW.noalias() = J.lazyProduct(P.W.leftCols(P.k));
      }
      Jh.noalias() -= JW * P.W.leftCols(P.k).transpose();
    }
  }

  /// P lost the unit direction u (a row joined the working set): J P' = J P - (J P u) u^T,
  /// since P u = u. A rank-one update instead of the product with the whole basis.
  void taken(const NullSpace& P)
  {
    if (P.full()) {
      kind = None;
      return;
    }
    if (kind != General)
      return;
    const auto u = P.W.col(P.k - 1);
    Ju.noalias() = Jh.lazyProduct(u);
    Jh.noalias() -= Ju * u.transpose();
    decomposed = false;
  }

  /// The level's increment for the wanted change e (the level's dx minus what the levels
  /// above already give it).
  void increment(const Eigen::VectorXd& e,
                 const NullSpace& P,
                 const SolverOptions& o,
                 double errorScale,
                 double goalDistance,
                 Eigen::VectorXd& delta)
  {
    if (kind == None) {
      delta.setZero(P.dim());
      return;
    }
    if (kind == Identity) {
      // A posture task on every active DOF (the rest posture): J P = P is a projector, its
      // own pseudo-inverse.
      delta = P.apply(e);
      return;
    }
    if (!decomposed)
      decompose(o);
    if (wellConditioned) {
      const Eigen::Index m = Jh.rows();
      y3.setZero();
      y3.head(m).noalias() = Linv3.topLeftCorner(m, m).lazyProduct(e);
      tmp.noalias() = Linv3.topLeftCorner(m, m).transpose().lazyProduct(y3.head(m));
      delta.noalias() = Jh.transpose().lazyProduct(tmp);
      return;
    }
    Ue.noalias() = U.transpose().lazyProduct(e);
    coef.setZero(s2.size());
    // The damping fades with the level's own error (as in Levenberg-Marquardt with
    // error-based damping, Sugihara 2011): far from the goal it keeps the steps bounded near
    // singular values; close to it, where the step is small anyway, it no longer slows
    // convergence down.
    const double fade = errorScale > 0 ? std::min(1.0, goalDistance / errorScale) : 1.0;
    for (Eigen::Index k = 0; k < s2.size(); ++k) {
      const double sigma = std::sqrt(std::max(0.0, s2[k]));
      if (sigma < o.rankTolerance)
        continue;
      const double eps = o.dampingThreshold;
      const double lambda2 =
        sigma < eps ? fade * o.maxDamping * o.maxDamping * (1.0 - (sigma / eps) * (sigma / eps))
                    : 0.0;
      coef[k] = Ue[k] / (s2[k] + lambda2);
    }
    // delta = Jh^T U diag(coef): the damped least-squares increment.
    tmp.noalias() = U.lazyProduct(coef);
    delta.noalias() = Jh.transpose().lazyProduct(tmp);
  }

  /// Takes the level out of P: P -= V V^T with V = Jh^T U_r Sigma_r^-1 (the right singular
  /// vectors of the rank), from the decomposition of the last increment.
  void project(NullSpace& P, const SolverOptions& o)
  {
    if (kind == Identity) {
      P.takeAll();
      return;
    }
    if (kind != General || !decomposed)
      return;
    if (wellConditioned) {
      const Eigen::Index m = Jh.rows();
      for (Eigen::Index k = 0; k < m; ++k) {
        tmp.noalias() = Jh.transpose().lazyProduct(Linv3.row(k).head(m).transpose());
        P.take(tmp);
      }
      return;
    }
    for (Eigen::Index k = 0; k < s2.size(); ++k)
      if (std::sqrt(std::max(0.0, s2[k])) >= o.rankTolerance) {
        tmp.noalias() = Jh.transpose().lazyProduct(U.col(k) / std::sqrt(s2[k]));
        P.take(tmp);
      }
  }
};

} // namespace

/// The working memory of step(), kept between calls so that an iteration allocates little.
struct IKSolver::Workspace
{
  NullSpace P;
  LevelSolver level;
  Eigen::VectorXd dq, delta, candidate, restore, savedDq, e, res, rest, cp, dxt;
  Eigen::VectorXd q0, move; ///< the last step's start and its scaled task part
  Eigen::VectorXd before;   ///< solve(): the posture before the last step
  Eigen::VectorXd resid;    ///< evaluate(): a task's dx
  Eigen::MatrixXd Jt;
  std::vector<std::pair<int, int>> order; ///< (level, task index), sorted
  // Per level, highest priority first (only the first `levels` entries are in use):
  std::vector<Eigen::MatrixXd> J;
  std::vector<Eigen::VectorXd> dx;
  std::vector<char> identity;   ///< the level is one posture task on every active DOF, in order
  std::vector<double> goalNorm; ///< |dx| of the level before solve()'s scalings
  std::vector<Row> rows;        ///< the hard constraints, linearized
  std::vector<char> inSet;      ///< rows in the working set
  std::vector<int> enteredAt;   ///< level at which a row joined it (-1: before the tasks)
  // The equalities' initialization:
  std::vector<size_t> eq;
  Eigen::MatrixXd C, G, Linv, LC;
  Eigen::VectorXd rc, y;
  Eigen::LLT<Eigen::MatrixXd> llt;
};

IKSolver::IKSolver(const Model& model, SolverOptions options)
  : model_(model), options_(options), data_(model), ws_(std::make_unique<Workspace>())
{
}

IKSolver::~IKSolver() = default;

namespace {

/// Puts one constraint row (c dq = r) into the working set at the current point of the
/// recursion: dq moves onto it within the null space P of everything above, and P loses its
/// direction. Returns false when P leaves the row no freedom (it is then left out).
template<typename RowT>
bool insertRow(const RowT& row,
               NullSpace& P,
               Eigen::VectorXd& dq,
               double tolerance,
               Eigen::VectorXd& cp)
{
  // P c (P is symmetric); for a joint limit, c = sign e_j and P c = sign (e_j - W W_j^T).
  if (row.bound < 0) {
    cp = P.apply(row.c.transpose());
  } else if (P.allTaken) {
    cp.setZero(P.dim());
  } else {
    if (P.k == 0)
      cp.setZero(P.dim());
    else
      cp.noalias() = P.W.leftCols(P.k) * P.W.row(row.bound).head(P.k).transpose();
    cp *= -row.sign;
    cp[row.bound] += row.sign;
  }
  const double n2 = cp.squaredNorm();
  const double r = row.r;
  if (n2 < tolerance * tolerance)
    return std::abs(row.dot(dq) - r) < 1e-9; // already implied by the rows above
  dq += cp * ((r - row.dot(dq)) / n2);
  P.take(cp / std::sqrt(n2));
  return true;
}

} // namespace

StepReport IKSolver::step(const IKProblem& pb, Eigen::VectorXd& q, double dt)
{
  StepReport rep;
  const std::vector<int>& act = pb.activeDofs;
  const Eigen::Index na = static_cast<Eigen::Index>(act.size());
  kinematics(pb, q);
  q = data_.q;
  time_ += dt;
  rep.time = time_;
  activeIds_.clear(); // none, unless the working set below has some
  if (na == 0)
    return rep;

  // Task levels, highest priority first; within a level the tasks in their order. The
  // working memory is the solver's, kept between steps.
  Workspace& ws = *ws_;
  std::vector<std::pair<int, int>>& order = ws.order;
  order.clear();
  for (size_t i = 0; i < pb.tasks.size(); ++i)
    order.emplace_back(pb.tasks[i].level, static_cast<int>(i));
  std::sort(order.begin(), order.end());
  std::vector<Eigen::MatrixXd>& J = ws.J;
  std::vector<Eigen::VectorXd>& dx = ws.dx;
  std::vector<char>& identity = ws.identity;
  std::vector<double>& goalNorm = ws.goalNorm;
  size_t levels = 0;
  for (size_t first = 0, last; first < order.size(); first = last) {
    int rows = 0;
    for (last = first; last < order.size() && order[last].first == order[first].first; ++last)
      rows += pb.tasks[static_cast<size_t>(order[last].second)].rows();
    if (J.size() <= levels) {
      J.emplace_back();
      dx.emplace_back();
      identity.push_back(0);
      goalNorm.push_back(0.0);
    }
    Eigen::MatrixXd& Jl = J[levels];
    Eigen::VectorXd& dl = dx[levels];
    Jl.resize(rows, na);
    dl.resize(rows);
    int r = 0;
    double goal2 = 0.0;
    for (size_t i = first; i < last; ++i) {
      const Task& t = pb.tasks[static_cast<size_t>(order[i].second)];
      t.evaluate(model_, data_, act, ws.Jt, ws.dxt); // the active DOFs' columns
      goal2 += ws.dxt.squaredNorm();
      Jl.middleRows(r, t.rows()) = ws.Jt;
      dl.segment(r, t.rows()) = taskScale_ * (t.optional ? optionalScale_ : 1.0) * ws.dxt;
      r += t.rows();
    }
    const Task& only = pb.tasks[static_cast<size_t>(order[first].second)];
    goalNorm[levels] = std::sqrt(goal2);
    identity[levels] = last - first == 1 && only.type == TaskType::Posture && only.weight == 1.0 &&
                       only.onlyDofs.empty() && only.dofs == act;
    ++levels;
  }

  // Hard constraints, linearized at q: c dq (=|<=) r.
  std::vector<Row>& rows = ws.rows;
  rows.clear();
  for (const LinearConstraint& lc : pb.constraints) {
    Row row{ Eigen::RowVectorXd(na),
             lc.b - lc.c.dot(q),
             lc.equality,
             Row::User,
             static_cast<int>(&lc - pb.constraints.data()) };
    for (Eigen::Index j = 0; j < na; ++j)
      row.c[j] = lc.c[act[static_cast<size_t>(j)]];
    rows.push_back(std::move(row));
  }
  if (pb.jointLimits) {
    for (Eigen::Index j = 0; j < na; ++j) {
      const int k = act[static_cast<size_t>(j)];
      const Dof& dof = model_.dofs()[static_cast<size_t>(k)];
      Row up{ Eigen::RowVectorXd(), dof.upper - q[k], false, Row::Upper, k };
      up.bound = static_cast<int>(j);
      up.sign = 1.0;
      Row lo{ Eigen::RowVectorXd(), q[k] - dof.lower, false, Row::Lower, k };
      lo.bound = static_cast<int>(j);
      lo.sign = -1.0;
      rows.push_back(std::move(up));
      rows.push_back(std::move(lo));
    }
  }
  if (!pb.supports.empty()) {
    Eigen::MatrixXd Jp, Jw;
    for (const auto& [seg, pose] : pb.supports) {
      const Eigen::Isometry3d& T = data_.pose[static_cast<size_t>(seg)];
      pointJacobian(model_, data_, seg, T.translation(), act, Jp);
      angularJacobian(model_, data_, seg, act, Jw);
      const Eigen::Vector3d dp = pose.translation() - T.translation();
      const Eigen::Vector3d dr = rotationError(pose.linear() * T.linear().transpose());
      for (int part = 0; part < 2; ++part) {
        const Eigen::MatrixXd& Ja = part == 0 ? Jp : Jw;
        for (int a = 0; a < 3; ++a) {
          if (Ja.row(a).squaredNorm() < 1e-20)
            continue; // the chain does not move this support: nothing to hold
          rows.push_back(Row{ Ja.row(a), part == 0 ? dp[a] : dr[a], true, Row::Support, seg });
        }
      }
    }
  }
  if (pb.supportPolygon.size() >= 3) {
    std::vector<Eigen::Vector2d> normals;
    std::vector<double> offsets;
    hullEdges(convexHull(pb.supportPolygon), normals, offsets);
    Eigen::MatrixXd Jca;
    comJacobian(model_, data_, act, Jca);
    const Eigen::Vector2d p(data_.com.x(), data_.com.z());
    for (size_t i = 0; i < normals.size(); ++i) {
      const Eigen::Vector2d& nrm = normals[i];
      Row row{ nrm.x() * Jca.row(0) + nrm.y() * Jca.row(2),
               offsets[i] - pb.balanceMargin - nrm.dot(p),
               false,
               Row::Balance,
               static_cast<int>(i) };
      rows.push_back(std::move(row));
    }
  }

  for (Row& row : rows)
    if (row.bound < 0)
      row.norm = row.c.norm();

  // Initialization with the equalities (seed §5.2.2): dq0 = C+ (b - C q), P = I - C+ C.
  Eigen::VectorXd& dq = ws.dq;
  Eigen::VectorXd& delta = ws.delta;
  Eigen::VectorXd& candidate = ws.candidate;
  Eigen::VectorXd& restore = ws.restore; // the equalities' own increment
  dq.setZero(na);
  delta.resize(na);
  candidate.resize(na);
  restore.setZero(na);
  NullSpace& P = ws.P;
  P.reset(na);
  std::vector<char>& inSet = ws.inSet;
  inSet.assign(rows.size(), 0);
  {
    std::vector<size_t>& eq = ws.eq;
    eq.clear();
    for (size_t i = 0; i < rows.size(); ++i)
      if (rows[i].equality)
        eq.push_back(i);
    if (!eq.empty()) {
      Eigen::MatrixXd& C = ws.C;
      Eigen::VectorXd& rc = ws.rc;
      const Eigen::Index ne = static_cast<Eigen::Index>(eq.size());
      C.resize(ne, na);
      rc.resize(ne);
      for (size_t i = 0; i < eq.size(); ++i) {
        C.row(static_cast<Eigen::Index>(i)) = rows[eq[i]].c;
        rc[static_cast<Eigen::Index>(i)] = rows[eq[i]].r;
        inSet[eq[i]] = 1;
      }
      ws.G.noalias() = C.lazyProduct(C.transpose());
      // Independent equalities (the supports, as a rule): the Cholesky factor G = L L^T gives
      // dq0 = C^T L^-T L^-1 rc, and the rows of L^-1 C are an orthonormal basis of what they
      // take. When G's smallest eigenvalue (at least 1 / |L^-1|_F^2) is not clearly positive,
      // the eigen-decomposition leaves the dependent directions out.
      const double traceInv = choleskyTraceInverse(ws.G, ne, ws.llt, ws.Linv);
      if (std::isfinite(traceInv) && traceInv * 1e-8 < 1.0) {
        ws.LC.noalias() = ws.Linv.triangularView<Eigen::Lower>() * C;
        ws.y.noalias() = ws.Linv.triangularView<Eigen::Lower>() * rc;
        dq.noalias() = ws.LC.transpose() * ws.y;
        for (Eigen::Index k = 0; k < ne; ++k)
          P.take(ws.LC.row(k).transpose());
      } else {
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(ws.G);
        const Eigen::VectorXd& s2 = eig.eigenvalues();
        const Eigen::MatrixXd& U = eig.eigenvectors();
        for (Eigen::Index k = 0; k < s2.size(); ++k) {
          if (!(s2[k] > options_.rankTolerance * options_.rankTolerance))
            continue;
          const Eigen::VectorXd v = C.transpose() * (U.col(k) / std::sqrt(s2[k]));
          dq += v * (U.col(k).dot(rc) / std::sqrt(s2[k]));
          P.take(v);
        }
      }
      rep.feasible = (C * dq - rc).cwiseAbs().maxCoeff() < 1e-7;
      if (!rep.feasible)
        rep.conflict = "the equality constraints";
      restore = dq;
    }
  }

  // Active set, level by level: an inequality that a level's increment would violate joins
  // the working set at that level, so it restricts that level and the ones below but never a
  // higher one; the level is then solved again (seed §5.2.2, made priority-aware).
  auto mostViolated = [&](const Eigen::VectorXd& x) {
    size_t worst = rows.size();
    double worstViolation = options_.constraintTolerance;
    for (size_t i = 0; i < rows.size(); ++i) {
      if (inSet[i])
        continue;
      const Row& row = rows[i];
      // A joint limit (|c| = 1) without the call of Row::dot.
      const double v = row.bound >= 0     ? row.sign * x[row.bound] - row.r
                       : row.norm < 1e-12 ? -1.0
                                          : (row.c.dot(x) - row.r) / row.norm;
      if (v > worstViolation) {
        worstViolation = v;
        worst = i;
      }
    }
    return worst;
  };
  auto rowName = [&](size_t i) { return constraintName(pb, rows[i].kind, rows[i].index); };
  rep.activeSetLoops = 0;
  // Constraints violated before any task (the equalities' initialization can cross them).
  for (size_t w;
       rep.activeSetLoops < options_.maxActiveSetLoops && (w = mostViolated(dq)) != rows.size();
       ++rep.activeSetLoops) {
    inSet[w] = 1;
    // A user constraint or a joint limit that the equalities (and the rows taken before it)
    // leave no freedom for, and that they violate by more than a linearization error, cannot
    // hold together with them: the hard constraints contradict each other.
    if (!insertRow(rows[w], P, dq, options_.rankTolerance, ws.cp) &&
        (rows[w].kind == Row::User || rows[w].bound >= 0) &&
        (rows[w].dot(dq) - rows[w].r) / std::max(rows[w].norm, 1e-300) > 1e-6 && rep.feasible) {
      rep.feasible = false;
      rep.conflict = rowName(w);
    }
  }
  const double errorScale = inSolve_ ? options_.dampingErrorScale : 0.0;
  LevelSolver& level = ws.level;
  // Warm start (solve() only): the joint limits that joined the working set at a level in
  // the previous iteration, and whose joint still sits on that limit, join it again before
  // the level is solved, instead of one solve of the level each. A warm limit that the level
  // would rather leave (its residual decreases when the joint moves off the limit) sends the
  // level back to the plain active-set loop.
  const bool warm = inSolve_ && options_.warmStartLimits && pb.jointLimits;
  const size_t firstBound = pb.constraints.size(); // rows: user, then 2 per active DOF
  std::vector<int>& enteredAt = ws.enteredAt;
  enteredAt.assign(rows.size(), -1);
  for (size_t l = 0; l < levels; ++l) {
    bool fresh = false; // delta is the increment for the current P and dq
    if (warm) {
      std::vector<std::pair<size_t, Eigen::Index>> spec; // row, its column of W (-1: none)
      const Eigen::Index savedK = P.k;
      Eigen::VectorXd& savedDq = ws.savedDq;
      savedDq = dq;
      for (const auto& [code, at] : warmLimits_) {
        if (at != static_cast<int>(l))
          continue;
        const size_t i = firstBound + static_cast<size_t>(code);
        if (i >= rows.size() || inSet[i] || rows[i].r > 1e-12)
          continue;
        inSet[i] = 1;
        enteredAt[i] = static_cast<int>(l);
        const Eigen::Index before = P.k;
        insertRow(rows[i], P, dq, options_.rankTolerance, ws.cp);
        spec.emplace_back(i, P.k > before ? P.k - 1 : -1);
      }
      if (!spec.empty()) {
        level.start(J[l], identity[l], P);
        ws.e.noalias() = dx[l] - J[l].lazyProduct(dq);
        level.increment(ws.e, P, options_, errorScale, goalNorm[l], delta);
        ws.candidate = dq + delta;
        ws.res.noalias() = dx[l] - J[l].lazyProduct(ws.candidate);
        bool release = false;
        for (const auto& [i, col] : spec)
          if (col >= 0 && ws.res.dot(J[l] * P.W.col(col)) < -1e-12)
            release = true;
        if (release) {
          P.k = savedK;
          dq = savedDq;
          for (const auto& sp : spec) {
            inSet[sp.first] = 0;
            enteredAt[sp.first] = -1;
          }
        } else {
          fresh = true;
        }
      }
    }
    if (!fresh)
      level.start(J[l], identity[l], P);
    for (;;) {
      if (!fresh) {
        ws.e.noalias() = dx[l] - J[l].lazyProduct(dq);
        level.increment(ws.e, P, options_, errorScale, goalNorm[l], delta);
      }
      fresh = false;
      candidate = dq + delta;
      const size_t w = mostViolated(candidate);
      if (w == rows.size() || rep.activeSetLoops >= options_.maxActiveSetLoops)
        break;
      ++rep.activeSetLoops;
      inSet[w] = 1;
      enteredAt[w] = static_cast<int>(l);
      // When the levels above leave this row no freedom it cannot be inserted; it is marked
      // all the same and the next violated row is tried.
      const Eigen::Index before = P.k;
      insertRow(rows[w], P, dq, options_.rankTolerance, ws.cp);
      if (P.k > before)
        level.taken(P);
    }
    // P and dq are those of the last increment: project with its decomposition.
    level.project(P, options_);
    dq += delta;
  }
  if (warm) {
    warmLimits_.clear();
    for (size_t i = firstBound; i < rows.size(); ++i)
      if (inSet[i] && rows[i].bound >= 0 && enteredAt[i] >= 0)
        warmLimits_.emplace_back(static_cast<int>(i - firstBound), enteredAt[i]);
  }
  // The names of the active inequalities; solve() keeps only their ids and names those of
  // its last iteration.
  activeIds_.clear();
  for (size_t i = 0; i < rows.size(); ++i)
    if (inSet[i] && !rows[i].equality) {
      if (inSolve_)
        activeIds_.emplace_back(rows[i].kind, rows[i].index);
      else
        rep.activeConstraints.push_back(rowName(i));
    }

  // Bounded step: per-iteration clamp and joint speed limit. The equalities' own increment
  // (restoring the supports from their linearization error, tiny) is always taken whole; the
  // rest is scaled uniformly, which keeps its direction and so the priorities. An inequality
  // that was already satisfied stays satisfied; one that the step had to push back onto its
  // boundary (c dq = r < 0) is then only partly restored this step, and is re-linearized at the
  // next one. That is what the simulation wants of the fatigue constraint: a small increment
  // compatible with the time step (seed §5.3.2), the tasks keeping up with it.
  Eigen::VectorXd& rest = ws.rest;
  rest = dq - restore;
  double scale = 1.0;
  auto limitScale = [&](double limit, bool revoluteOnly) {
    for (Eigen::Index j = 0; j < na; ++j) {
      if (revoluteOnly &&
          model_.dofs()[static_cast<size_t>(act[static_cast<size_t>(j)])].type != DofType::Revolute)
        continue;
      const double r = std::abs(rest[j]);
      if (r < 1e-300)
        continue;
      // |restore_j + s rest_j| <= limit for s in [0, scale].
      const double room = limit - std::abs(restore[j]);
      scale = std::min(scale, room > 0 ? room / r : 0.0);
    }
  };
  limitScale(options_.maxJointStep, false);
  if (std::isfinite(options_.maxJointSpeed) && dt > 0)
    limitScale(options_.maxJointSpeed * dt, true);
  dq = restore + scale * rest;
  ws.q0 = q;
  ws.move = scale * rest;
  for (Eigen::Index j = 0; j < na; ++j) {
    const int k = act[static_cast<size_t>(j)];
    q[k] += dq[j];
    if (pb.jointLimits) {
      const Dof& dof = model_.dofs()[static_cast<size_t>(k)];
      q[k] = std::min(std::max(q[k], dof.lower), dof.upper);
    }
  }
  rep.stepNorm = dq.norm();
  updateForwardKinematics(model_, data_, q, pb.root, needsMass(pb));
  q = data_.q;
  return rep;
}

void IKSolver::shorten(const IKProblem& pb, Eigen::VectorXd& q, double alpha)
{
  const Workspace& ws = *ws_;
  q = ws.q0;
  for (size_t j = 0; j < pb.activeDofs.size(); ++j) {
    const int k = pb.activeDofs[j];
    const Eigen::Index jj = static_cast<Eigen::Index>(j);
    q[k] += ws.restore[jj] + alpha * ws.move[jj];
    if (pb.jointLimits) {
      const Dof& dof = model_.dofs()[static_cast<size_t>(k)];
      q[k] = std::min(std::max(q[k], dof.lower), dof.upper);
    }
  }
  updateForwardKinematics(model_, data_, q, pb.root, needsMass(pb));
  q = data_.q;
}

std::string IKSolver::constraintName(const IKProblem& pb, int kind, int index) const
{
  switch (static_cast<Row::Kind>(kind)) {
    case Row::User:
      return pb.constraints[static_cast<size_t>(index)].name;
    case Row::Upper:
    case Row::Lower:
      return model_.dofs()[static_cast<size_t>(index)].name +
             (kind == Row::Upper ? " upper limit" : " lower limit");
    case Row::Support:
      return "support " + model_.segments()[static_cast<size_t>(index)].name;
    case Row::Balance:
      return "balance edge " + std::to_string(index);
  }
  return "?";
}

bool IKSolver::needsMass(const IKProblem& pb) const
{
  // Within solve(), the mass moments are kept up only for a CoM task or the balance polygon;
  // the posture a solve or a step returns always has them (data() describes it whole).
  if (!inSolve_ || pb.supportPolygon.size() >= 3)
    return true;
  for (const Task& t : pb.tasks)
    if (t.type == TaskType::CenterOfMass)
      return true;
  return false;
}

void IKSolver::kinematics(const IKProblem& pb, const Eigen::VectorXd& q)
{
  // Only what changed since the last FK is recomputed (the same result as a full one).
  updateForwardKinematics(model_, data_, q, pb.root, needsMass(pb));
}

SolveReport IKSolver::evaluate(const IKProblem& pb, const Eigen::VectorXd& q)
{
  SolveReport rep;
  evaluate(pb, q, rep);
  return rep;
}

void IKSolver::evaluate(const IKProblem& pb, const Eigen::VectorXd& q, SolveReport& rep)
{
  // Fills rep in place: solve() evaluates every iteration, and reuses the task reports' memory.
  kinematics(pb, q);
  rep.tasks.resize(pb.tasks.size());
  for (size_t i = 0; i < pb.tasks.size(); ++i) {
    const Task& t = pb.tasks[i];
    const double res = t.residual(model_, data_, ws_->resid);
    TaskReport& tr = rep.tasks[i];
    tr.name = t.name;
    tr.type = t.type;
    tr.level = t.level;
    tr.residual = res;
    tr.met = res <= t.tolerance;
  }
  double viol = 0.0;
  for (const LinearConstraint& lc : pb.constraints) {
    const double v = lc.c.dot(data_.q) - lc.b;
    viol = std::max(viol, lc.equality ? std::abs(v) : v);
  }
  if (pb.jointLimits)
    for (int k : pb.activeDofs) {
      const Dof& dof = model_.dofs()[static_cast<size_t>(k)];
      viol = std::max({ viol, data_.q[k] - dof.upper, dof.lower - data_.q[k] });
    }
  rep.maxConstraintViolation = viol;
  rep.supportDrift = 0.0;
  for (const auto& [seg, pose] : pb.supports)
    rep.supportDrift =
      std::max(rep.supportDrift,
               (data_.pose[static_cast<size_t>(seg)].translation() - pose.translation()).norm());
  rep.comInSupport = true;
  if (pb.supportPolygon.size() >= 3)
    rep.comInSupport =
      insideConvexPolygon(pb.supportPolygon, Eigen::Vector2d(data_.com.x(), data_.com.z()));
  rep.time = time_;
}

namespace {
/// Merit of a posture for solve(): the required tasks' residuals, higher levels weighing far
/// more, plus the drift of the supports and the violation of the hard constraints.
double merit(const IKProblem& pb, const SolveReport& r)
{
  int top = std::numeric_limits<int>::max();
  for (const Task& t : pb.tasks)
    if (!t.optional)
      top = std::min(top, t.level);
  double score = 0.0;
  for (size_t i = 0; i < r.tasks.size(); ++i)
    if (!pb.tasks[i].optional)
      score += r.tasks[i].residual * std::pow(1e-2, std::min(pb.tasks[i].level - top, 4));
  return score + r.supportDrift + std::max(0.0, r.maxConstraintViolation);
}
} // namespace

SolveReport IKSolver::solve(const IKProblem& pb, Eigen::VectorXd& q)
{
  // A solve depends only on its inputs, never on what this solver did before: the forward
  // kinematics left from the last solve is only updated, and updateForwardKinematics() gives
  // the bits a full computation would (Testing/Unit/TestKinematics.cxx checks it).
  const Eigen::VectorXd start = q;
  SolveReport best = solveOnce(pb, q);
  // Restart only when the highest required level is missed (a stall below it is the answer).
  int topLevel = std::numeric_limits<int>::max();
  for (const Task& t : pb.tasks)
    if (!t.optional)
      topLevel = std::min(topLevel, t.level);
  auto topMissed = [&](const SolveReport& r) {
    for (size_t i = 0; i < r.tasks.size(); ++i)
      if (!pb.tasks[i].optional && pb.tasks[i].level == topLevel && !r.tasks[i].met)
        return true;
    return false;
  };
  if (best.reason != StopReason::Stalled || options_.restarts <= 0 || !topMissed(best))
    return best;
  // DOFs that may be drawn at random: those that move neither a support nor the root relative
  // to each other (a random leg would tear a planted foot away).
  std::vector<int> free;
  for (int k : pb.activeDofs) {
    if (k < Model::kBaseDofs)
      continue;
    const int child =
      model_.joints()[static_cast<size_t>(model_.dofs()[static_cast<size_t>(k)].joint)].child;
    bool movesSupport = !pb.root.floating() && model_.isAncestorOrSelf(child, pb.root.segment);
    for (const auto& sp : pb.supports)
      movesSupport = movesSupport || model_.isAncestorOrSelf(child, sp.first);
    if (!movesSupport)
      free.push_back(k);
  }
  Eigen::VectorXd bestQ = q;
  int iterations = best.iterations;
  std::mt19937 rng(0x5eedu);
  for (int a = 1; a <= options_.restarts && !free.empty(); ++a) {
    Eigen::VectorXd qa = start;
    for (int k : free) {
      const Dof& d = model_.dofs()[static_cast<size_t>(k)];
      qa[k] = std::uniform_real_distribution<double>(d.lower, d.upper)(rng);
    }
    SolveReport r = solveOnce(pb, qa);
    iterations += r.iterations;
    const bool better = (topMissed(best) && !topMissed(r)) || merit(pb, r) < merit(pb, best);
    if (better) {
      best = r;
      bestQ = qa;
    }
    best.restarts = a;
    if (!topMissed(best))
      break;
  }
  best.iterations = iterations;
  q = bestQ;
  kinematics(pb, q); // data() describes the returned posture
  return best;
}

SolveReport IKSolver::solveOnce(const IKProblem& pb, Eigen::VectorXd& q)
{
  SolveReport rep;
  int noProgress = 0;
  double best = std::numeric_limits<double>::infinity();
  StepReport last;
  std::vector<std::pair<int, int>> lastIds; // active inequalities of the last iteration
  StopReason reason = StopReason::IterationCap;
  auto requiredMet = [&](const SolveReport& r) {
    for (size_t i = 0; i < r.tasks.size(); ++i)
      if (!pb.tasks[i].optional && !r.tasks[i].met)
        return false;
    return r.maxConstraintViolation <= 1e-9 && r.supportDrift <= 1e-5; // polished below
  };
  // Once the highest required level is met, the lower required ones get less patience
  // (options.lowerLevelPatience).
  int topLevel = std::numeric_limits<int>::max();
  for (const Task& t : pb.tasks)
    if (!t.optional)
      topLevel = std::min(topLevel, t.level);
  auto topMet = [&](const SolveReport& r) {
    for (size_t i = 0; i < r.tasks.size(); ++i)
      if (!pb.tasks[i].optional && pb.tasks[i].level == topLevel && !r.tasks[i].met)
        return false;
    return true;
  };
  auto topExcess = [&](const SolveReport& r) {
    double e = 0.0;
    for (size_t i = 0; i < r.tasks.size(); ++i)
      if (!pb.tasks[i].optional && pb.tasks[i].level == topLevel)
        e += std::max(0.0, r.tasks[i].residual - pb.tasks[i].tolerance);
    return e;
  };
  std::vector<double> excess; // of the accepted iterations, while the top level was never met
  bool topWasMet = false;
  // What the linearization promises the top level for the next step: its tasks' clamped steps.
  auto topResidual = [&](const SolveReport& r) {
    double e = 0.0;
    for (size_t i = 0; i < r.tasks.size(); ++i)
      if (!pb.tasks[i].optional && pb.tasks[i].level == topLevel)
        e += r.tasks[i].residual;
    return e;
  };
  auto topPromise = [&](const SolveReport& r) {
    double e = 0.0;
    for (size_t i = 0; i < r.tasks.size(); ++i)
      if (!pb.tasks[i].optional && pb.tasks[i].level == topLevel)
        e += std::min(pb.tasks[i].gain * r.tasks[i].residual, pb.tasks[i].maxStep);
    return e * taskScale_;
  };
  taskScale_ = 1.0;
  optionalScale_ = 1.0;
  inSolve_ = true;
  warmLimits_.clear();
  evaluate(pb, q, rep);
  double current = merit(pb, rep);
  int it = 0;
  for (; it < options_.maxIterations; ++it) {
    if (requiredMet(rep)) {
      reason = StopReason::Converged;
      break;
    }
    Eigen::VectorXd& before = ws_->before;
    before = q;
    const double topBefore = topResidual(rep), promised = topPromise(rep);
    last = step(pb, q, options_.dt);
    lastIds = activeIds_;
    if (!last.feasible) {
      reason = StopReason::Infeasible;
      ++it;
      evaluate(pb, q, rep);
      break;
    }
    evaluate(pb, q, rep);
    const double next = merit(pb, rep);
    double next2 = next, promise = promised;
    if (next > current && taskScale_ > options_.minTaskScale) {
      // Worse: first try shorter steps along the same direction (uniform scaling keeps the
      // priorities and the satisfied inequalities; it costs a forward kinematics, not a step).
      bool shorter = false;
      for (double alpha = 0.5; options_.backtrack && alpha >= 0.25 && !shorter; alpha *= 0.5) {
        shorten(pb, q, alpha);
        evaluate(pb, q, rep);
        next2 = merit(pb, rep);
        if (next2 <= current) {
          shorter = true;
          taskScale_ = std::max(options_.minTaskScale, taskScale_ * alpha);
          promise *= alpha;
        }
      }
      if (!shorter) {
        q = before; // take the step back and ask the tasks for less
        taskScale_ *= 0.5;
        optionalScale_ *= 0.5;
        evaluate(pb, q, rep);
        continue;
      }
    }
    current = next2;
    taskScale_ = std::min(1.0, taskScale_ * 1.5);
    // The optional tasks move the body in the top level's null space, to first order only:
    // large null-space steps cost the top level second-order errors that it then chases. When
    // the top level got less than half of what its linearization promised, the optional tasks
    // are asked for less; when it got it, for more again.
    if (options_.optionalTaskDamping) {
      if (topBefore - topResidual(rep) < 0.5 * promise)
        optionalScale_ *= 0.5;
      else
        optionalScale_ = std::min(1.0, optionalScale_ * 1.5);
    }
    const bool patient = !topMet(rep);
    // Only a top level that was never met is extrapolated (an unreachable target); one that a
    // lower level drags slightly off again is left to the stall rule.
    topWasMet = topWasMet || !patient;
    if (!topWasMet && options_.projectedProgressFactor > 0) {
      excess.push_back(topExcess(rep));
      const size_t K = static_cast<size_t>(std::max(1, options_.stallIterations));
      if (excess.size() > K) {
        const double rate = (excess[excess.size() - 1 - K] - excess.back()) / double(K);
        const double left = double(options_.maxIterations - (it + 1));
        if (excess.back() > options_.projectedProgressFactor * std::max(0.0, rate) * left) {
          reason = StopReason::Stalled;
          ++it;
          break;
        }
      }
    }
    if (current <
        best * (1.0 - (patient ? options_.progressTolerance : options_.lowerLevelProgress))) {
      best = current;
      noProgress = 0;
    } else if (++noProgress >= (patient ? options_.stallIterations : options_.lowerLevelPatience)) {
      reason = StopReason::Stalled;
      ++it;
      break;
    }
    if (last.stepNorm < options_.stallStep) {
      reason = StopReason::Stalled;
      ++it;
      break;
    }
  }
  // Polish: with the tasks asking for nothing, a few steps bring the supports and the
  // equalities back onto their linearization's fixed point (first-order neutral for the tasks).
  taskScale_ = 0.0;
  for (int polish = 0; polish < 5 && reason != StopReason::Infeasible &&
                       (rep.supportDrift > 1e-9 || rep.maxConstraintViolation > 1e-9);
       ++polish) {
    step(pb, q, 0.0);
    evaluate(pb, q, rep);
  }
  taskScale_ = 1.0;
  optionalScale_ = 1.0;
  inSolve_ = false;
  kinematics(pb, q); // the mass moments of the final posture, if they were left out
  SolveReport out = rep;
  out.reason = reason;
  out.iterations = it;
  out.activeConstraints.clear();
  for (const auto& [kind, index] : lastIds)
    out.activeConstraints.push_back(constraintName(pb, kind, index));
  if (reason == StopReason::Infeasible)
    out.conflict = last.conflict;
  return out;
}

} // namespace fik
