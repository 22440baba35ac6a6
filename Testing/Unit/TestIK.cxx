#include "Body/DefaultHuman.h"
#include "Common/Error.h"
#include "Common/Units.h"
#include "IK/Seat.h"
#include "IK/ShoulderRhythm.h"
#include "IK/Solver.h"
#include "IK/Strategy.h"
#include "Kinematics/BodyVolume.h"
#include "TestSupport.h"

#include <catch2/catch.hpp>

#include <random>

#include <Eigen/SVD>

using namespace fik;
using Catch::Matchers::Contains;

namespace {

using test::human;

std::vector<int> dofsOf(const Model& m, std::initializer_list<const char*> names)
{
  std::vector<int> out;
  for (const char* n : names)
    out.push_back(m.dofIndex(n));
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<int> arm7(const Model& m)
{
  return dofsOf(m,
                { "r_shoulder_flexion",
                  "r_shoulder_abduction",
                  "r_shoulder_rotation",
                  "r_elbow_flexion",
                  "r_elbow_pronation",
                  "r_wrist_flexion",
                  "r_wrist_deviation" });
}

/// A problem on the given DOFs with the pelvis fixed where it stands.
IKProblem fixedPelvisProblem(const Model& m, std::vector<int> dofs)
{
  Data d(m);
  forwardKinematics(m, d, m.zeroPosture());
  IKProblem p;
  p.root = fixSegment(d, m.rootSegment());
  p.activeDofs = std::move(dofs);
  return p;
}

Eigen::Vector3d gripAt(const Model& m, const Eigen::VectorXd& q)
{
  Data d(m);
  forwardKinematics(m, d, q);
  return sitePosition(m, d, m.siteIndex("r_grip"));
}

Eigen::VectorXd randomWithin(const Model& m, const std::vector<int>& dofs, std::mt19937& rng)
{
  Eigen::VectorXd q = m.zeroPosture();
  for (int k : dofs) {
    const Dof& d = m.dofs()[static_cast<size_t>(k)];
    q[k] = std::uniform_real_distribution<double>(d.lower, d.upper)(rng);
  }
  return q;
}

Eigen::MatrixXd activeColumns(const Eigen::MatrixXd& J, const std::vector<int>& dofs)
{
  Eigen::MatrixXd out(J.rows(), static_cast<Eigen::Index>(dofs.size()));
  for (size_t j = 0; j < dofs.size(); ++j)
    out.col(static_cast<Eigen::Index>(j)) = J.col(dofs[j]);
  return out;
}

} // namespace

TEST_CASE("a higher level is unaffected by a conflicting lower one, which is minimized",
          "[ik][priority]")
{
  const Model& m = human();
  const std::vector<int> dofs = arm7(m);
  std::mt19937 rng(5);
  const int forearm = m.segmentIndex("r_forearm");
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Vector3d hand = gripAt(m, randomWithin(m, dofs, rng));
    // Level 2 wants the elbow high above the shoulder: impossible with the hand where it is.
    Task elbow;
    elbow.type = TaskType::Position;
    elbow.name = "elbow";
    elbow.segment = forearm;
    elbow.target = Eigen::Vector3d(0.1, 2.2, 0.5);
    elbow.level = 2;

    IKProblem alone = fixedPelvisProblem(m, dofs);
    alone.tasks.push_back(positionTask(m, "r_grip", hand, 1));
    IKProblem both = alone;
    both.tasks.push_back(elbow);

    IKSolver solver(m);
    // Minimize the lower level as far as it goes (the defaults stop earlier, for speed).
    solver.options().lowerLevelPatience = solver.options().stallIterations;
    solver.options().lowerLevelProgress = solver.options().progressTolerance;
    // The lower level is minimized from the higher level's own solution, so the two
    // solutions lie on the same self-motion manifold (started elsewhere, the lower level could
    // settle in another local minimum, better or worse than qa's).
    Eigen::VectorXd qa = m.restPosture();
    const SolveReport ra = solver.solve(alone, qa);
    Eigen::VectorXd qb = qa;
    const SolveReport rb = solver.solve(both, qb);
    CAPTURE(trial, toString(rb.reason));
    CHECK(ra.tasks[0].residual < 1e-4);
    CHECK(rb.tasks[0].residual == Approx(ra.tasks[0].residual).margin(1e-4));
    CHECK_FALSE(rb.tasks[1].met);

    // The lower level is minimized in what the higher one leaves: its residual is no larger
    // than at the level-1-only solution, and its gradient projected on the null space of the
    // hand task (over the DOFs not at a limit) vanishes.
    const double e2alone = elbow.residual(m, [&] {
      Data d(m);
      forwardKinematics(m, d, qa, alone.root);
      return d;
    }());
    CHECK(rb.tasks[1].residual <= e2alone + 1e-9);
    Data d(m);
    forwardKinematics(m, d, qb, both.root);
    std::vector<int> free;
    for (int k : dofs) {
      const Dof& dof = m.dofs()[static_cast<size_t>(k)];
      if (qb[k] > dof.lower + 1e-6 && qb[k] < dof.upper - 1e-6)
        free.push_back(k);
    }
    Eigen::MatrixXd J1, J2;
    Eigen::VectorXd dx1, e2;
    both.tasks[0].evaluate(m, d, J1, dx1);
    Task raw = elbow;
    raw.maxStep = 1e9;
    raw.evaluate(m, d, J2, e2);
    const Eigen::MatrixXd A = activeColumns(J1, free), B = activeColumns(J2, free);
    const Eigen::MatrixXd N = Eigen::MatrixXd::Identity(A.cols(), A.cols()) -
                              A.completeOrthogonalDecomposition().pseudoInverse() * A;
    const Eigen::VectorXd g = N * B.transpose() * e2;
    CHECK(g.norm() < 1e-3 * std::max(1.0, (B.transpose() * e2).norm()));
  }
}

TEST_CASE("compatible tasks on several levels are all met", "[ik][priority]")
{
  const Model& m = human();
  const Strategy st = loadStrategy("direct");
  const ReachSetup setup(m, st, "upper-body", Hand::Right);
  IKProblem p = setup.problem(Eigen::Vector3d(0.45, 1.2, 0.25));
  p.tasks.push_back(positionTask(m, "l_grip", Eigen::Vector3d(0.35, 1.0, -0.3), 2));
  p.activeDofs = [&] {
    std::vector<int> a = setup.activeDofs();
    for (const char* n :
         { "l_shoulder_flexion", "l_shoulder_abduction", "l_shoulder_rotation", "l_elbow_flexion" })
      a.push_back(m.dofIndex(n));
    std::sort(a.begin(), a.end());
    return a;
  }();
  IKSolver solver(m);
  Eigen::VectorXd q = setup.startPosture();
  const SolveReport r = solver.solve(p, q);
  CHECK(r.reason == StopReason::Converged);
  for (size_t i = 0; i < r.tasks.size(); ++i) {
    CAPTURE(r.tasks[i].name);
    if (!p.tasks[i].optional)
      CHECK(r.tasks[i].met);
  }
  CHECK(r.tasks[0].residual < 5e-4); // hand
}

TEST_CASE("joint limits hold over 1000 random targets", "[ik][limits]")
{
  const Model& m = human();
  const Strategy st = loadStrategy("direct");
  const ReachSetup setup(m, st, "arm", Hand::Right);
  IKSolver solver(m);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> x(-0.6, 1.0), y(0.2, 2.4), z(-0.6, 1.0);
  int atLimit = 0, reached = 0;
  for (int i = 0; i < 1000; ++i) {
    const Eigen::Vector3d goal(x(rng), y(rng), z(rng));
    const ReachResult r = reach(solver, setup, goal);
    reached += r.reached;
    bool touched = false;
    for (int k : setup.activeDofs()) {
      const Dof& d = m.dofs()[static_cast<size_t>(k)];
      REQUIRE(r.posture[k] >= d.lower);
      REQUIRE(r.posture[k] <= d.upper);
      touched = touched || r.posture[k] <= d.lower + 1e-9 || r.posture[k] >= d.upper - 1e-9;
    }
    atLimit += touched;
  }
  // The limits were really in play (many targets push joints onto them), and the box holds
  // both reachable and unreachable targets.
  CHECK(atLimit > 200);
  CHECK(reached > 50);
  CHECK(reached < 950);
}

