#include "Body/DefaultHuman.h"
#include "Body/ModelIO.h"
#include "Common/Error.h"
#include "Common/Files.h"
#include "Common/JsonReader.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>
#include <functional>
#include <set>

using namespace fik;
using Catch::Matchers::Contains;
using nlohmann::json;

namespace {

json defaultJson()
{
  return json::parse(writeModelString(buildDefaultHuman()));
}

std::string mutated(const std::function<void(json&)>& f)
{
  json j = defaultJson();
  f(j);
  return j.dump(1);
}

json& segmentNamed(json& j, const std::string& name)
{
  for (auto& s : j["segments"])
    if (s["name"] == name)
      return s;
  throw std::runtime_error("no segment " + name);
}

} // namespace

TEST_CASE("a model written and read back is the same model", "[io]")
{
  for (Sex sex : { Sex::Male, Sex::Female }) {
    const Model a = buildDefaultHuman({ sex, 1.62, 58.0 });
    const std::string text = writeModelString(a);
    const Model b = readModelString(text, "roundtrip");
    REQUIRE(a.numSegments() == b.numSegments());
    REQUIRE(a.numDofs() == b.numDofs());
    REQUIRE(a.sites().size() == b.sites().size());
    CHECK(a.name() == b.name());
    CHECK(a.metadata() == b.metadata());
    CHECK(a.segments() == b.segments());
    CHECK(a.joints() == b.joints());
    CHECK(a.sites() == b.sites());
    for (int k = 0; k < a.numDofs(); ++k) {
      const Dof& x = a.dofs()[static_cast<size_t>(k)];
      const Dof& y = b.dofs()[static_cast<size_t>(k)];
      CAPTURE(x.name);
      CHECK(x.name == y.name);
      CHECK(x.axis == y.axis);
      // Angles pass through degrees in the file: equal to the last bits of a double.
      CHECK(x.lower == Approx(y.lower).epsilon(1e-14).margin(1e-15));
      CHECK(x.upper == Approx(y.upper).epsilon(1e-14).margin(1e-15));
      CHECK(x.rest == Approx(y.rest).margin(1e-15));
      for (const auto& [hx, hy] :
           { std::pair(&x.positive, &y.positive), std::pair(&x.negative, &y.negative) }) {
        CHECK(hx->motion == hy->motion);
        CHECK(hx->group == hy->group);
        CHECK(hx->strength.peak == hy->strength.peak);
        CHECK(hx->strength.torques == hy->strength.torques);
        CHECK(hx->strength.source == hy->strength.source);
        REQUIRE(hx->strength.angles.size() == hy->strength.angles.size());
        for (size_t i = 0; i < hx->strength.angles.size(); ++i)
          CHECK(hx->strength.angles[i] ==
                Approx(hy->strength.angles[i]).epsilon(1e-14).margin(1e-15));
      }
    }
    // And writing the read model gives the same text again.
    CHECK(writeModelString(b) == text);
  }
}

TEST_CASE("the shipped default model file is the built default model", "[io]")
{
  const Model shipped =
    readModelFile(std::string(FATIGUEIK_DATA_DIR) + "/Models/default-male.json");
  CHECK(writeModelString(shipped) == writeModelString(buildDefaultHuman()));
  const Model female =
    readModelFile(std::string(FATIGUEIK_DATA_DIR) + "/Models/default-female.json");
  CHECK(writeModelString(female) ==
        writeModelString(buildDefaultHuman({ Sex::Female, 1.62, 62.0 })));
}

TEST_CASE("segments may be listed in any order in a model file", "[io]")
{
  json j = defaultJson();
  std::reverse(j["segments"].begin(), j["segments"].end());
  const Model m = readModelString(j.dump(), "reversed");
  CHECK(m.segments()[0].name == "pelvis");
  CHECK(m.numDofs() == buildDefaultHuman().numDofs());
}

