#include "gltf_schema.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "caustics/bake/error.h"
#include "gltf_document.h"

namespace caustics::bake::detail {
namespace {

using nlohmann::json;

// Integers above 2^53 cannot round-trip through tinygltf's double-based parsing.
constexpr int64_t kMaxSafeInteger = int64_t(1) << 53;
constexpr size_t kMaxReported = 8;

// What the importer reads (docs/gltf-import.md, "Materials"); a file may require only these.
constexpr std::array kSupportedExtensions = {
    "KHR_lights_punctual",     "KHR_materials_transmission", "KHR_materials_ior",
    "KHR_materials_volume",    "KHR_materials_specular",     "KHR_materials_emissive_strength",
    "KHR_materials_clearcoat", "KHR_materials_dispersion",   "KHR_texture_transform",
};

std::string member(const std::string& path, const char* key) {
  return path.empty() ? std::string(key) : path + "." + key;
}
std::string element(const std::string& path, size_t i) {
  return path + "[" + std::to_string(i) + "]";
}

std::string describe(const json& j) {
  std::string s = j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return std::string(jsonTypeName(j)) + " " + s;
}

class SchemaValidator {
 public:
  SchemaValidator(const json& root, const std::filesystem::path& file)
      : m_root(root), m_file(file) {}

  void run() {
    countTopLevel();
    asset();
    extensionLists();
    if (auto scene = intProp(m_root, "", "scene", false, 0)) checkIndex("scene", *scene, "scenes");
    eachObject("buffers", [&](const json& o, const std::string& p) { buffer(o, p); });
    eachObject("bufferViews", [&](const json& o, const std::string& p) { bufferView(o, p); });
    eachObject("accessors", [&](const json& o, const std::string& p) { accessor(o, p); });
    eachObject("images", [&](const json& o, const std::string& p) { image(o, p); });
    eachObject("samplers", [&](const json& o, const std::string& p) { sampler(o, p); });
    eachObject("textures", [&](const json& o, const std::string& p) { texture(o, p); });
    eachObject("materials", [&](const json& o, const std::string& p) { material(o, p); });
    eachObject("meshes", [&](const json& o, const std::string& p) { mesh(o, p); });
    eachObject("cameras", [&](const json& o, const std::string& p) { camera(o, p); });
    eachObject("skins", [&](const json& o, const std::string& p) { skin(o, p); });
    eachObject("nodes", [&](const json& o, const std::string& p) { node(o, p); });
    eachObject("scenes", [&](const json& o, const std::string& p) { scene(o, p); });
    eachObject("animations", [&](const json& o, const std::string& p) { animation(o, p); });
    lights();
    extensionsProp(m_root, "");
    if (!m_problems.empty()) {
      if (m_problems.size() == 1) throw BakeError(m_file, m_problems[0].path, m_problems[0].what);
      std::string what = std::to_string(m_problemCount) + " glTF schema problems: ";
      for (size_t i = 0; i < m_problems.size(); ++i) {
        if (i) what += "; ";
        what += m_problems[i].path + ": " + m_problems[i].what;
      }
      if (m_problemCount > m_problems.size()) what += "; ...";
      throw BakeError(m_file, "", what);
    }
  }

 private:
  struct Problem {
    std::string path;
    std::string what;
  };

  void problem(const std::string& path, const std::string& what) {
    ++m_problemCount;
    if (m_problems.size() < kMaxReported) m_problems.push_back({path, what});
  }

  // --- generic property checks: absent -> nullopt/nullptr; mistyped -> problem + nullopt -------

  const json* find(const json& obj, const char* key) {
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }

  const json* typed(const json& obj, const std::string& path, const char* key, bool required,
                    json::value_t type, const char* typeName) {
    const json* v = find(obj, key);
    if (!v) {
      if (required) problem(member(path, key), "required property is missing");
      return nullptr;
    }
    if (v->type() != type) {
      problem(member(path, key), std::string("expected ") + typeName + ", got " + describe(*v));
      return nullptr;
    }
    return v;
  }

