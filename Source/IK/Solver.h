// FatigueIK: prioritized inverse kinematics with hard constraints (thesis §5.2, §5.2.1, §5.2.2).
//
// Resolved motion-rate control: each iteration linearizes every task, x(q + dq) ~ x + J dq, and
// solves the levels in strict priority with the recursive null-space projector of Baerlocher &
// Boulic (2004): level i is solved in the null space of the hard constraints and of levels
// 1..i-1,
//
//     dq_i = dq_{i-1} + (J_i P_{i-1})^+_lambda (dx_i - J_i dq_{i-1}),
//     P_i  = P_{i-1} - (J_i P_{i-1})^+ (J_i P_{i-1}),
//
// with damped least squares per level whose damping grows only for singular values below a
// threshold (numerical filtering, Maciejewski 1990); the projector always uses the undamped
// pseudo-inverse. Hard constraints sit above every task: the working set W of active equality
// and inequality constraints initializes the recursion with dq_0 = C^+ (b - C q) and
// P_0 = I - C^+ C; inequalities (joint limits, user inequalities, the balance polygon, the
// fatigue constraint of the simulation) that the step would violate join W and the step is
// recomputed until none is violated (the active-set method of the thesis' §5.2.2).
//
// The implementation: Solver.cxx runs solve() and step(); step()'s phases live in IK/detail
// (internal, not installed): the task levels and one level's solver (LevelSolver.h), the
// constraint rows (ConstraintRows.h), the null space and the equalities' start (NullSpace.h),
// the working set and the recursion through the levels (ActiveSet.h), the bounded step
// (StepLimits.h).
#pragma once

#include "IK/Task.h"

#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace fik {

/// A hard constraint linear in the posture: c^T q = b, or c^T q <= b. Constraints whose
/// coefficients change with the posture (supports, balance) are re-linearized every iteration
/// internally; these are the user's fixed ones (joint couplings, the fatigue constraint...).
struct LinearConstraint
{
  std::string name;
  Eigen::VectorXd c; ///< numDofs coefficients
  double b = 0.0;
  bool equality = false;
};

/// Self-collision: two segments' volumes kept apart (IKProblem::clearances). Each volume is
/// its axis (in the segment's frame) with an equivalent radius (Kinematics/BodyVolume.h);
/// re-linearized at every iteration, the axes' closest points stay radiusA + radiusB apart
/// (once closer than that, at the start posture say, they may not come closer).
struct Clearance
{
  int segmentA = -1, segmentB = -1;
  Eigen::Vector3d a0 = Eigen::Vector3d::Zero(), a1 = Eigen::Vector3d::Zero();
  Eigen::Vector3d b0 = Eigen::Vector3d::Zero(), b1 = Eigen::Vector3d::Zero();
  double radiusA = 0.0, radiusB = 0.0;
  double activation = 0.05; ///< m: a row only when the surfaces are closer than this
};

/// A segment's long-axis rotation kept within a range that depends on the segment's elevation
/// (IKProblem::rotationRanges; the humerus': IK/ShoulderRhythm.h). The rotation rho and the
/// elevation beta are those of Kinematics/AxialRotation.h (axialRotation() of the segment,
/// reference, axis and twistAxis below: the swing-twist decomposition about the rest
/// posture). The range lower(beta) <= rho <= upper(beta) is piecewise linear in beta over the
/// table, and is re-linearized at every iteration (two hard inequalities, like the clearances).
struct RotationRange
{
  std::string name;
  int segment = -1;   ///< the segment turned and elevated (the humerus)
  int reference = -1; ///< the segment whose -y axis is elevation 0 (the thorax)
  Eigen::Vector3d axis = -Eigen::Vector3d::UnitY(); ///< long axis, segment frame, at rest along -y
  Eigen::Vector3d twistAxis = Eigen::Vector3d::UnitY(); ///< positive rho turns about it
  /// The table: increasing elevations (rad) from 0 to pi, and the range's ends there (rad).
  std::vector<double> elevation, lower, upper;
};

/// A rotation range's state at a posture (data: its forward kinematics): the rotation rho, the
/// elevation, the range's ends there and their slopes d/d(elevation), and the world vectors
/// whose dot products with the segment's angular velocity relative to the reference give the
/// rates of rho and of the elevation (zero at the charts' singular points).
struct RotationRangeState
{
  double rho = 0, elevation = 0, lower = 0, upper = 0, lowerSlope = 0, upperSlope = 0;
  Eigen::Vector3d turn = Eigen::Vector3d::Zero();  ///< d rho = turn . (w_segment - w_reference)
  Eigen::Vector3d raise = Eigen::Vector3d::Zero(); ///< d elevation = raise . (w_seg - w_ref)
};
RotationRangeState rotationRangeState(const RotationRange& range, const Data& data);