TEST_CASE("a user equality holds exactly and a user inequality holds", "[ik][constraints]")
{
  const Model& m = human();
  const Strategy st = loadStrategy("direct");
  const ReachSetup setup(m, st, "upper-body", Hand::Right);
  // Target in front at shoulder height: needs more shoulder flexion than the inequality allows.
  IKProblem p = setup.problem(Eigen::Vector3d(0.55, 1.45, 0.2));
  const int n = m.numDofs();
  LinearConstraint coupling{
    "lumbar-thoracic rotation coupling", Eigen::VectorXd::Zero(n), 0.0, true
  };
  coupling.c[m.dofIndex("vl5_rotation")] = 1.0;
  coupling.c[m.dofIndex("vt10_rotation")] = -2.0;
  LinearConstraint pron{ "pronation", Eigen::VectorXd::Zero(n), 0.3, true };
  pron.c[m.dofIndex("r_elbow_pronation")] = 1.0;
  LinearConstraint cap{ "shoulder flexion cap", Eigen::VectorXd::Zero(n), 0.0, false };
  cap.c[m.dofIndex("r_shoulder_flexion")] = 1.0;
  cap.c[m.dofIndex("r_shoulder_abduction")] = 0.5;
  IKSolver solver(m);
  // Without the cap the solution has c q = v; capping at v - 0.3 must bind.
  p.constraints = { coupling, pron };
  Eigen::VectorXd q = setup.startPosture();
  solver.solve(p, q);
  cap.b = cap.c.dot(q) - 0.3;
  p.constraints = { coupling, pron, cap };
  q = setup.startPosture();
  const SolveReport r = solver.solve(p, q);
  CHECK(std::abs(coupling.c.dot(q) - coupling.b) < 1e-9);
  CHECK(std::abs(pron.c.dot(q) - pron.b) < 1e-9);
  CHECK(cap.c.dot(q) <= cap.b + 1e-9);
  CHECK(cap.c.dot(q) == Approx(cap.b).margin(1e-6)); // it binds: the hand wants more
  CHECK(r.maxConstraintViolation < 1e-9);
  CHECK(std::find(r.activeConstraints.begin(), r.activeConstraints.end(), "shoulder flexion cap") !=
        r.activeConstraints.end());
  SECTION("a following solve with no active DOFs reports none of them")
  {
    // The active constraints of a step are cleared even when the step has nothing to move
    // (they named the last problem's constraints, out of this one's range).
    IKProblem still = p;
    still.activeDofs.clear();
    still.constraints.clear();
    Eigen::VectorXd q2 = setup.startPosture();
    const SolveReport r2 = solver.solve(still, q2);
    CHECK(r2.activeConstraints.empty());
  }
}

// A level band (IKProblem::levelBands; crouch's level pelvis): an orientation task asks the
// floating pelvis for 30 degrees of turn and 20 of obliquity; with the pelvis' left-right axis
// held within 5 degrees of the horizontal, the obliquity stops on the band's edge (the upper or
// the lower row, by the tilt's sign) while the turn, which the band leaves free, is met.
// Without the band both are met; a seed outside it comes back.
TEST_CASE("a level band holds a segment's axis near the horizontal and leaves its turn free",
          "[ik][constraints]")
{
  const Model& m = human();
  const int pelvis = m.rootSegment();
  IKProblem p;
  p.activeDofs = dofsOf(m, { "base_yaw", "base_tilt", "base_obliquity" });
  IKSolver solver(m);
  struct Answer
  {
    double tipDeg, headingDeg;
    SolveReport rep;
  };
  // Asks the floating pelvis for 30 degrees of turn and `obliquityDeg` about its x axis (positive
  // lowers the right hip: the z axis' tip goes down), from `seed`, with a band of bandDeg.
  const auto solveFor = [&](double obliquityDeg, double bandDeg, const Eigen::VectorXd& seed) {
    Task t;
    t.type = TaskType::Orientation;
    t.name = "pelvis pose";
    t.segment = pelvis;
    t.targetRotation = (Eigen::AngleAxisd(30 * kDegToRad, Eigen::Vector3d::UnitY()) *
                        Eigen::AngleAxisd(obliquityDeg * kDegToRad, Eigen::Vector3d::UnitX()))
                         .toRotationMatrix();
    t.tolerance = 1e-6;
    p.tasks = { t };
    p.levelBands.clear();
    if (bandDeg > 0)
      p.levelBands.push_back(
        { "pelvis_level", pelvis, Eigen::Vector3d::UnitZ(), bandDeg * kDegToRad });
    Eigen::VectorXd q = seed;
    Answer a;
    a.rep = solver.solve(p, q);
    Data d(m);
    forwardKinematics(m, d, q);
    const Eigen::Matrix3d R = d.pose[static_cast<size_t>(pelvis)].linear();
    a.tipDeg = std::asin(R.col(2).y()) * kRadToDeg; // the z axis' tip above the horizontal
    a.headingDeg = std::atan2(-R.col(0).z(), R.col(0).x()) * kRadToDeg;
    CAPTURE(obliquityDeg, bandDeg, a.tipDeg, a.headingDeg, a.rep.maxConstraintViolation);
    CHECK(a.rep.maxConstraintViolation <= 1e-9); // the rows aim 1e-7 inside the band
    return a;
  };
  const Eigen::VectorXd zero = m.zeroPosture();
  SECTION("without a band both the turn and the tilt are met")
  {
    const Answer a = solveFor(20, 0, zero);
    CHECK(a.rep.reason == StopReason::Converged);
    CHECK(a.tipDeg == Approx(-20.0).margin(1e-3));
    CHECK(a.headingDeg == Approx(30.0).margin(1e-3));
  }
  SECTION("the band stops the tilt at its edge, either way, and the turn is met")
  {
    for (const double sign : { 1.0, -1.0 }) {
      const Answer a = solveFor(20 * sign, 5, zero);
      CHECK(a.tipDeg == Approx(-5.0 * sign).margin(1e-3));
      CHECK(a.headingDeg == Approx(30.0).margin(0.5));
      const std::string row = sign > 0 ? "pelvis_level_lower" : "pelvis_level_upper";
      CAPTURE(row);
      CHECK(std::find(a.rep.activeConstraints.begin(), a.rep.activeConstraints.end(), row) !=
            a.rep.activeConstraints.end());
    }
  }
  SECTION("a seed outside the band is brought back into it")
  {
    Eigen::VectorXd seed = zero;
    seed[m.dofIndex("base_obliquity")] = 15 * kDegToRad; // the right hip 15 degrees high
    const Answer a = solveFor(0, 5, seed);
    CHECK(a.rep.reason == StopReason::Converged);
    CHECK(std::abs(a.tipDeg) < 1e-3);
  }
}