  const json* objectProp(const json& obj, const std::string& path, const char* key,
                         bool required = false) {
    return typed(obj, path, key, required, json::value_t::object, "an object");
  }
  const json* arrayProp(const json& obj, const std::string& path, const char* key,
                        bool required = false) {
    return typed(obj, path, key, required, json::value_t::array, "an array");
  }
  void stringProp(const json& obj, const std::string& path, const char* key, bool required = false,
                  std::initializer_list<const char*> allowed = {}) {
    const json* v = typed(obj, path, key, required, json::value_t::string, "a string");
    if (!v || allowed.size() == 0) return;
    const std::string& s = v->get_ref<const std::string&>();
    std::string list;
    for (const char* a : allowed) {
      if (s == a) return;
      list += list.empty() ? "" : ", ";
      list += a;
    }
    problem(member(path, key), "'" + s + "' is not one of " + list);
  }
  void boolProp(const json& obj, const std::string& path, const char* key) {
    typed(obj, path, key, false, json::value_t::boolean, "a boolean");
  }

  // JSON integers only: tinygltf ignores 1.0 where it wants an integer, so 1.0 must not pass.
  std::optional<int64_t> intValue(const json& v, const std::string& path, int64_t min,
                                  int64_t max = kMaxSafeInteger) {
    int64_t x = 0;
    if (v.is_number_unsigned()) {
      const uint64_t u = v.get<uint64_t>();
      x = u > uint64_t(kMaxSafeInteger) ? kMaxSafeInteger + 1 : int64_t(u);
    } else if (v.is_number_integer()) {
      x = v.get<int64_t>();
    } else {
      problem(path, "expected an integer, got " + describe(v));
      return std::nullopt;
    }
    if (x < min || x > max) {
      problem(path, std::to_string(x) + " is outside [" + std::to_string(min) + ", " +
                        std::to_string(max) + "]");
      return std::nullopt;
    }
    return x;
  }
  std::optional<int64_t> intProp(const json& obj, const std::string& path, const char* key,
                                 bool required, int64_t min, int64_t max = kMaxSafeInteger) {
    const json* v = find(obj, key);
    if (!v) {
      if (required) problem(member(path, key), "required property is missing");
      return std::nullopt;
    }
    return intValue(*v, member(path, key), min, max);
  }
  void enumIntProp(const json& obj, const std::string& path, const char* key, bool required,
                   std::initializer_list<int64_t> allowed) {
    auto v = intProp(obj, path, key, required, std::numeric_limits<int32_t>::min(),
                     std::numeric_limits<int32_t>::max());
    if (!v) return;
    std::string list;
    for (int64_t a : allowed) {
      if (*v == a) return;
      list += (list.empty() ? "" : ", ") + std::to_string(a);
    }
    problem(member(path, key), std::to_string(*v) + " is not one of " + list);
  }

  bool numberValue(const json& v, const std::string& path) {
    if (!v.is_number()) {
      problem(path, "expected a number, got " + describe(v));
      return false;
    }
    if (!std::isfinite(v.get<double>())) {
      problem(path, "number is not finite");
      return false;
    }
    return true;
  }
  void numberProp(const json& obj, const std::string& path, const char* key,
                  bool required = false) {
    const json* v = find(obj, key);
    if (!v) {
      if (required) problem(member(path, key), "required property is missing");
      return;
    }
    numberValue(*v, member(path, key));
  }
  // An array of numbers; size 0 means "any non-empty size".
  void numberArrayProp(const json& obj, const std::string& path, const char* key, size_t size) {
    const json* a = arrayProp(obj, path, key);
    if (!a) return;
    const std::string p = member(path, key);
    if (size ? a->size() != size : a->empty()) {
      problem(p, "expected " + (size ? std::to_string(size) : std::string("at least 1")) +
                     " numbers, got " + std::to_string(a->size()));
      return;
    }
    for (size_t i = 0; i < a->size(); ++i)
      numberValue((*a)[i], element(p, i));
  }

  void checkIndex(const std::string& path, int64_t index, const char* target) {
    const size_t count = m_counts.count(target) ? m_counts.at(target) : 0;
    if (index < 0 || uint64_t(index) >= count) {
      problem(path, std::to_string(index) + " is out of range (" + target + " has " +
                        std::to_string(count) + (count == 1 ? " entry)" : " entries)"));
    }
  }
  void indexProp(const json& obj, const std::string& path, const char* key, bool required,
                 const char* target) {
    const json* v = find(obj, key);
    if (!v) {
      if (required) problem(member(path, key), "required property is missing");
      return;
    }
    if (auto i = intValue(*v, member(path, key), std::numeric_limits<int64_t>::min())) {
      checkIndex(member(path, key), *i, target);
    }
  }
  void indexArrayProp(const json& obj, const std::string& path, const char* key, bool required,
                      const char* target, bool nonEmpty) {
    const json* a = arrayProp(obj, path, key, required);
    if (!a) return;
    const std::string p = member(path, key);
    if (nonEmpty && a->empty()) problem(p, "must not be empty");
    std::set<int64_t> seen;
    for (size_t i = 0; i < a->size(); ++i) {
      auto v = intValue((*a)[i], element(p, i), std::numeric_limits<int64_t>::min());
      if (!v) continue;
      checkIndex(element(p, i), *v, target);
      if (!seen.insert(*v).second) problem(element(p, i), std::to_string(*v) + " is listed twice");
    }
  }

