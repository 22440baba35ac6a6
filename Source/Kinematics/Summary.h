// FatigueIK: anthropometric summary of a body model in its zero (standing) posture.
#pragma once

#include "Body/Model.h"

namespace fik {

/// Anthropometric figures of a model in its zero posture (summarize), in SI units. It needs the
/// default human's limb segment names (r_upperarm, r_hand, r_thigh...); measures that need a
/// missing site (vertex, r_fingertip) are 0.
struct ModelSummary
{
  int dof = 0;      ///< configuration size, floating base included
  int jointDof = 0; ///< rotational DOFs of the body's joints
  int segments = 0;
  int halfJoints = 0;
  double mass = 0;           ///< kg
  double stature = 0;        ///< m, floor to vertex
  double comHeight = 0;      ///< m, standing CoM above the floor
  double shoulderHeight = 0; ///< m, floor to the shoulder joint centres (mean of both sides)
  double armLength = 0;      ///< m, shoulder to wrist joint centre (right arm)
  double handLength = 0;     ///< m, wrist joint centre to the middle fingertip (right hand)
  double hipHeight = 0;      ///< m, floor to the hip joint centres
};

ModelSummary summarize(const Model& model);

} // namespace fik
