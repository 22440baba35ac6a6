// FatigueIK: inverse-kinematics tasks (thesis §5.2, Table 5-3).
//
// A task is a function x(q) of the posture with a goal; each IK iteration asks it for its
// Jacobian J (rows x numDofs of the model), the wanted change dx of its value (the error
// times the gain, clamped to a maximum step) and its residual (the error norm, m or rad).
#pragma once

#include "Body/Model.h"
#include "Kinematics/Kinematics.h"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace fik {

enum class TaskType
{
  Position,     ///< a point of a segment (any subset of the world axes) reaches a target
  Orientation,  ///< a segment's full orientation, or one of its axes, reaches a target
  CenterOfMass, ///< the whole-body CoM (3D, or its ground projection x, z) reaches a target
  LookAt,       ///< a segment's gaze axis (e.g. the eyes site) points at a target
  Posture,      ///< a set of DOFs reaches reference values ("flexing legs", rest posture)
  FixedPose,    ///< a segment keeps a pose: position and orientation (a support)
};

std::string toString(TaskType t);

/// One IK task: what it controls, its goal, gain, clamp, tolerance and priority level.
struct Task
{
  TaskType type = TaskType::Position;
  std::string name;        ///< for reports, e.g. "hand", "gaze"
  int level = 1;           ///< priority: 1 is the highest task level (hard constraints are above)
  double gain = 1.0;       ///< fraction of the error asked for per iteration
  double weight = 1.0;     ///< row weight within a level
  double maxStep = 0.1;    ///< clamp of |dx| per iteration (m, or rad for angular tasks)
  double tolerance = 1e-4; ///< residual below which the task counts as met (m or rad)
  /// Optional tasks (a rest posture, CoM centring, flexing legs) shape the solution but do not
  /// decide convergence: solve() stops when every required task is met.
  bool optional = false;

  int segment = -1;                                ///< Position, Orientation, LookAt, FixedPose
  Eigen::Vector3d point = Eigen::Vector3d::Zero(); ///< point / gaze origin, segment frame
  Eigen::Vector3d axis =
    Eigen::Vector3d::UnitX(); ///< Orientation (one axis), LookAt: segment frame
  bool axisOnly = false;      ///< Orientation: only `axis` is controlled
  Eigen::Vector3d target = Eigen::Vector3d::Zero();             ///< world point or direction
  Eigen::Matrix3d targetRotation = Eigen::Matrix3d::Identity(); ///< Orientation, FixedPose
  Eigen::Vector3d targetPosition = Eigen::Vector3d::Zero();     ///< FixedPose
  bool axes[3] = { true, true, true }; ///< Position, CenterOfMass: controlled world axes
  /// LookAt: half-angle (rad) of the cone around the gaze axis within which the target counts
  /// as seen (the eyes turn in the head): inside it the task asks for nothing and takes no
  /// direction from the lower levels (zero rows); outside it the gaze axis turns until the
  /// target is on the cone. The residual is the angle beyond the cone. 0: an exact aim.
  double cone = 0.0;

  /// DOFs the task may use (empty: all); the Jacobian columns of the others are zeroed, so a
  /// task such as CoM centring can be kept off the free arm.
  std::vector<int> onlyDofs;

  std::vector<int> dofs;         ///< Posture
  std::vector<double> reference; ///< Posture: values (rad), one per dof

  /// Rows of the task (its dimension).
  int rows() const;

  /// Fills J (rows x numDofs), dx (rows) and returns the residual, at the posture of `data`.
  double evaluate(const Model& model,
                  const Data& data,
                  Eigen::MatrixXd& J,
                  Eigen::VectorXd& dx) const;
  /// The same with J restricted to some DOFs: rows x columns.size(), column j for DOF
  /// columns[j] (an IK chain's active DOFs), as the full J's columns would be.
  double evaluate(const Model& model,
                  const Data& data,
                  const std::vector<int>& columns,
                  Eigen::MatrixXd& J,
                  Eigen::VectorXd& dx) const;
  /// Only the residual (no Jacobian is computed).
  double residual(const Model& model, const Data& data) const;
  /// The same, with dx as working memory (a solver's, reused between calls).
  double residual(const Model& model, const Data& data, Eigen::VectorXd& dx) const;

private:
  double compute(const Model& model,
                 const Data& data,
                 const std::vector<int>* columns,
                 Eigen::MatrixXd* J,
                 Eigen::VectorXd& dx) const;

public:
};

/// Convenience constructors.
Task positionTask(const Model& m,
                  const std::string& site,
                  const Eigen::Vector3d& target,
                  int level);
Task comTask(const Eigen::Vector3d& target, bool groundOnly, int level);
Task lookAtTask(const Model& m,
                const std::string& eyesSite,
                const Eigen::Vector3d& target,
                int level);
Task postureTask(const Model& m,
                 const std::vector<std::pair<std::string, double>>& dofsRad,
                 int level);
Task fixedPoseTask(const Data& data, int segment, int level);

/// Rotation vector (axis * angle) of R.
Eigen::Vector3d rotationError(const Eigen::Matrix3d& R);

} // namespace fik
