// Strict reading of the JSON we author: the rig file and a glTF scene's `extras.caustics`
// (docs/rig-format.md). Unknown keys, wrong types, out-of-range or non-finite numbers are
// BakeErrors naming the file and the JSON path ("lights[2].color[1]"). Internal to
// caustics_bake_import.
#pragma once

#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include <glm/glm.hpp>

#include "caustics/bake/scene.h"

namespace caustics::bake::detail {

// "a.b" (or "b" at the root): the JSON path of a member, for messages.
std::string member(const std::string& path, const char* key);
// Nine significant digits: every float prints exactly.
std::string formatNumber(double v);

class StrictJson {
 public:
  static constexpr double kInf = std::numeric_limits<double>::infinity();

  // `path` prefixes every JSON path in messages ("" for a file's root, "scenes[0].extras.caustics"
  // inside a glTF).
  explicit StrictJson(std::filesystem::path file) : m_file(std::move(file)) {}
  const std::filesystem::path& file() const { return m_file; }

  [[noreturn]] void fail(const std::string& path, const std::string& what) const;

  // Absent -> default / nullptr / nullopt; present with the wrong type or range -> fail.
  void allowKeys(const nlohmann::json& obj, const std::string& path,
                 std::initializer_list<const char*> keys) const;
  const nlohmann::json* find(const nlohmann::json& obj, const char* key) const;
  const nlohmann::json* object(const nlohmann::json& obj, const std::string& path,
                               const char* key) const;
  const nlohmann::json* array(const nlohmann::json& obj, const std::string& path,
                              const char* key) const;
  std::optional<std::string> string(const nlohmann::json& obj, const std::string& path,
                                    const char* key) const;
  bool boolean(const nlohmann::json& obj, const std::string& path, const char* key,
               bool fallback) const;
  // In [lo, hi] ((lo, hi] with exclusiveLo, [lo, hi) with exclusiveHi).
  double checkedNumber(const nlohmann::json& v, const std::string& path, double lo, double hi,
                       bool exclusiveLo = false, bool exclusiveHi = false) const;
  std::optional<double> number(const nlohmann::json& obj, const std::string& path, const char* key,
                               double lo = -kInf, double hi = kInf, bool exclusiveLo = false,
                               bool exclusiveHi = false) const;
  std::optional<glm::dvec3> vec3(const nlohmann::json& obj, const std::string& path,
                                 const char* key, double lo = -kInf, double hi = kInf) const;

 private:
  const nlohmann::json* typed(const nlohmann::json& obj, const std::string& path, const char* key,
                              bool ok(const nlohmann::json&), const char* what) const;
  std::filesystem::path m_file;
};

// A directional light's "angularDiameter" (rig light key, KHR_lights_punctual light extras): the
// full angle of the source's disc in radians, in [0, pi/2) (formats::LightRecord).
std::optional<double> angularDiameter(const StrictJson& r, const nlohmann::json& obj,
                                      const std::string& path);

// The "environment" and "ambient" keys of a rig's root or a glTF scene's extras.caustics
// (docs/rig-format.md): each one given replaces the scene's value. The image is relative to
// r.file()'s folder and must exist.
struct EnvironmentKeys {
  std::optional<Environment> environment;  // color, intensity, image (ambient not used)
  std::optional<float> ambient;
};
EnvironmentKeys readEnvironmentKeys(const StrictJson& r, const nlohmann::json& obj,
                                    const std::string& path);
// Sets what `keys` gives; a new image is appended to scene.sourceFiles (its bytes are part of the
// package's source identity).
void applyEnvironmentKeys(const EnvironmentKeys& keys, Scene& scene);

}  // namespace caustics::bake::detail
