#include "Body/Model.h"

#include "Common/Error.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>

namespace fik {

namespace {

bool finite(const Eigen::Vector3d& v)
{
  return v.allFinite();
}

// Plausibility bounds: a body model far outside them is a typo or a unit mix-up, and its
// forward kinematics, torques and fatigue would overflow to infinities and NaNs downstream.
constexpr double kMaxLength = 10.0;        ///< m, any offset, CoM, end or site position
constexpr double kMaxSegmentMass = 1000.0; ///< kg
constexpr double kMaxInertia = 1000.0;     ///< kg·m²
constexpr double kMaxStrength = 1e5;       ///< N·m
constexpr double kMaxAngle = 2 * M_PI;     ///< rad, revolute limits (a full turn each way)
constexpr double kMaxTranslation = 1000.0; ///< m, the floating base's translation limits

bool within(const Eigen::Vector3d& v, double bound)
{
  return v.allFinite() && v.cwiseAbs().maxCoeff() <= bound;
}

template<typename T>
std::string str(const T& v)
{
  std::ostringstream o;
  o.precision(10);
  o << v;
  return o.str();
}

} // namespace

double Strength::at(double q) const
{
  if (angles.empty())
    return peak;
  if (q <= angles.front())
    return torques.front();
  if (q >= angles.back())
    return torques.back();
  const auto it = std::upper_bound(angles.begin(), angles.end(), q);
  const size_t i = static_cast<size_t>(it - angles.begin());
  const double t = (q - angles[i - 1]) / (angles[i] - angles[i - 1]);
  return torques[i - 1] + t * (torques[i] - torques[i - 1]);
}

bool Strength::operator==(const Strength& o) const
{
  return peak == o.peak && angles == o.angles && torques == o.torques && source == o.source;
}
bool HalfJoint::operator==(const HalfJoint& o) const
{
  return motion == o.motion && group == o.group && strength == o.strength;
}
bool Dof::operator==(const Dof& o) const
{
  return name == o.name && joint == o.joint && type == o.type && axis == o.axis &&
         lower == o.lower && upper == o.upper && rest == o.rest && positive == o.positive &&
         negative == o.negative;
}
bool Joint::operator==(const Joint& o) const
{
  return name == o.name && parent == o.parent && child == o.child && offset == o.offset &&
         firstDof == o.firstDof && numDofs == o.numDofs && limitsSource == o.limitsSource;
}
bool Segment::operator==(const Segment& o) const
{
  return name == o.name && parent == o.parent && joint == o.joint && mass == o.mass &&
         com == o.com && inertia == o.inertia && end == o.end && source == o.source;
}
bool Site::operator==(const Site& o) const
{
  return name == o.name && segment == o.segment && position == o.position &&
         direction == o.direction && description == o.description;
}

Model::Model(ModelDescription description) : d_(std::move(description))
{
  validate();
}

void Model::validate()
{
  auto fail = [](const std::string& what) { throw ModelError(what); };
  const int ns = static_cast<int>(d_.segments.size());
  if (ns == 0)
    fail("model has no segments");
  if (ns > kMaxSegments)
    fail("model has " + str(ns) + " segments (at most " + str(kMaxSegments) + ")");
  if (d_.joints.size() != d_.segments.size())
    fail("model must have exactly one joint per segment (" + str(d_.segments.size()) +
         " segments, " + str(d_.joints.size()) + " joints)");

  auto unique = [&](std::map<std::string, int>& index,
                    const std::string& kind,
                    const std::string& name,
                    int i) {
    if (name.empty())
      fail(kind + " " + str(i) + " has an empty name");
    if (!index.emplace(name, i).second)
      fail("duplicate " + kind + " name '" + name + "'");
  };

  for (int s = 0; s < ns; ++s) {
    const Segment& seg = d_.segments[s];
    unique(segIndex_, "segment", seg.name, s);
    if (s == 0 && seg.parent != -1)
      fail("the first segment ('" + seg.name + "') must be the root (no parent)");
    if (s > 0 && seg.parent == -1)
      fail("segment '" + seg.name + "' has no parent: a model has exactly one root");
    if (s > 0 && (seg.parent < 0 || seg.parent >= s))
      fail("segment '" + seg.name + "' must come after its parent");
    if (seg.joint != s)
      fail("segment '" + seg.name + "' must use joint " + str(s));
    if (!std::isfinite(seg.mass) || seg.mass < 0)
      fail("segment '" + seg.name + "' has an invalid mass " + str(seg.mass) +
           " kg (must be finite and >= 0)");
    if (!finite(seg.com) || !finite(seg.end) || !seg.inertia.allFinite())
      fail("segment '" + seg.name + "' has a non-finite centre of mass, end or inertia");
    if ((seg.inertia - seg.inertia.transpose()).cwiseAbs().maxCoeff() > 1e-12)
      fail("segment '" + seg.name + "' has a non-symmetric inertia tensor");
    if (seg.inertia.diagonal().minCoeff() < 0)
      fail("segment '" + seg.name + "' has a negative moment of inertia");
    if (seg.mass > kMaxSegmentMass)
      fail("segment '" + seg.name + "' has an absurd mass " + str(seg.mass) + " kg (at most " +
           str(kMaxSegmentMass) + " kg)");
    if (!within(seg.com, kMaxLength) || !within(seg.end, kMaxLength))
      fail("segment '" + seg.name + "' has its centre of mass or end more than " + str(kMaxLength) +
           " m from its joint");
    if (seg.inertia.cwiseAbs().maxCoeff() > kMaxInertia)
      fail("segment '" + seg.name + "' has an absurd inertia (at most " + str(kMaxInertia) +
           " kg·m²)");
    totalMass_ += seg.mass;
  }
  if (!(totalMass_ > 0))
    fail("model has no mass (total mass " + str(totalMass_) + " kg)");

  int expectedDof = 0;
  for (int j = 0; j < ns; ++j) {
    const Joint& jt = d_.joints[j];
    unique(jointIndex_, "joint", jt.name, j);
    if (jt.child != j)
      fail("joint '" + jt.name + "' must move segment " + str(j));
    if (jt.parent != d_.segments[j].parent)
      fail("joint '" + jt.name + "' parent does not match its segment's parent");
    if (!finite(jt.offset))
      fail("joint '" + jt.name + "' has a non-finite offset");
    if (!within(jt.offset, kMaxLength))
      fail("joint '" + jt.name + "' has an absurd offset (more than " + str(kMaxLength) +
           " m from its parent's origin)");
    if (jt.firstDof != expectedDof)
      fail("joint '" + jt.name + "' DOFs are not contiguous");
    if (j == 0) {
      if (jt.numDofs != kBaseDofs)
        fail("the root joint '" + jt.name + "' must be the 6-DOF floating base");
    } else if (jt.numDofs < 0 || jt.numDofs > 3) {
      fail("joint '" + jt.name + "' has " + str(jt.numDofs) +
           " degrees of freedom (a body joint has 0 to 3)");
    }
    expectedDof += jt.numDofs;
  }
  if (expectedDof != static_cast<int>(d_.dofs.size()))
    fail("model lists " + str(d_.dofs.size()) + " DOFs but its joints use " + str(expectedDof));

  for (int k = 0; k < static_cast<int>(d_.dofs.size()); ++k) {
    const Dof& dof = d_.dofs[k];
    unique(dofIndex_, "DOF", dof.name, k);
    const Joint& jt = d_.joints.at(static_cast<size_t>(std::max(dof.joint, 0)));
    if (dof.joint < 0 || k < jt.firstDof || k >= jt.firstDof + jt.numDofs)
      fail("DOF '" + dof.name + "' does not belong to its joint");
    if (k < kBaseDofs) {
      // The floating base: translations along x, y, z, then yaw (y), tilt (z), obliquity (x).
      static const int axes[kBaseDofs] = { 0, 1, 2, 1, 2, 0 };
      if (dof.type != (k < 3 ? DofType::Prismatic : DofType::Revolute) ||
          !dof.axis.isApprox(Eigen::Vector3d::Unit(axes[k])))
        fail("DOF '" + dof.name + "' of the floating base must be " +
             (k < 3 ? "a translation along " : "a rotation about ") + "xyzyzx"[k]);
    }
    if (k >= kBaseDofs && dof.type != DofType::Revolute)
      fail("DOF '" + dof.name + "' must be rotational (only the floating base translates)");
    if (!finite(dof.axis) || std::abs(dof.axis.norm() - 1.0) > 1e-9)
      fail("DOF '" + dof.name + "' axis must be a finite unit vector");
    if (!std::isfinite(dof.lower) || !std::isfinite(dof.upper) || !std::isfinite(dof.rest))
      fail("DOF '" + dof.name + "' has a non-finite limit or rest value");
    const double maxLimit = dof.type == DofType::Revolute ? kMaxAngle : kMaxTranslation;
    if (std::abs(dof.lower) > maxLimit || std::abs(dof.upper) > maxLimit)
      fail(
        "DOF '" + dof.name + "' has an absurd limit (at most " +
        (dof.type == DofType::Revolute ? std::string("360 degrees") : str(kMaxTranslation) + " m") +
        " either way)");
    if (dof.lower > dof.upper)
      fail("DOF '" + dof.name + "' has its lower limit " + str(dof.lower) +
           " above its upper limit " + str(dof.upper));
    if (dof.rest < dof.lower || dof.rest > dof.upper)
      fail("DOF '" + dof.name + "' has its rest value outside its limits");
    for (const HalfJoint* h : { &dof.positive, &dof.negative }) {
      const Strength& st = h->strength;
      if (!std::isfinite(st.peak) || st.peak < 0)
        fail("DOF '" + dof.name + "' (" + h->motion + ") has an invalid strength " + str(st.peak) +
             " N·m");
      if (st.peak > kMaxStrength)
        fail("DOF '" + dof.name + "' (" + h->motion + ") has an absurd strength " + str(st.peak) +
             " N·m (at most " + str(kMaxStrength) + " N·m)");
      if (st.angles.size() != st.torques.size())
        fail("DOF '" + dof.name + "' (" + h->motion + ") strength table sizes differ");
      for (size_t i = 0; i < st.angles.size(); ++i) {
        if (!std::isfinite(st.angles[i]) || !std::isfinite(st.torques[i]) || st.torques[i] < 0 ||
            st.torques[i] > kMaxStrength)
          fail("DOF '" + dof.name + "' (" + h->motion + ") strength table has a bad entry");
        if (i > 0 && !(st.angles[i] > st.angles[i - 1]))
          fail("DOF '" + dof.name + "' (" + h->motion +
               ") strength table angles must increase strictly");
      }
    }
  }

  for (int i = 0; i < static_cast<int>(d_.sites.size()); ++i) {
    const Site& site = d_.sites[i];
    unique(siteIndex_, "site", site.name, i);
    if (site.segment < 0 || site.segment >= ns)
      fail("site '" + site.name + "' is on no segment of the model");
    if (!finite(site.position) || !finite(site.direction))
      fail("site '" + site.name + "' has a non-finite position or direction");
    if (!within(site.position, kMaxLength))
      fail("site '" + site.name + "' is more than " + str(kMaxLength) + " m from its segment");
    if (!site.direction.isZero(0.0) && std::abs(site.direction.norm() - 1.0) > 1e-9)
      fail("site '" + site.name + "' has a direction that is neither zero nor a unit vector");
  }

  // Euler-tour numbering for O(1) ancestor tests.
  std::vector<std::vector<int>> children(static_cast<size_t>(ns));
  for (int s = 1; s < ns; ++s)
    children[static_cast<size_t>(d_.segments[s].parent)].push_back(s);
  tin_.assign(static_cast<size_t>(ns), 0);
  tout_.assign(static_cast<size_t>(ns), 0);
  // Iterative (a deep chain must not overflow the stack): (segment, next child) pairs.
  int clock = 0;
  std::vector<std::pair<int, size_t>> stack{ { 0, 0 } };
  tin_[0] = clock++;
  while (!stack.empty()) {
    auto& [s, next] = stack.back();
    const std::vector<int>& kids = children[static_cast<size_t>(s)];
    if (next < kids.size()) {
      const int c = kids[next++];
      tin_[static_cast<size_t>(c)] = clock++;
      stack.emplace_back(c, 0);
    } else {
      tout_[static_cast<size_t>(s)] = clock++;
      stack.pop_back();
    }
  }
}

const HalfJoint& Model::halfJoint(int h) const
{
  const Dof& dof = d_.dofs.at(static_cast<size_t>(halfJointDof(h)));
  return halfJointIsPositive(h) ? dof.positive : dof.negative;
}

std::string Model::halfJointName(int h) const
{
  return d_.dofs.at(static_cast<size_t>(halfJointDof(h))).name +
         (halfJointIsPositive(h) ? "+" : "-");
}

namespace {
int lookup(const std::map<std::string, int>& index, const std::string& name)
{
  const auto it = index.find(name);
  return it == index.end() ? -1 : it->second;
}
int require(const std::map<std::string, int>& index,
            const std::string& kind,
            const std::string& name,
            const std::string& modelName)
{
  const int i = lookup(index, name);
  if (i < 0) {
    std::string known;
    int n = 0;
    for (const auto& kv : index) {
      if (n++ == 12) {
        known += ", ...";
        break;
      }
      known += (known.empty() ? "" : ", ") + kv.first;
    }
    throw UnknownNameError("unknown " + kind + " '" + name + "' in model '" + modelName +
                           "' (known: " + known + ")");
  }
  return i;
}
} // namespace

int Model::findSegment(const std::string& n) const
{
  return lookup(segIndex_, n);
}
int Model::findJoint(const std::string& n) const
{
  return lookup(jointIndex_, n);
}
int Model::findDof(const std::string& n) const
{
  return lookup(dofIndex_, n);
}
int Model::findSite(const std::string& n) const
{
  return lookup(siteIndex_, n);
}
int Model::segmentIndex(const std::string& n) const
{
  return require(segIndex_, "segment", n, d_.name);
}
int Model::jointIndex(const std::string& n) const
{
  return require(jointIndex_, "joint", n, d_.name);
}
int Model::dofIndex(const std::string& n) const
{
  return require(dofIndex_, "DOF", n, d_.name);
}
int Model::siteIndex(const std::string& n) const
{
  return require(siteIndex_, "site", n, d_.name);
}

Eigen::VectorXd Model::lowerLimits() const
{
  Eigen::VectorXd v(numDofs());
  for (int k = 0; k < numDofs(); ++k)
    v[k] = d_.dofs[static_cast<size_t>(k)].lower;
  return v;
}
Eigen::VectorXd Model::upperLimits() const
{
  Eigen::VectorXd v(numDofs());
  for (int k = 0; k < numDofs(); ++k)
    v[k] = d_.dofs[static_cast<size_t>(k)].upper;
  return v;
}
Eigen::VectorXd Model::restPosture() const
{
  Eigen::VectorXd v(numDofs());
  for (int k = 0; k < numDofs(); ++k)
    v[k] = d_.dofs[static_cast<size_t>(k)].rest;
  return v;
}

std::vector<int> Model::subtree(int s) const
{
  std::vector<int> out;
  for (int t = 0; t < numSegments(); ++t)
    if (isAncestorOrSelf(s, t))
      out.push_back(t);
  std::sort(out.begin(), out.end(), [&](int a, int b) { return tin_[a] < tin_[b]; });
  return out;
}

std::vector<int> Model::path(int a, int b) const
{
  std::vector<int> up, down;
  int x = a;
  while (!isAncestorOrSelf(x, b)) {
    up.push_back(x);
    x = d_.segments[static_cast<size_t>(x)].parent;
  }
  for (int y = b; y != x; y = d_.segments[static_cast<size_t>(y)].parent)
    down.push_back(y);
  up.push_back(x);
  up.insert(up.end(), down.rbegin(), down.rend());
  return up;
}

} // namespace fik
