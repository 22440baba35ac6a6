// FatigueIK: reachable volumes labelled with fatigue (seed §5.4, Fig. 5-7, appendix C).
//
// An adaptive octree over a root cube: the IK engine is asked, for a reaching strategy, whether
// the grip reaches each voxel corner; a voxel whose eight corners are reached is reachable, one
// with none reached is unreachable, a mixed one is split into eight children, down to the
// maximum depth (mixed voxels there are the boundary). Down to the minimum depth every voxel is
// split, so a coarse all-unreachable root cannot end the search. Corners live on the integer
// lattice of the finest level and each is solved exactly once. Levels are processed one after
// the other; within a level the corners are solved in parallel, each seeded with the posture of
// the nearest reached corner of its parent voxel (known before the level starts), so the result
// is the same for any number of threads. Every reached corner then holds its posture for a
// given time with a load in the hand (seed §5.4.2), and the fatigue labels the point.
#pragma once

#include "Fatigue/Hold.h"
#include "IK/Strategy.h"

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace fik {

/// What a reach volume is built from: bounds, depths, the reach tolerance, the hold and the
/// IK limits per corner.
struct ReachVolumeOptions
{
  Eigen::AlignedBox3d bounds;     ///< the root cube (m); empty: sized from the body and chain
  int minDepth = 2;               ///< levels split whatever their corners say
  int maxDepth = 5;               ///< finest level (the lattice has 2^maxDepth cells per side)
  double tolerance = 0.005;       ///< m, reach tolerance
  double load = 0.0;              ///< kg held in the reaching hand during the hold
  double hold = 60.0;             ///< s of holding each reached posture (0: no annotation)
  bool adaptiveHold = false;      ///< let the posture adapt during the hold (fatigue minimization)
  double tonus = 0.5;             ///< for the adaptive hold
  int threads = 0;                ///< 0: all cores
  int restarts = 0;               ///< IK restarts per corner (see SolverOptions::restarts)
  int maxIterations = 100;        ///< IK iteration cap per corner
  int stallIterations = 6;        ///< IK stall window per corner (see SolverOptions)
  double projectedProgress = 1.0; ///< see SolverOptions::projectedProgressFactor (0: off)
  /// false (default): a corner's query ends when the hand is there, the gaze need not have
  /// converged (it still turns the head meanwhile).
  bool gazeRequired = false;
  /// The hand task of a corner's query counts as met at this fraction of `tolerance` (the
  /// strategy's finer tolerance is for single queries); 0: the strategy's.
  double handTolerance = 0.5;
  bool floorBlocks = true;              ///< corners below the floor (y < 0) are unreachable, no IK
  std::function<void(double)> progress; ///< called with the fraction done (from one thread)
};

/// The root cube the options would use when bounds is empty.
Eigen::AlignedBox3d defaultReachBounds(const ReachSetup& setup);

/// Refuses options that would exhaust memory or make no sense; throws fik::Error.
void checkReachOptions(const ReachVolumeOptions& o, const Model& model);

/// One lattice corner: where it is, whether the grip reached it, its posture and fatigue.
struct ReachCorner
{
  std::array<int, 3> lattice; ///< integer coordinates on the finest lattice
  Eigen::Vector3d position;   ///< world (m)
  bool reached = false;
  double positionError = 0.0;                                  ///< m
  Eigen::VectorXd posture;                                     ///< the solved (closest) posture
  double fatigue = std::numeric_limits<double>::quiet_NaN();   ///< max MF after the hold
  double endurance = std::numeric_limits<double>::quiet_NaN(); ///< s, weakest half-joint
  int weakest = -1;                                            ///< its index
  bool queried = false; ///< false: decided without IK (below the floor)
  int iterations = 0;   ///< IK iterations its query took (all attempts)
};

/// One leaf voxel of the octree: its place, depth, status and corners.
struct ReachLeaf
{
  std::array<int, 3> origin; ///< lattice coordinates of its minimum corner
  int depth = 0;
  int status = 0;             ///< 0 unreachable, 1 boundary, 2 reachable
  std::array<int, 8> corners; ///< indices into ReachVolume::corners (VTK voxel order)
};

/// A built reach volume: its corners (solved once each) and leaves.
struct ReachVolume
{
  Eigen::AlignedBox3d bounds;
  int maxDepth = 0, minDepth = 0;
  std::vector<ReachCorner> corners;
  std::vector<ReachLeaf> leaves;
  long ikQueries = 0;
  double seconds = 0.0;
  int threads = 1;
  double cellSize() const { return bounds.sizes().x() / (1 << maxDepth); }
  double leafVolume(const ReachLeaf& l) const
  {
    const double s = bounds.sizes().x() / (1 << l.depth);
    return s * s * s;
  }
  double volume(int status) const; ///< m^3 of the leaves with that status
};

ReachVolume buildReachVolume(const Model& model,
                             const ReachSetup& setup,
                             const ReachVolumeOptions& options);

} // namespace fik