TEST_CASE("malformed model files are rejected, each with its own message", "[io][errors]")
{
  struct Case
  {
    const char* what;
    std::string text;
    const char* message;
  };
  const std::vector<Case> cases = {
    { "empty", "", "not valid JSON" },
    { "not JSON", "{\"format\": \"fatigueik-model\", ", "not valid JSON at line 1" },
    { "not an object", "[1, 2, 3]", "expected a JSON object at the top level" },
    { "wrong format", mutated([](json& j) { j["format"] = "urdf"; }), "/format: expected" },
    { "missing field",
      mutated([](json& j) { segmentNamed(j, "r_calf").erase("mass_kg"); }),
      "missing field 'mass_kg'" },
    { "wrong type",
      mutated([](json& j) { segmentNamed(j, "skull")["mass_kg"] = "heavy"; }),
      "mass_kg: expected a number, got string" },
    { "unknown parent",
      mutated([](json& j) { segmentNamed(j, "r_hand")["parent"] = "r_paw"; }),
      "unknown parent segment 'r_paw'" },
    { "cycle",
      mutated([](json& j) { segmentNamed(j, "r_upperarm")["parent"] = "r_hand"; }),
      "forms a cycle" },
    { "negative mass",
      mutated([](json& j) { segmentNamed(j, "r_thigh")["mass_kg"] = -3.0; }),
      "mass must be >= 0 kg, got -3" },
    { "number too large",
      [] {
        // JSON has no infinity; a literal too large for a double parses as one.
        std::string t = mutated([](json& j) { segmentNamed(j, "r_thigh")["mass_kg"] = 4242.4242; });
        return t.replace(t.find("4242.4242"), 9, "1e999");
      }(),
      "number overflow parsing '1e999'" },
    { "min above max",
      mutated([](json& j) {
        segmentNamed(j, "r_forearm")["joint"]["dofs"][0]["limits_deg"] = { 150, -5 };
      }),
      "limits_deg: minimum 150 is above maximum -5" },
    { "duplicate segment",
      mutated([](json& j) { segmentNamed(j, "l_hand")["name"] = "r_hand"; }),
      "duplicate segment name 'r_hand'" },
    { "duplicate DOF",
      mutated([](json& j) {
        segmentNamed(j, "l_forearm")["joint"]["dofs"][0]["name"] = "r_elbow_flexion";
      }),
      "duplicate DOF name 'r_elbow_flexion'" },
    { "duplicate joint",
      mutated([](json& j) { segmentNamed(j, "l_forearm")["joint"]["name"] = "r_elbow"; }),
      "duplicate joint name 'r_elbow'" },
    { "two roots",
      mutated([](json& j) { segmentNamed(j, "skull")["parent"] = nullptr; }),
      "exactly one root segment" },
    { "too many DOFs",
      mutated([](json& j) {
        auto& dofs = segmentNamed(j, "r_calf")["joint"]["dofs"];
        for (int i = 0; i < 3; ++i) {
          json d = dofs[0];
          d["name"] = "extra" + std::to_string(i);
          dofs.push_back(d);
        }
      }),
      "at most 3 DOFs" },
    { "zero axis",
      mutated([](json& j) {
        segmentNamed(j, "r_calf")["joint"]["dofs"][0]["axis"] = { 0, 0, 0 };
      }),
      "axis must not be zero" },
    { "unknown DOF type",
      mutated([](json& j) { segmentNamed(j, "r_calf")["joint"]["dofs"][0]["type"] = "ball"; }),
      "unknown DOF type 'ball'" },
    { "site on unknown segment",
      mutated([](json& j) { j["sites"][0]["segment"] = "tail"; }),
      "unknown segment 'tail'" },
    { "rest outside limits",
      mutated([](json& j) { segmentNamed(j, "r_calf")["joint"]["dofs"][0]["rest_deg"] = 170; }),
      "rest value is outside the limits" },
    { "negative strength",
      mutated([](json& j) {
        segmentNamed(j, "r_calf")["joint"]["dofs"][0]["positive"]["strength_Nm"] = -1;
      }),
      "strength must be >= 0" },
    { "wrong vector size",
      mutated([](json& j) {
        segmentNamed(j, "r_calf")["joint"]["offset_m"] = { 0, 1 };
      }),
      "expected 3 numbers, got 2" },
    { "unknown key (a typo)",
      mutated([](json& j) { segmentNamed(j, "r_calf")["mas_kg"] = 3.0; }),
      "unknown key 'mas_kg'" },
    { "wrong unit",
      mutated([](json& j) { j["units"]["angle"] = "rad"; }),
      "/units/angle: model files use deg" },
    { "body DOF without half-joints",
      mutated([](json& j) { segmentNamed(j, "r_calf")["joint"]["dofs"][0].erase("negative"); }),
      "missing field 'negative'" },
    { "translating body joint",
      mutated([](json& j) {
        auto& d = segmentNamed(j, "r_calf")["joint"]["dofs"][0];
        d["type"] = "prismatic";
        d["limits_m"] = { -0.1, 0.1 };
        d["rest_m"] = 0;
      }),
      "must be rotational" },
    // Plausibility bounds (issue 8): numbers that would overflow FK, torques or fatigue.
    { "absurd mass",
      mutated([](json& j) { segmentNamed(j, "r_thigh")["mass_kg"] = 1e300; }),
      "absurd mass 1e+300 kg" },
    { "absurd offset",
      mutated([](json& j) {
        segmentNamed(j, "r_calf")["joint"]["offset_m"] = { 0, -1e300, 0 };
      }),
      "has an absurd offset" },
    { "absurd centre of mass",
      mutated([](json& j) {
        segmentNamed(j, "r_calf")["com_m"] = { 0, 50, 0 };
      }),
      "centre of mass or end more than 10 m" },
    { "absurd inertia",
      mutated([](json& j) { segmentNamed(j, "r_calf")["inertia_kg_m2"][0] = 1e200; }),
      "absurd inertia" },
    { "absurd strength",
      mutated([](json& j) {
        segmentNamed(j, "r_calf")["joint"]["dofs"][0]["positive"]["strength_Nm"] = 1e300;
      }),
      "absurd strength 1e+300" },
    { "absurd joint limits (Riener's exponentials overflow)",
      mutated([](json& j) {
        segmentNamed(j, "r_thigh")["joint"]["dofs"][0]["limits_deg"] = { -1e6, 1e6 };
      }),
      "absurd limit (at most 360 degrees" },
    { "absurd site position",
      mutated([](json& j) {
        j["sites"][0]["position_m"] = { 1e9, 0, 0 };
      }),
      "more than 10 m from its segment" },
    { "site direction too small to normalize",
      mutated([](json& j) {
        j["sites"][0]["direction"] = { 1e-200, 0, 0 };
      }),
      "direction must be a non-zero vector" },
    { "too many segments",
      mutated([](json& j) {
        json chain = segmentNamed(j, "r_hand");
        std::string parent = "r_hand";
        for (int i = 0; i < 1001; ++i) {
          json s = chain;
          s["name"] = "link" + std::to_string(i);
          s["parent"] = parent;
          s["joint"]["name"] = "joint" + std::to_string(i);
          for (size_t k = 0; k < s["joint"]["dofs"].size(); ++k)
            s["joint"]["dofs"][k]["name"] = "dof" + std::to_string(i) + "_" + std::to_string(k);
          parent = s["name"];
          j["segments"].push_back(s);
        }
      }),
      "at most 1000 segments" },
  };
  std::set<std::string> messages;
  for (const Case& c : cases) {
    CAPTURE(c.what);
    try {
      readModelString(c.text, "bad.json");
      FAIL("accepted a malformed model: " << c.what);
    } catch (const ModelError& e) {
      const std::string msg = e.what();
      CHECK_THAT(msg, Contains(c.message));
      CHECK_THAT(msg, Contains("bad.json"));
      messages.insert(msg);
    }
  }
  CHECK(messages.size() == cases.size()); // every problem has its own message
}