// The working set's start (ActiveSet::enforce, Method.md "Recovery of a violated re-linearized
// row"): a seed outside a rotation range, whose row asks for at most 0.1 rad per iteration, and
// a linear row (a user constraint) in its way. The rows both move the shoulder's rotation DOF
// alone (the arm at the side: the twist is the DOF), so whichever joins the working set first
// leaves the other no freedom. A linear row that way is a contradiction of the hard
// constraints (the step is infeasible); a re-linearized one is only left out of the step.
TEST_CASE("the active set's start: a re-linearized row's correction never makes a step infeasible",
          "[ik][constraints][rotation]")
{
  const Model& m = human();
  IKProblem p = fixedPelvisProblem(
    m, dofsOf(m, { "r_shoulder_flexion", "r_shoulder_abduction", "r_shoulder_rotation" }));
  std::vector<RotationRange> ranges = shoulderRotationRanges(m, p.activeDofs);
  REQUIRE(ranges.size() == 1);
  RotationRange& rr = ranges[0];
  rr.elevation = { 0.0 };
  rr.lower = { -30 * kDegToRad };
  rr.upper = { 30 * kDegToRad };
  p.rotationRanges = ranges;
  const int rot = m.dofIndex("r_shoulder_rotation");
  Eigen::VectorXd seed = m.zeroPosture();
  seed[rot] = -50 * kDegToRad; // 20 deg past the range's external end, within the DOF's limits
  LinearConstraint cap{ "rotation cap", Eigen::VectorXd::Zero(m.numDofs()), 0.0, false };
  cap.c[rot] = 1.0;
  IKSolver solver(m);
  Data d(m);
  // One step from the seed with the cap at capDeg: a feasible step that keeps the cap.
  Eigen::VectorXd q;
  const auto stepWithCap = [&](double capDeg) {
    cap.b = capDeg * kDegToRad;
    p.constraints = { cap };
    q = seed;
    const StepReport rep = solver.step(p, q, 0.01);
    CAPTURE(rep.conflict, q[rot] * kRadToDeg);
    CHECK(rep.feasible);
    CHECK(q[rot] <= cap.b + 1e-9);
    return rep;
  };
  SECTION("a violated linear row holds against the range's correction")
  {
    // rotation <= -52 deg: violated by 2 deg, less than the range's 0.1 rad (5.7 deg), which
    // made the range's row join first and the cap infeasible.
    stepWithCap(-52);
    CHECK(q[rot] == Approx(cap.b).margin(1e-9));
  }
  SECTION("a re-linearized row whose correction crosses a linear row waits")
  {
    // rotation <= -48 deg: satisfied at the seed, crossed by the range's 0.1 rad correction.
    const StepReport rep = stepWithCap(-48);
    // It waited (no task moves the rotation here, so it stays where the seed has it) and is not
    // reported among the step's active constraints.
    CHECK(q[rot] == Approx(seed[rot]).margin(1e-9));
    REQUIRE(!rr.name.empty());
    for (const std::string& name : rep.activeConstraints)
      CHECK(name.find(rr.name) == std::string::npos);
  }
  SECTION("a range and a linear row that contradict each other give no converged answer")
  {
    // The range wants rotation >= -30 deg, the cap <= -48: every step leaves the range's row
    // out, so the solve must end unconverged with the violation reported (not "converged").
    cap.b = -48 * kDegToRad;
    p.constraints = { cap };
    q = seed;
    const SolveReport r = solver.solve(p, q);
    CAPTURE(toString(r.reason), q[rot] * kRadToDeg, r.maxConstraintViolation);
    CHECK(r.reason != StopReason::Converged);
    CHECK(r.maxConstraintViolation > 17.9 * kDegToRad); // -48 against -30, at least
    CHECK(q[rot] <= cap.b + 1e-9);                      // the linear row holds
  }
  SECTION("without a linear row in the way the range is brought back 0.1 rad per iteration")
  {
    p.constraints.clear();
    q = seed;
    for (int it = 0; it < 3; ++it) {
      const double before = q[rot];
      const StepReport rep = solver.step(p, q, 0.01);
      CHECK(rep.feasible);
      CHECK(q[rot] - before == Approx(0.1).margin(1e-6));
    }
    for (int it = 0; it < 3; ++it)
      solver.step(p, q, 0.01);
    forwardKinematics(m, d, q);
    const RotationRangeState st = rotationRangeState(rr, d);
    CHECK(st.rho >= st.lower - 1e-9);
    CHECK(st.rho == Approx(st.lower).margin(1e-6)); // it stops at the end
  }
}

TEST_CASE("one step is the filtered damped least-squares step of the SVD", "[ik][singular]")
{
  // dq = sum_k sigma_k / (sigma_k^2 + lambda_k^2) v_k u_k^T dx, with lambda_k^2 =
  // maxDamping^2 (1 - (sigma_k / dampingThreshold)^2) below the threshold and 0 above (step()
  // keeps the damping constant): the plain pseudo-inverse step for a well-conditioned arm (the
  // solver takes a Cholesky factor then), a damped one near the stretched arm's singularity.
  const Model& m = human();
  const std::vector<int> dofs = arm7(m);
  IKProblem p = fixedPelvisProblem(m, dofs);
  p.jointLimits = false;
  for (const double elbow : { 1.2, 0.02 }) {
    DYNAMIC_SECTION("elbow flexion " << elbow << " rad")
    {
      Eigen::VectorXd q = m.zeroPosture();
      q[m.dofIndex("r_elbow_flexion")] = elbow;
      q[m.dofIndex("r_shoulder_flexion")] = 0.4;
      Data d(m);
      forwardKinematics(m, d, q, p.root);
      const Eigen::Vector3d grip = sitePosition(m, d, m.siteIndex("r_grip"));
      Eigen::MatrixXd Jfull;
      pointJacobian(
        m, d, m.sites()[static_cast<size_t>(m.siteIndex("r_grip"))].segment, grip, Jfull);
      const Eigen::MatrixXd J = activeColumns(Jfull, dofs);
      const Eigen::Vector3d dx(0.004, -0.003, 0.002);
      p.tasks = { positionTask(m, "r_grip", grip + dx, 1) };
      IKSolver solver(m);
      const SolverOptions& o = solver.options();
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
      Eigen::VectorXd expected = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(dofs.size()));
      for (Eigen::Index k = 0; k < svd.singularValues().size(); ++k) {
        const double sigma = svd.singularValues()[k];
        const double r = sigma / o.dampingThreshold;
        const double lambda2 =
          sigma < o.dampingThreshold ? o.maxDamping * o.maxDamping * (1 - r * r) : 0.0;
        expected +=
          svd.matrixV().col(k) * (sigma / (sigma * sigma + lambda2) * svd.matrixU().col(k).dot(dx));
      }
      const double smallest = svd.singularValues().minCoeff();
      CHECK((elbow > 1 ? smallest > o.dampingThreshold : smallest < o.dampingThreshold));
      const Eigen::VectorXd before = q;
      solver.step(p, q, 0.01);
      Eigen::VectorXd step(static_cast<Eigen::Index>(dofs.size()));
      for (size_t j = 0; j < dofs.size(); ++j)
        step[static_cast<Eigen::Index>(j)] = q[dofs[j]] - before[dofs[j]];
      REQUIRE(expected.cwiseAbs().maxCoeff() < o.maxJointStep); // no clamp involved
      CHECK((step - expected).norm() <= 1e-12 * std::max(1.0, expected.norm()));
    }
  }
}

TEST_CASE("a fully stretched arm gives bounded steps and no NaN", "[ik][singular]")
{
  const Model& m = human();
  const std::vector<int> dofs = arm7(m);
  IKProblem p = fixedPelvisProblem(m, dofs);
  // In the zero posture the arm hangs straight: a target further along it is singular.
  const Eigen::Vector3d grip = gripAt(m, m.zeroPosture());
  const Eigen::Vector3d shoulder = [&] {
    Data d(m);
    forwardKinematics(m, d, m.zeroPosture());
    return Eigen::Vector3d(d.pose[static_cast<size_t>(m.segmentIndex("r_upperarm"))].translation());
  }();
  for (const Eigen::Vector3d& goal : { Eigen::Vector3d(grip + 0.5 * (grip - shoulder).normalized()),
                                       Eigen::Vector3d(grip + Eigen::Vector3d(0.0, -0.01, 0.0)),
                                       Eigen::Vector3d(grip + Eigen::Vector3d(0.05, 0, 0)) }) {
    p.tasks = { positionTask(m, "r_grip", goal, 1) };
    IKSolver solver(m);
    Eigen::VectorXd q = m.zeroPosture();
    for (int i = 0; i < 200; ++i) {
      const Eigen::VectorXd before = q;
      const StepReport s = solver.step(p, q, 0.01);
      REQUIRE(q.allFinite());
      CHECK((q - before).cwiseAbs().maxCoeff() <= solver.options().maxJointStep + 1e-12);
      CHECK(std::isfinite(s.stepNorm));
    }
  }
}

