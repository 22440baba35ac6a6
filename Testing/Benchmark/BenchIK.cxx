// Inverse-kinematics benchmark after the TRAC-IK evaluation protocol (Beeson & Ames 2015,
// "TRAC-IK: An open-source library for improved solving of generic inverse kinematics",
// IEEE-RAS Humanoids): N random joint configurations drawn uniformly within the joint limits,
// target = forward kinematics of each, success = a solution within tolerance, per-query wall
// time (std::chrono::steady_clock) reported as median and 95th percentile.
//
// Rows:
//   arm-7dof    the right arm of the default human, shoulder (3) + elbow (2) + wrist (2), base
//               at the right clavicle (pelvis fixed, every other DOF at zero), end effector the
//               r_grip site: fik::IKSolver (position task), and Orocos KDL's
//               ChainIkSolverPos_LMA (position only) and ChainIkSolverPos_NR_JL (full pose)
//               on a KDL::Chain built from the same model (checked against our FK).
//   whole-body  the `direct` strategy, whole-body chain, right hand, fik::reach().
// Seeds: "cold" = the rest / start posture; "warm" = the target's own random configuration
// perturbed by a small random offset (a neighbouring solution). All random numbers come from
// fixed-seed std::mt19937 generators, so runs are repeatable on one platform.
// Rounds: every row's queries run `rounds` times, the rows taking turns (ours, then KDL's,
// then ours again...), and the times of all rounds make the row's statistics, so that a slow
// spell of the machine falls on every solver alike; each round must give the same answers.
//
// Usage: fatigueik_bench_ik [samples [rounds]]   (default 1000 and 3; e.g. 50 1 for a quick
// run)
// This is a benchmark that prints a table, not a test; ctest does not run it.
#include "Body/DefaultHuman.h"
#include "IK/Solver.h"
#include "IK/Strategy.h"
#include "Kinematics/BodyVolume.h"
#include "Kinematics/Kinematics.h"

#ifdef FATIGUEIK_BENCH_HAVE_KDL
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainiksolverpos_nr_jl.hpp>
#include <kdl/chainiksolvervel_pinv.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>
#endif

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <functional>
#include <random>
#include <string>
#include <vector>