/// Tuning of the IK solver: damping, step limits, stopping rules (see Documentation/Method.md).
struct SolverOptions
{
  double dampingThreshold = 0.05; ///< singular value below which damping starts
  double maxDamping = 0.1;        ///< damping at a zero singular value
  /// The damping is scaled by min(1, |e| / dampingErrorScale), e the level's wanted change
  /// (m or rad): it fades as the level nears its goal. 0: constant damping. solve() only:
  /// step(dt) keeps the constant damping (its explicit-time steps are small already).
  double dampingErrorScale = 0.05;
  double rankTolerance = 1e-9; ///< singular values below this are rank deficiency
  double maxJointStep = 0.5;   ///< largest change of one DOF per iteration (rad or m)
  double maxJointSpeed = std::numeric_limits<double>::infinity(); ///< rad/s, applies in step(dt)
  double constraintTolerance = 1e-9; ///< violation of a linearized constraint that counts
  int maxIterations = 300;           ///< solve(): iteration cap
  int maxActiveSetLoops = 60;        ///< per iteration
  /// solve(): the joint limits active at a level in the previous iteration, whose joints still
  /// sit on them, join that level's working set at once (released again when the level would
  /// rather move off them); step(dt) alone always starts from an empty working set.
  bool warmStartLimits = true;
  double stallStep = 1e-9;         ///< solve(): |dq| below which the solver has stalled
  int stallIterations = 12;        ///< ... for that many iterations in a row, or this many
                                   ///< iterations without progress of the required tasks
  double progressTolerance = 1e-4; ///< relative decrease of the required residuals that counts
                                   ///< as progress
  /// solve(): while the highest required level is not met, its excess residual (residual
  /// minus tolerance, summed over its tasks) is extrapolated at its mean rate of decrease over
  /// the last stallIterations accepted iterations; when even that rate, kept up for every
  /// iteration left before the cap (times this factor), could not meet it, the solve stops as
  /// Stalled. Convergence near a reach boundary slows down, so the linear extrapolation is
  /// optimistic: the stop only ends early what the iteration cap would have ended short of the
  /// goal anyway. 0 disables.
  double projectedProgressFactor = 1.0;
  /// solve(): once every required task is met, the optional tasks (the rest posture, CoM
  /// centring, flexing legs) go on for up to this many iterations, while their weighted
  /// residual still falls by settleProgress (relative) per iteration and the required tasks
  /// stay met: the posture then minimizes the optional tasks' error among those that meet the
  /// required ones (the joint-displacement objective of the rest posture, with the joint
  /// weights), instead of being wherever the path to the goal left it. 0 disables.
  int settleIterations = 40;
  double settleProgress = 2e-3;
  /// solve(): when a step gives the highest required level less than half of what its
  /// linearization promised, the optional tasks' steps are halved (and grow back by 1.5 after
  /// a step that gave it): their null-space motion costs the top level second-order errors.
  bool optionalTaskDamping = true;
  /// Once the highest required level is met, the lower required levels (a gaze the chain
  /// cannot turn, say) stop the solve after this many iterations without a relative
  /// improvement of lowerLevelProgress: reach queries are about the hand, and a lower level
  /// that only creeps costs time. Set them to stallIterations / progressTolerance to minimize
  /// the lower levels as far as they go.
  int lowerLevelPatience = 4;
  double lowerLevelProgress = 1e-2;
  double dt = 0.01; ///< solve(): simulated time per iteration (s)
  /// solve(): a step that makes the required tasks worse is taken back and the task steps are
  /// halved (down to this fraction); good steps let them grow back (a simple trust region
  /// that stops the active set from chattering).
  double minTaskScale = 1.0 / 64.0;
  /// solve(): before a worse step is taken back, it is tried at half and a quarter of its
  /// length (a backtracking line search along the same direction).
  bool backtrack = true;
  /// solve(): when a solve stalls short of its required tasks, start again from this many
  /// other seeds (the start posture with the DOFs that move no support drawn at random within
  /// their limits, from a fixed-seed generator: deterministic), keeping the best answer (as
  /// TRAC-IK's restarts do). 0 disables.
  int restarts = 2;
};

