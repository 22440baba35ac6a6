#include "Body/DefaultHuman.h"
#include "Common/Error.h"
#include "Fatigue/Hold.h"
#include "Fatigue/Simulation.h"

#include "TestSupport.h"

#include <catch2/catch.hpp>

#include <limits>
#include <random>

using namespace fik;
using Catch::Matchers::Contains;

namespace {
using test::human;
Scenario scenario(const std::string& name)
{
  return readScenarioFile(std::string(FATIGUEIK_DATA_DIR) + "/Scenarios/" + name + ".json");
}
} // namespace

TEST_CASE("fatigue minimization lowers the peak fatigue while the tasks stay met", "[simulation]")
{
  for (const char* name : { "arm-hold", "lifting", "contrapposto" }) {
    Scenario sc = scenario(name);
    const SimulationResult with = runScenario(human(), sc);
    sc.options.minimization = false;
    const SimulationResult without = runScenario(human(), sc);
    CAPTURE(name, with.peakFatigue, without.peakFatigue, with.maxTaskError);
    CHECK(with.initialReached);
    // Standing on both legs (lifting, contrapposto), quiet stance loads every leg half-joint
    // at 5-9 % (Validation: quiet stance), so the minimization can only move the load between
    // half-joints loaded alike: it lowers the peak, by less than the arm's 0.1. (Before the
    // quiet-stance posture the knee extensors carried 19 % and unloading them gave 0.1 and more.)
    if (std::string(name) == "arm-hold") {
      // The arm chain's shoulder girdle follows the scapulohumeral rhythm (equalities), and
      // the fatigue constraint acts only in the null space of the equalities and of the hand
      // on the load: what is left is the elbow's swivel (and the wrist), which moves almost
      // no load off the shoulder flexors. Measured: peak 0.8960 with, 0.8966 without (before
      // the rhythm, 0.63 with, the clavicle shrugged to 20 deg of elevation to carry the arm;
      // with the thesis' unprojected constraint 0.74, but the hand dropped 19 cm off the
      // load). So the minimization must not make the peak worse here...
      CHECK(with.peakFatigue <= without.peakFatigue + 0.005);
      // ...and the same hold with the upper body, the girdle within its +-2 SD band and the
      // spine (30x dearer) free, does lower it: 0.90 -> 0.40, the hand within 0.1 mm, the
      // clavicle elevated 8.4 deg (6.4 above the rhythm, within the band's 6.6), the lumbar
      // spine flexed 3.6 deg.
      Scenario up = scenario(name);
      up.chain = "upper-body";
      const SimulationResult upWith = runScenario(human(), up);
      up.options.minimization = false;
      const SimulationResult upWithout = runScenario(human(), up);
      CAPTURE(upWith.peakFatigue, upWithout.peakFatigue, upWith.maxTaskError);
      CHECK(upWith.peakFatigue < upWithout.peakFatigue - 0.1);
      CHECK(upWith.maxTaskError < 0.01);
    } else {
      CHECK(with.peakFatigue < without.peakFatigue);
    }
    if (std::string(name) == "contrapposto") {
      // The thesis' contrapposto shifted the weight onto one leg to unload the other leg's
      // knee extensors, which carried 19 % in the old stance. In the quiet stance of Woodhull et
      // al. (1985) both legs' half-joints carry 5-9 % and no weight shift emerges (the posture
      // stays symmetric); what the minimization does is hold every half-joint near the
      // threshold: peak 0.12 against 0.69 without it (threshold 0.1).
      CHECK(with.peakFatigue < 0.25 * without.peakFatigue);
      CHECK(with.peakFatigue < sc.options.threshold + 0.05);
    }
    CHECK(with.activations > 0);
    CHECK(with.maxTaskError < 0.01); // the hands stay on the load (1 cm)
    for (const SimulationFrame& f : with.frames) {
      // Feet planted: the supports are re-linearized every step, so a speed-limited step leaves
      // a second-order drift (up to about 0.5 mm at 1.2 deg/s and 2 s steps) that the next one
      // removes.
      CHECK(f.supportDrift < 1e-3);
      CHECK(f.comInSupport); // balance
    }
  }
}

