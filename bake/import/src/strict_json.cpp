#include "strict_json.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "caustics/bake/error.h"
#include "gltf_document.h"

namespace caustics::bake::detail {

using nlohmann::json;
namespace fs = std::filesystem;

std::string member(const std::string& path, const char* key) {
  return path.empty() ? std::string(key) : path + "." + key;
}

std::string formatNumber(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.9g", v);
  return s;
}

void StrictJson::fail(const std::string& path, const std::string& what) const {
  throw BakeError(m_file, path, what);
}

void StrictJson::allowKeys(const json& obj, const std::string& path,
                           std::initializer_list<const char*> keys) const {
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    if (std::any_of(keys.begin(), keys.end(), [&](const char* k) { return it.key() == k; }))
      continue;
    std::string list;
    for (const char* k : keys)
      list += (list.empty() ? "" : ", ") + std::string(k);
    fail(member(path, it.key().c_str()), "unknown key (allowed here: " + list + ")");
  }
}

const json* StrictJson::find(const json& obj, const char* key) const {
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

const json* StrictJson::typed(const json& obj, const std::string& path, const char* key,
                              bool ok(const json&), const char* what) const {
  const json* v = find(obj, key);
  if (v && !ok(*v))
    fail(member(path, key), std::string("expected ") + what + ", got " + jsonTypeName(*v));
  return v;
}

const json* StrictJson::object(const json& obj, const std::string& path, const char* key) const {
  return typed(
      obj, path, key, [](const json& j) { return j.is_object(); }, "an object");
}

const json* StrictJson::array(const json& obj, const std::string& path, const char* key) const {
  return typed(
      obj, path, key, [](const json& j) { return j.is_array(); }, "an array");
}

std::optional<std::string> StrictJson::string(const json& obj, const std::string& path,
                                              const char* key) const {
  const json* v = typed(
      obj, path, key, [](const json& j) { return j.is_string(); }, "a string");
  return v ? std::optional<std::string>(v->get<std::string>()) : std::nullopt;
}

bool StrictJson::boolean(const json& obj, const std::string& path, const char* key,
                         bool fallback) const {
  const json* v = typed(
      obj, path, key, [](const json& j) { return j.is_boolean(); }, "a boolean");
  return v ? v->get<bool>() : fallback;
}

double StrictJson::checkedNumber(const json& v, const std::string& path, double lo, double hi,
                                 bool exclusiveLo, bool exclusiveHi) const {
  if (!v.is_number()) fail(path, std::string("expected a number, got ") + jsonTypeName(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(path, "number is not finite");
  if (x < lo || x > hi || (exclusiveLo && x == lo) || (exclusiveHi && x == hi)) {
    fail(path, formatNumber(x) + " is outside " + (exclusiveLo ? "(" : "[") + formatNumber(lo) +
                   ", " + (hi == kInf ? "inf)" : formatNumber(hi) + (exclusiveHi ? ")" : "]")));
  }
  return x;
}

std::optional<double> StrictJson::number(const json& obj, const std::string& path, const char* key,
                                         double lo, double hi, bool exclusiveLo,
                                         bool exclusiveHi) const {
  const json* v = find(obj, key);
  if (!v) return std::nullopt;
  return checkedNumber(*v, member(path, key), lo, hi, exclusiveLo, exclusiveHi);
}

std::optional<glm::dvec3> StrictJson::vec3(const json& obj, const std::string& path,
                                           const char* key, double lo, double hi) const {
  const json* v = find(obj, key);
  if (!v) return std::nullopt;
  const std::string p = member(path, key);
  if (!v->is_array() || v->size() != 3) {
    fail(p, std::string("expected an array of 3 numbers, got ") +
                (v->is_array() ? "an array of " + std::to_string(v->size())
                               : std::string(jsonTypeName(*v))));
  }
  glm::dvec3 r;
  for (int c = 0; c < 3; ++c)
    r[c] = checkedNumber((*v)[size_t(c)], p + "[" + std::to_string(c) + "]", lo, hi);
  return r;
}

std::optional<double> angularDiameter(const StrictJson& r, const json& obj,
                                      const std::string& path) {
  return r.number(obj, path, "angularDiameter", 0.0, std::numbers::pi / 2, false, true);
}

namespace {

std::string lowerExtension(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

EnvironmentKeys readEnvironmentKeys(const StrictJson& r, const json& obj, const std::string& path) {
  EnvironmentKeys keys;
  if (const auto ambient = r.number(obj, path, "ambient", 0.0)) keys.ambient = float(*ambient);
  const json* env = r.object(obj, path, "environment");
  if (!env) return keys;
  const std::string p = member(path, "environment");
  r.allowKeys(*env, p, {"color", "intensity", "image"});
  Environment e;
  // Given at all, the environment is white unless it says otherwise (docs/rig-format.md).
  e.color = glm::vec3(r.vec3(*env, p, "color", 0.0).value_or(glm::dvec3(1.0)));
  e.intensity = float(r.number(*env, p, "intensity", 0.0).value_or(1.0));
  if (const auto image = r.string(*env, p, "image")) {
    const std::string ip = member(p, "image");
    if (image->empty()) r.fail(ip, "is empty (leave the key out for a constant environment)");
    if (image->find('\0') != std::string::npos) r.fail(ip, "contains a NUL byte");
    const fs::path file = r.file().parent_path() / fs::path(*image);
    const std::string ext = lowerExtension(file);
    if (ext != ".exr" && ext != ".hdr")
      r.fail(ip, "'" + *image + "' is not an equirectangular .exr or .hdr image");
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) {
      r.fail(ip,
             (fs::exists(file, ec) ? "not a regular file: " : "file not found: ") + file.string());
    }
    e.image = file;
  }
  keys.environment = std::move(e);
  return keys;
}

void applyEnvironmentKeys(const EnvironmentKeys& keys, Scene& scene) {
  if (keys.ambient) scene.environment.ambient = *keys.ambient;
  if (!keys.environment) return;
  const float ambient = scene.environment.ambient;
  scene.environment = *keys.environment;
  scene.environment.ambient = ambient;
  const fs::path& image = scene.environment.image;
  if (!image.empty() && std::find(scene.sourceFiles.begin(), scene.sourceFiles.end(), image) ==
                            scene.sourceFiles.end())
    scene.sourceFiles.push_back(image);
}

}  // namespace caustics::bake::detail