  // glTFProperty: "extensions" is an object whose values are objects; "extras" is free-form.
  void extensionsProp(const json& obj, const std::string& path) {
    const json* ext = objectProp(obj, path, "extensions");
    if (!ext) return;
    const std::string p = member(path, "extensions");
    for (auto it = ext->begin(); it != ext->end(); ++it) {
      if (!it->is_object()) {
        problem(p + "." + it.key(), "expected an object, got " + describe(*it));
      }
    }
  }
  const json* extension(const json& obj, const char* name) {
    const json* ext = find(obj, "extensions");
    if (!ext || !ext->is_object()) return nullptr;
    const json* e = find(*ext, name);
    return e && e->is_object() ? e : nullptr;
  }

  template <class F>
  void eachObject(const char* key, F&& f) {
    const json* a = find(m_root, key);
    if (!a || !a->is_array()) return;  // reported by countTopLevel
    for (size_t i = 0; i < a->size(); ++i) {
      const std::string p = element(key, i);
      if (!(*a)[i].is_object()) {
        problem(p, "expected an object, got " + describe((*a)[i]));
        continue;
      }
      f((*a)[i], p);
      extensionsProp((*a)[i], p);
    }
  }

  // --- glTF objects ---------------------------------------------------------------------------

  void countTopLevel() {
    for (const char* key :
         {"accessors", "animations", "buffers", "bufferViews", "cameras", "images", "materials",
          "meshes", "nodes", "samplers", "scenes", "skins", "textures"}) {
      const json* a = arrayProp(m_root, "", key);
      m_counts[key] = a ? a->size() : 0;
    }
    m_counts["lights"] = 0;
    if (const json* e = extension(m_root, "KHR_lights_punctual")) {
      const json* lights = find(*e, "lights");
      if (lights && lights->is_array()) m_counts["lights"] = lights->size();
    }
  }

  void asset() {
    const json* a = objectProp(m_root, "", "asset", true);
    if (!a) return;
    stringProp(*a, "asset", "version", true);
    stringProp(*a, "asset", "minVersion");
    stringProp(*a, "asset", "generator");
    stringProp(*a, "asset", "copyright");
    extensionsProp(*a, "asset");
    if (const json* v = find(*a, "version"); v && v->is_string()) {
      const std::string& s = v->get_ref<const std::string&>();
      if (s.rfind("2.", 0) != 0) problem("asset.version", "'" + s + "' is not glTF 2.x");
    }
  }

  void extensionLists() {
    for (const char* key : {"extensionsUsed", "extensionsRequired"}) {
      const json* a = arrayProp(m_root, "", key);
      if (!a) continue;
      for (size_t i = 0; i < a->size(); ++i) {
        const json& e = (*a)[i];
        if (!e.is_string()) {
          problem(element(key, i), "expected a string, got " + describe(e));
        } else if (std::string(key) == "extensionsRequired" &&
                   !isSupportedExtension(e.get<std::string>())) {
          problem(element(key, i), "required extension '" + e.get<std::string>() +
                                       "' is not supported by the importer");
        }
      }
    }
  }

  void buffer(const json& o, const std::string& p) {
    stringProp(o, p, "name");
    stringProp(o, p, "uri");
    intProp(o, p, "byteLength", true, 1);
  }

  void bufferView(const json& o, const std::string& p) {
    stringProp(o, p, "name");
    indexProp(o, p, "buffer", true, "buffers");
    intProp(o, p, "byteOffset", false, 0);
    intProp(o, p, "byteLength", true, 1);
    if (auto stride = intProp(o, p, "byteStride", false, 4, 252); stride && *stride % 4 != 0) {
      problem(member(p, "byteStride"), std::to_string(*stride) + " is not a multiple of 4");
    }
    enumIntProp(o, p, "target", false, {34962, 34963});
  }