namespace {

constexpr double kArmTolerance = 1e-4;   // m, grip position
constexpr double kArmTaskMaxStep = 0.3;  // m, clamp of the position task's step
constexpr double kArmWarmOffset = 0.1;   // rad, per joint
constexpr double kBodyTolerance = 0.005; // m, fik::reach's default
constexpr double kBodyWarmOffset = 0.05; // rad, per randomized joint
constexpr double kLimitSlack = 1e-9;     // rad, a solution this far outside counts as inside
#ifdef FATIGUEIK_BENCH_HAVE_KDL
constexpr int kLmaMaxIter = 500;
constexpr int kNrJlMaxIter = 1000;
#endif
constexpr unsigned kTargetSeed = 20151103; // Humanoids 2015
constexpr unsigned kWarmSeed = 7;

const std::vector<std::string> kArmDofs = { "r_shoulder_flexion",  "r_shoulder_abduction",
                                            "r_shoulder_rotation", "r_elbow_flexion",
                                            "r_elbow_pronation",   "r_wrist_flexion",
                                            "r_wrist_deviation" };

/// One query's outcome.
struct Query
{
  double us = 0.0;      // wall time of the query
  bool success = false; // within tolerance
  bool inLimits = true; // the solution respects the joint limits
  int iterations = 0;
  double error = 0.0; // m
  std::string reason; // the solver's stop reason / status
};

/// A row of the table: the queries of the first round, the times of all rounds.
struct Row
{
  std::string chain, solver, seed;
  std::vector<Query> queries;
  std::vector<double> times;
};

/// Solves query i of a row.
using Runner = std::function<Query(int)>;

/// Runs the rows' queries `rounds` times, the rows taking turns. Returns false when a round
/// answered a query differently from the first (the solvers are deterministic).
bool runRounds(std::vector<Row>& rows, const std::vector<Runner>& runners, int samples, int rounds)
{
  bool same = true;
  for (int r = 0; r < rounds; ++r)
    for (size_t k = 0; k < rows.size(); ++k)
      for (int i = 0; i < samples; ++i) {
        const Query q = runners[k](i);
        rows[k].times.push_back(q.us);
        if (r == 0) {
          rows[k].queries.push_back(q);
        } else {
          const Query& q0 = rows[k].queries[static_cast<size_t>(i)];
          if (q.success != q0.success || q.iterations != q0.iterations || q.error != q0.error) {
            if (same)
              std::fprintf(stderr,
                           "warning: %s / %s / %s query %d answered differently in round %d\n",
                           rows[k].chain.c_str(),
                           rows[k].solver.c_str(),
                           rows[k].seed.c_str(),
                           i,
                           r + 1);
            same = false;
          }
        }
      }
  return same;
}

double percentile(std::vector<double> v, double p)
{
  if (v.empty())
    return 0.0;
  std::sort(v.begin(), v.end());
  // Nearest rank.
  const double rank = std::ceil(p * static_cast<double>(v.size()));
  const size_t i = static_cast<size_t>(std::max(1.0, rank)) - 1;
  return v[std::min(i, v.size() - 1)];
}

void printHeader()
{
  std::printf("%-11s %-18s %-5s %8s %8s %10s %9s %9s %10s\n",
              "chain",
              "solver",
              "seed",
              "success",
              "in_lim",
              "median_us",
              "p95_us",
              "max_us",
              "mean_iter");
}

void printRow(const Row& r)
{
  const std::vector<double>& t = r.times;
  int ok = 0, okLim = 0;
  double iter = 0.0;
  for (const Query& q : r.queries) {
    ok += q.success ? 1 : 0;
    okLim += q.success && q.inLimits ? 1 : 0;
    iter += q.iterations;
  }
  const double n = static_cast<double>(std::max<size_t>(1, r.queries.size()));
  std::printf("%-11s %-18s %-5s %7.1f%% %7.1f%% %10.1f %9.1f %9.1f %10.1f\n",
              r.chain.c_str(),
              r.solver.c_str(),
              r.seed.c_str(),
              100.0 * ok / n,
              100.0 * okLim / n,
              percentile(t, 0.5),
              percentile(t, 0.95),
              percentile(t, 1.0),
              iter / n);
}

std::string vec3(const Eigen::Vector3d& v)
{
  char b[96];
  std::snprintf(b, sizeof b, "(%.4f, %.4f, %.4f)", v.x(), v.y(), v.z());
  return b;
}

double elapsedUs(std::chrono::steady_clock::time_point t0)
{
  return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
}

bool withinLimits(const fik::Model& m, const Eigen::VectorXd& q, const std::vector<int>& dofs)
{
  for (int k : dofs) {
    const fik::Dof& d = m.dofs()[static_cast<size_t>(k)];
    if (q[k] < d.lower - kLimitSlack || q[k] > d.upper + kLimitSlack)
      return false;
  }
  return true;
}

/// q's `dofs` drawn uniformly within their limits (the others unchanged).
void randomize(const fik::Model& m,
               const std::vector<int>& dofs,
               std::mt19937& rng,
               Eigen::VectorXd& q)
{
  for (int k : dofs) {
    const fik::Dof& d = m.dofs()[static_cast<size_t>(k)];
    q[k] = std::uniform_real_distribution<double>(d.lower, d.upper)(rng);
  }
}

/// q's `dofs` moved by up to +-offset each, clamped to the limits.
Eigen::VectorXd perturb(const fik::Model& m,
                        const std::vector<int>& dofs,
                        double offset,
                        std::mt19937& rng,
                        Eigen::VectorXd q)
{
  for (int k : dofs) {
    const fik::Dof& d = m.dofs()[static_cast<size_t>(k)];
    q[k] = std::clamp(
      q[k] + std::uniform_real_distribution<double>(-offset, offset)(rng), d.lower, d.upper);
  }
  return q;
}

/// Up to `count` failed queries of a row, with their targets, for the report.
void printFailures(const Row& r,
                   const std::vector<Eigen::Vector3d>& targets,
                   const std::vector<Eigen::VectorXd>& configs,
                   const fik::Model& m,
                   const std::vector<int>& dofs,
                   int count)
{
  int shown = 0;
  for (size_t i = 0; i < r.queries.size() && shown < count; ++i) {
    const Query& q = r.queries[i];
    if (q.success && q.inLimits)
      continue;
    if (shown == 0)
      std::printf("  %s / %s / %s, failed queries (first %d):\n",
                  r.chain.c_str(),
                  r.solver.c_str(),
                  r.seed.c_str(),
                  count);
    std::printf("    #%zu target %s m, error %.3g m, %d iterations, %.0f us, %s%s\n",
                i,
                vec3(targets[i]).c_str(),
                q.error,
                q.iterations,
                q.us,
                q.reason.c_str(),
                q.inLimits ? "" : ", outside the joint limits");
    std::printf("       generating configuration (deg):");
    for (int k : dofs)
      std::printf(
        " %s=%.1f", m.dofs()[static_cast<size_t>(k)].name.c_str(), configs[i][k] * 180.0 / M_PI);
    std::printf("\n");
    ++shown;
  }
}

#ifdef FATIGUEIK_BENCH_HAVE_KDL
KDL::Vector toKdl(const Eigen::Vector3d& v)
{
  return KDL::Vector(v.x(), v.y(), v.z());
}
Eigen::Vector3d fromKdl(const KDL::Vector& v)
{
  return Eigen::Vector3d(v.x(), v.y(), v.z());
}
KDL::Rotation toKdl(const Eigen::Matrix3d& R)
{
  return KDL::Rotation(
    R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1), R(2, 2));
}
Eigen::Matrix3d fromKdl(const KDL::Rotation& R)
{
  Eigen::Matrix3d m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      m(i, j) = R(i, j);
  return m;
}