/// A segment's axis held near the horizontal (a hard inequality, above every task): the angle
/// between the axis in the world and the horizontal plane stays within maxAngle (rad), turning
/// about the vertical and rotation about the axis left free. Strategies use it for a level
/// pelvis (crouch: no pelvic obliquity in a squat).
struct LevelBand
{
  std::string name;
  int segment = -1;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ(); ///< unit, segment frame
  double maxAngle = 0.0;                           ///< rad, in [0, pi/2)
};

/// How far a level band is from holding at the posture of data: the axis' angle to the
/// horizontal beyond maxAngle (rad; negative inside).
double levelBandViolation(const LevelBand& band, const Data& data);

/// Converged: every required task is met and the constraints hold; Stalled: the required
/// tasks stopped improving (a target out of reach, conflicting tasks); IterationCap;
/// Infeasible: the equality constraints contradict each other.
enum class StopReason
{
  Converged,
  Stalled,
  IterationCap,
  Infeasible
};
std::string toString(StopReason r);

/// What to solve. Build one per query; the solver does not keep it.
struct IKProblem
{
  Root root;                   ///< motion-flow root (kFloating: the base DOFs move)
  std::vector<int> activeDofs; ///< the DOFs the solver may move (a strategy's chain)
  std::vector<Task> tasks;
  std::vector<LinearConstraint> constraints;
  bool jointLimits = true;
  /// Supports: segments that keep a world pose (the feet when standing), as six hard equality
  /// constraints each, re-linearized at every iteration.
  std::vector<std::pair<int, Eigen::Isometry3d>> supports;
  /// Balance: the CoM's ground projection (x, z) stays inside this convex polygon (any
  /// orientation) shrunk by balanceMargin; empty: no balance constraint.
  std::vector<Eigen::Vector2d> supportPolygon;
  double balanceMargin = 0.01; ///< m
  /// Joint weights w_k of the weighted least-norm solution (one per model DOF, > 0; empty: all
  /// 1). Every level then minimizes dq^T W dq among its solutions, W = diag(w): a DOF of
  /// weight 10 moves about a tenth as much as one of weight 1 for the same task effect (the
  /// weighted pseudo-inverse J W^-1 J^T of Whitney 1969 and Zhang, Kuo & Chaffin 1998), and a
  /// posture task weighs its DOF k's error by w_k (a joint-displacement objective, as in
  /// Santos). The hard constraints hold as before.
  Eigen::VectorXd dofWeights;
  /// Self-collision pairs (hard inequalities, above every task).
  std::vector<Clearance> clearances;
  /// Long-axis rotation ranges that depend on elevation (hard inequalities, above every task):
  /// the humerus' (IK/ShoulderRhythm.h, shoulderRotationRanges()).
  std::vector<RotationRange> rotationRanges;
  /// Segment axes held near the horizontal (hard inequalities, above every task).
  std::vector<LevelBand> levelBands;
};

/// A task's state at the end of a solve.
struct TaskReport
{
  std::string name;
  TaskType type;
  int level;
  double residual; ///< m or rad
  bool met;
};

/// What one IK iteration did.
struct StepReport
{
  double time = 0.0; ///< simulated time after the step (s)
  int activeSetLoops = 0;
  double stepNorm = 0.0;  ///< |dq| taken
  double stepScale = 1.0; ///< the share of the task step taken within the joint-step bounds
  bool feasible = true;   ///< the working set could be satisfied
  std::string conflict;   ///< when not: the constraint that contradicts the ones before it
  std::vector<std::string> activeConstraints; ///< inequalities in the final working set
};

/// Where a solve's iterations went (over all attempts; for profiles: fatigueik_bench_reach
/// --stats). approach + lowerLevels + settling + takenBack = iterations.
struct IterationPhases
{
  /// steps while the highest required level was not met (accepted, or the last one when it
  /// was infeasible)
  int approach = 0;
  /// accepted steps with it met but another required task, a hard constraint (to 1e-9), a
  /// support or the balance not yet
  int lowerLevels = 0;
  int settling = 0; ///< steps of the optional tasks once everything required was met
  /// steps that made the required tasks worse, taken back (a settling step taken back at the
  /// end is in no phase: `iterations` leaves it out, though its rows entered count)
  int takenBack = 0;
  int bounded = 0; ///< approach steps cut short by the joint-step bound (or the speed limit)
  long activeSetLoops = 0; ///< over every step (StepReport::activeSetLoops): rows entered
  /// Over the approach steps: the highest required level's decrease of its residual, and what
  /// the linearization promised for it (the tasks' clamped steps times the task scale).
  double gained = 0.0, promised = 0.0;
  IterationPhases& operator+=(const IterationPhases& o);
};