TEST_CASE("a missing model file is an error naming the file", "[io][errors]")
{
  REQUIRE_THROWS_WITH(readModelFile("/nonexistent/model.json"),
                      Contains("/nonexistent/model.json") && Contains("cannot be opened"));
}

TEST_CASE("an axis of huge components is normalized without overflow", "[io]")
{
  // Its plain norm overflows to infinity, which made the axis zero.
  const Model m = readModelString(mutated([](json& j) {
    segmentNamed(j, "r_calf")["joint"]["dofs"][0]["axis"] = { 0, 1e308, 1e308 };
  }));
  const Dof& d = m.dofs()[static_cast<size_t>(m.dofIndex("r_knee_flexion"))];
  CHECK(d.axis.isApprox(Eigen::Vector3d(0, 1, 1).normalized()));
}

TEST_CASE("a folder given as a model file is refused as a folder", "[io][errors]")
{
  REQUIRE_THROWS_WITH(readModelFile(FATIGUEIK_DATA_DIR), Contains("it is a folder"));
  REQUIRE_THROWS_WITH(readDocument("scenario file", FATIGUEIK_DATA_DIR),
                      Contains("scenario file") && Contains("it is a folder"));
}

TEST_CASE("a huge integer is refused, not wrapped around", "[io][errors]")
{
  // 4294967297 = 2^32 + 1 would read as 1 through a plain conversion to int.
  const JsonReader r("test file", "t.json");
  for (const char* text : { R"({"level": 4294967297})",
                            R"({"level": -4294967295})",
                            R"({"level": 18446744073709551615})" }) {
    CAPTURE(text);
    REQUIRE_THROWS_WITH(r.integer(r.parse(text), "", "level"), Contains("out of range"));
  }
  CHECK(r.integer(r.parse(R"({"level": 2147483647})"), "", "level") == 2147483647);
  CHECK(r.integer(r.parse(R"({"level": -2147483648})"), "", "level") == -2147483647 - 1);
}

TEST_CASE("checkWritable refuses what cannot be written and leaves nothing behind", "[io]")
{
  CHECK_THROWS_WITH(checkWritable("/nonexistent-dir/x.json"), Contains("no folder"));
  CHECK_THROWS_WITH(checkWritable(FATIGUEIK_DATA_DIR), Contains("it is a folder"));
  CHECK_THROWS_WITH(checkWritable(std::string(FATIGUEIK_DATA_DIR) + "/Models/default-male.json/x"),
                    Contains("is not a folder"));
  CHECK_THROWS_WITH(checkWritable(""), Contains("empty file name"));
  const std::string path = "fatigueik_writable_test.json";
  std::remove(path.c_str());
  checkWritable(path);
  CHECK_FALSE(std::ifstream(path).good());
  CHECK_FALSE(std::ifstream(path + ".tmp-fatigueik").good());
}

TEST_CASE("atomic writes leave no file behind on failure", "[io]")
{
  REQUIRE_THROWS_AS(writeFileAtomically("/nonexistent-dir/x.json", "{}"), Error);
  const std::string path = "fatigueik_atomic_test.json";
  writeFileAtomically(path, "abc");
  CHECK(readFile(path) == "abc");
  std::remove(path.c_str());
}
