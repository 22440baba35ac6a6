// FatigueIK: joint torques of a held posture (thesis §5.3): load torques from segment weights and
// external loads, passive torques of tendons and ligaments, active torques, half-joint loads.
//
// Load torque of DOF l: the generalized force the DOF must produce to hold the posture,
//   tau_l = -omega_l . sum_{i in S_l} (p_i - c_l) x F_i,
// where S_l is the part of the body that DOF l moves relative to the motion-flow root (its
// child side, or the rest of the body when the root is on the child side), omega_l its signed
// unit axis, c_l its centre, and F_i the weights m_i g of the segments' centres of mass and the
// external forces. For gravity alone this is -M J_com^T g. The root "takes the rest" (it is
// the support). With several supports (standing on both feet, sitting on both thighs), the
// first is the root and each other one pushes back with its share of the total weight
// (lever rule of the weight's line of action between the supports) as a vertical force at its
// centre of pressure, the supports' origins shifted so that the reactions' resultant passes
// through the weight's line: a statically admissible, physically usual split with no
// spurious frontal-plane moments at the ankles.
#pragma once

#include "Body/Model.h"
#include "Kinematics/Kinematics.h"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace fik {

/// Standard gravity (m/s^2), along -y.
inline constexpr double kStandardGravity = 9.81;

/// A force applied at a point fixed to a segment (a held mass, a push).
struct ExternalLoad
{
  std::string name;
  int segment = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero(); ///< segment frame (m)
  Eigen::Vector3d force = Eigen::Vector3d::Zero(); ///< world frame (N)
};

/// A mass (kg) held at a site (e.g. "r_grip"): its weight, m g downwards.
/// What a held posture rests on and carries: the segments it is supported by (the fixed root
/// and the strategy's supports, ReachSetup::contactSegments; the first takes the rest) and the
/// external loads. It travels with the posture through the torques, the hold and the
/// simulation.
struct LoadCase
{
  std::vector<int> supports;
  std::vector<ExternalLoad> loads;
};

ExternalLoad massAtSite(const Model& model, const std::string& site, double kg);

/// Load torques (numDofs; N·m, N for the base translations) for the posture and root of `data`.
void loadTorques(const Model& model,
                 const Data& data,
                 const std::vector<ExternalLoad>& loads,
                 Eigen::VectorXd& tau);

/// Gradient of DOF l's load torque with respect to every DOF, for the posture and root of
/// `data` (analytic; the thesis' Vq, §5.3.2). grad has numDofs entries (N·m/rad).
void loadTorqueGradient(const Model& model,
                        const Data& data,
                        const std::vector<ExternalLoad>& loads,
                        int l,
                        Eigen::VectorXd& grad);

/// Passive joint moments (tendons, ligaments, joint capsule): Riener & Edrich (1999) for hip
/// and knee flexion and ankle dorsiflexion, mapped to the model's signs; a double-exponential
/// joint-limit stiffness for every other body DOF,
///   tau_p = A [exp(-(q - q_min)/theta0) - exp(-(q_max - q)/theta0)],
/// A = kPassiveStiffnessFraction x the mean strength of the DOF's two half-joints,
/// theta0 = kPassiveDecay: negligible mid-range, rising steeply within a few degrees of a
/// limit. Positive tau_p pushes the DOF in its positive direction.
class PassiveTorques
{
public:
  explicit PassiveTorques(const Model& model);
  void torques(const Eigen::VectorXd& q, Eigen::VectorXd& tau) const;
  /// d tau_p / d q (numDofs x numDofs).
  void gradient(const Eigen::VectorXd& q, Eigen::MatrixXd& G) const;
  /// "riener-hip", "riener-knee", "riener-ankle", "limits" or "none" (base) per DOF.
  std::string modelOf(int dof) const;

private:
  enum class Kind
  {
    None,
    Limits,
    Hip,
    Knee,
    Ankle
  };
  struct Entry
  {
    Kind kind = Kind::None;
    int hip = -1, knee = -1, ankle = -1; ///< DOFs of the same side (Riener)
    double A = 0.0;
  };
  const Model& model_;
  std::vector<Entry> entries_;
};

