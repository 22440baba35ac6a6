// FatigueIK: one reach query and the hold that labels it (thesis §5.4.2: "the achieved posture
// is maintained during certain time in order to assess how fatiguing the posture is"), for a
// reach volume's corners and for any given points (holdFatigueAt, vtkHoldFatigue).
#pragma once

#include "Fatigue/Hold.h"
#include "Fatigue/Simulation.h"
#include "IK/Strategy.h"
#include "Kinematics/BodyVolume.h"

#include <functional>
#include <limits>
#include <vector>

namespace fik {

/// What a point's query found. The numbers are stored in the VTK arrays (PointStatus).
enum class PointStatus : int
{
  NotReached = 0, ///< the grip did not come within the tolerance
  Reached = 1,    ///< reached, and the hold annotated it (when a hold was asked)
  InsideBody = 2, ///< the goal lies inside the body at the closest posture: not reached
  BelowFloor = 3, ///< below the floor (y < 0): not reached, no IK asked
  /// reached, but the held posture's weakest half-joint gives out before the hold ends (its
  /// endurance is shorter than the hold time): reachable, not sustainable (Reachable stays 1)
  ReachedOverloaded = 4
};
const char* toString(PointStatus s);

/// The hold that labels a reached point: a mass in the reaching hand, held for a time,
/// statically (the posture as solved) or adaptively (fatigue minimization from it).
struct HoldOptions
{
  double load = 0.0;         ///< kg held in the reaching hand
  double hold = 60.0;        ///< s of holding the posture (0: no annotation)
  bool adaptiveHold = false; ///< let the posture adapt during the hold (fatigue minimization)
  double tonus = 0.5;        ///< for the adaptive hold
  /// Choose the reached posture with the load in mind (Documentation/Method.md, "Effort-aware
  /// reach"): after the reach, a lowest-priority effort task (a gradient step on the sum of
  /// the squared target loads, at the level of the rest posture) moves the redundant DOFs
  /// while the hand stays on the goal; the lighter posture is kept if it is still reached.
  bool effortAware = true;
  int effortIterations = 4;    ///< effort steps at most (each one IK step)
  double effortGain = 0.2;     ///< rad asked per unit of |grad E| (E is dimensionless)
  double effortMaxStep = 0.15; ///< rad, clamp of one effort step (over the chain)
  /// No effort steps when the reached posture's largest target load is below this: a light
  /// posture has nothing to gain (and the map stays as fast as without).
  double effortThreshold = 0.15;
};

/// How a point's reach query is asked: the reach tolerance, the convergence rules and the
/// IK limits per point.
struct PointQueryOptions
{
  double tolerance = 0.005; ///< m, reach tolerance
  /// false (default): a query ends when the hand is there, the gaze need not have converged
  /// (it still turns the head meanwhile).
  bool gazeRequired = false;
  /// The hand task counts as met at this fraction of `tolerance` (the strategy's finer
  /// tolerance is for single queries); 0: the strategy's.
  double handTolerance = 0.5;
  bool floorBlocks = true; ///< points below the floor (y < 0) are unreachable, no IK asked
  /// Points outside one of the chain's reach balls (chainReachBalls) by more than `tolerance`
  /// are not reached, no IK asked: no posture of the chain puts the grip there.
  bool quickReject = true;
  /// The solver's options per query: a cap of 100 iterations, a stall window of 6, no restarts,
  /// an extrapolated stop at a factor of 2, damping that fades from 0.5 m (defaultIK()).
  SolverOptions ik = defaultIK();