  void accessor(const json& o, const std::string& p) {
    stringProp(o, p, "name");
    indexProp(o, p, "bufferView", false, "bufferViews");
    intProp(o, p, "byteOffset", false, 0);
    enumIntProp(o, p, "componentType", true, {5120, 5121, 5122, 5123, 5125, 5126});
    boolProp(o, p, "normalized");
    intProp(o, p, "count", true, 1);
    stringProp(o, p, "type", true, {"SCALAR", "VEC2", "VEC3", "VEC4", "MAT2", "MAT3", "MAT4"});
    numberArrayProp(o, p, "max", 0);
    numberArrayProp(o, p, "min", 0);
    if (const json* s = objectProp(o, p, "sparse")) {
      const std::string sp = member(p, "sparse");
      intProp(*s, sp, "count", true, 1, std::numeric_limits<int32_t>::max());
      if (const json* idx = objectProp(*s, sp, "indices", true)) {
        const std::string ip = member(sp, "indices");
        indexProp(*idx, ip, "bufferView", true, "bufferViews");
        intProp(*idx, ip, "byteOffset", false, 0, std::numeric_limits<int32_t>::max());
        enumIntProp(*idx, ip, "componentType", true, {5121, 5123, 5125});
      }
      if (const json* val = objectProp(*s, sp, "values", true)) {
        const std::string vp = member(sp, "values");
        indexProp(*val, vp, "bufferView", true, "bufferViews");
        intProp(*val, vp, "byteOffset", false, 0, std::numeric_limits<int32_t>::max());
      }
    }
  }

  void image(const json& o, const std::string& p) {
    stringProp(o, p, "name");
    stringProp(o, p, "uri");
    stringProp(o, p, "mimeType");
    indexProp(o, p, "bufferView", false, "bufferViews");
    const bool hasUri = find(o, "uri") != nullptr;
    const bool hasView = find(o, "bufferView") != nullptr;
    if (hasUri == hasView) problem(p, "exactly one of 'uri' and 'bufferView' must be defined");
  }

  void sampler(const json& o, const std::string& p) {
    stringProp(o, p, "name");
    enumIntProp(o, p, "magFilter", false, {9728, 9729});
    enumIntProp(o, p, "minFilter", false, {9728, 9729, 9984, 9985, 9986, 9987});
    enumIntProp(o, p, "wrapS", false, {33071, 33648, 10497});
    enumIntProp(o, p, "wrapT", false, {33071, 33648, 10497});
  }

  void texture(const json& o, const std::string& p) {
    stringProp(o, p, "name");
    indexProp(o, p, "sampler", false, "samplers");
    indexProp(o, p, "source", false, "images");
    // KHR_texture_basisu / EXT_texture_webp / MSFT_texture_dds name an alternative image source.
    if (const json* ext = find(o, "extensions"); ext && ext->is_object()) {
      for (auto it = ext->begin(); it != ext->end(); ++it) {
        if (it->is_object() && it->contains("source")) {
          indexProp(*it, member(member(p, "extensions"), it.key().c_str()), "source", false,
                    "images");
        }
      }
    }
  }

  void textureInfo(const json& obj, const std::string& path, const char* key) {
    const json* t = objectProp(obj, path, key);
    if (!t) return;
    const std::string p = member(path, key);
    indexProp(*t, p, "index", true, "textures");
    intProp(*t, p, "texCoord", false, 0);
    numberProp(*t, p, "scale");     // normalTextureInfo
    numberProp(*t, p, "strength");  // occlusionTextureInfo
    extensionsProp(*t, p);
    if (const json* x = extension(*t, "KHR_texture_transform")) {
      const std::string xp = member(member(p, "extensions"), "KHR_texture_transform");
      numberArrayProp(*x, xp, "offset", 2);
      numberProp(*x, xp, "rotation");
      numberArrayProp(*x, xp, "scale", 2);
      intProp(*x, xp, "texCoord", false, 0);
    }
  }