TEST_CASE("an unreachable target is refused with the nearest posture", "[ik][reach]")
{
  const Model& m = human();
  const std::vector<int> dofs = arm7(m);
  Data d(m);
  forwardKinematics(m, d, m.zeroPosture());
  const Eigen::Vector3d shoulder =
    d.pose[static_cast<size_t>(m.segmentIndex("r_upperarm"))].translation();
  // Longest shoulder-to-grip distance: arm straight (the zero posture), any rotation.
  const double reachMax = (gripAt(m, m.zeroPosture()) - shoulder).norm();
  IKProblem p = fixedPelvisProblem(m, dofs);
  const Eigen::Vector3d goal = shoulder + Eigen::Vector3d(2.0, 0.0, 0.0);
  p.tasks = { positionTask(m, "r_grip", goal, 1) };
  IKSolver solver(m);
  Eigen::VectorXd q = m.zeroPosture();
  q[m.dofIndex("r_elbow_flexion")] = 0.5; // start bent, away from the singularity
  const SolveReport r = solver.solve(p, q);
  CHECK(r.reason == StopReason::Stalled);
  CHECK(r.tasks[0].residual == Approx(2.0 - reachMax).margin(2e-3));

  // Through a strategy: reached = false, the posture is the closest one.
  const Strategy st = loadStrategy("direct");
  const ReachSetup setup(m, st, "arm", Hand::Right);
  const ReachResult rr = reach(solver, setup, goal);
  CHECK_FALSE(rr.reached);
  CHECK(rr.posture.allFinite());
  CHECK(rr.positionError > 1.0);
  CHECK(rr.positionError < 2.0 - reachMax + 0.05); // the clavicle adds a little reach
}

TEST_CASE("standing reaches keep both feet planted and the CoM over the support polygon",
          "[ik][balance]")
{
  const Model& m = human();
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> x(0.2, 1.2), y(0.1, 2.0), z(-0.4, 0.8);
  for (const char* name : { "direct", "crouch" }) {
    const Strategy st = loadStrategy(name);
    const ReachSetup setup(m, st, "whole-body", Hand::Right);
    IKSolver solver(m);
    Data start(m);
    forwardKinematics(m, start, setup.startPosture());
    int reached = 0;
    for (int i = 0; i < 40; ++i) {
      const Eigen::Vector3d goal(x(rng), y(rng), z(rng));
      const ReachResult r = reach(solver, setup, goal);
      CAPTURE(name, goal.transpose());
      reached += r.reached;
      Data d(m);
      forwardKinematics(m, d, r.posture);
      for (const char* foot : { "l_foot", "r_foot" }) {
        const auto s = static_cast<size_t>(m.segmentIndex(foot));
        CHECK((d.pose[s].translation() - start.pose[s].translation()).norm() < 1e-6);
        CHECK((d.pose[s].linear() - start.pose[s].linear()).norm() < 1e-6);
      }
      CHECK(insideConvexPolygon(setup.supportPolygon(), Eigen::Vector2d(d.com.x(), d.com.z())));
      CHECK(r.comInSupport);
    }
    CHECK(reached > 5);
  }
}

// The balance polygon is a hard constraint, so a solve is not converged while the CoM is outside
// it, even when every required task is met. Crouch's crouched start posture is outside its
// polygon (Method.md §4): asked to keep the hand where it is, the solve must bring the CoM in and
// keep the hand. Before, the start counted as met, and the solve ended as converged after one
// iteration with the hand 3 cm from its goal.
TEST_CASE("a solve is not converged while the centre of mass is outside the support polygon",
          "[ik][balance]")
{
  const Model& m = human();
  const Strategy st = loadStrategy("crouch");
  const ReachSetup setup(m, st, "whole-body", Hand::Right);
  Data d(m);
  forwardKinematics(m, d, setup.startPosture());
  REQUIRE_FALSE(insideConvexPolygon(setup.supportPolygon(), Eigen::Vector2d(d.com.x(), d.com.z())));
  const Eigen::Vector3d grip = sitePosition(m, d, m.siteIndex("r_grip"));
  IKProblem p = setup.problem(grip);
  int hand = -1;
  for (size_t i = 0; i < p.tasks.size(); ++i) {
    Task& t = p.tasks[i];
    if (t.type == TaskType::LookAt)
      t.optional = true;
    if (t.type == TaskType::Position && t.target == grip)
      hand = static_cast<int>(i);
  }
  REQUIRE(hand >= 0);
  IKSolver solver(m);
  Eigen::VectorXd q = setup.startPosture();
  const SolveReport r = solver.solve(p, q);
  CHECK(r.reason == StopReason::Converged);
  CHECK(r.iterations > 1);
  CHECK(r.comInSupport);
  forwardKinematics(m, d, q);
  CHECK(insideConvexPolygon(setup.supportPolygon(), Eigen::Vector2d(d.com.x(), d.com.z())));
  CHECK(r.tasks[static_cast<size_t>(hand)].met);
}

TEST_CASE("a solve's iteration phases add up to its iterations", "[ik][profile]")
{
  const Model& m = human();
  for (const char* name : { "direct", "crouch" }) {
    const ReachSetup setup(m, loadStrategy(name), "whole-body", Hand::Right);
    IKSolver solver(m);
    // Reached near and far, and out of reach (restarts: the phases of every attempt count).
    for (const Eigen::Vector3d& goal : { Eigen::Vector3d(0.45, 1.3, 0.2),
                                         Eigen::Vector3d(0.4, 0.3, 0.4),
                                         Eigen::Vector3d(0.0, 3.0, 0.2) }) {
      INFO(name << " goal " << goal.transpose());
      Eigen::VectorXd q = setup.startPosture();
      const SolveReport r = solver.solve(setup.problem(goal), q);
      const IterationPhases& ph = r.phases;
      CHECK(ph.approach + ph.lowerLevels + ph.settling + ph.takenBack == r.iterations);
      CHECK(ph.approach >= 1); // every goal starts far from the grip
      CHECK(ph.bounded <= ph.approach);
      CHECK(ph.promised > 0);
      if (r.allTasksMet())
        CHECK(ph.gained > 0);
      if (goal.y() < 0.5)
        CHECK(ph.activeSetLoops > 0); // a low reach meets joint limits and the balance
      if (goal.y() > 2.5) {
        CHECK(r.reason != StopReason::Converged);
        CHECK(ph.settling == 0); // never met: nothing to settle
      }
    }
  }
  // The hand already at its goal, the centre of mass outside crouch's polygon: the first step,
  // which starts bringing the balance in, is one of "lower levels and constraints" (the later
  // ones, with the hand pulled off its goal by the first, are approach steps again).
  const ReachSetup setup(m, loadStrategy("crouch"), "whole-body", Hand::Right);
  Data d(m);
  forwardKinematics(m, d, setup.startPosture());
  const Eigen::Vector3d grip = sitePosition(m, d, m.siteIndex("r_grip"));
  IKProblem p = setup.problem(grip);
  for (Task& t : p.tasks)
    if (t.type == TaskType::LookAt)
      t.optional = true;
  IKSolver solver(m);
  Eigen::VectorXd q = setup.startPosture();
  const SolveReport r = solver.solve(p, q);
  CHECK(r.phases.lowerLevels >= 1);
  CHECK(r.phases.approach + r.phases.lowerLevels + r.phases.settling + r.phases.takenBack ==
        r.iterations);
}

TEST_CASE("a step reports the share of its task step that the joint-step bound let through",
          "[ik][profile]")
{
  const Model& m = human();
  const ReachSetup setup(m, loadStrategy("direct"), "whole-body", Hand::Right);
  const IKProblem p = setup.problem(Eigen::Vector3d(0.6, 1.6, 0.5));
  for (double bound : { 0.02, 10.0 }) {
    SolverOptions o;
    o.maxJointStep = bound;
    IKSolver solver(m, o);
    Eigen::VectorXd q = setup.startPosture();
    const Eigen::VectorXd q0 = q;
    const StepReport s = solver.step(p, q, 0.01);
    double largest = 0.0;
    for (int k : p.activeDofs)
      largest = std::max(largest, std::abs(q[k] - q0[k]));
    INFO("bound " << bound << " largest DOF change " << largest);
    if (bound < 1.0) {
      CHECK(s.stepScale < 1.0);
      CHECK(largest <= bound + 1e-3); // the supports' own restoring increment is taken whole
      CHECK(largest > 0.5 * bound);
    } else {
      CHECK(s.stepScale == 1.0);
      CHECK(largest > 0.02); // the same step uncut moves some DOF further than the tight bound
    }
  }
}