  static SolverOptions defaultIK();
};

/// A ball that holds every grip position the chain can give (Documentation/Method.md §8,
/// "Quick rejects"): centred on a point fixed to a segment that the solve keeps in place (the
/// fixed root or the unmoving pelvis and the segments joined to them by joints outside the
/// chain, a support: its inboard joint's centre at the start posture), of radius the sum
/// of the distances, each within one rigid segment, between the joint centres on the tree
/// path from it to the grip site, plus a support's drift allowance (1e-5 m). Infinite when a
/// joint on the path has a sliding DOF in the chain.
struct ReachBall
{
  int segment = -1; ///< the fixed segment
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = std::numeric_limits<double>::infinity(); ///< m
  /// m: every volume (Kinematics/BodyVolume.h) of a segment that the chain moves lies within
  /// this distance of the centre; a point beyond it can lie only in a segment kept in place.
  double bodyRadius = std::numeric_limits<double>::infinity();
};
/// One ball per segment the solve keeps in place; a grip position outside any of them cannot
/// be reached.
std::vector<ReachBall> chainReachBalls(const ReachSetup& setup);

/// The answer at one point: reached or not (and why), the posture, and the hold's fatigue.
struct PointAnswer
{
  PointStatus status = PointStatus::NotReached;
  bool reached = false;
  double positionError = 0.0; ///< m; a lower bound when decided by a reach ball (no IK)
  Eigen::VectorXd posture;    ///< the solved (closest) posture; empty when no IK was asked
  double fatigue = std::numeric_limits<double>::quiet_NaN();   ///< max MF after the hold
  double endurance = std::numeric_limits<double>::quiet_NaN(); ///< s, weakest half-joint
  int weakest = -1;                                            ///< its index
  bool queried = false; ///< false: decided without IK (below the floor, outside a reach ball)
  int iterations = 0;   ///< IK iterations its query took (all attempts)
  /// Where the reach solve's iterations went (all its attempts; without the effort task's);
  /// for profiles only, like `seconds` (not written, not carried between MPI ranks).
  IterationPhases phases;
  /// The effort task's steps and its verifying solve's iterations, whether or not its posture
  /// was kept (those of a kept one are also in `iterations`); for profiles only.
  int effortIterations = 0;
  int insideSegment = -1; ///< the segment holding the goal (PointStatus::InsideBody)
  /// Largest target load of the reached posture before and after the effort task (NaN when
  /// it did not run); maxTargetLoad <= maxTargetLoadBefore.
  double maxTargetLoadBefore = std::numeric_limits<double>::quiet_NaN();
  double maxTargetLoad = std::numeric_limits<double>::quiet_NaN();
  /// Wall time of the query's phases (s): the reach IK (every attempt), the effort task (its
  /// steps and its re-solve), the hold's fatigue. For profiles only: never written to a file
  /// (files are the same bytes on every run).
  struct Phases
  {
    double reach = 0.0, effort = 0.0, hold = 0.0;
  } seconds;
};

/// What the queries of one setup share (built once, read by every worker): the passive
/// torques and the load case of the hold.
class PointHoldContext
{
public:
  PointHoldContext(const ReachSetup& setup, const HoldOptions& hold);
  const ReachSetup& setup() const { return *setup_; }
  const HoldOptions& hold() const { return hold_; }
  const PassiveTorques& passive() const { return passive_; }
  const LoadCase& loadCase() const { return loadCase_; }
  const std::vector<ReachBall>& reachBalls() const { return balls_; }
  /// The body's volumes at the start posture, and the segments that the chain moves (whose
  /// volumes are not known before a solve): what a point the reach balls reject may lie in.
  const std::vector<Capsule>& startVolumes() const { return startVolumes_; }
  const std::vector<int>& movingSegments() const { return moving_; }

private:
  const ReachSetup* setup_;
  HoldOptions hold_;
  PassiveTorques passive_;
  LoadCase loadCase_;
  std::vector<ReachBall> balls_;
  std::vector<Capsule> startVolumes_;
  std::vector<int> moving_;
};

/// Reaches `goal` from `seed` (the start posture when empty) and, when reached and a hold is
/// asked, holds the solved posture: statically, or adaptively (a simulation from the solved
/// posture). A solve from a neighbour's seed that ends with the goal inside the body is asked
/// once more from the start posture. `solver` and `scratch` belong to the calling thread.
PointAnswer reachAndHold(IKSolver& solver,
                         Data& scratch,
                         const PointHoldContext& context,
                         const Eigen::Vector3d& goal,
                         const Eigen::VectorXd& seed,
                         const PointQueryOptions& query);

/// The hold at each of `points`: every point asked from the start posture (so the answers do
/// not depend on the order or the thread count), on `threads` workers (0: all cores).
std::vector<PointAnswer> holdFatigueAt(const ReachSetup& setup,
                                       const std::vector<Eigen::Vector3d>& points,
                                       const HoldOptions& hold,
                                       const PointQueryOptions& query = {},
                                       int threads = 0,
                                       const std::function<void(double)>& progress = {});

/// What `fatigueik hold` (and fatigueik.core.hold) reports: the posture held, its hold over
/// time, and whether the centre of mass stays over the support.
struct HeldPosture
{
  PointAnswer answer; ///< the posture (reached, or prescribed) and its status
  HoldResult hold;    ///< torques, target loads, the fatigue over time, endurance times
  bool comInSupport = true;
};

/// The hold `fatigueik hold` reports. With `prescribed` empty: the posture a reach map holds at
/// `goal` (reachAndHold with a map's query options: the same reach, the same effort-aware
/// choice, so a map and a hold agree); a goal decided without IK (below the floor) throws
/// fik::Error. With `prescribed` (a full posture): that posture placed from the strategy's root,
/// held as it is (no IK). Then held with hold.load in the hand for hold.hold s from the rested
/// state, sampled every sampleDt s.
HeldPosture holdAt(const ReachSetup& setup,
                   const Eigen::Vector3d& goal,
                   const HoldOptions& hold,
                   double sampleDt,
                   const Eigen::VectorXd& prescribed = Eigen::VectorXd());

} // namespace fik
