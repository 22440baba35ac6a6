// FatigueIK: the immutable description of an articulated human body.
//
// A body is a tree of rigid segments. Each segment but the root hangs from its parent by one
// joint of one to three rotational degrees of freedom (DOFs); the root segment (the pelvis)
// hangs from the world by the 6-DOF floating base joint `HumanoidRoot` (three translations,
// then yaw about y, tilt about z and obliquity about x). Strategies may hold the base fixed
// or re-root the tree (see Kinematics.h).
//
// Frames: in the zero posture (q = 0: standing upright, arms hanging, palms facing the thighs)
// every segment frame is parallel to the world frame (ISB: x anterior, y up, z right) and
// has its origin at the centre of the segment's inboard joint. A joint's offset is the
// position of its centre in the parent segment's frame. A joint rotates its child by the
// product R(a1, q1) R(a2, q2) R(a3, q3) of its DOFs' rotations, in order; each axis is
// expressed in the frame left by the rotations before it (intrinsic order).
//
// Every DOF is split into two half-joints, one per direction of motion (q > 0 and q < 0),
// each with its own strength (maximum voluntary torque) and fatigue-parameter group.
//
// The Model is immutable once built and may be shared by any number of threads; all
// per-posture working state lives in fik::Data (Kinematics.h).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace fik {

enum class DofType
{
  Revolute,
  Prismatic
};

/// Maximum voluntary torque of a half-joint (N·m), constant or a piecewise-linear function of
/// the DOF's value (rad), clamped at the ends of its table.
struct Strength
{
  double peak = 0.0;           ///< N·m; the value used when the table is empty
  std::vector<double> angles;  ///< rad, strictly increasing (may be empty)
  std::vector<double> torques; ///< N·m, one per angle
  std::string source;          ///< citation of the numbers
  double at(double q) const;   ///< N·m at DOF value q
  bool operator==(const Strength& o) const;
};

/// One direction of one DOF, the unit of the fatigue model.
struct HalfJoint
{
  std::string motion; ///< anatomical name of the motion, e.g. "flexion", "extension"
  std::string group;  ///< fatigue-parameter group: "shoulder", "elbow", "knee", ...
  Strength strength;
  bool operator==(const HalfJoint& o) const;
};

/// One degree of freedom of a joint: a rotation about `axis` (a translation along it only for
/// the floating base), its limits and rest value in rad (m for translations), and its two
/// half-joints, one per direction of motion.
struct Dof
{
  std::string name; ///< e.g. "r_shoulder_flexion": unique in the model
  int joint = -1;   ///< owning joint
  DofType type = DofType::Revolute;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ(); ///< unit axis (see the header comment)
  double lower = 0.0;                              ///< limit (rad or m)
  double upper = 0.0;                              ///< limit (rad or m)
  double rest = 0.0;                               ///< neutral value of the rest posture (rad or m)
  HalfJoint positive; ///< the half-joint acting when q increases (q > 0 side)
  HalfJoint negative; ///< the half-joint acting when q decreases
  bool operator==(const Dof& o) const;
};

/// The joint by which a segment hangs from its parent segment (or the world, for the floating
/// base): its centre, and the numDofs consecutive DOFs from firstDof that it applies in order.
struct Joint
{
  std::string name; ///< H-Anim joint name, e.g. "r_shoulder", "vl5"
  int parent = -1;  ///< parent segment, -1 for the world (floating base)
  int child = -1;   ///< the segment this joint moves
  Eigen::Vector3d offset = Eigen::Vector3d::Zero(); ///< centre, parent frame (m)
  int firstDof = 0;                                 ///< index of its first DOF in q
  int numDofs = 0;
  std::string limitsSource; ///< citation of the range of motion
  bool operator==(const Joint& o) const;
};

/// A rigid segment of the body tree: its parent and inboard joint, and its inertial parameters
/// (mass, CoM, inertia about the CoM) in its own frame, whose origin is the inboard joint's centre.
struct Segment
{
  std::string name;                                  ///< H-Anim segment name, e.g. "r_upperarm"
  int parent = -1;                                   ///< parent segment, -1 for the root
  int joint = -1;                                    ///< inboard joint
  double mass = 0.0;                                 ///< kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();     ///< centre of mass, segment frame (m)
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero(); ///< about the CoM, segment frame (kg·m²)
  Eigen::Vector3d end = Eigen::Vector3d::Zero();     ///< distal landmark, segment frame (m)
  std::string source;                                ///< citation of the inertial parameters
  bool operator==(const Segment& o) const;
};

