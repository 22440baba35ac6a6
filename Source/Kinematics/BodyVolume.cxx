#include "Kinematics/BodyVolume.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>

namespace fik {

namespace {

/// ANSUR II medians (mm) of one sex: the public working data (4082 men, 1986 women; Gordon et
/// al. 2014), unweighted medians as tabulated in Documentation/Validation.md.
struct Anthropometry
{
  double stature, mass; ///< mm, kg
  double chestBreadth, chestDepth, waistBreadth, waistDepth, hipBreadth, buttockDepth;
  double thighCirc, lowerThighCirc, calfCirc, ankleCirc;
  double bicepsCirc, forearmCirc, wristCirc, neckCirc;
  double headBreadth, headLength, handBreadth;
};

constexpr Anthropometry kAnsurMale{ 1755, 84.6, 289, 253, 325, 234, 344, 246, 624, 408,
                                    392,  228,  357, 310, 176, 395, 154, 200, 88 };
constexpr Anthropometry kAnsurFemale{ 1626, 66.8, 268, 245, 298, 209, 353, 231, 613, 398,
                                      372,  215,  304, 263, 154, 328, 147, 190, 78 };
/// Hand thickness at the metacarpals (mm, men): no ANSUR II median in the public data; the
/// hand's volume matters only for the hand that does not reach.
constexpr double kHandThicknessMale = 33.0;

/// Ramanujan's perimeter of an ellipse with semi-axes a, b.
double ellipsePerimeter(double a, double b)
{
  return M_PI * (3 * (a + b) - std::sqrt((3 * a + b) * (a + 3 * b)));
}

/// The semi-axis b that gives an ellipse of semi-axis a the perimeter P (bisection).
double semiAxisForPerimeter(double a, double P)
{
  double lo = 0.0, hi = P;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ellipsePerimeter(a, mid) < P ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// A segment's volume in its own frame.
struct Local
{
  bool valid = false;
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  Eigen::Vector3d u = Eigen::Vector3d::UnitX(), w = Eigen::Vector3d::UnitZ();
  double ua = 0, wa = 0, ub = 0, wb = 0, cap = 0;
};

bool metadataNumber(const Model& m, const char* key, double& out)
{
  const auto it = m.metadata().find(key);
  if (it == m.metadata().end())
    return false;
  char* end = nullptr;
  out = std::strtod(it->second.c_str(), &end);
  return end != it->second.c_str() && std::isfinite(out) && out > 0;
}

bool endsWith(const std::string& s, const char* tail)
{
  const std::string t = tail;
  return s.size() >= t.size() && s.compare(s.size() - t.size(), t.size(), t) == 0;
}

Local equalVolume(const Model& model, int segment)
{
  Local l;
  const Segment& s = model.segments()[static_cast<size_t>(segment)];
  const double length = s.end.norm();
  if (!(s.mass > 0) || !(length > 1e-6))
    return l;
  const double r = std::sqrt(s.mass / (1000.0 * M_PI * length));
  l.valid = true;
  l.b = s.end;
  l.ua = l.wa = l.ub = l.wb = l.cap = r;
  return l;
}

Local anthropometric(const Model& model, int segment, const Anthropometry& A, double scale)
{
  Local l;
  const Segment& s = model.segments()[static_cast<size_t>(segment)];
  const std::string& n = s.name;
  const double k = 0.001 * scale; // mm of the ANSUR median -> m of this body
  auto set = [&](double ua, double wa, double ub, double wb, double capFraction) {
    l.valid = true;
    l.b = s.end;
    l.ua = ua * k;
    l.wa = wa * k;
    l.ub = ub * k;
    l.wb = wb * k;
    l.cap = capFraction * std::min({ l.ua, l.wa, l.ub, l.wb });
  };
  auto circle = [](double circumference) { return circumference / (2 * M_PI); };
  const double handThickness =
    kHandThicknessMale * A.handBreadth / kAnsurMale.handBreadth; // by hand size
  if (n == "pelvis") {
    set(A.buttockDepth / 2, A.hipBreadth / 2, A.waistDepth / 2, A.waistBreadth / 2, 0.6);
  } else if (n == "abdomen") {
    set(A.waistDepth / 2, A.waistBreadth / 2, A.chestDepth / 2, A.chestBreadth / 2, 0.5);
  } else if (n == "thorax") {
    set(A.chestDepth / 2, A.chestBreadth / 2, A.chestDepth / 2, A.chestBreadth / 2, 0.3);
  } else if (n == "neck") {
    const double r = circle(A.neckCirc);
    set(r, r, r, r, 0.3);
  } else if (n == "skull") {
    // An ellipsoid over the head segment (mid-gonion to vertex): head length and breadth.
    set(A.headLength / 2, A.headBreadth / 2, A.headLength / 2, A.headBreadth / 2, 0.0);
    l.a = l.b = 0.5 * s.end;
    l.cap = 0.5 * s.end.norm();
  } else if (endsWith(n, "_upperarm")) {
    const double ra = circle(A.bicepsCirc), rb = circle(A.forearmCirc);
    set(ra, ra, rb, rb, 1.0);
  } else if (endsWith(n, "_forearm")) {
    const double ra = circle(A.forearmCirc), rb = circle(A.wristCirc);
    set(ra, ra, rb, rb, 1.0);
  } else if (endsWith(n, "_hand")) {
    // Palms face the thighs at rest: the hand's breadth lies along x, its thickness along z.
    const double r = circle(A.wristCirc);
    set(r, handThickness / 2, A.handBreadth / 2, handThickness / 2, 1.0);
  } else if (endsWith(n, "_thigh")) {
    // Proximal: the two thighs side by side span the hip breadth; the depth gives the upper
    // thigh circumference (Ramanujan). Distal: the lower thigh circumference, round.
    const double breadth = A.hipBreadth / 4;
    const double depth = semiAxisForPerimeter(breadth, A.thighCirc);
    const double rb = circle(A.lowerThighCirc);
    set(depth, breadth, rb, rb, 1.0);
  } else if (endsWith(n, "_calf")) {
    const double ra = circle(A.calfCirc), rb = circle(A.ankleCirc);
    set(ra, ra, rb, rb, 1.0);
  } else if (endsWith(n, "_foot")) {
    // The model's own foot (heel to toe, on the floor): from the heel at 0.4 of the ankle
    // height, as thick, to the toes at 0.2; as wide as the model's foot.
    const int heelSite = model.findSite(n.substr(0, n.size() - 4) + "heel");
    const int toeSite = model.findSite(n.substr(0, n.size() - 4) + "toe");
    if (heelSite < 0 || toeSite < 0 ||
        model.sites()[static_cast<size_t>(heelSite)].segment != segment ||
        model.sites()[static_cast<size_t>(toeSite)].segment != segment)
      return equalVolume(model, segment);
    const Eigen::Vector3d heel = model.sites()[static_cast<size_t>(heelSite)].position;
    const Eigen::Vector3d toe = model.sites()[static_cast<size_t>(toeSite)].position;
    const double h = -heel.y(), length = (toe - heel).norm();
    double width = 0.0;
    for (const Site& site : model.sites())
      if (site.segment == segment && site.name.find("sole_toe") != std::string::npos)
        width = std::max(width, std::abs(site.position.z()));
    if (!(h > 0) || !(length > 0) || !(width > 0))
      return equalVolume(model, segment);
    l.valid = true;
    l.u = Eigen::Vector3d::UnitY();
    l.w = Eigen::Vector3d::UnitZ();
    l.ua = 0.4 * h;
    l.ub = 0.2 * h;
    l.wa = 0.7 * width;
    l.wb = width;
    l.cap = l.ub;
    l.a = heel + Eigen::Vector3d(l.cap, l.ua, 0);
    l.b = toe + Eigen::Vector3d(-l.cap, l.ub, 0);
  }
  if (!l.valid)
    return equalVolume(model, segment); // a segment ANSUR does not size: its equal-volume capsule
  return l;
}

Local localVolume(const Model& model, int segment)
{
  double H = 0, M = 0;
  const auto sex = model.metadata().find("sex");
  if (sex == model.metadata().end() || !metadataNumber(model, "stature_m", H) ||
      !metadataNumber(model, "mass_kg", M))
    return equalVolume(model, segment);
  const Anthropometry& A = sex->second == "female" ? kAnsurFemale : kAnsurMale;
  const double scale = std::sqrt((M / A.mass) / (1000.0 * H / A.stature));
  return anthropometric(model, segment, A, scale);
}

} // namespace

double capsuleRadius(const Model& model, int segment)
{
  const Local l = localVolume(model, segment);
  if (!l.valid)
    return 0.0;
  return std::sqrt(0.25 * (l.ua + l.ub) * (l.wa + l.wb));
}

bool segmentAxis(const Model& model,
                 int segment,
                 Eigen::Vector3d& a,
                 Eigen::Vector3d& b,
                 double& radius)
{
  const Local l = localVolume(model, segment);
  if (!l.valid)
    return false;
  a = l.a;
  b = l.b;
  radius = std::sqrt(0.25 * (l.ua + l.ub) * (l.wa + l.wb));
  return true;
}

double closestPoints(const Eigen::Vector3d& a0,
                     const Eigen::Vector3d& a1,
                     const Eigen::Vector3d& b0,
                     const Eigen::Vector3d& b1,
                     Eigen::Vector3d& pa,
                     Eigen::Vector3d& pb)
{
  const Eigen::Vector3d d1 = a1 - a0, d2 = b1 - b0, r = a0 - b0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  const double eps = 1e-18;
  double s = 0.0, t = 0.0;
  if (a <= eps && e <= eps) {
    s = t = 0.0;
  } else if (a <= eps) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= eps) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), den = a * e - b * b;
      s = den > eps ? std::clamp((b * f - c * e) / den, 0.0, 1.0) : 0.0;
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  pa = a0 + s * d1;
  pb = b0 + t * d2;
  return (pa - pb).norm();
}