TEST_CASE("the constraint switches on at the threshold and off at the recovery level",
          "[simulation]")
{
  // Standing relaxed: as the posture shifts, half-joints that were loaded get unloaded and
  // recover, so the hysteresis releases during the run. At tonus 0 the constraint leans on the
  // passive structures and moves the load from one half-joint to another (19 releases in 30
  // min); at tonus 0.4 (the scenario's) and 1 every leg half-joint stays loaded alike and none
  // recovers.
  Scenario sc = scenario("contrapposto");
  sc.options.tonus = 0.0;
  sc.options.outputInterval = 0.0; // every step
  const SimulationResult r = runScenario(human(), sc);
  const int nh = human().numHalfJoints();
  const double margin = 0.1 * (sc.options.threshold - sc.options.recovery) + 1e-12;
  int on = 0, off = 0;
  for (size_t i = 1; i < r.frames.size(); ++i)
    for (int h = 0; h < nh; ++h) {
      const auto prev = r.frames[i - 1], cur = r.frames[i];
      const double mf = cur.fatigue[static_cast<size_t>(h)].MF;
      const double mfPrev = prev.fatigue[static_cast<size_t>(h)].MF;
      const bool was = prev.constraintOn[static_cast<size_t>(h)],
                 is = cur.constraintOn[static_cast<size_t>(h)];
      if (!was && is) {
        ++on;
        CHECK(mf > sc.options.threshold);
        CHECK(mfPrev <= sc.options.threshold);
      } else if (was && !is) {
        ++off;
        CHECK(mf < sc.options.recovery);
        CHECK(mfPrev >= sc.options.recovery);
      } else if (is) {
        CHECK(mf >= sc.options.recovery); // on until recovered
      } else {
        CHECK(mf <= sc.options.threshold); // off until the threshold
      }
      // The constraint in force is on, and the most fatigued of those that are on up to a
      // tenth of the hysteresis band (it is kept until another is more fatigued by that).
      if (cur.constrained >= 0) {
        CHECK(cur.constraintOn[static_cast<size_t>(cur.constrained)]);
        CHECK(cur.fatigue[static_cast<size_t>(cur.constrained)].MF >= mf - (is ? margin : 1.0));
      }
    }
  CHECK(on == r.activations);
  CHECK(on > 0);
  CHECK(off > 0); // the hysteresis released at least once
}

TEST_CASE("the joint speed bound holds; runs are deterministic", "[simulation]")
{
  Scenario sc = scenario("lifting");
  sc.options.duration = 120;
  const SimulationResult a = runScenario(human(), sc), b = runScenario(human(), sc);
  CHECK(a.maxJointSpeed <= sc.options.maxJointSpeedDeg * M_PI / 180.0 + 1e-12);
  REQUIRE(a.frames.size() == b.frames.size());
  for (size_t i = 0; i < a.frames.size(); ++i)
    CHECK(a.frames[i].q == b.frames[i].q);
  CHECK(a.peakFatigue == b.peakFatigue);
}

TEST_CASE("tonus 0 leans on the passive torques of tendons and ligaments more than tonus 1",
          "[simulation][tonus]")
{
  // Seed §5.3.2: tonus 0 lowers the active torque by the passive torques of tendons and
  // ligaments alone, which are large near the joint limits; tonus 1 by the active ones. So at
  // tonus 0 the half-joint whose constraint is in force leans on its passive torque: in the
  // quiet stance of `contrapposto`, over the steps a constraint is in force (every step), the
  // passive torque on the constrained half-joint's side averages 14.6 N m at tonus 0 against
  // -3.0 at tonus 1 (10.9 against 0.8 before the balance changes of issue 13, 14.1 against 0.8
  // with a free shoulder girdle). The body's total passive torque is not a robust measure: it
  // depends on which slouch the path ends in (now 130 against 65 N m; with the girdle's band
  // and the old CoM task, 75 against 68).
  Scenario sc = scenario("contrapposto");
  sc.options.outputInterval = 0.0; // every step: the passive torque swings within seconds
  sc.options.tonus = 0.0;
  const SimulationResult passive = runScenario(human(), sc);
  sc.options.tonus = 1.0;
  const SimulationResult active = runScenario(human(), sc);
  const Eigen::VectorXd& q0 = passive.frames.back().q;
  const Eigen::VectorXd& q1 = active.frames.back().q;
  CHECK((q0 - q1).cwiseAbs().maxCoeff() > 5 * M_PI / 180);
  // The passive torque that helps the constrained half-joint (its own direction), averaged
  // over the steps its constraint is in force.
  auto helpingPassive = [](const SimulationResult& r, int& steps) {
    double sum = 0.0;
    steps = 0;
    for (size_t i = 1; i < r.frames.size(); ++i) {
      const int l = r.frames[i - 1].constrained;
      if (l < 0)
        continue;
      const double sign = Model::halfJointIsPositive(l) ? 1.0 : -1.0;
      sum += sign * r.frames[i].loads.passive[Model::halfJointDof(l)];
      ++steps;
    }
    return sum / std::max(1, steps);
  };
  int n0 = 0, n1 = 0;
  const double h0 = helpingPassive(passive, n0), h1 = helpingPassive(active, n1);
  CAPTURE(h0, h1, n0, n1);
  CHECK(n0 > 100); // the constraints were in force for a good part of the run
  CHECK(n1 > 100);
  CHECK(h0 > 5.0 * std::max(h1, 0.1));
}