TEST_CASE("the gaze meets a free look-at target within 2 degrees", "[ik][lookat]")
{
  const Model& m = human();
  const Strategy st = loadStrategy("direct");
  for (const char* chain : { "upper-body", "whole-body" }) {
    const ReachSetup setup(m, st, chain, Hand::Right);
    IKSolver solver(m);
    for (const Eigen::Vector3d& goal : { Eigen::Vector3d(0.5, 1.1, 0.3),
                                         Eigen::Vector3d(0.4, 1.5, -0.1),
                                         Eigen::Vector3d(0.45, 0.9, 0.35) }) {
      const ReachResult r = reach(solver, setup, goal);
      CAPTURE(chain, goal.transpose());
      CHECK(r.reached);
      CHECK(r.gazeError < 2.0 * M_PI / 180.0);
    }
  }
}

TEST_CASE("reach queries of every strategy and chain", "[ik][reach]")
{
  const Model& m = human();
  struct Q
  {
    const char* strategy;
    Eigen::Vector3d goal;
  };
  // A comfortable target for each strategy, reachable with every chain.
  for (const Q& c : { Q{ "direct", Eigen::Vector3d(0.35, 1.05, 0.3) },
                      Q{ "crouch", Eigen::Vector3d(0.35, 0.9, 0.3) },
                      Q{ "seated", Eigen::Vector3d(0.4, 0.75, 0.3) } }) {
    const Strategy st = loadStrategy(c.strategy);
    for (const char* chain : { "arm", "upper-body", "whole-body" }) {
      const ReachSetup setup(m, st, chain, Hand::Right);
      IKSolver solver(m);
      const ReachResult r = reach(solver, setup, c.goal);
      CAPTURE(c.strategy, chain, r.positionError, toString(r.solve.reason));
      CHECK(r.reached);
      CHECK(r.positionError <= 0.005);
      const ReachResult far = reach(solver, setup, c.goal + Eigen::Vector3d(3, 0, 0));
      CHECK_FALSE(far.reached);
    }
  }
  // The left hand mirrors the right.
  const Strategy st = loadStrategy("direct");
  IKSolver solver(m);
  const ReachResult r =
    reach(solver, ReachSetup(m, st, "arm", Hand::Right), Eigen::Vector3d(0.3, 1.0, 0.3));
  const ReachResult l =
    reach(solver, ReachSetup(m, st, "arm", Hand::Left), Eigen::Vector3d(0.3, 1.0, -0.3));
  CHECK(r.reached == l.reached);
  CHECK(r.posture[m.dofIndex("r_shoulder_flexion")] ==
        Approx(l.posture[m.dofIndex("l_shoulder_flexion")]).margin(1e-6));
}

TEST_CASE("the seated strategy's seat lies under both thighs, at the seat points' height",
          "[ik][seat]")
{
  const Model& m = human();
  for (const Hand hand : { Hand::Right, Hand::Left }) {
    const ReachSetup setup(m, loadStrategy("seated"), "whole-body", hand);
    const std::optional<Seat> seat = seatOf(setup);
    REQUIRE(seat);
    const Eigen::AlignedBox3d& b = seat->board;
    const double top = b.max().y();
    CAPTURE(toString(hand), b.min().transpose(), b.max().transpose());
    // The top at the height of every support point of the start posture (within 1 mm), each
    // point over the board; two points per thigh.
    REQUIRE(setup.supportPoints().size() == 4);
    for (const auto& [segment, p] : setup.supportPoints()) {
      CAPTURE(m.segments()[static_cast<size_t>(segment)].name, p.transpose());
      CHECK(std::abs(p.y() - top) < 0.001);
      CHECK(p.x() > b.min().x());
      CHECK(p.x() < b.max().x());
      CHECK(p.z() > b.min().z());
      CHECK(p.z() < b.max().z());
    }
    Data data(m);
    forwardKinematics(m, data, setup.startPosture());
    // The points of a volume's cross-sections at its axis ends (ellipses), every degree.
    const auto sectionPoints = [](const Capsule& c) {
      std::vector<Eigen::Vector3d> pts;
      for (int end = 0; end < 2; ++end)
        for (int deg = 0; deg < 360; ++deg) {
          const double t = deg * M_PI / 180.0;
          pts.push_back((end == 0 ? c.a : c.b) + std::cos(t) * (end == 0 ? c.ua : c.ub) * c.u +
                        std::sin(t) * (end == 0 ? c.wa : c.wb) * c.w);
        }
      return pts;
    };
    // Under both thighs: each thigh's volume axis over the board, above its top, and the
    // board as wide as both thighs' volumes (their sections sampled, side to side).
    for (const char* name : { "l_thigh", "r_thigh" }) {
      const int seg = m.segmentIndex(name);
      bool found = false;
      for (const Capsule& c : bodyCapsules(m, data))
        if (c.segment == seg) {
          found = true;
          const Eigen::Vector3d mid = 0.5 * (c.a + c.b);
          CAPTURE(name, mid.transpose());
          CHECK(mid.y() > top);
          CHECK(mid.x() > b.min().x());
          CHECK(mid.x() < b.max().x());
          double zmin = 1e9, zmax = -1e9;
          for (const Eigen::Vector3d& q : sectionPoints(c)) {
            zmin = std::min(zmin, q.z());
            zmax = std::max(zmax, q.z());
          }
          CHECK(zmin >= b.min().z() - 0.001);
          CHECK(zmax <= b.max().z() + 0.001);
        }
      CHECK(found);
    }
    // Below the pelvis, which sits over the board's middle (side to side).
    const Eigen::Vector3d pelvis =
      data.pose[static_cast<size_t>(m.segmentIndex("pelvis"))].translation();
    CHECK(pelvis.y() > top + 0.05);
    CHECK(pelvis.z() == Approx(b.center().z()).margin(0.01));
    CHECK(b.sizes().y() == Approx(kSeatThickness));
    // The buttocks rest on it: no point of the pelvis volume's cross-sections at its axis ends
    // (ellipses, sampled every degree) lies behind the board's back edge.
    double rear = 1e9;
    for (const Capsule& c : bodyCapsules(m, data))
      if (c.segment == m.segmentIndex("pelvis"))
        for (const Eigen::Vector3d& q : sectionPoints(c))
          rear = std::min(rear, q.x());
    REQUIRE(rear < 1e9);
    CHECK(rear >= b.min().x() - 1e-4);
    // The legs stand on the floor and carry the board.
    REQUIRE(seat->legs.size() == 4);
    for (const Eigen::AlignedBox3d& leg : seat->legs) {
      CHECK(leg.min().y() == 0.0);
      CHECK(leg.max().y() == Approx(b.min().y()));
      CHECK(b.contains(Eigen::Vector3d(leg.center().x(), b.center().y(), leg.center().z())));
    }
    // A reach leaves the thighs where they were: the solved posture still sits on the seat.
    const std::vector<Eigen::Isometry3d> start = data.pose;
    IKSolver solver(m);
    const ReachResult r =
      reach(solver, setup, Eigen::Vector3d(0.55, 0.75, hand == Hand::Right ? 0.35 : -0.35));
    forwardKinematics(m, data, r.posture);
    for (const auto& [segment, p] : setup.supportPoints()) {
      const size_t s = static_cast<size_t>(segment);
      CHECK((data.pose[s] * (start[s].inverse() * p) - p).norm() < 0.001);
    }
  }
  // Standing and crouching bodies have no seat.
  for (const char* name : { "direct", "crouch" })
    CHECK_FALSE(seatOf(ReachSetup(m, loadStrategy(name), "whole-body", Hand::Right)));
}

