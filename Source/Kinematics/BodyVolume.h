// FatigueIK: a volume of the body close to its surface, for telling a reach into one's own body
// from a reach into space.
//
// Each segment is an elliptic frustum along its axis with rounded (half-ellipsoid) ends: two
// semi-axes (depth, front to back, and breadth, side to side) at the proximal and at the distal
// end, linear in between. The sizes are ANSUR II breadths, depths and circumferences (Gordon et
// al. 2014, US Army NATICK/TR-15/007; medians of the public data, Documentation/Validation.md),
// of the model's sex, scaled to its stature H and mass M as a body of the same shape: every
// breadth by sqrt((M / M50) / (H / H50)) (cross-sections scale with M / H at a constant
// density), M50 and H50 the ANSUR medians. A model without sex, stature and mass metadata (a
// custom model file) falls back to equal-volume capsules: the cylinder of the segment's mass at
// the density of the body, r = sqrt(m / (rho pi L)).
#pragma once

#include "Kinematics/Kinematics.h"

#include <vector>

namespace fik {

/// A segment's volume at a posture: the axis from a to b, the two cross-section directions u
/// (depth) and w (breadth), both perpendicular to the axis, their semi-axes at a and at b, and
/// the semi-axis of the rounded ends along the axis.
struct Capsule
{
  int segment = -1;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero(); ///< axis ends, world
  double radius = 0.0; ///< m, equivalent radius at mid-length (sqrt of the semi-axes' product)
  Eigen::Vector3d u = Eigen::Vector3d::UnitX(), w = Eigen::Vector3d::UnitZ(); ///< world
  double ua = 0.0, wa = 0.0, ub = 0.0, wb = 0.0; ///< m, semi-axes along u and w at a and b
  double cap = 0.0;                              ///< m, semi-axis of the ends along the axis
};

/// Equivalent radius (m) of a segment's volume at mid-length; 0 for a segment without volume.
double capsuleRadius(const Model& model, int segment);

/// A segment's volume axis in the segment's own frame (a, b) and its equivalent radius;
/// false for a segment without volume.
bool segmentAxis(const Model& model,
                 int segment,
                 Eigen::Vector3d& a,
                 Eigen::Vector3d& b,
                 double& radius);
/// The closest points pa on [a0, a1] and pb on [b0, b1] (Ericson, Real-Time Collision
/// Detection, 5.1.9); returns |pa - pb|.
double closestPoints(const Eigen::Vector3d& a0,
                     const Eigen::Vector3d& a1,
                     const Eigen::Vector3d& b0,
                     const Eigen::Vector3d& b1,
                     Eigen::Vector3d& pa,
                     Eigen::Vector3d& pb);
/// The volume of every segment that has one, at the posture of the last FK of `data`.
std::vector<Capsule> bodyCapsules(const Model& model, const Data& data);

/// Distance from p to the segment [a, b].
double distanceToSegment(const Eigen::Vector3d& p,
                         const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b);

/// The normalized distance of p from a volume's axis: below 1 inside, 1 on the surface.
double normalizedDistance(const Capsule& c, const Eigen::Vector3d& p);

/// Volume (m^3) of a volume's frustum, the rounded ends left out (they overlap the neighbours);
/// of the ellipsoid for a volume with a = b (the head).
double frustumVolume(const Capsule& c);

/// The first segment (index) whose volume contains p, or -1; segments in `ignore` are skipped.
int segmentContaining(const std::vector<Capsule>& capsules,
                      const Eigen::Vector3d& p,
                      const std::vector<int>& ignore = {});

} // namespace fik
