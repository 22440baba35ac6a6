// FatigueIK: reading validated values from JSON documents (model, strategy and scenario
// files). Every problem is reported as a ModelError naming the kind of file, the file, the
// place (a JSON pointer such as /segments/3/mass_kg) and the problem.
#pragma once

#include "Common/Error.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <utility>

namespace fik {

/// Reads checked values from one JSON document (a model, strategy or scenario file). Every
/// problem throws ModelError naming the kind of file, its origin and a JSON pointer (`where`).
class JsonReader
{
public:
  using json = nlohmann::json;
  JsonReader(std::string kind, std::string origin)
    : kind_(std::move(kind)), origin_(std::move(origin))
  {
  }

  /// Parses text; syntax errors name the line and column.
  json parse(const std::string& text) const;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const;

  const json& member(const json& obj, const std::string& where, const char* key) const;
  bool has(const json& obj, const char* key) const { return obj.is_object() && obj.contains(key); }
  std::string string(const json& obj, const std::string& where, const char* key) const;
  std::string optString(const json& obj, const std::string& where, const char* key) const;
  double number(const json& v, const std::string& where) const;
  double number(const json& obj, const std::string& where, const char* key) const;
  double optNumber(const json& obj, const std::string& where, const char* key, double dflt) const;
  bool optBool(const json& obj, const std::string& where, const char* key, bool dflt) const;
  int integer(const json& obj, const std::string& where, const char* key) const;
  const json& array(const json& obj, const std::string& where, const char* key) const;
  const json& object(const json& obj, const std::string& where, const char* key) const;
  Eigen::Vector3d vec3(const json& obj, const std::string& where, const char* key) const;
  Eigen::Vector3d optVec3(const json& obj, const std::string& where, const char* key) const;
  /// An object of name -> number (e.g. DOF pattern -> degrees).
  std::map<std::string, double> numberMap(const json& obj,
                                          const std::string& where,
                                          const char* key) const;
  std::pair<double, double> range(const json& obj, const std::string& where, const char* key) const;
  /// Checks the "format" and "version" keys.
  void header(const json& doc, const char* format, int version) const;
  /// Rejects keys of `obj` that are not in `known` (a typo must not pass silently).
  void onlyKeys(const json& obj,
                const std::string& where,
                std::initializer_list<const char*> known) const;

  static std::string fmt(double x);
  const std::string& origin() const { return origin_; }
  const std::string& kind() const { return kind_; }

private:
  std::string kind_;
  std::string origin_;
};

} // namespace fik
