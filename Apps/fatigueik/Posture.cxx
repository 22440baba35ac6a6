// fatigueik posture: a posture of the body as .vtp (and a picture of it).
#include "Subcommands.h"

#include "Options.h"

#include "Common/Error.h"
#include "Kinematics/Kinematics.h"
#include "Render/Render.h"

#include "FatigueIKConvert.h"
#include "vtkNew.h"
#include "vtkPolyData.h"
#include "vtkRenderWindow.h"

#include <cmath>
#include <iostream>
#include <sstream>

namespace fik {
namespace cli {

int cmdPosture(const std::string& name, const std::vector<std::string>& args)
{
  BodyOptions body;
  std::string output, png, view = "oblique";
  std::vector<std::string> dofs;
  po::options_description d("Options");
  body.add(d);
  addViewOption(d, view);
  d.add_options()("output,o",
                  po::value(&output)->value_name("FILE.vtp")->required(),
                  "write the posture as VTK polydata")(
    "png", po::value(&png)->value_name("FILE.png"), "also write a picture of it")(
    "dof",
    po::value(&dofs)->value_name("NAME=DEG")->composing(),
    "set one DOF (degrees; metres for base_tx/ty/tz); repeatable");
  po::variables_map vm;
  if (!parse(name,
             "-o FILE.vtp [--png FILE.png] [--dof NAME=DEG ...] [options]\n\n"
             "Writes a posture of the body (default: standing) for ParaView.",
             d,
             args,
             vm))
    return 0;
  requireExtension("--output", output, ".vtp");
  requireExtensionIfGiven("--png", png, ".png");
  viewAzimuth(view); // a bad --view is a usage error before any work
  prepareOutputs({ output, png });
  const fik::Model m = body.load(vm);
  Eigen::VectorXd q = m.zeroPosture();
  for (const std::string& s : dofs) {
    const auto eq = s.find('=');
    if (eq == std::string::npos)
      throw UsageError("--dof '" + s + "' must be NAME=DEGREES");
    const int k = m.dofIndex(s.substr(0, eq));
    double v;
    std::istringstream in(s.substr(eq + 1));
    if (!(in >> v) || !(in >> std::ws).eof() || !std::isfinite(v))
      throw UsageError("--dof '" + s + "': '" + s.substr(eq + 1) + "' is not a finite number");
    const fik::Dof& dof = m.dofs()[static_cast<size_t>(k)];
    const bool rev = dof.type == fik::DofType::Revolute;
    q[k] = rev ? v * M_PI / 180.0 : v;
    if (q[k] < dof.lower - 1e-12 || q[k] > dof.upper + 1e-12) {
      const double f = rev ? 180.0 / M_PI : 1.0;
      throw fik::Error("--dof " + s + " is outside the limits of " + dof.name + " [" +
                       fixed(dof.lower * f, 1) + ", " + fixed(dof.upper * f, 1) + "]");
    }
  }
  fik::Data data(m);
  fik::forwardKinematics(m, data, q);
  vtkNew<vtkPolyData> poly;
  fik::vtk::PosturePolyData(m, data, poly);
  fik::render::writeXML(poly, output);
  if (!png.empty()) {
    fik::render::SceneOptions o;
    o.cameraAzimuth = viewAzimuth(view);
    o.title = m.name();
    fik::render::writePNG(fik::render::postureWindow(poly, o), png);
  }
  std::cout << "Wrote " << output << (png.empty() ? "" : " and " + png) << "\n";
  return 0;
}

} // namespace cli
} // namespace fik
