#include "IK/detail/StepLimits.h"

#include <algorithm>
#include <cmath>

namespace fik {
namespace detail {

namespace {
/// q[k] += d, clamped to DOF k's limits when the problem has joint limits.
inline void moveDof(const Model& model, const IKProblem& pb, int k, double d, Eigen::VectorXd& q)
{
  q[k] += d;
  if (pb.jointLimits) {
    const Dof& dof = model.dofs()[static_cast<size_t>(k)];
    q[k] = std::min(std::max(q[k], dof.lower), dof.upper);
  }
}
} // namespace

double StepLimits::take(const Model& model,
                        const IKProblem& pb,
                        const SolverOptions& o,
                        double dt,
                        const Eigen::VectorXd& restore,
                        Eigen::VectorXd& dq,
                        Eigen::VectorXd& q)
{
  const std::vector<int>& act = pb.activeDofs;
  const Eigen::Index na = static_cast<Eigen::Index>(act.size());
  rest = dq - restore;
  double scale = 1.0;
  auto limitScale = [&](double limit, bool revoluteOnly) {
    for (Eigen::Index j = 0; j < na; ++j) {
      if (revoluteOnly &&
          model.dofs()[static_cast<size_t>(act[static_cast<size_t>(j)])].type != DofType::Revolute)
        continue;
      const double r = std::abs(rest[j]);
      if (r < 1e-300)
        continue;
      // |restore_j + s rest_j| <= limit for s in [0, scale].
      const double room = limit - std::abs(restore[j]);
      scale = std::min(scale, room > 0 ? room / r : 0.0);
    }
  };
  limitScale(o.maxJointStep, false);
  if (std::isfinite(o.maxJointSpeed) && dt > 0)
    limitScale(o.maxJointSpeed * dt, true);
  dq = restore + scale * rest;
  q0 = q;
  move = scale * rest;
  for (Eigen::Index j = 0; j < na; ++j)
    moveDof(model, pb, act[static_cast<size_t>(j)], dq[j], q);
  return scale;
}

void StepLimits::shorten(const Model& model,
                         const IKProblem& pb,
                         const Eigen::VectorXd& restore,
                         double alpha,
                         Eigen::VectorXd& q) const
{
  q = q0;
  for (size_t j = 0; j < pb.activeDofs.size(); ++j) {
    const Eigen::Index jj = static_cast<Eigen::Index>(j);
    moveDof(model, pb, pb.activeDofs[j], restore[jj] + alpha * move[jj], q);
  }
}

} // namespace detail
} // namespace fik