/// A named point fixed to a segment: grip points, heel, toe, vertex, eyes...
struct Site
{
  std::string name;
  int segment = -1;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< segment frame (m)
  Eigen::Vector3d direction = Eigen::Vector3d::Zero(); ///< optional unit direction (gaze...)
  std::string description;
  bool operator==(const Site& o) const;
};

/// Everything needed to build a Model. Names refer to each other; Model's constructor
/// resolves and validates them.
struct ModelDescription
{
  std::string name;
  std::string description;
  std::map<std::string, std::string> metadata; ///< sex, stature, mass, sources...
  std::vector<Segment> segments;               ///< parent listed before child
  std::vector<Joint> joints;                   ///< joints[i].child == i: one per segment
  std::vector<Dof> dofs;                       ///< in joint order
  std::vector<Site> sites;
};

/// An articulated body: segments, joints, DOFs and sites, validated and indexed by name (frames
/// and half-joints: see the header comment). Immutable once built; threads may share it.
class Model
{
public:
  /// Validates the description and builds the model; throws ModelError naming the problem.
  explicit Model(ModelDescription description);

  const std::string& name() const { return d_.name; }
  const std::string& description() const { return d_.description; }
  const std::map<std::string, std::string>& metadata() const { return d_.metadata; }
  const std::vector<Segment>& segments() const { return d_.segments; }
  const std::vector<Joint>& joints() const { return d_.joints; }
  const std::vector<Dof>& dofs() const { return d_.dofs; }
  const std::vector<Site>& sites() const { return d_.sites; }
  const ModelDescription& modelDescription() const { return d_; }

  int numSegments() const { return static_cast<int>(d_.segments.size()); }
  int numJoints() const { return static_cast<int>(d_.joints.size()); }
  /// Size of the configuration vector q, base included.
  int numDofs() const { return static_cast<int>(d_.dofs.size()); }
  /// Number of half-joints: two per DOF of the body's joints (the floating base has none).
  /// Half-joint h belongs to DOF halfJointDof(h); even h is the DOF's positive side (q > 0),
  /// odd h its negative side.
  int numHalfJoints() const { return 2 * (numDofs() - kBaseDofs); }
  static int halfJointDof(int h) { return kBaseDofs + h / 2; }
  static bool halfJointIsPositive(int h) { return h % 2 == 0; }
  static int halfJointOf(int dof, bool positive)
  {
    return 2 * (dof - kBaseDofs) + (positive ? 0 : 1);
  }
  const HalfJoint& halfJoint(int h) const;
  /// e.g. "r_elbow_flexion+" / "r_elbow_flexion-"; the motion names are in halfJoint(h).
  std::string halfJointName(int h) const;

  /// Index lookups: throw UnknownNameError naming the kind and the name.
  int segmentIndex(const std::string& name) const;
  int jointIndex(const std::string& name) const;
  int dofIndex(const std::string& name) const;
  int siteIndex(const std::string& name) const;
  /// Index or -1.
  int findSegment(const std::string& name) const;
  int findJoint(const std::string& name) const;
  int findDof(const std::string& name) const;
  int findSite(const std::string& name) const;

  /// True when segment a is b or one of b's ancestors.
  bool isAncestorOrSelf(int a, int b) const { return tin_[a] <= tin_[b] && tout_[b] <= tout_[a]; }
  /// The root segment (the one on the floating base).
  int rootSegment() const { return 0; }
  /// The floating base joint (HumanoidRoot), always joint 0, DOFs 0..5.
  static constexpr int kBaseDofs = 6;
  /// The most segments a model may have (a human model has tens).
  static constexpr int kMaxSegments = 1000;

  double totalMass() const { return totalMass_; }
  Eigen::VectorXd lowerLimits() const;
  Eigen::VectorXd upperLimits() const;
  Eigen::VectorXd restPosture() const;
  /// The zero posture: standing upright, arms hanging, palms facing the thighs.
  Eigen::VectorXd zeroPosture() const { return Eigen::VectorXd::Zero(numDofs()); }
  /// Segments in the subtree of s (s included), in depth-first order.
  std::vector<int> subtree(int s) const;
  /// The segments from a to b through the tree (both included).
  std::vector<int> path(int a, int b) const;

private:
  void validate();
  ModelDescription d_;
  std::vector<int> tin_, tout_;
  std::map<std::string, int> segIndex_, jointIndex_, dofIndex_, siteIndex_;
  double totalMass_ = 0.0;
};

} // namespace fik