TEST_CASE("a seat's surface is its boxes' faces, outward", "[ik][seat]")
{
  const Model& m = human();
  const std::optional<Seat> seat =
    seatOf(ReachSetup(m, loadStrategy("seated"), "arm", Hand::Right));
  REQUIRE(seat);
  const SeatSurface s = seatSurface(*seat);
  REQUIRE(s.points.size() == 120);
  REQUIRE(s.normals.size() == 120);
  REQUIRE(s.quads.size() == 30);
  REQUIRE(s.parts.size() == 30);
  std::vector<Eigen::AlignedBox3d> boxes{ seat->board };
  boxes.insert(boxes.end(), seat->legs.begin(), seat->legs.end());
  for (size_t f = 0; f < s.quads.size(); ++f) {
    const int part = s.parts[f];
    REQUIRE(part == static_cast<int>(f / 6));
    const Eigen::AlignedBox3d& box = boxes[static_cast<size_t>(part)];
    const std::array<int, 4>& q = s.quads[f];
    const Eigen::Vector3d& n = s.normals[static_cast<size_t>(q[0])];
    // The corners on the box's surface, in the face's plane; the winding gives the normal,
    // which points away from the box's centre.
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (const int k : q) {
      const Eigen::Vector3d& p = s.points[static_cast<size_t>(k)];
      CHECK(box.exteriorDistance(p) < 1e-12);
      CHECK((s.normals[static_cast<size_t>(k)] - n).norm() == 0.0);
      centroid += 0.25 * p;
    }
    const Eigen::Vector3d a = s.points[static_cast<size_t>(q[0])],
                          b = s.points[static_cast<size_t>(q[1])],
                          c = s.points[static_cast<size_t>(q[2])];
    CHECK((b - a).cross(c - a).normalized().dot(n) == Approx(1.0));
    CHECK((centroid - box.center()).dot(n) > 0.0);
  }
  // The board's top face at the seat's height.
  double top = -1.0;
  for (size_t f = 0; f < 6; ++f)
    if (s.normals[static_cast<size_t>(s.quads[f][0])].y() > 0.5)
      top = s.points[static_cast<size_t>(s.quads[f][0])].y();
  CHECK(top == seat->board.max().y());
}

TEST_CASE("reach queries are deterministic", "[ik][reach]")
{
  const Model& m = human();
  const Strategy st = loadStrategy("direct");
  const ReachSetup setup(m, st, "whole-body", Hand::Right);
  IKSolver a(m), b(m);
  const ReachResult ra = reach(a, setup, Eigen::Vector3d(0.55, 1.3, 0.2));
  (void)reach(b, setup, Eigen::Vector3d(0.1, 0.4, -0.2)); // other work in between
  const ReachResult rb = reach(b, setup, Eigen::Vector3d(0.55, 1.3, 0.2));
  CHECK(ra.posture == rb.posture); // bit for bit
  CHECK(ra.solve.iterations == rb.solve.iterations);
}

TEST_CASE("steps advance simulated time and respect the joint speed limit", "[ik][time]")
{
  const Model& m = human();
  const std::vector<int> dofs = arm7(m);
  IKProblem p = fixedPelvisProblem(m, dofs);
  p.tasks = { positionTask(m, "r_grip", Eigen::Vector3d(0.5, 1.3, 0.3), 1) };
  IKSolver solver(m);
  solver.options().maxJointSpeed = 1.2 * M_PI / 180.0; // the thesis' arm case study
  Eigen::VectorXd q = m.zeroPosture();
  for (int i = 0; i < 50; ++i) {
    const Eigen::VectorXd before = q;
    const StepReport s = solver.step(p, q, 0.5);
    CHECK(s.time == Approx(0.5 * (i + 1)));
    CHECK((q - before).cwiseAbs().maxCoeff() <= 0.6 * M_PI / 180.0 + 1e-12);
  }
  CHECK(solver.time() == Approx(25.0));
}

TEST_CASE("strategy files are validated and unknown names refused", "[ik][errors]")
{
  const Model& m = human();
  const Strategy st = loadStrategy("direct");
  REQUIRE_THROWS_WITH(ReachSetup(m, st, "tentacle", Hand::Right),
                      Contains("unknown chain 'tentacle'") &&
                        Contains("arm, upper-body, whole-body"));
  REQUIRE_THROWS_WITH(loadStrategy("sprint"), Contains("unknown strategy 'sprint'"));
  REQUIRE_THROWS_WITH(parseHand("middle"), Contains("unknown hand 'middle'"));
  REQUIRE_THROWS_WITH(readStrategyString("{\"format\": \"fatigueik-strategy\"", "s.json"),
                      Contains("s.json") && Contains("not valid JSON"));
  const std::string base = R"({"format": "fatigueik-strategy", "version": 1, "name": "x",
    "root": "pelvis", "chains": {"arm": ["r_shoulder_*"]}, "tasks": [)";
  REQUIRE_THROWS_WITH(readStrategyString(base + R"({"type": "fly", "level": 1}]})", "s.json"),
                      Contains("/tasks/0/type") && Contains("unknown task type 'fly'"));
  REQUIRE_THROWS_WITH(
    readStrategyString(
      base + R"({"type": "position", "site": "r_grip", "target": "goal", "level": 1, "gian": 2}]})",
      "s.json"),
    Contains("unknown key 'gian'"));
  REQUIRE_THROWS_WITH(
    readStrategyString(
      base + R"({"type": "position", "site": "r_grip", "target": "goal", "level": 0}]})", "s.json"),
    Contains("/tasks/0/level"));
  const Strategy noHand = readStrategyString(base + "]}", "s.json");
  REQUIRE_THROWS_WITH(ReachSetup(m, noHand, "arm", Hand::Right), Contains("no position task"));
}