inline constexpr double kPassiveStiffnessFraction = 0.1;
inline constexpr double kPassiveDecay = 0.1; ///< rad

/// Riener & Edrich (1999) moments (N·m) in their own convention: angles in degrees, ankle
/// phiA > 0 plantarflexion, M_A > 0 plantarflexing; knee and hip flexion positive, M_K, M_H
/// flexing. M_K includes the thesis' M_K* knee hyper-extension term.
double rienerAnkle(double phiA, double phiK);
double rienerKnee(double phiA, double phiK, double phiH);
double rienerHip(double phiK, double phiH);

/// Torques and half-joint loads of one posture.
struct JointLoads
{
  Eigen::VectorXd load;    ///< load torque per DOF (N·m)
  Eigen::VectorXd passive; ///< passive torque per DOF (N·m)
  Eigen::VectorXd active;  ///< active = load - passive, per DOF (N·m)
  /// Per half-joint (Model::numHalfJoints()): the active torque it carries (>= 0, N·m), its
  /// strength at the posture (N·m) and its target load (torque / strength; above 1 is overload).
  Eigen::VectorXd halfTorque, halfStrength, targetLoad;
  std::vector<double> supportShares; ///< share of body weight per support
};

/// Computes everything for posture q held with `loads`, supported by `supports` (segments in
/// contact: their load torques combine by weight share; empty: the floating base holds it).
JointLoads jointLoads(const Model& model,
                      const PassiveTorques& passive,
                      const Eigen::VectorXd& q,
                      const LoadCase& loadCase,
                      Data& scratch);

/// The vertical ground reactions on supports[1..] (see the header comment); sharesOut gets
/// every support's share of the weight.
std::vector<ExternalLoad> supportReactions(const Model& model,
                                           const Data& data,
                                           const std::vector<int>& supports,
                                           const std::vector<ExternalLoad>& loads,
                                           std::vector<double>* sharesOut);

/// Gradient of DOF `dof`'s active torque (load - passive) with respect to every DOF, for the
/// support model of jointLoads (analytic; the reactions' split and centres of pressure are
/// held at their values at q: their own dependence on the posture through the CoM is
/// second order for the fatigue-reduction direction and left out).
void activeTorqueGradient(const Model& model,
                          const PassiveTorques& passive,
                          const Eigen::VectorXd& q,
                          const LoadCase& loadCase,
                          int dof,
                          Data& scratch,
                          Eigen::VectorXd& grad);

/// The two parts of that gradient: of the load torque and of the passive torque.
void torqueGradients(const Model& model,
                     const PassiveTorques& passive,
                     const Eigen::VectorXd& q,
                     const LoadCase& loadCase,
                     int dof,
                     Data& scratch,
                     Eigen::VectorXd& loadGrad,
                     Eigen::VectorXd& passiveGrad);

/// The effort of a held posture, E = sum over the half-joints of their squared target loads,
/// and its gradient with respect to every DOF (numDofs): the active torques' analytic
/// gradients (the support split held, as in activeTorqueGradient) and the strengths' change
/// with the angle. Squares weigh the most loaded half-joints most: lowering E first unloads
/// the one that limits the endurance. The gradient leaves out the half-joints loaded less than
/// kEffortGradientFloor times the most loaded one (their rows, weighted by 2 TL, add little and
/// each costs O(n)); E counts every half-joint. Returns E; `loads` gets the joint loads.
inline constexpr double kEffortGradientFloor = 0.25;
double effortGradient(const Model& model,
                      const PassiveTorques& passive,
                      const Eigen::VectorXd& q,
                      const LoadCase& loadCase,
                      Data& scratch,
                      Eigen::VectorXd& grad,
                      JointLoads* loads = nullptr);

/// Weight shares of the supports from the CoM's ground projection (lever rule along the line
/// through the supports' origins for two; 1 for one).
std::vector<double> supportShares(const Model& model,
                                  const Data& data,
                                  const std::vector<int>& supports);

} // namespace fik