/// How a solve ended, with the residuals and constraints at its final posture.
struct SolveReport
{
  StopReason reason = StopReason::IterationCap;
  int iterations = 0;                         ///< over all attempts
  IterationPhases phases;                     ///< where they went
  int restarts = 0;                           ///< attempts after the first
  double time = 0.0;                          ///< simulated time at the end (s)
  std::vector<TaskReport> tasks;              ///< residuals at the final posture
  std::vector<std::string> activeConstraints; ///< at the last iteration
  /// At the end: of the fixed constraints, the joint limits and the rotation ranges (rad)
  double maxConstraintViolation = 0;
  double supportDrift = 0;  ///< m, largest distance of a support from its pose
  bool comInSupport = true; ///< balance at the end (true without a polygon)
  std::string conflict;     ///< Infeasible: the constraint that contradicts the others
  bool allTasksMet() const;
};

/// The solver owns the working memory (a Data among it); use one per thread.
class IKSolver
{
public:
  explicit IKSolver(const Model& model, SolverOptions options = {});
  ~IKSolver();
  IKSolver(const IKSolver&) = delete;
  IKSolver& operator=(const IKSolver&) = delete;

  /// One iteration: advances simulated time by dt and moves q (in place; with a fixed root
  /// its base coordinates are rewritten to match). Joint speeds stay below
  /// options.maxJointSpeed.
  StepReport step(const IKProblem& problem, Eigen::VectorXd& q, double dt);
  /// Iterates step(options.dt) until every required task is met, the solver stalls, or the
  /// cap; restarts (options.restarts) when it stalls short.
  SolveReport solve(const IKProblem& problem, Eigen::VectorXd& q);

  /// Residuals and balance of the problem at q (does not move q).
  SolveReport evaluate(const IKProblem& problem, const Eigen::VectorXd& q);

  const Data& data() const { return data_; }
  double time() const { return time_; }
  void setTime(double t) { time_ = t; }
  const SolverOptions& options() const { return options_; }
  SolverOptions& options() { return options_; }
  const Model& model() const { return model_; }

private:
  struct Workspace;
  /// What solve() changes in the steps it takes (Solver.cxx); a step(dt) of the user's takes
  /// none (nullptr).
  struct SolveMode;
  StepReport step(const IKProblem& problem, Eigen::VectorXd& q, double dt, SolveMode* mode);
  SolveReport solveOnce(const IKProblem& problem, Eigen::VectorXd& q);
  /// solveOnce(): the last step made the merit worse than `current`; tries it at half and a
  /// quarter of its length (options.backtrack). True when one is no worse: q, rep, next (its
  /// merit) and promise (the top level's, scaled alike) are then that step's.
  bool backtrack(const IKProblem& problem,
                 Eigen::VectorXd& q,
                 double current,
                 SolveMode& mode,
                 SolveReport& rep,
                 double& next,
                 double& promise);
  /// solveOnce(): up to five steps with the tasks asking for nothing, while the supports
  /// drift or a constraint is violated.
  void polish(const IKProblem& problem, Eigen::VectorXd& q, SolveMode& mode, SolveReport& rep);
  /// evaluate() into rep (its residuals, violation, drift and balance; the rest untouched).
  /// inSolve: the mass moments only where needed (needsMass()).
  void evaluate(const IKProblem& problem, const Eigen::VectorXd& q, SolveReport& rep, bool inSolve);
  void kinematics(const IKProblem& problem, const Eigen::VectorXd& q, bool inSolve);
  bool needsMass(const IKProblem& problem, bool inSolve) const;
  /// solve(): replaces the last step by alpha times its task part (its equality part whole).
  void shorten(const IKProblem& pb, Eigen::VectorXd& q, double alpha);
  const Model& model_;
  SolverOptions options_;
  Data data_;
  double time_ = 0.0;
  std::unique_ptr<Workspace> ws_; ///< step()'s and solve()'s working memory
};

/// True when p lies inside the convex polygon shrunk by margin (any vertex order).
bool insideConvexPolygon(const std::vector<Eigen::Vector2d>& polygon,
                         const Eigen::Vector2d& p,
                         double margin = 0.0);
/// Convex hull (counter-clockwise in the (x, z) plane seen from above, +y) of points.
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);

} // namespace fik