  void material(const json& o, const std::string& p) {
    stringProp(o, p, "name");
    if (const json* pbr = objectProp(o, p, "pbrMetallicRoughness")) {
      const std::string pp = member(p, "pbrMetallicRoughness");
      numberArrayProp(*pbr, pp, "baseColorFactor", 4);
      textureInfo(*pbr, pp, "baseColorTexture");
      numberProp(*pbr, pp, "metallicFactor");
      numberProp(*pbr, pp, "roughnessFactor");
      textureInfo(*pbr, pp, "metallicRoughnessTexture");
      extensionsProp(*pbr, pp);
    }
    textureInfo(o, p, "normalTexture");
    textureInfo(o, p, "occlusionTexture");
    textureInfo(o, p, "emissiveTexture");
    numberArrayProp(o, p, "emissiveFactor", 3);
    stringProp(o, p, "alphaMode", false, {"OPAQUE", "MASK", "BLEND"});
    numberProp(o, p, "alphaCutoff");
    boolProp(o, p, "doubleSided");
    const std::string ep = member(p, "extensions");
    if (const json* e = extension(o, "KHR_materials_transmission")) {
      const std::string xp = member(ep, "KHR_materials_transmission");
      numberProp(*e, xp, "transmissionFactor");
      textureInfo(*e, xp, "transmissionTexture");
    }
    if (const json* e = extension(o, "KHR_materials_ior")) {
      numberProp(*e, member(ep, "KHR_materials_ior"), "ior");
    }
    if (const json* e = extension(o, "KHR_materials_volume")) {
      const std::string xp = member(ep, "KHR_materials_volume");
      numberProp(*e, xp, "thicknessFactor");
      textureInfo(*e, xp, "thicknessTexture");
      numberProp(*e, xp, "attenuationDistance");
      numberArrayProp(*e, xp, "attenuationColor", 3);
    }
    if (const json* e = extension(o, "KHR_materials_specular")) {
      const std::string xp = member(ep, "KHR_materials_specular");
      numberProp(*e, xp, "specularFactor");
      textureInfo(*e, xp, "specularTexture");
      numberArrayProp(*e, xp, "specularColorFactor", 3);
      textureInfo(*e, xp, "specularColorTexture");
    }
    if (const json* e = extension(o, "KHR_materials_emissive_strength")) {
      numberProp(*e, member(ep, "KHR_materials_emissive_strength"), "emissiveStrength");
    }
    if (const json* e = extension(o, "KHR_materials_clearcoat")) {
      const std::string xp = member(ep, "KHR_materials_clearcoat");
      numberProp(*e, xp, "clearcoatFactor");
      textureInfo(*e, xp, "clearcoatTexture");
      numberProp(*e, xp, "clearcoatRoughnessFactor");
      textureInfo(*e, xp, "clearcoatRoughnessTexture");
      textureInfo(*e, xp, "clearcoatNormalTexture");
    }
    if (const json* e = extension(o, "KHR_materials_dispersion")) {
      numberProp(*e, member(ep, "KHR_materials_dispersion"), "dispersion");
    }
  }

  void attributeMap(const json& obj, const std::string& path, const char* key, bool required) {
    if (const json* a = objectProp(obj, path, key, required))
      attributeValues(*a, member(path, key));
  }
  void attributeValues(const json& a, const std::string& p) {
    for (auto it = a.begin(); it != a.end(); ++it) {
      const std::string ap = p + "." + it.key();
      if (auto i = intValue(*it, ap, std::numeric_limits<int64_t>::min())) {
        checkIndex(ap, *i, "accessors");
      }
    }
  }

  void mesh(const json& o, const std::string& p) {
    stringProp(o, p, "name");
    numberArrayProp(o, p, "weights", 0);
    const json* prims = arrayProp(o, p, "primitives", true);
    if (!prims) return;
    const std::string pp = member(p, "primitives");
    if (prims->empty()) problem(pp, "must not be empty");
    for (size_t i = 0; i < prims->size(); ++i) {
      const json& prim = (*prims)[i];
      const std::string ip = element(pp, i);
      if (!prim.is_object()) {
        problem(ip, "expected an object, got " + describe(prim));
        continue;
      }
      attributeMap(prim, ip, "attributes", true);
      indexProp(prim, ip, "indices", false, "accessors");
      indexProp(prim, ip, "material", false, "materials");
      intProp(prim, ip, "mode", false, 0, 6);
      if (const json* targets = arrayProp(prim, ip, "targets")) {
        for (size_t t = 0; t < targets->size(); ++t) {
          const std::string tp = element(member(ip, "targets"), t);
          if ((*targets)[t].is_object()) {
            attributeValues((*targets)[t], tp);
          } else {
            problem(tp, "expected an object, got " + describe((*targets)[t]));
          }
        }
      }
      extensionsProp(prim, ip);
    }
  }

