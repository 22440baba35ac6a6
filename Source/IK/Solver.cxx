#include "IK/Solver.h"

#include "IK/detail/ActiveSet.h"
#include "IK/detail/ConstraintRows.h"
#include "IK/detail/LevelSolver.h"
#include "IK/detail/StepLimits.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

namespace fik {

double levelBandViolation(const LevelBand& band, const Data& data)
{
  const double gy = (data.pose[static_cast<size_t>(band.segment)].linear() * band.axis).y();
  return std::asin(std::clamp(std::abs(gy), 0.0, 1.0)) - band.maxAngle;
}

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

IterationPhases& IterationPhases::operator+=(const IterationPhases& o)
{
  approach += o.approach;
  lowerLevels += o.lowerLevels;
  settling += o.settling;
  takenBack += o.takenBack;
  bounded += o.bounded;
  activeSetLoops += o.activeSetLoops;
  gained += o.gained;
  promised += o.promised;
  return *this;
}

bool SolveReport::allTasksMet() const
{
  return std::all_of(tasks.begin(), tasks.end(), [](const TaskReport& t) { return t.met; });
}

/// solve()'s state across its steps. It lives in the workspace, so that its lists keep their
/// storage from one solve to the next.
struct IKSolver::SolveMode
{
  double taskScale = 1.0;     ///< multiplies every task's dx (the trust region)
  double optionalScale = 1.0; ///< multiplies the optional tasks' dx
  /// The joint limits of the last step's working set, for the warm start of the next step.
  std::vector<detail::WarmLimit> warmLimits;
  std::vector<std::pair<int, int>> activeIds; ///< the last step's active inequalities (kind, index)
  /// Back to the start of a solve.
  void reset()
  {
    taskScale = 1.0;
    optionalScale = 1.0;
    warmLimits.clear();
  }
  /// A step taken back: the tasks are asked for less (a simple trust region that stops the
  /// active set from chattering).
  void rejected()
  {
    taskScale *= 0.5;
    optionalScale *= 0.5;
  }
  /// An accepted step, which gave the top level `gained` of the `promised` decrease of its
  /// residual: the task steps grow back. The optional tasks move the body in the top level's
  /// null space, to first order only: large null-space steps cost the top level second-order
  /// errors that it then chases. When the top level got less than half of what its
  /// linearization promised, the optional tasks are asked for less; when it got it, for more
  /// again (SolverOptions::optionalTaskDamping).
  void accepted(const SolverOptions& o, double gained, double promised)
  {
    taskScale = std::min(1.0, taskScale * 1.5);
    if (o.optionalTaskDamping) {
      if (gained < 0.5 * promised)
        optionalScale *= 0.5;
      else
        optionalScale = std::min(1.0, optionalScale * 1.5);
    }
  }
};

/// The working memory of step(), kept between calls so that an iteration allocates little:
/// one member per phase (Source/IK/detail).
struct IKSolver::Workspace
{
  SolveMode mode;                     ///< solve()'s state
  detail::TaskLevels levels;          ///< the tasks, linearized and stacked by level
  std::vector<detail::Row> rows;      ///< the hard constraints, linearized
  detail::ActiveSet active;           ///< the working set, the null space and the step so far
  detail::StepLimits limits;          ///< the bounded step taken
  Eigen::VectorXd before;             ///< solve(): the posture before the last step
  std::vector<Eigen::VectorXd> resid; ///< evaluate(): each task's dx (sized once per task)
  Eigen::VectorXd scale;              ///< step(): the active DOFs' d_j = w_j^-1/2
  const Eigen::VectorXd noScale;      ///< step(): the empty scale of an unweighted problem
};

IKSolver::IKSolver(const Model& model, SolverOptions options)
  : model_(model), options_(options), data_(model), ws_(std::make_unique<Workspace>())
{
}

IKSolver::~IKSolver() = default;

// One iteration, in phases (each in Source/IK/detail): the task levels and the hard
// constraints linearized at q; the working set started from the equalities, which give the
// null space the tasks work in; the inequalities violated before any task; the levels solved
// in priority order with the active-set loop; the bounded step taken.
StepReport IKSolver::step(const IKProblem& pb, Eigen::VectorXd& q, double dt)
{
  return step(pb, q, dt, nullptr);
}

StepReport IKSolver::step(const IKProblem& pb, Eigen::VectorXd& q, double dt, SolveMode* mode)
{
  StepReport rep;
  const bool inSolve = mode != nullptr;
  kinematics(pb, q, inSolve);
  q = data_.q;
  time_ += dt;
  rep.time = time_;
  if (inSolve)
    mode->activeIds.clear(); // none, unless the working set below has some
  if (pb.activeDofs.empty())
    return rep;
  Workspace& ws = *ws_;
  detail::ActiveSet& active = ws.active;

  // 0. Joint weights: the step is solved in y = D^-1 dq, D = W^-1/2, where the plain
  // least-norm solution is the weighted one in dq (IKProblem::dofWeights).
  const bool weighted = pb.dofWeights.size() == model_.numDofs();
  if (weighted) {
    ws.scale.resize(static_cast<Eigen::Index>(pb.activeDofs.size()));
    for (size_t j = 0; j < pb.activeDofs.size(); ++j)
      ws.scale[static_cast<Eigen::Index>(j)] = 1.0 / std::sqrt(pb.dofWeights[pb.activeDofs[j]]);
  }
  const Eigen::VectorXd& scale = weighted ? ws.scale : ws.noScale;
  // 1. Task levels (LevelSolver.h) and 2. constraint rows (ConstraintRows.h), linearized at q.
  ws.levels.build(
    model_, data_, pb, inSolve ? mode->taskScale : 1.0, inSolve ? mode->optionalScale : 1.0, scale);
  detail::linearizeConstraints(model_, data_, pb, q, ws.rows);
  if (weighted)
    detail::scaleRows(scale, ws.rows);
  // 3. Null space: the working set starts from the equalities (NullSpace.h); the inequalities
  // that start crosses join it before any task.
  active.start(
    ws.rows, static_cast<Eigen::Index>(pb.activeDofs.size()), options_.rankTolerance, rep);
  active.enforce(model_, pb, ws.rows, options_, rep);
  // 4. Level solve with the active set, level by level (ActiveSet.h, LevelSolver.h).
  const bool warm = inSolve && options_.warmStartLimits && pb.jointLimits;
  active.solveLevels(ws.levels,
                     pb,
                     ws.rows,
                     options_,
                     inSolve ? options_.dampingErrorScale : 0.0,
                     warm ? &mode->warmLimits : nullptr,
                     rep);
  if (warm)
    active.warmLimitsOf(pb, ws.rows, mode->warmLimits);
  // The active inequalities: solve() keeps only their ids and names those of its last
  // iteration.
  if (inSolve)
    active.activeInequalities(ws.rows, mode->activeIds);
  else
    active.activeInequalities(model_, pb, ws.rows, rep.activeConstraints);

  // 5. Step limits: the bounded step is taken (StepLimits.h), back in joint coordinates.
  if (weighted) {
    active.dq.array() *= scale.array();
    active.restore.array() *= scale.array();
  }
  rep.stepScale = ws.limits.take(model_, pb, options_, dt, active.restore, active.dq, q);
  rep.stepNorm = active.dq.norm();
  updateForwardKinematics(model_, data_, q, pb.root, needsMass(pb, inSolve));
  q = data_.q;
  return rep;
}

void IKSolver::shorten(const IKProblem& pb, Eigen::VectorXd& q, double alpha)
{
  ws_->limits.shorten(model_, pb, ws_->active.restore, alpha, q);
  updateForwardKinematics(model_, data_, q, pb.root, needsMass(pb, true));
  q = data_.q;
}

bool IKSolver::needsMass(const IKProblem& pb, bool inSolve) const
{
  // Within solve(), the mass moments are kept up only for a CoM task or the balance polygon;
  // the posture a solve or a step returns always has them (data() describes it whole).
  if (!inSolve || pb.supportPolygon.size() >= 3)
    return true;
  for (const Task& t : pb.tasks)
    if (t.type == TaskType::CenterOfMass)
      return true;
  return false;
}

void IKSolver::kinematics(const IKProblem& pb, const Eigen::VectorXd& q, bool inSolve)
{
  // Only what changed since the last FK is recomputed (the same result as a full one).
  updateForwardKinematics(model_, data_, q, pb.root, needsMass(pb, inSolve));
}

SolveReport IKSolver::evaluate(const IKProblem& pb, const Eigen::VectorXd& q)
{
  SolveReport rep;
  evaluate(pb, q, rep, false);
  return rep;
}

void IKSolver::evaluate(const IKProblem& pb,
                        const Eigen::VectorXd& q,
                        SolveReport& rep,
                        bool inSolve)
{
  // Fills rep in place: solve() evaluates every iteration, and reuses the task reports' memory.
  kinematics(pb, q, inSolve);
  rep.tasks.resize(pb.tasks.size());
  ws_->resid.resize(pb.tasks.size());
  for (size_t i = 0; i < pb.tasks.size(); ++i) {
    const Task& t = pb.tasks[i];
    const double res = t.residual(model_, data_, ws_->resid[i]);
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
  for (const RotationRange& rr : pb.rotationRanges) {
    const RotationRangeState st = rotationRangeState(rr, data_);
    viol = std::max({ viol, st.lower - st.rho, st.rho - st.upper });
  }
  for (const LevelBand& band : pb.levelBands)
    viol = std::max(viol, levelBandViolation(band, data_));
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

/// The optional tasks' residuals, weighted as the posture tasks weigh them (the joint weights):
/// what the settling phase of solve() decreases.
double optionalMerit(const IKProblem& pb, const SolveReport& r)
{
  double score = 0.0;
  for (size_t i = 0; i < r.tasks.size(); ++i)
    if (pb.tasks[i].optional)
      score += r.tasks[i].residual;
  return score;
}

/// Every required task is met, and the constraints and supports hold (to the polish's
/// precision: solveOnce() polishes them at the end).
bool requiredMet(const IKProblem& pb, const SolveReport& r)
{
  for (size_t i = 0; i < r.tasks.size(); ++i)
    if (!pb.tasks[i].optional && !r.tasks[i].met)
      return false;
  return r.maxConstraintViolation <= 1e-9 && r.supportDrift <= 1e-5 && r.comInSupport;
}

/// The highest required level of a problem (the hand, in a reach) and the figures of its
/// tasks in a report that solve() watches.
struct TopLevel
{
  const IKProblem& pb;
  int level = std::numeric_limits<int>::max();

  explicit TopLevel(const IKProblem& problem) : pb(problem)
  {
    for (const Task& t : pb.tasks)
      if (!t.optional)
        level = std::min(level, t.level);
  }
  bool isTop(size_t i) const { return !pb.tasks[i].optional && pb.tasks[i].level == level; }
  /// Every task of the level is met.
  bool met(const SolveReport& r) const
  {
    for (size_t i = 0; i < r.tasks.size(); ++i)
      if (isTop(i) && !r.tasks[i].met)
        return false;
    return true;
  }
  /// Residual minus tolerance, summed over the level's tasks.
  double excess(const SolveReport& r) const
  {
    double e = 0.0;
    for (size_t i = 0; i < r.tasks.size(); ++i)
      if (isTop(i))
        e += std::max(0.0, r.tasks[i].residual - pb.tasks[i].tolerance);
    return e;
  }
  /// The residuals, summed over the level's tasks.
  double residual(const SolveReport& r) const
  {
    double e = 0.0;
    for (size_t i = 0; i < r.tasks.size(); ++i)
      if (isTop(i))
        e += r.tasks[i].residual;
    return e;
  }
  /// What the linearization promises the level for the next step at full task scale: its
  /// tasks' clamped steps.
  double promise(const SolveReport& r) const
  {
    double e = 0.0;
    for (size_t i = 0; i < r.tasks.size(); ++i)
      if (isTop(i))
        e += std::min(pb.tasks[i].gain * r.tasks[i].residual, pb.tasks[i].maxStep);
    return e;
  }
};

/// solveOnce()'s stall rules, applied after every accepted step (SolverOptions: stallIterations
/// and progressTolerance while the top level is not met, lowerLevelPatience and
/// lowerLevelProgress once it is, projectedProgressFactor, stallStep).
class StallRules
{
public:
  StallRules(const SolverOptions& o, const TopLevel& top) : o_(o), top_(top) {}
  /// After accepted iteration `it`, with the merit `current` of its posture, rep its report
  /// and stepNorm its |dq|: true when the solve has stalled.
  bool stalled(const SolveReport& rep, double current, double stepNorm, int it)
  {
    const bool patient = !top_.met(rep);
    // Only a top level that was never met is extrapolated (an unreachable target); one that a
    // lower level drags slightly off again is left to the stall rule.
    topWasMet_ = topWasMet_ || !patient;
    if (!topWasMet_ && o_.projectedProgressFactor > 0) {
      excess_.push_back(top_.excess(rep));
      const size_t K = static_cast<size_t>(std::max(1, o_.stallIterations));
      if (excess_.size() > K) {
        const double rate = (excess_[excess_.size() - 1 - K] - excess_.back()) / double(K);
        const double left = double(o_.maxIterations - (it + 1));
        if (excess_.back() > o_.projectedProgressFactor * std::max(0.0, rate) * left)
          return true;
      }
    }
    // Once the highest required level is met, the lower required ones get less patience.
    if (current < best_ * (1.0 - (patient ? o_.progressTolerance : o_.lowerLevelProgress))) {
      best_ = current;
      noProgress_ = 0;
    } else if (++noProgress_ >= (patient ? o_.stallIterations : o_.lowerLevelPatience)) {
      return true;
    }
    return stepNorm < o_.stallStep;
  }

private:
  const SolverOptions& o_;
  const TopLevel& top_;
  int noProgress_ = 0;
  double best_ = std::numeric_limits<double>::infinity();
  std::vector<double> excess_; ///< of the accepted iterations, while the top level was never met
  bool topWasMet_ = false;
};
} // namespace

SolveReport IKSolver::solve(const IKProblem& pb, Eigen::VectorXd& q)
{
  // A solve depends only on its inputs, never on what this solver did before: the forward
  // kinematics left from the last solve is only updated, and updateForwardKinematics() gives
  // the bits a full computation would (Testing/Unit/TestKinematics.cxx checks it).
  const Eigen::VectorXd start = q;
  SolveReport best = solveOnce(pb, q);
  // Restart only when the highest required level is missed (a stall below it is the answer).
  const TopLevel top(pb);
  if (best.reason != StopReason::Stalled || options_.restarts <= 0 || top.met(best))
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
  IterationPhases phases = best.phases;
  std::mt19937 rng(0x5eedu);
  for (int a = 1; a <= options_.restarts && !free.empty(); ++a) {
    Eigen::VectorXd qa = start;
    for (int k : free) {
      const Dof& d = model_.dofs()[static_cast<size_t>(k)];
      qa[k] = std::uniform_real_distribution<double>(d.lower, d.upper)(rng);
    }
    SolveReport r = solveOnce(pb, qa);
    iterations += r.iterations;
    phases += r.phases;
    const bool better = (!top.met(best) && top.met(r)) || merit(pb, r) < merit(pb, best);
    if (better) {
      best = r;
      bestQ = qa;
    }
    best.restarts = a;
    if (top.met(best))
      break;
  }
  best.iterations = iterations;
  best.phases = phases;
  q = bestQ;
  kinematics(pb, q, false); // data() describes the returned posture
  return best;
}

// One attempt of solve(): steps (each with solve()'s mode) until the required tasks are met or
// a stall rule or the cap stops it. A step that makes the merit worse is shortened
// (backtrack()) or taken back with smaller task steps; the accepted ones adapt the task
// scales (SolveMode::accepted()) and go through the stall rules; the supports and equalities
// are polished at the end (polish()).
SolveReport IKSolver::solveOnce(const IKProblem& pb, Eigen::VectorXd& q)
{
  SolveMode& mode = ws_->mode;
  mode.reset();
  const TopLevel top(pb);
  StallRules stall(options_, top);
  SolveReport rep;
  StepReport last;
  std::vector<std::pair<int, int>> lastIds; // active inequalities of the last iteration
  StopReason reason = StopReason::IterationCap;
  evaluate(pb, q, rep, true);
  double current = merit(pb, rep);
  const bool anyOptional =
    std::any_of(pb.tasks.begin(), pb.tasks.end(), [](const Task& t) { return t.optional; });
  IterationPhases phases;
  int settling = 0; // iterations since the required tasks were first met (0: not yet)
  double settleBest = std::numeric_limits<double>::infinity();
  int it = 0;
  for (; it < options_.maxIterations; ++it) {
    if (requiredMet(pb, rep)) {
      // Settling: the optional tasks go on while they still gain (SolverOptions).
      const double opt = optionalMerit(pb, rep);
      const bool gains = opt < settleBest * (1.0 - options_.settleProgress);
      settleBest = std::min(settleBest, opt);
      if (!anyOptional || settling >= options_.settleIterations || (settling > 0 && !gains)) {
        reason = StopReason::Converged;
        break;
      }
      ++settling;
      ++phases.settling;
      mode.taskScale = std::min(1.0, mode.taskScale * 1.5);
      mode.optionalScale = std::min(1.0, mode.optionalScale * 1.5);
      Eigen::VectorXd& before = ws_->before;
      before = q;
      const SolveReport kept = rep;
      last = step(pb, q, options_.dt, &mode);
      phases.activeSetLoops += last.activeSetLoops;
      lastIds = mode.activeIds;
      evaluate(pb, q, rep, true);
      if (!last.feasible || !requiredMet(pb, rep)) {
        // A settling step may cost the required tasks a second-order error: shorter ones,
        // else the last posture that met them is the answer.
        bool ok = false;
        for (double alpha = 0.5; last.feasible && alpha >= 0.125 && !ok; alpha *= 0.5) {
          shorten(pb, q, alpha);
          evaluate(pb, q, rep, true);
          ok = requiredMet(pb, rep);
        }
        if (!ok) {
          --phases.settling; // taken back: not an iteration (as `it` counts them)
          q = before;
          rep = kept;
          kinematics(pb, q, true);
          reason = StopReason::Converged;
          break;
        }
      }
      current = merit(pb, rep);
      continue;
    }
    Eigen::VectorXd& before = ws_->before;
    before = q;
    const double topBefore = top.residual(rep);
    double promise = top.promise(rep) * mode.taskScale;
    last = step(pb, q, options_.dt, &mode);
    phases.activeSetLoops += last.activeSetLoops;
    lastIds = mode.activeIds;
    const bool approaching = !top.met(rep);
    if (!last.feasible) {
      reason = StopReason::Infeasible;
      ++(approaching ? phases.approach : phases.lowerLevels);
      ++it;
      evaluate(pb, q, rep, true);
      break;
    }
    evaluate(pb, q, rep, true);
    double next = merit(pb, rep);
    if (next > current && mode.taskScale > options_.minTaskScale &&
        !backtrack(pb, q, current, mode, rep, next, promise)) {
      q = before; // take the step back and ask the tasks for less
      ++phases.takenBack;
      mode.rejected();
      evaluate(pb, q, rep, true);
      continue;
    }
    current = next;
    const double gained = topBefore - top.residual(rep);
    if (approaching) {
      ++phases.approach;
      phases.bounded += last.stepScale < 1.0 ? 1 : 0;
      phases.gained += gained;
      phases.promised += promise;
    } else {
      ++phases.lowerLevels;
    }
    mode.accepted(options_, gained, promise);
    if (stall.stalled(rep, current, last.stepNorm, it)) {
      reason = StopReason::Stalled;
      ++it;
      break;
    }
  }
  if (reason != StopReason::Infeasible)
    polish(pb, q, mode, rep);
  kinematics(pb, q, false); // the mass moments of the final posture, if they were left out
  SolveReport out = rep;
  out.reason = reason;
  out.iterations = it;
  out.phases = phases;
  out.activeConstraints.clear();
  for (const auto& [kind, index] : lastIds)
    out.activeConstraints.push_back(detail::constraintName(model_, pb, kind, index));
  if (reason == StopReason::Infeasible)
    out.conflict = last.conflict;
  return out;
}

bool IKSolver::backtrack(const IKProblem& pb,
                         Eigen::VectorXd& q,
                         double current,
                         SolveMode& mode,
                         SolveReport& rep,
                         double& next,
                         double& promise)
{
  // Shorter steps along the same direction: uniform scaling keeps the priorities and the
  // satisfied inequalities; it costs a forward kinematics, not a step.
  for (double alpha = 0.5; options_.backtrack && alpha >= 0.25; alpha *= 0.5) {
    shorten(pb, q, alpha);
    evaluate(pb, q, rep, true);
    next = merit(pb, rep);
    if (next <= current) {
      mode.taskScale = std::max(options_.minTaskScale, mode.taskScale * alpha);
      promise *= alpha;
      return true;
    }
  }
  return false;
}

void IKSolver::polish(const IKProblem& pb, Eigen::VectorXd& q, SolveMode& mode, SolveReport& rep)
{
  // With the tasks asking for nothing, a few steps bring the supports and the equalities back
  // onto their linearization's fixed point (first-order neutral for the tasks).
  mode.taskScale = 0.0;
  for (int polish = 0; polish < 5 && (rep.supportDrift > 1e-9 || rep.maxConstraintViolation > 1e-9);
       ++polish) {
    step(pb, q, 0.0, &mode);
    evaluate(pb, q, rep, true);
  }
}

} // namespace fik