TEST_CASE("scenario files are validated", "[simulation][errors]")
{
  const std::string head = R"({"format": "fatigueik-scenario", "version": 1, "name": "x", )";
  REQUIRE_THROWS_WITH(readScenarioString(head + R"("duration_s": -5})", "s.json"),
                      Contains("s.json") && Contains("duration"));
  REQUIRE_THROWS_WITH(readScenarioString(head + R"("tonus": 2})", "s.json"), Contains("tonus"));
  REQUIRE_THROWS_WITH(
    readScenarioString(head + R"("fatigue_threshold": 0.1, "recovery_level": 0.3})", "s.json"),
    Contains("recovery level"));
  REQUIRE_THROWS_WITH(
    readScenarioString(head + R"("loads": [{"site": "r_grip", "mass_kg": -1}]})", "s.json"),
    Contains("/loads/0/mass_kg"));
  REQUIRE_THROWS_WITH(readScenarioString(head + R"("durration_s": 5})", "s.json"),
                      Contains("unknown key 'durration_s'"));
  REQUIRE_THROWS_WITH(readScenarioFile("/nonexistent/s.json"), Contains("/nonexistent/s.json"));
  Scenario sc = scenario("arm-hold");
  sc.loads.push_back({ "r_tail", 1.0 });
  REQUIRE_THROWS_WITH(runScenario(human(), sc), Contains("unknown site 'r_tail'"));
  // Targets kilometres away (their distances overflow the IK's norms) and values that only
  // a program, not a file, can set.
  REQUIRE_THROWS_WITH(readScenarioString(head + R"("goal_m": [1e300, 0, 0]})", "s.json"),
                      Contains("goal must be finite and within 1000 m"));
  REQUIRE_THROWS_WITH(
    readScenarioString(head + R"("extra_tasks": [{"site": "l_grip", "target_m": [0, 5000, 0]}]})",
                       "s.json"),
    Contains("extra task target of 'l_grip'"));
  sc = scenario("arm-hold");
  sc.loads = { { "r_grip", std::numeric_limits<double>::quiet_NaN() } };
  REQUIRE_THROWS_WITH(runScenario(human(), sc), Contains("held mass"));
  sc = scenario("arm-hold");
  sc.initialPostureDeg["r_elbow_flexion"] = std::numeric_limits<double>::infinity();
  REQUIRE_THROWS_WITH(runScenario(human(), sc), Contains("initial posture of 'r_elbow_flexion'"));
}

TEST_CASE("a hold's weakest half-joint is the same with only the endurance times that can be "
          "the shortest",
          "[hold]")
{
  const Model& m = human();
  const PassiveTorques passive(m);
  Data scratch(m);
  std::mt19937 rng(11);
  const std::vector<int> feet = { m.segmentIndex("l_foot"), m.segmentIndex("r_foot") };
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q = m.restPosture();
    for (const char* dof : { "r_shoulder_flexion",
                             "r_shoulder_abduction",
                             "r_elbow_flexion",
                             "vl5_flexion",
                             "r_hip_flexion",
                             "l_knee_flexion" }) {
      const Dof& d = m.dofs()[static_cast<size_t>(m.dofIndex(dof))];
      q[m.dofIndex(dof)] = std::uniform_real_distribution<double>(d.lower, d.upper)(rng);
    }
    const double kg = std::uniform_real_distribution<double>(0.0, 12.0)(rng);
    const std::vector<ExternalLoad> loads = { massAtSite(m, "r_grip", kg) };
    const HoldResult all = holdPosture(m, passive, q, { feet, loads }, 60.0, 0.0, scratch, true);
    const HoldResult some = holdPosture(m, passive, q, { feet, loads }, 60.0, 0.0, scratch, false);
    CAPTURE(trial, kg);
    CHECK(some.weakest == all.weakest);
    CHECK(some.weakestEndurance == all.weakestEndurance);
    CHECK(some.maxFatigue == all.maxFatigue);
    CHECK(some.mostFatigued == all.mostFatigued);
    // The skipped ones are NaN, the computed ones the same as with all of them.
    int skipped = 0;
    for (size_t h = 0; h < all.endurance.size(); ++h) {
      if (std::isnan(some.endurance[h]))
        ++skipped;
      else
        CHECK(some.endurance[h] == all.endurance[h]);
      CHECK(all.endurance[h] >= all.weakestEndurance);
    }
    CHECK(skipped > 0);
  }
}