/// Forward kinematics that counts its calls: ChainIkSolverPos_NR_JL does one per iteration
/// and does not report its iteration count.
class CountingFk : public KDL::ChainFkSolverPos_recursive
{
public:
  using KDL::ChainFkSolverPos_recursive::ChainFkSolverPos_recursive;
  using KDL::ChainFkSolverPos_recursive::JntToCart;
  int JntToCart(const KDL::JntArray& q, KDL::Frame& p, int segmentNr = -1) override
  {
    ++calls;
    return KDL::ChainFkSolverPos_recursive::JntToCart(q, p, segmentNr);
  }
  int calls = 0;
};
#endif

int run(int samples, int rounds)
{
  const fik::Model model = fik::buildDefaultHuman();
  std::printf("FatigueIK inverse-kinematics benchmark (TRAC-IK protocol, Beeson & Ames 2015)\n");
  std::printf("model: default human (%d DOFs), %d random samples per row, %d round%s (the rows "
              "take turns), per-query wall time (steady_clock), median/p95/max over the queries "
              "of all rounds (nearest rank)\n\n",
              model.numDofs(),
              samples,
              rounds,
              rounds == 1 ? "" : "s");
#ifndef FATIGUEIK_BENCH_HAVE_KDL
  std::printf("KDL comparison rows: not built (Orocos KDL was not found at configure time)\n\n");
#endif

  // ---------------------------------------------------------------------------------------
  // 7-DOF arm.
  std::vector<int> arm;
  for (const std::string& n : kArmDofs)
    arm.push_back(model.dofIndex(n));
  const int grip = model.siteIndex("r_grip");
  const int hand = model.sites()[static_cast<size_t>(grip)].segment;
  const int pelvis = model.segmentIndex("pelvis");
  const Eigen::VectorXd zero = model.zeroPosture();
  fik::Data data(model);
  fik::forwardKinematics(model, data, zero);
  // Cold seed: the model's rest posture on the arm DOFs (every other DOF at zero).
  Eigen::VectorXd armRest = zero;
  std::string restText;
  for (int k : arm) {
    armRest[k] = model.dofs()[static_cast<size_t>(k)].rest;
    if (armRest[k] != 0.0) {
      char b[96];
      std::snprintf(b,
                    sizeof b,
                    "%s%s = %.1f deg",
                    restText.empty() ? "" : ", ",
                    model.dofs()[static_cast<size_t>(k)].name.c_str(),
                    armRest[k] * 180.0 / M_PI);
      restText += b;
    }
  }
  if (restText.empty())
    restText = "all zero: arm straight down, elbow at its limit, a singular configuration";
  fik::Root pelvisRoot;
  pelvisRoot.segment = pelvis;
  pelvisRoot.pose = data.pose[static_cast<size_t>(pelvis)];

  // Targets: the grip point (and, for NR_JL, the hand's full frame) of random configurations.
  std::mt19937 rng(kTargetSeed);
  std::vector<Eigen::VectorXd> armConfigs, armWarm;
  std::vector<Eigen::Vector3d> armTargets;
  std::vector<Eigen::Matrix3d> armTargetRotations;
  for (int i = 0; i < samples; ++i) {
    Eigen::VectorXd q = zero;
    randomize(model, arm, rng, q);
    fik::forwardKinematics(model, data, q, pelvisRoot);
    armConfigs.push_back(q);
    armTargets.push_back(fik::sitePosition(model, data, grip));
    armTargetRotations.push_back(data.pose[static_cast<size_t>(hand)].rotation());
  }
  std::mt19937 warmRng(kWarmSeed);
  for (int i = 0; i < samples; ++i)
    armWarm.push_back(perturb(model, arm, kArmWarmOffset, warmRng, armConfigs[i]));

  // Grip error of a solution (the arm DOFs of q; everything else at zero), with our FK.
  auto armError = [&](const Eigen::VectorXd& q, int i) {
    fik::forwardKinematics(model, data, q, pelvisRoot);
    return (fik::sitePosition(model, data, grip) - armTargets[static_cast<size_t>(i)]).norm();
  };

  std::vector<Row> rows;
  std::vector<Runner> runners;
  fik::SolverOptions armOptions; // the defaults suffice (see the printout)
  fik::IKSolver armSolver(model, armOptions);
  for (const bool warm : { false, true }) {
    rows.push_back(Row{ "arm-7dof", "fatigueik", warm ? "warm" : "cold", {}, {} });
    runners.push_back([&, warm](int i) {
      Eigen::VectorXd q = warm ? armWarm[static_cast<size_t>(i)] : armRest;
      const auto t0 = std::chrono::steady_clock::now();
      fik::IKProblem problem;
      problem.root = pelvisRoot;
      problem.activeDofs = arm;
      fik::Task task = fik::positionTask(model, "r_grip", armTargets[static_cast<size_t>(i)], 1);
      task.tolerance = kArmTolerance;
      task.maxStep = kArmTaskMaxStep;
      problem.tasks.push_back(task);
      problem.jointLimits = true;
      const fik::SolveReport rep = armSolver.solve(problem, q);
      Query r;
      r.us = elapsedUs(t0);
      r.iterations = rep.iterations;
      r.error = armError(q, i);
      r.success = r.error <= kArmTolerance;
      r.inLimits = withinLimits(model, q, arm);
      r.reason = fik::toString(rep.reason);
      return r;
    });
  }

#ifdef FATIGUEIK_BENCH_HAVE_KDL
  // The same chain in KDL: one segment per DOF, rotating about the DOF's world axis through
  // its joint centre at the zero posture (where every frame is parallel to the world's), then
  // a fixed segment to the grip point. The chain's base frame is the world frame, which is
  // also the right clavicle's (fixed) frame up to a translation.
  fik::forwardKinematics(model, data, zero, pelvisRoot);
  KDL::Chain chain;
  for (int k : arm)
    chain.addSegment(KDL::Segment(model.dofs()[static_cast<size_t>(k)].name,
                                  KDL::Joint(model.dofs()[static_cast<size_t>(k)].name,
                                             toKdl(data.centre[static_cast<size_t>(k)]),
                                             toKdl(data.axis[static_cast<size_t>(k)]),
                                             KDL::Joint::RotAxis),
                                  KDL::Frame::Identity()));
  chain.addSegment(KDL::Segment("r_grip",
                                KDL::Joint(KDL::Joint::Fixed),
                                KDL::Frame(toKdl(fik::sitePosition(model, data, grip)))));
  const unsigned nj = chain.getNrOfJoints();
  KDL::JntArray qMin(nj), qMax(nj);
  for (unsigned j = 0; j < nj; ++j) {
    qMin(j) = model.dofs()[static_cast<size_t>(arm[j])].lower;
    qMax(j) = model.dofs()[static_cast<size_t>(arm[j])].upper;
  }
  auto toJnt = [&](const Eigen::VectorXd& q) {
    KDL::JntArray a(nj);
    for (unsigned j = 0; j < nj; ++j)
      a(j) = q[arm[j]];
    return a;
  };
  auto fromJnt = [&](const KDL::JntArray& a) {
    Eigen::VectorXd q = zero;
    for (unsigned j = 0; j < nj; ++j)
      q[arm[j]] = a(j);
    return q;
  };

  // Check KDL's FK against ours.
  {
    KDL::ChainFkSolverPos_recursive fk(chain);
    std::mt19937 checkRng(99);
    double maxPos = 0.0, maxRot = 0.0;
    const int checks = 20;
    for (int i = 0; i < checks; ++i) {
      Eigen::VectorXd q = zero;
      randomize(model, arm, checkRng, q);
      KDL::Frame f;
      if (fk.JntToCart(toJnt(q), f) < 0) {
        std::fprintf(stderr, "error: KDL forward kinematics failed\n");
        return 1;
      }
      fik::forwardKinematics(model, data, q, pelvisRoot);
      maxPos = std::max(maxPos, (fromKdl(f.p) - fik::sitePosition(model, data, grip)).norm());
      const Eigen::Matrix3d dR =
        fromKdl(f.M).transpose() * data.pose[static_cast<size_t>(hand)].rotation();
      maxRot = std::max(maxRot, Eigen::AngleAxisd(dR).angle());
    }
    std::printf("KDL chain: %u joints, %u segments; FK check at %d random configurations: max "
                "|p_KDL - p_ours| = %.2e m, max rotation difference = %.2e rad\n",
                nj,
                chain.getNrOfSegments(),
                checks,
                maxPos,
                maxRot);
    if (!(maxPos <= 1e-9) || !(maxRot <= 1e-9)) {
      std::fprintf(stderr,
                   "error: the KDL chain does not reproduce our forward kinematics "
                   "(tolerance 1e-9 m / 1e-9 rad)\n");
      return 1;
    }
  }

  // LMA: position only (orientation weights 0); stops when |dp| < eps = the tolerance.
  Eigen::Matrix<double, 6, 1> L;
  L << 1, 1, 1, 0, 0, 0;
  KDL::ChainIkSolverPos_LMA lma(chain, L, kArmTolerance, kLmaMaxIter);
  // NR_JL: full pose; every twist component below eps = tol/sqrt(3) puts |dp| below tol.
  const double nrEps = kArmTolerance / std::sqrt(3.0);
  CountingFk nrFk(chain);
  KDL::ChainIkSolverVel_pinv nrVel(chain);
  KDL::ChainIkSolverPos_NR_JL nrjl(chain, qMin, qMax, nrFk, nrVel, kNrJlMaxIter, nrEps);

  KDL::JntArray out(nj);
  for (const bool useLma : { true, false })
    for (const bool warm : { false, true }) {
      rows.push_back(
        Row{ "arm-7dof", useLma ? "KDL LMA" : "KDL NR_JL", warm ? "warm" : "cold", {}, {} });
      runners.push_back([&, useLma, warm](int i) {
        const KDL::JntArray init = toJnt(warm ? armWarm[static_cast<size_t>(i)] : armRest);
        const KDL::Frame goal = useLma
                                  ? KDL::Frame(toKdl(armTargets[static_cast<size_t>(i)]))
                                  : KDL::Frame(toKdl(armTargetRotations[static_cast<size_t>(i)]),
                                               toKdl(armTargets[static_cast<size_t>(i)]));
        nrFk.calls = 0;
        const auto t0 = std::chrono::steady_clock::now();
        const int status =
          useLma ? lma.CartToJnt(init, goal, out) : nrjl.CartToJnt(init, goal, out);
        Query r;
        r.us = elapsedUs(t0);
        // NR_JL: one FK per iteration, plus the final one that finds it converged.
        r.iterations = useLma ? lma.lastNrOfIter
                              : (status == KDL::SolverI::E_NOERROR ? nrFk.calls - 1 : nrFk.calls);
        const Eigen::VectorXd q = fromJnt(out);
        r.error = armError(q, i);
        r.success = r.error <= kArmTolerance;
        r.inLimits = withinLimits(model, q, arm);
        r.reason = useLma ? lma.strError(status) : nrjl.strError(status);
        return r;
      });
    }
#endif
  bool deterministic = runRounds(rows, runners, samples, rounds);
  const size_t armRows = rows.size();

  // ---------------------------------------------------------------------------------------
  // Whole body, direct strategy.
  const fik::Strategy strategy = fik::loadStrategy("direct");
  const fik::ReachSetup setup(model, strategy, "whole-body", fik::Hand::Right);
  const Eigen::VectorXd start = setup.startPosture();
  // Randomized: the right arm (clavicle to wrist) and the lumbar and thoracic spine; the legs,
  // the base, the neck and the other arm stay at the start posture, so the feet are on their
  // supports. Configurations whose CoM leaves the balance polygon, or whose grip lies inside
  // the body (Kinematics/BodyVolume.h: a reach query refuses those), are drawn again.
  std::vector<int> bodyRandom;
  for (int k = 0; k < model.numDofs(); ++k) {
    const std::string& n = model.dofs()[static_cast<size_t>(k)].name;
    if (n.rfind("r_sternoclavicular_", 0) == 0 || n.rfind("r_shoulder_", 0) == 0 ||
        n.rfind("r_elbow_", 0) == 0 || n.rfind("r_wrist_", 0) == 0 || n.rfind("vl5_", 0) == 0 ||
        n.rfind("vt10_", 0) == 0)
      bodyRandom.push_back(k);
  }
  std::vector<Eigen::VectorXd> bodyConfigs, bodyWarm;
  std::vector<Eigen::Vector3d> bodyTargets;
  int rejected = 0;
  std::mt19937 bodyRng(kTargetSeed + 1);
  while (static_cast<int>(bodyConfigs.size()) < samples) {
    Eigen::VectorXd q = start;
    randomize(model, bodyRandom, bodyRng, q);
    fik::forwardKinematics(model, data, q);
    const Eigen::Vector3d grip = fik::sitePosition(model, data, setup.gripSite());
    const int hand = model.sites()[static_cast<size_t>(setup.gripSite())].segment;
    if (!fik::insideConvexPolygon(setup.supportPolygon(),
                                  Eigen::Vector2d(data.com.x(), data.com.z()),
                                  strategy.balanceMargin) ||
        fik::segmentContaining(fik::bodyCapsules(model, data),
                               grip,
                               { hand, model.segments()[static_cast<size_t>(hand)].parent }) >= 0) {
      if (++rejected > 100 * samples + 1000) {
        std::fprintf(stderr, "error: cannot draw balanced whole-body configurations\n");
        return 1;
      }
      continue;
    }
    bodyConfigs.push_back(q);
    bodyTargets.push_back(fik::sitePosition(model, data, setup.gripSite()));
  }
  std::mt19937 bodyWarmRng(kWarmSeed + 1);
  for (int i = 0; i < samples; ++i)
    bodyWarm.push_back(perturb(
      model, bodyRandom, kBodyWarmOffset, bodyWarmRng, bodyConfigs[static_cast<size_t>(i)]));

  fik::SolverOptions bodyOptions; // the defaults
  fik::IKSolver bodySolver(model, bodyOptions);
  std::vector<Row> bodyRows;
  std::vector<Runner> bodyRunners;
  for (const bool warm : { false, true }) {
    bodyRows.push_back(Row{ "whole-body", "fatigueik(direct)", warm ? "warm" : "cold", {}, {} });
    bodyRunners.push_back([&, warm](int i) {
      const Eigen::VectorXd& seed = warm ? bodyWarm[static_cast<size_t>(i)] : start;
      const auto t0 = std::chrono::steady_clock::now();
      const fik::ReachResult res =
        fik::reach(bodySolver, setup, bodyTargets[static_cast<size_t>(i)], seed, kBodyTolerance);
      Query r;
      r.us = elapsedUs(t0);
      r.iterations = res.solve.iterations;
      r.error = res.positionError;
      r.success = res.reached;
      r.inLimits = withinLimits(model, res.posture, setup.activeDofs());
      r.reason = fik::toString(res.solve.reason);
      if (!res.comInSupport)
        r.reason += ", CoM outside the support polygon";
      if (res.supportDrift > 1e-5)
        r.reason += ", support drift " + std::to_string(res.supportDrift) + " m";
      if (res.maxConstraintViolation > 1e-9)
        r.reason += ", constraint violation " + std::to_string(res.maxConstraintViolation);
      if (res.insideSegment >= 0)
        r.reason += ", goal inside the " +
                    model.segments()[static_cast<size_t>(res.insideSegment)].name +
                    " (body volume)";
      return r;
    });
  }
  deterministic = runRounds(bodyRows, bodyRunners, samples, rounds) && deterministic;
  for (Row& r : bodyRows)
    rows.push_back(std::move(r));

  // ---------------------------------------------------------------------------------------
  printHeader();
  for (size_t i = 0; i < rows.size(); ++i) {
    if (i == armRows)
      std::printf("\n");
    printRow(rows[i]);
  }

  std::printf("\nsuccess: final grip position within tolerance (our FK on the returned joint "
              "angles); in_lim: success and every joint within its limits.\n");
  std::printf("iterations: fatigueik = SolveReport::iterations, LMA = lastNrOfIter, NR_JL = "
              "Newton steps (FK calls).\n\n");
  std::printf("arm-7dof: %s; base = right clavicle (pelvis fixed, every other DOF at zero); "
              "end effector = r_grip.\n",
              "r_shoulder_{flexion,abduction,rotation}, r_elbow_{flexion,pronation}, "
              "r_wrist_{flexion,deviation}");
  std::printf("  targets: grip point of %d configurations uniform within the joint limits; "
              "tolerance %.0e m on the grip POSITION\n",
              samples,
              kArmTolerance);
  std::printf("  (TRAC-IK uses 1e-5 on the full pose; the grip is a point, so fatigueik and "
              "LMA solve position only; NR_JL solves the FULL 6-D pose of the hand frame,\n"
              "  target = the random configuration's hand frame, and counts success on the "
              "position error).\n");
  std::printf("  seeds: cold = the model's rest posture on the arm DOFs (%s); warm = the "
              "target's configuration + U(-%.2f, %.2f) rad per joint, clamped to the limits.\n",
              restText.c_str(),
              kArmWarmOffset,
              kArmWarmOffset);
  std::printf("  fatigueik: position task (gain 1, maxStep %.2f m, tolerance %.0e m), "
              "jointLimits on, root fixed at the pelvis; SolverOptions: maxIterations %d, "
              "maxJointStep %.2f, dampingThreshold %.3f, maxDamping %.2f, stallIterations %d, "
              "progressTolerance %.0e.\n",
              kArmTaskMaxStep,
              kArmTolerance,
              armOptions.maxIterations,
              armOptions.maxJointStep,
              armOptions.dampingThreshold,
              armOptions.maxDamping,
              armOptions.stallIterations,
              armOptions.progressTolerance);
#ifdef FATIGUEIK_BENCH_HAVE_KDL
  std::printf("  KDL LMA: L = (1,1,1,0,0,0), eps %.0e, maxiter %d, no joint limits (in_lim "
              "shows how many of its solutions are valid).\n",
              kArmTolerance,
              kLmaMaxIter);
  std::printf("  KDL NR_JL: ChainFkSolverPos_recursive + ChainIkSolverVel_pinv (defaults), "
              "q_min/q_max from the model (clamping), eps %.2e per twist component, maxiter "
              "%d.\n",
              nrEps,
              kNrJlMaxIter);
  std::printf("  (TRAC-IK comparisons cap KDL by a ~5 ms timeout; here by the iteration caps "
              "above.)\n");
#else
  std::printf("  KDL rows skipped: Orocos KDL (orocos_kdl) was not found when this benchmark "
              "was configured; install liborocos-kdl-dev and re-run CMake.\n");
#endif
  double handTolerance = 0.0;
  for (const fik::StrategyTask& t : strategy.tasks)
    if (t.task.type == fik::TaskType::Position && handTolerance == 0.0)
      handTolerance = t.task.tolerance;
  std::printf("\nwhole-body: strategy 'direct', chain 'whole-body' (%zu active DOFs; %s; "
              "both feet planted; balance polygon with margin %.2f m), right hand, "
              "fik::reach tolerance %.3f m\n",
              setup.activeDofs().size(),
              setup.root().floating() ? "floating base"
                                      : "solved with the left foot as the root, the right held",
              strategy.balanceMargin,
              kBodyTolerance);
  std::printf("  (the strategy's hand task stops at its own tolerance of %.4f m; success = "
              "ReachResult::reached: position, balance, supports and constraints).\n",
              handTolerance);
  std::printf("  targets: grip point of random configurations of the right arm (clavicle to "
              "wrist) and the vl5/vt10 spine, uniform within the limits, with the legs, base, "
              "neck and left arm at the start posture;\n  configurations whose CoM leaves the "
              "balance polygon or whose grip lies inside the body were redrawn (%d rejected), "
              "so every target has a valid witness posture.\n",
              rejected);
  std::printf("  seeds: cold = setup.startPosture(); warm = the target's configuration + "
              "U(-%.2f, %.2f) rad on the randomized joints, clamped to the limits.\n",
              kBodyWarmOffset,
              kBodyWarmOffset);
  std::printf("  SolverOptions: the defaults (maxIterations %d, maxJointStep %.2f).\n",
              bodyOptions.maxIterations,
              bodyOptions.maxJointStep);

  std::printf("\nrounds: %d; every round gave the same answers as the first: %s\n",
              rounds,
              deterministic ? "yes" : "NO (see the warnings above)");

  // Failures, if any.
  bool header = false;
  for (size_t i = 0; i < rows.size(); ++i) {
    const bool body = i >= armRows;
    const bool anyFailed = std::any_of(rows[i].queries.begin(),
                                       rows[i].queries.end(),
                                       [](const Query& q) { return !(q.success && q.inLimits); });
    if (!anyFailed)
      continue;
    if (!header)
      std::printf("\nexamples of failed queries (index, target, final error, iterations, "
                  "time, stop reason):\n");
    header = true;
    printFailures(rows[i],
                  body ? bodyTargets : armTargets,
                  body ? bodyConfigs : armConfigs,
                  model,
                  body ? bodyRandom : arm,
                  2);
  }
  return 0;
}

} // namespace

int main(int argc, char** argv)
{
  int values[2] = { 1000, 3 }; // samples, rounds
  if (argc > 3 ||
      (argc >= 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help"))) {
    std::printf("usage: %s [samples [rounds]]   (random targets per row, default 1000; rounds "
                "of every row, default 3)\n",
                argv[0]);
    return argc > 3 ? 2 : 0;
  }
  const char* what[2] = { "samples", "rounds" };
  const long most[2] = { 1000000, 100 };
  for (int a = 1; a < argc; ++a) {
    char* end = nullptr;
    const long n = std::strtol(argv[a], &end, 10);
    if (end == argv[a] || *end != '\0' || n < 1 || n > most[a - 1]) {
      std::fprintf(stderr,
                   "error: %s must be an integer in [1, %ld], got '%s'\n",
                   what[a - 1],
                   most[a - 1],
                   argv[a]);
      return 2;
    }
    values[a - 1] = static_cast<int>(n);
  }
  try {
    return run(values[0], values[1]);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
