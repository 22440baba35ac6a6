#include "Kinematics/BodyVolume.h"

#include <algorithm>
#include <cmath>

namespace fik {

double capsuleRadius(const Model& model, int segment, double density)
{
  const Segment& s = model.segments()[static_cast<size_t>(segment)];
  const double length = s.end.norm();
  if (!(s.mass > 0) || !(length > 1e-6) || !(density > 0))
    return 0.0;
  return std::sqrt(s.mass / (density * M_PI * length));
}

std::vector<Capsule> bodyCapsules(const Model& model, const Data& data, double density)
{
  std::vector<Capsule> out;
  for (int k = 0; k < model.numSegments(); ++k) {
    const double r = capsuleRadius(model, k, density);
    if (r <= 0)
      continue;
    const Eigen::Isometry3d& T = data.pose[static_cast<size_t>(k)];
    out.push_back(
      Capsule{ k, T.translation(), T * model.segments()[static_cast<size_t>(k)].end, r });
  }
  return out;
}

double distanceToSegment(const Eigen::Vector3d& p,
                         const Eigen::Vector3d& a,
                         const Eigen::Vector3d& b)
{
  const Eigen::Vector3d ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

int segmentContaining(const std::vector<Capsule>& capsules,
                      const Eigen::Vector3d& p,
                      const std::vector<int>& ignore)
{
  for (const Capsule& c : capsules) {
    if (std::find(ignore.begin(), ignore.end(), c.segment) != ignore.end())
      continue;
    if (distanceToSegment(p, c.a, c.b) < c.radius)
      return c.segment;
  }
  return -1;
}

} // namespace fik