TEST_CASE("strategy ranges and clearances: validated, and bound as the file says", "[ik][errors]")
{
  const Model& m = human();
  const std::string head = R"({"format": "fatigueik-strategy", "version": 1, "name": "x",
    "root": "pelvis", "chains": {"arm": ["r_shoulder_*", "r_elbow_*"]}, )";
  const std::string tasks =
    R"("tasks": [{"type": "position", "site": "r_grip", "target": "goal", "level": 1}]})";
  REQUIRE_THROWS_WITH(
    readStrategyString(head + R"("range_deg": {"r_elbow_flexion": [50, 20]}, )" + tasks, "s.json"),
    Contains("/range_deg/r_elbow_flexion") && Contains("lower < upper"));
  REQUIRE_THROWS_WITH(
    readStrategyString(head + R"("range_deg": {"r_elbow_flexion": 20}, )" + tasks, "s.json"),
    Contains("[lower, upper]"));
  REQUIRE_THROWS_WITH(
    readStrategyString(head + R"("clearance": [["r_forearm"]], )" + tasks, "s.json"),
    Contains("/clearance/0"));
  REQUIRE_THROWS_WITH(
    ReachSetup(
      m,
      readStrategyString(head + R"("clearance": [["r_forearm", "tail"]], )" + tasks, "s.json"),
      "arm",
      Hand::Right),
    Contains("clearance pair") && Contains("tail"));
  REQUIRE_THROWS_WITH(
    readStrategyString(
      head + R"("level_deg": [{"segment": "pelvis", "axis": [0, 0, 1], "max_deg": 90}], )" + tasks,
      "s.json"),
    Contains("/level_deg/0/max_deg") && Contains("[0, 90)"));
  REQUIRE_THROWS_WITH(
    readStrategyString(
      head + R"("level_deg": [{"segment": "pelvis", "axis": [0, 0, 0], "max_deg": 5}], )" + tasks,
      "s.json"),
    Contains("/level_deg/0/axis") && Contains("zero"));
  REQUIRE_THROWS_WITH(
    ReachSetup(
      m,
      readStrategyString(
        head + R"("level_deg": [{"segment": "pelvs", "axis": [0, 0, 1], "max_deg": 5}], )" + tasks,
        "s.json"),
      "arm",
      Hand::Right),
    Contains("pelvs"));
  // A start posture outside the band is refused (the default start is level: tilt it).
  REQUIRE_THROWS_WITH(
    ReachSetup(
      m,
      readStrategyString(
        head +
          R"("initial_posture_deg": {"base_obliquity": 10}, "level_deg": [{"segment": "pelvis", "axis": [0, 0, 1], "max_deg": 5}], )" +
          tasks,
        "s.json"),
      "arm",
      Hand::Right),
    Contains("pelvis_level is outside level_deg"));
  // A pattern that names nothing is a typo, not a no-op.
  REQUIRE_THROWS_WITH(
    ReachSetup(
      m,
      readStrategyString(head + R"("range_deg": {"*_hip_flexon": [70, 125]}, )" + tasks, "s.json"),
      "arm",
      Hand::Right),
    Contains("range_deg pattern '*_hip_flexon' matches no DOF"));
  REQUIRE_THROWS_WITH(
    ReachSetup(m,
               readStrategyString(head + R"("joint_weights": {"*_elbw_*": 3}, )" + tasks, "s.json"),
               "arm",
               Hand::Right),
    Contains("joint_weights pattern '*_elbw_*' matches no DOF"));
  // The most specific pattern wins; two as specific with different weights are an error.
  const ReachSetup weighted(
    m,
    readStrategyString(head + R"("joint_weights": {"*_elbow_*": 3, "{side}_elbow_*": 7}, )" + tasks,
                       "s.json"),
    "arm",
    Hand::Right);
  const Dof& elbow = m.dofs()[static_cast<size_t>(m.dofIndex("r_elbow_flexion"))];
  const double range = elbow.upper - elbow.lower;
  CHECK(weighted.jointWeights()[m.dofIndex("r_elbow_flexion")] == Approx(7 / (range * range)));
  CHECK(weighted.jointWeights()[m.dofIndex("l_elbow_flexion")] == Approx(3 / (range * range)));
  REQUIRE_THROWS_WITH(
    ReachSetup(
      m,
      readStrategyString(head + R"("joint_weights": {"r_elbow_*": 3, "*_elbow_f*": 7}, )" + tasks,
                         "s.json"),
      "arm",
      Hand::Right),
    Contains("equally specific"));
  // The start posture (elbow at 10 degrees) outside a range is an error, not a silent jump.
  REQUIRE_THROWS_WITH(
    ReachSetup(m,
               readStrategyString(head + R"("range_deg": {"r_elbow_flexion": [30, 90]}, )" + tasks,
                                  "s.json"),
               "arm",
               Hand::Right),
    Contains("r_elbow_flexion") && Contains("range_deg"));
  // A range becomes two rows, c q <= b, on the chain's DOF only; a pair, one clearance.
  const ReachSetup setup(m,
                         readStrategyString(head + R"("range_deg": {"*_elbow_flexion": [5, 90]},
      "clearance": [["{side}_forearm", "thorax"]], )" +
                                              tasks,
                                            "s.json"),
                         "arm",
                         Hand::Right);
  const IKProblem pb = setup.problem({ 0.4, 1.2, 0.2 });
  REQUIRE(pb.constraints.size() == 2);
  const int k = m.dofIndex("r_elbow_flexion");
  CHECK(pb.constraints[0].c[k] == 1.0);
  CHECK(pb.constraints[0].b == Approx(90 * M_PI / 180));
  CHECK(pb.constraints[1].c[k] == -1.0);
  CHECK(pb.constraints[1].b == Approx(-5 * M_PI / 180));
  CHECK(pb.constraints[0].c.cwiseAbs().sum() == 1.0);
  REQUIRE(pb.clearances.size() == 1);
  CHECK(pb.clearances[0].segmentA == m.segmentIndex("r_forearm"));
  CHECK(pb.clearances[0].segmentB == m.segmentIndex("thorax"));
  CHECK(pb.clearances[0].radiusA > 0.02);
  CHECK(pb.clearances[0].radiusB > 0.08);
  // Solving towards the other side of the elbow range: the solver stops at the strategy's bound.
  IKSolver solver(m);
  Data d(m);
  forwardKinematics(m, d, setup.startPosture());
  const Eigen::Vector3d shoulder =
    d.pose[static_cast<size_t>(m.segmentIndex("r_upperarm"))].translation();
  const Eigen::Vector3d near = shoulder + Eigen::Vector3d(0.05, -0.05, 0.0);
  reach(solver, setup, near, Eigen::VectorXd());
  CHECK(solver.data().q[k] <= 90 * M_PI / 180 + 1e-9);
  const ReachSetup free(m, readStrategyString(head + tasks, "s.json"), "arm", Hand::Right);
  reach(solver, free, near, Eigen::VectorXd());
  CHECK(solver.data().q[k] > 100 * M_PI / 180); // without the range the elbow goes past it
}

TEST_CASE("closest points of two segments", "[kinematics]")
{
  Eigen::Vector3d pa, pb;
  // Crossing perpendicular segments 1 apart.
  CHECK(closestPoints({ -1, 0, 0 }, { 1, 0, 0 }, { 0, -1, 1 }, { 0, 1, 1 }, pa, pb) == Approx(1.0));
  CHECK(pa.isApprox(Eigen::Vector3d(0, 0, 0)));
  CHECK(pb.isApprox(Eigen::Vector3d(0, 0, 1)));
  // Parallel, overlapping: the distance between the lines.
  CHECK(closestPoints({ 0, 0, 0 }, { 2, 0, 0 }, { 1, 0.5, 0 }, { 3, 0.5, 0 }, pa, pb) ==
        Approx(0.5));
  // End to end: the nearest ends.
  CHECK(closestPoints({ 0, 0, 0 }, { 1, 0, 0 }, { 2, 0, 0 }, { 3, 1, 0 }, pa, pb) == Approx(1.0));
  CHECK(pa.isApprox(Eigen::Vector3d(1, 0, 0)));
  CHECK(pb.isApprox(Eigen::Vector3d(2, 0, 0)));
  // A point against a segment.
  CHECK(closestPoints({ 0.5, 2, 0 }, { 0.5, 2, 0 }, { 0, 0, 0 }, { 1, 0, 0 }, pa, pb) ==
        Approx(2.0));
  CHECK(pb.isApprox(Eigen::Vector3d(0.5, 0, 0)));
  // Against brute force on random segments.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d a0(u(rng), u(rng), u(rng)), a1(u(rng), u(rng), u(rng));
    const Eigen::Vector3d b0(u(rng), u(rng), u(rng)), b1(u(rng), u(rng), u(rng));
    double best = 1e9;
    for (int s = 0; s <= 200; ++s)
      for (int t = 0; t <= 200; ++t)
        best =
          std::min(best, ((a0 + (a1 - a0) * (s / 200.0)) - (b0 + (b1 - b0) * (t / 200.0))).norm());
    const double d = closestPoints(a0, a1, b0, b1, pa, pb);
    CHECK(d <= best + 1e-12);
    CHECK(d >= best - 0.02);
    CHECK((pa - pb).norm() == Approx(d));
  }
}

TEST_CASE("wildcard patterns", "[ik]")
{
  CHECK(matchPattern("*", "anything"));
  CHECK(matchPattern("r_*_flexion", "r_knee_flexion"));
  CHECK_FALSE(matchPattern("r_*_flexion", "l_knee_flexion"));
  CHECK(matchPattern("*_sole_*", "l_sole_heel_medial"));
  CHECK_FALSE(matchPattern("vl5_*", "vt10_flexion"));
}

namespace {
/// The humerus' rotation relative to the thorax about its long axis, from the forward
/// kinematics alone: the twist about the shoulder_rotation axis of R (the humerus relative to
/// the thorax) once the minimal swing of the long axis from hanging is taken out.
double twistFromHanging(const Model& m, const Eigen::VectorXd& q, const std::string& side)
{
  Data d(m);
  forwardKinematics(m, d, q);
  const Eigen::Matrix3d R =
    d.pose[static_cast<size_t>(m.segmentIndex("thorax"))].linear().transpose() *
    d.pose[static_cast<size_t>(m.segmentIndex(side + "upperarm"))].linear();
  // Swing: the shortest rotation taking -y to R (-y); the twist is what is left, about y.
  const Eigen::Vector3d down = -Eigen::Vector3d::UnitY();
  const Eigen::Matrix3d S = Eigen::Quaterniond::FromTwoVectors(down, R * down).toRotationMatrix();
  const Eigen::Matrix3d T = S.transpose() * R; // a turn about y
  const Eigen::Vector3d axis =
    m.dofs()[static_cast<size_t>(m.dofIndex(side + "shoulder_rotation"))].axis;
  return std::atan2(T(0, 2) - T(2, 0), T(0, 0) + T(2, 2)) * axis.y();
}
} // namespace

