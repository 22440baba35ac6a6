// FatigueIK: the bounded step of an IK iteration (internal to the solver; not installed). See
// IK/Solver.h for the method.
#pragma once

#include "IK/Solver.h"

#include <Eigen/Core>

namespace fik {
namespace detail {

/// The step actually taken: per-iteration clamp (SolverOptions::maxJointStep) and joint speed
/// limit (maxJointSpeed dt, revolute DOFs). The equalities' own increment (restoring the
/// supports from their linearization error, tiny) is always taken whole; the rest is scaled
/// uniformly, which keeps its direction and so the priorities. An inequality that was already
/// satisfied stays satisfied; one that the step had to push back onto its boundary
/// (c dq = r < 0) is then only partly restored this step, and is re-linearized at the next
/// one. That is what the simulation wants of the fatigue constraint: a small increment
/// compatible with the time step (thesis §5.3.2), the tasks keeping up with it. Remembers the
/// step, so that solve()'s line search can take a shorter one along it (shorten()).
struct StepLimits
{
  Eigen::VectorXd rest; ///< the step's task part, before the scaling
  Eigen::VectorXd q0;   ///< the last step's start
  Eigen::VectorXd move; ///< the last step's task part, scaled

  /// dq (over the active DOFs) = restore + s (dq - restore), s the largest scale in [0, 1]
  /// within the limits; q moves by it, each DOF clamped to its joint limits when the problem
  /// has them. Returns s.
  double take(const Model& model,
              const IKProblem& pb,
              const SolverOptions& o,
              double dt,
              const Eigen::VectorXd& restore,
              Eigen::VectorXd& dq,
              Eigen::VectorXd& q);
  /// q = the last step's start moved by restore + alpha times its scaled task part (clamped
  /// likewise).
  void shorten(const Model& model,
               const IKProblem& pb,
               const Eigen::VectorXd& restore,
               double alpha,
               Eigen::VectorXd& q) const;
};

} // namespace detail
} // namespace fik