std::vector<Capsule> bodyCapsules(const Model& model, const Data& data)
{
  std::vector<Capsule> out;
  for (int k = 0; k < model.numSegments(); ++k) {
    const Local l = localVolume(model, k);
    if (!l.valid)
      continue;
    const Eigen::Isometry3d& T = data.pose[static_cast<size_t>(k)];
    Capsule c;
    c.segment = k;
    c.a = T * l.a;
    c.b = T * l.b;
    c.u = T.linear() * l.u;
    c.w = T.linear() * l.w;
    c.ua = l.ua;
    c.wa = l.wa;
    c.ub = l.ub;
    c.wb = l.wb;
    c.cap = l.cap;
    c.radius = std::sqrt(0.25 * (l.ua + l.ub) * (l.wa + l.wb));
    out.push_back(c);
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

double normalizedDistance(const Capsule& c, const Eigen::Vector3d& p)
{
  const Eigen::Vector3d ab = c.b - c.a;
  const double L = ab.norm();
  const Eigen::Vector3d e = L > 1e-9 ? Eigen::Vector3d(ab / L) : c.u.cross(c.w).normalized();
  const Eigen::Vector3d ap = p - c.a;
  const double s = ap.dot(e);
  const double t = L > 1e-9 ? std::clamp(s / L, 0.0, 1.0) : 0.0;
  const double over = s - t * L; // beyond an end: into its rounded cap
  const Eigen::Vector3d radial = ap - s * e;
  const double ru = c.ua + t * (c.ub - c.ua), rw = c.wa + t * (c.wb - c.wa);
  if (!(ru > 0) || !(rw > 0))
    return std::numeric_limits<double>::infinity();
  const double x = radial.dot(c.u) / ru, z = radial.dot(c.w) / rw;
  double y = 0.0;
  if (over != 0.0)
    y = c.cap > 0 ? over / c.cap : std::numeric_limits<double>::infinity();
  return std::sqrt(x * x + y * y + z * z);
}

double frustumVolume(const Capsule& c)
{
  const double L = (c.b - c.a).norm();
  if (L < 1e-9) // an ellipsoid (the head)
    return 4.0 / 3.0 * M_PI * c.ua * c.wa * c.cap;
  return M_PI * L * (c.ua * c.wa + 0.5 * (c.ua * c.wb + c.ub * c.wa) + c.ub * c.wb) / 3.0;
}

int segmentContaining(const std::vector<Capsule>& capsules,
                      const Eigen::Vector3d& p,
                      const std::vector<int>& ignore)
{
  for (const Capsule& c : capsules) {
    if (std::find(ignore.begin(), ignore.end(), c.segment) != ignore.end())
      continue;
    if (normalizedDistance(c, p) < 1.0)
      return c.segment;
  }
  return -1;
}

} // namespace fik