TEST_CASE("the humerus' axial-rotation range: its angle, elevation and rows",
          "[ik][shoulder][rotation]")
{
  const Model& m = human();
  std::vector<int> all;
  for (int k = Model::kBaseDofs; k < m.numDofs(); ++k)
    all.push_back(k);
  const std::vector<RotationRange> ranges = shoulderRotationRanges(m, all);
  REQUIRE(ranges.size() == 2);
  CHECK(ranges[0].name == "r_shoulder_axial_rotation");
  CHECK(ranges[1].name == "l_shoulder_axial_rotation");
  // A chain without the shoulder's three DOFs has none.
  CHECK(shoulderRotationRanges(m, arm7(m)).size() == 1);
  CHECK(shoulderRotationRanges(m, dofsOf(m, { "r_shoulder_flexion", "r_elbow_flexion" })).empty());

  Data d(m);
  auto state = [&](const RotationRange& rr, const Eigen::VectorXd& q) {
    forwardKinematics(m, d, q);
    return rotationRangeState(rr, d);
  };
  SECTION("analytic postures")
  {
    for (const RotationRange& rr : ranges) {
      const std::string side = rr.name.substr(0, 2);
      Eigen::VectorXd q = m.zeroPosture();
      RotationRangeState st = state(rr, q);
      CHECK(st.rho == Approx(0).margin(1e-12));
      CHECK(st.elevation == Approx(0).margin(1e-7));
      CHECK(st.lower == Approx(-77 * kDegToRad)); // external rotation at the side
      CHECK(st.upper == Approx(95 * kDegToRad));
      // 90 deg of flexion then 90 of abduction: the arm beside the body, forearm up: the
      // clinical 90 deg of external rotation at the DOF's zero.
      q[m.dofIndex(side + "shoulder_flexion")] = 90 * kDegToRad;
      q[m.dofIndex(side + "shoulder_abduction")] = 90 * kDegToRad;
      st = state(rr, q);
      CHECK(st.rho == Approx(-90 * kDegToRad));
      CHECK(st.elevation == Approx(90 * kDegToRad));
      CHECK(st.lower == Approx(-90 * kDegToRad));
      CHECK(st.upper == Approx(70 * kDegToRad));
      CHECK(twistFromHanging(m, q, side) == Approx(-90 * kDegToRad));
      // 45 deg of abduction: halfway along the table, its slopes those of the first piece.
      q.setZero();
      q[m.dofIndex(side + "shoulder_abduction")] = 45 * kDegToRad;
      st = state(rr, q);
      CHECK(st.elevation == Approx(45 * kDegToRad));
      CHECK(st.lower == Approx(-83.5 * kDegToRad));
      CHECK(st.upper == Approx(82.5 * kDegToRad));
      CHECK(st.lowerSlope == Approx(-13.0 / 90.0));
      CHECK(st.upperSlope == Approx(-25.0 / 90.0));
    }
  }
  SECTION("the angle is the twist from hanging; the rows' gradients are the angles'")
  {
    std::mt19937 rng(7);
    int compared = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const Eigen::VectorXd q = test::randomPosture(m, rng);
      for (const RotationRange& rr : ranges) {
        const std::string side = rr.name.substr(0, 2);
        const RotationRangeState st = state(rr, q);
        CAPTURE(trial, side, st.rho, st.elevation);
        if (st.elevation > 170 * kDegToRad)
          continue; // near the arm straight up, where the twist is singular
        ++compared;
        CHECK(std::remainder(st.rho - twistFromHanging(m, q, side), 2 * M_PI) ==
              Approx(0).margin(1e-9));
        // With the girdle at rest: rho = rotation - 2 atan(tan(f / 2) tan(a / 2)).
        Eigen::VectorXd q0 = q;
        for (const char* g : { "sternoclavicular_elevation", "sternoclavicular_protraction" })
          q0[m.dofIndex(side + g)] = 0;
        const double f = q0[m.dofIndex(side + "shoulder_flexion")];
        const double a = q0[m.dofIndex(side + "shoulder_abduction")];
        const double r = q0[m.dofIndex(side + "shoulder_rotation")];
        const double analytic =
          r - 2 * std::atan2(std::sin(f / 2) * std::sin(a / 2), std::cos(f / 2) * std::cos(a / 2));
        if (state(rr, q0).elevation < 170 * kDegToRad)
          CHECK(std::remainder(state(rr, q0).rho - analytic, 2 * M_PI) == Approx(0).margin(1e-9));
        // d rho / dq = turn . (J_humerus - J_thorax), d elevation / dq = raise . (...), against
        // central differences over every DOF.
        forwardKinematics(m, d, q);
        Eigen::MatrixXd Ja, Jb;
        angularJacobian(m, d, rr.segment, all, Ja);
        angularJacobian(m, d, rr.reference, all, Jb);
        const Eigen::RowVectorXd dRho = st.turn.transpose() * (Ja - Jb);
        const Eigen::RowVectorXd dEl = st.raise.transpose() * (Ja - Jb);
        const double h = 1e-6;
        for (size_t j = 0; j < all.size(); ++j) {
          Eigen::VectorXd qp = q, qm = q;
          qp[all[j]] += h;
          qm[all[j]] -= h;
          const RotationRangeState sp = state(rr, qp), sm = state(rr, qm);
          CAPTURE(m.dofs()[static_cast<size_t>(all[j])].name);
          CHECK(dRho[static_cast<Eigen::Index>(j)] ==
                Approx(std::remainder(sp.rho - sm.rho, 2 * M_PI) / (2 * h)).margin(1e-5));
          CHECK(dEl[static_cast<Eigen::Index>(j)] ==
                Approx((sp.elevation - sm.elevation) / (2 * h)).margin(1e-5));
        }
        // The range's ends and their slopes against differences along the elevation.
        Eigen::VectorXd qa = q;
        qa[m.dofIndex(side + "shoulder_abduction")] += 1e-6;
        const RotationRangeState sa = state(rr, qa);
        const double de = sa.elevation - st.elevation;
        if (std::abs(de) > 1e-8 && sa.lowerSlope == st.lowerSlope) {
          CHECK((sa.lower - st.lower) / de == Approx(st.lowerSlope).margin(1e-6));
          CHECK((sa.upper - st.upper) / de == Approx(st.upperSlope).margin(1e-6));
        }
      }
    }
    CHECK(compared > 300);
  }
  SECTION("the solver keeps the range")
  {
    // The arm chain 0.5 m behind and 20 deg above the shoulder: without the range the
    // shoulder turns the bent forearm to point backwards, far outside the range.
    const Strategy st = loadStrategy("direct");
    const ReachSetup setup(m, st, "arm", Hand::Right);
    IKSolver solver(m);
    Data d0(m);
    forwardKinematics(m, d0, setup.startPosture());
    const Eigen::Vector3d sjc =
      d0.pose[static_cast<size_t>(m.segmentIndex("r_upperarm"))].translation();
    const Eigen::Vector3d goal = sjc + 0.5 * Eigen::Vector3d(-std::cos(0.35), std::sin(0.35), 0);
    IKProblem p = setup.problem(goal);
    REQUIRE(p.rotationRanges.size() == 1);
    const RotationRange rr = p.rotationRanges[0];
    Eigen::VectorXd q = setup.startPosture();
    const SolveReport with = solver.solve(p, q);
    const RotationRangeState s1 = state(rr, q);
    CAPTURE(s1.rho, s1.lower, s1.upper, s1.elevation, with.maxConstraintViolation);
    auto handMet = [](const SolveReport& r) {
      for (const TaskReport& t : r.tasks)
        if (t.type == TaskType::Position)
          return t.met;
      return false;
    };
    CHECK(!handMet(with));
    // Hard constraints hold whether or not the hand gets there (it does not: the target is
    // out of the range's reach), so the range is checked on the closest posture.
    CHECK(with.maxConstraintViolation <= 1e-9);
    CHECK(s1.rho >= s1.lower - 1e-9);
    CHECK(s1.rho <= s1.upper + 1e-9);
    p.rotationRanges.clear();
    q = setup.startPosture();
    const SolveReport without = solver.solve(p, q);
    const RotationRangeState s0 = state(rr, q);
    CAPTURE(s0.rho, s0.lower, s0.elevation);
    CHECK(handMet(without));
    // more than 30 deg outside (the twist near the whole turn: the forearm points back)
    CHECK((s0.rho < s0.lower - 0.5 || s0.rho > s0.upper + 0.5));
  }
}