  void camera(const json& o, const std::string& p) {
    stringProp(o, p, "name");
    stringProp(o, p, "type", true, {"perspective", "orthographic"});
    const json* type = find(o, "type");
    const bool persp = type && type->is_string() && *type == "perspective";
    const bool ortho = type && type->is_string() && *type == "orthographic";
    if (const json* c = objectProp(o, p, "perspective", persp)) {
      const std::string cp = member(p, "perspective");
      numberProp(*c, cp, "yfov", true);
      numberProp(*c, cp, "znear", true);
      numberProp(*c, cp, "zfar");
      numberProp(*c, cp, "aspectRatio");
    }
    if (const json* c = objectProp(o, p, "orthographic", ortho)) {
      const std::string cp = member(p, "orthographic");
      for (const char* k : {"xmag", "ymag", "znear", "zfar"})
        numberProp(*c, cp, k, true);
    }
  }

  void skin(const json& o, const std::string& p) {
    stringProp(o, p, "name");
    indexProp(o, p, "inverseBindMatrices", false, "accessors");
    indexProp(o, p, "skeleton", false, "nodes");
    indexArrayProp(o, p, "joints", true, "nodes", true);
  }

  void node(const json& o, const std::string& p) {
    stringProp(o, p, "name");
    indexProp(o, p, "camera", false, "cameras");
    indexProp(o, p, "mesh", false, "meshes");
    indexProp(o, p, "skin", false, "skins");
    indexArrayProp(o, p, "children", false, "nodes", false);
    numberArrayProp(o, p, "matrix", 16);
    numberArrayProp(o, p, "rotation", 4);
    numberArrayProp(o, p, "scale", 3);
    numberArrayProp(o, p, "translation", 3);
    numberArrayProp(o, p, "weights", 0);
    if (find(o, "matrix") && (find(o, "translation") || find(o, "rotation") || find(o, "scale"))) {
      problem(p, "defines both 'matrix' and translation/rotation/scale");
    }
    if (const json* e = extension(o, "KHR_lights_punctual")) {
      indexProp(*e, member(member(p, "extensions"), "KHR_lights_punctual"), "light", true,
                "lights");
    }
  }

  void scene(const json& o, const std::string& p) {
    stringProp(o, p, "name");
    indexArrayProp(o, p, "nodes", false, "nodes", false);
  }

  void animation(const json& o, const std::string& p) {
    // Not imported (the bake is static), but tinygltf parses them: only types are checked.
    stringProp(o, p, "name");
    arrayProp(o, p, "channels", true);
    arrayProp(o, p, "samplers", true);
  }

  void lights() {
    const json* e = extension(m_root, "KHR_lights_punctual");
    if (!e) return;
    const std::string root = "extensions.KHR_lights_punctual";
    const json* lights = arrayProp(*e, root, "lights", true);
    if (!lights) return;
    for (size_t i = 0; i < lights->size(); ++i) {
      const json& l = (*lights)[i];
      const std::string p = element(member(root, "lights"), i);
      if (!l.is_object()) {
        problem(p, "expected an object, got " + describe(l));
        continue;
      }
      stringProp(l, p, "name");
      stringProp(l, p, "type", true, {"directional", "point", "spot"});
      numberArrayProp(l, p, "color", 3);
      numberProp(l, p, "intensity");
      numberProp(l, p, "range");
      const json* type = find(l, "type");
      const bool spot = type && type->is_string() && *type == "spot";
      if (const json* s = objectProp(l, p, "spot", spot)) {
        numberProp(*s, member(p, "spot"), "innerConeAngle");
        numberProp(*s, member(p, "spot"), "outerConeAngle");
      }
      extensionsProp(l, p);
    }
  }

  const json& m_root;
  const std::filesystem::path& m_file;
  std::map<std::string, size_t> m_counts;
  std::vector<Problem> m_problems;
  size_t m_problemCount = 0;
};

}  // namespace

bool isSupportedExtension(const std::string& name) {
  for (const char* e : kSupportedExtensions) {
    if (name == e) return true;
  }
  return false;
}

void validateGltfSchema(const nlohmann::json& root, const std::filesystem::path& file) {
  SchemaValidator(root, file).run();
}

}  // namespace caustics::bake::detail
