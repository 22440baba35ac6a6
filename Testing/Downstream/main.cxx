// A downstream program built against an installed FatigueIK (find_package(FatigueIK)): it
// uses the core (default human, forward kinematics, a reach with the installed direct
// strategy, an endurance time) and the VTK module (vtkPostureSource), and checks the answers.
// Exit code 0 when every check holds, 1 otherwise.
#include "Body/DefaultHuman.h"
#include "Fatigue/ThreeCompartment.h"
#include "IK/Strategy.h"
#include "Kinematics/Kinematics.h"

#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkPostureSource.h"

#include <cmath>
#include <cstdio>
#include <string>

namespace {

int failures = 0;

void check(bool ok, const std::string& what)
{
  std::printf("%s: %s\n", ok ? "ok" : "FAILED", what.c_str());
  if (!ok)
    ++failures;
}

} // namespace

int main()
{
  const fik::Model model = fik::buildDefaultHuman();
  check(model.numDofs() == 47, "the default human has 47 DOFs");

  // Shoulder flexion of 90 degrees swings the grip forward, level with the shoulder.
  fik::Data data(model);
  Eigen::VectorXd q = model.zeroPosture();
  q[model.dofIndex("r_shoulder_flexion")] = M_PI / 2;
  fik::forwardKinematics(model, data, q);
  const Eigen::Vector3d grip = fik::sitePosition(model, data, model.siteIndex("r_grip"));
  const Eigen::Vector3d shoulder = data.centre[model.dofIndex("r_shoulder_flexion")];
  std::printf("  grip %.3f %.3f %.3f, shoulder %.3f %.3f %.3f\n",
              grip.x(),
              grip.y(),
              grip.z(),
              shoulder.x(),
              shoulder.y(),
              shoulder.z());
  check(grip.x() - shoulder.x() > 0.5 && std::abs(grip.y() - shoulder.y()) < 0.05,
        "the flexed arm points forward at shoulder height");

  // A reach with the installed direct strategy file.
  const fik::Strategy direct =
    fik::loadStrategy(std::string(DOWNSTREAM_DATA_DIR) + "/Strategies/direct.json");
  const fik::ReachSetup setup(model, direct, "whole-body", fik::Hand::Right);
  fik::IKSolver solver(model);
  const fik::ReachResult r = fik::reach(solver, setup, Eigen::Vector3d(0.4, 1.2, 0.3));
  std::printf("  reach: error %.4f m after %d iterations\n", r.positionError, r.solve.iterations);
  check(r.reached && r.positionError < 0.005, "the direct strategy reaches (0.4, 1.2, 0.3)");

  // 3CC-r: the shoulder holds 30 % of its strength for about 145 s (user guide).
  const double et = fik::enduranceTime(0.3, fik::fatigueParameters("shoulder"));
  std::printf("  shoulder endurance at 30 %%: %.1f s\n", et);
  check(std::abs(et - 144.8) < 0.5, "shoulder endurance at 30 % is 144.8 s");

  // The VTK module: the posture source gives one point per joint centre, then the sites.
  vtkNew<vtkPostureSource> source;
  source->Update();
  vtkPolyData* poly = source->GetOutput();
  check(poly->GetNumberOfPoints() > model.numJoints() && poly->GetNumberOfLines() > 0,
        "vtkPostureSource draws the body");

  std::printf("%d failed\n", failures);
  return failures == 0 ? 0 : 1;
}
