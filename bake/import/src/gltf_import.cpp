// importGltf: glTF 2.0 -> Scene. Order of checks: container and JSON syntax, schema (types and
// indices, gltf_schema.cpp), external files, tinygltf's load, then every accessor the scene uses
// (gltf_accessor.cpp) and the node hierarchy. docs/gltf-import.md lists what is repaired (with a
// warning) and what is rejected.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <stb_image.h>
#include <tiny_gltf.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "caustics/bake/error.h"
#include "caustics/bake/import.h"
#include "gltf_accessor.h"
#include "gltf_document.h"
#include "gltf_schema.h"
#include "gltf_texture_range.h"
#include "strict_json.h"

namespace caustics::bake {
namespace {

using detail::AccessorContext;
namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
// |q| this far from 1 is a real authoring error worth a warning; closer is float round-off.
constexpr double kUnitTolerance = 1e-3;
// Normals shorter than this carry no direction.
constexpr float kMinNormalLength = 1e-6f;

std::string label(const char* kind, size_t index, const std::string& name) {
  std::string s = std::string(kind) + " " + std::to_string(index);
  if (!name.empty()) s += " '" + name + "'";
  return s;
}

std::string fmt(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.9g", v);
  return s;
}

const char* modeName(int mode) {
  switch (mode) {
    case TINYGLTF_MODE_POINTS:
      return "POINTS";
    case TINYGLTF_MODE_LINE:
      return "LINES";
    case TINYGLTF_MODE_LINE_LOOP:
      return "LINE_LOOP";
    case TINYGLTF_MODE_LINE_STRIP:
      return "LINE_STRIP";
    case TINYGLTF_MODE_TRIANGLES:
      return "TRIANGLES";
    case TINYGLTF_MODE_TRIANGLE_STRIP:
      return "TRIANGLE_STRIP";
    case TINYGLTF_MODE_TRIANGLE_FAN:
      return "TRIANGLE_FAN";
    default:
      return "unknown";
  }
}

// --- tinygltf callbacks ---------------------------------------------------------------------

struct FsState {
  std::string baseDir;  // absolute folder of the glTF, as handed to tinygltf
};

// tinygltf joins base dir and the raw (still %-encoded) URI, then expands. We decode the URI part
// here and refuse every other candidate: tinygltf 2.7 also searches the current directory, which
// would let a missing file be silently replaced by an unrelated one.
std::string expandFilePath(const std::string& joined, void* user) {
  const auto* state = static_cast<const FsState*>(user);
  std::string prefix = state->baseDir;
  if (prefix.empty() || prefix.back() != '/') prefix += '/';
  if (joined.compare(0, prefix.size(), prefix) != 0) return {};
  std::string decoded;
  if (!detail::percentDecode(std::string_view(joined).substr(prefix.size()), decoded)) return {};
  return (fs::path(state->baseDir) / decoded).lexically_normal().string();
}

bool fileExists(const std::string& path, void* user) {
  if (path.empty()) return false;
  return tinygltf::FileExists(path, user);
}

struct ImageState {
  std::vector<detail::ImageUse> uses;  // per image: why it must be decoded, if at all
  // Per image: its texel ranges (decoded images only) and why it cannot be decoded (empty: it can).
  std::vector<std::optional<detail::ChannelRange>> ranges;
  std::vector<std::string> failures;
  // Per image whose alpha a Mask/Blend base colour needs: the alpha channel (null: none, or the
  // image has no alpha channel, i.e. alpha 1).
  std::vector<std::shared_ptr<const TexelChannel>> alphas;
};

// tinygltf hands every image's bytes here exactly once (external file, data URI or bufferView),
// so each image is decoded at most once however many materials share it. Images that
// classification reads (docs/gltf-import.md, "Texture ranges") are decoded and reduced to their
// channel ranges; of Mask/Blend base-colour images the alpha channel is kept, for alpha-tested
// shadow rays (docs/bake-visibility.md, "Alpha"); the others are only checked for decodability
// (stb_image reads the header) and left to the runtime.
bool checkImage(tinygltf::Image* image, const int imageIndex, std::string* /*err*/,
                std::string* /*warn*/, int /*reqWidth*/, int /*reqHeight*/,
                const unsigned char* bytes, int size, void* user) {
  auto* state = static_cast<ImageState*>(user);
  const size_t i = size_t(imageIndex);
  if (i >= state->failures.size()) return true;  // cannot happen: the schema counted the images
  int w = 0, h = 0, comp = 0;
  if (size <= 0 || !stbi_info_from_memory(bytes, size, &w, &h, &comp)) {
    const char* reason = size <= 0 ? "empty" : stbi_failure_reason();
    state->failures[i] = reason ? reason : "unknown format";
    return true;
  }
  image->width = w;
  image->height = h;
  image->component = comp;
  const detail::ImageUse use = state->uses[i];
  if (use.range || use.alpha) {
    std::string error;
    TexelChannel alpha;
    state->ranges[i] =
        detail::imageChannelRange(bytes, size_t(size), error, use.alpha ? &alpha : nullptr);
    if (!state->ranges[i]) state->failures[i] = error;
    if (state->ranges[i] && !alpha.texels.empty()) {
      state->alphas[i] = std::make_shared<const TexelChannel>(std::move(alpha));
    }
  }
  return true;
}

// --- the importer ---------------------------------------------------------------------------

class Importer {
 public:
  explicit Importer(const fs::path& path) : m_file(path) {}

  Scene run() {
    detail::GltfDocument doc = detail::readGltfDocument(m_file);
    detail::validateGltfSchema(doc.json, m_file);
    m_scene.gltfPath = m_file;
    m_scene.sourceFiles.push_back(m_file);
    collectExternalFiles(doc);
    readCausticsExtras(doc);
    checkImageViews(doc);
    load(doc);
    warnUnsupportedExtensions();
    importMaterials();
    importMeshes();
    importHierarchy();
    return std::move(m_scene);
  }

 private:
  void warn(std::string s) { m_scene.warnings.push_back(std::move(s)); }
  [[noreturn]] void fail(const std::string& object, const std::string& what) const {
    throw BakeError(m_file, object, what);
  }

  // Every buffer and image stored in its own file must exist: the baker hashes them for the
  // package's source identity, and the runtime loads the images.
  void collectExternalFiles(const detail::GltfDocument& doc) {
    std::set<fs::path> seen;
    struct Kind {
      const char* array;
      const char* object;
      bool isBuffer;
    };
    for (const Kind kind : {Kind{"buffers", "buffer", true}, Kind{"images", "image", false}}) {
      auto list = doc.json.find(kind.array);
      if (list == doc.json.end()) continue;
      for (size_t i = 0; i < list->size(); ++i) {
        const auto& item = (*list)[i];
        auto nameIt = item.find("name");
        const std::string object = label(
            kind.object, i, nameIt == item.end() ? std::string() : nameIt->get<std::string>());
        auto uri = item.find("uri");
        if (uri == item.end()) {
          if (kind.isBuffer && !(doc.binary && i == 0)) {
            fail(object, "has no uri (only buffer 0 of a .glb may use the binary chunk)");
          }
          continue;
        }
        const std::string& u = uri->get_ref<const std::string&>();
        if (detail::isDataUri(u)) continue;
        const fs::path file = detail::resolveFileUri(m_file, u, object);
        std::error_code ec;
        if (!fs::is_regular_file(file, ec)) {
          fail(
              object + " ('" + u + "')",
              (fs::exists(file, ec) ? "not a regular file: " : "file not found: ") + file.string());
        }
        if (seen.insert(file).second) m_scene.sourceFiles.push_back(file);
      }
    }
  }

  // Our own keys in the glTF (docs/gltf-import.md, "extras"), read as strictly as a rig: the
  // default scene's extras.caustics {"environment", "ambient"} (the image relative to the glTF),
  // and each KHR_lights_punctual light's extras.angularDiameter. Other extras are free-form.
  void readCausticsExtras(const detail::GltfDocument& doc) {
    const detail::StrictJson r(m_file);
    const auto scenes = doc.json.find("scenes");
    if (scenes != doc.json.end() && !scenes->empty()) {
      const size_t s = doc.json.contains("scene") ? doc.json["scene"].get<size_t>() : 0;
      const auto& extras = (*scenes)[s].find("extras");
      if (extras != (*scenes)[s].end() && extras->is_object()) {
        const std::string path = "scenes[" + std::to_string(s) + "].extras";
        if (const nlohmann::json* caustics = r.object(*extras, path, "caustics")) {
          const std::string p = detail::member(path, "caustics");
          r.allowKeys(*caustics, p, {"environment", "ambient"});
          detail::applyEnvironmentKeys(detail::readEnvironmentKeys(r, *caustics, p), m_scene);
        }
      }
    }
    const auto ext = doc.json.find("extensions");
    if (ext == doc.json.end() || !ext->contains("KHR_lights_punctual")) return;
    const auto& punctual = (*ext)["KHR_lights_punctual"];
    const auto lights = punctual.find("lights");
    if (lights == punctual.end() || !lights->is_array()) return;
    m_lightAngularDiameters.resize(lights->size());
    for (size_t i = 0; i < lights->size(); ++i) {
      const auto extras = (*lights)[i].find("extras");
      if (extras == (*lights)[i].end() || !extras->is_object()) continue;
      const std::string path =
          "extensions.KHR_lights_punctual.lights[" + std::to_string(i) + "].extras";
      m_lightAngularDiameters[i] = detail::angularDiameter(r, *extras, path);
    }
  }

  // tinygltf hands the image loader a pointer into the buffer without checking that the image's
  // bufferView lies inside it (it does enforce each buffer's byteLength against the GLB chunk,
  // data URI or file), so an overlong view would be read past the end: check before the load.
  void checkImageViews(const detail::GltfDocument& doc) {
    const auto images = doc.json.find("images");
    if (images == doc.json.end()) return;
    for (size_t i = 0; i < images->size(); ++i) {
      const auto& image = (*images)[i];
      auto view = image.find("bufferView");
      if (view == image.end()) continue;
      const size_t v = view->get<size_t>();
      const auto& bv = doc.json["bufferViews"][v];
      const uint64_t offset = bv.value("byteOffset", uint64_t(0));
      const uint64_t length = bv["byteLength"].get<uint64_t>();
      const size_t b = bv["buffer"].get<size_t>();
      const uint64_t bufferLength = doc.json["buffers"][b]["byteLength"].get<uint64_t>();
      if (offset > bufferLength || length > bufferLength - offset) {
        fail(label("image", i, image.value("name", std::string())),
             "bufferView " + std::to_string(v) + " (bytes " + std::to_string(offset) + " to " +
                 std::to_string(offset + length) + ") lies outside buffer " + std::to_string(b) +
                 " (" + std::to_string(bufferLength) + " bytes)");
      }
    }
  }

  void load(const detail::GltfDocument& doc) {
    tinygltf::TinyGLTF loader;
    FsState fsState;
    std::error_code ec;
    fsState.baseDir = fs::absolute(m_file, ec).parent_path().lexically_normal().string();
    if (ec) fail("", "cannot make the path absolute: " + ec.message());
    loader.SetFsCallbacks({&fileExists, &expandFilePath, &tinygltf::ReadWholeFile,
                           &tinygltf::WriteWholeFile, &fsState});
    ImageState imageState;
    imageState.uses = detail::imageUses(doc.json);
    imageState.ranges.resize(imageState.uses.size());
    imageState.failures.resize(imageState.uses.size());
    imageState.alphas.resize(imageState.uses.size());
    loader.SetImageLoader(&checkImage, &imageState);

    std::string err, warnText;
    const auto length = static_cast<unsigned int>(doc.bytes.size());
    const bool ok =
        doc.binary ? loader.LoadBinaryFromMemory(&m_model, &err, &warnText, doc.bytes.data(),
                                                 length, fsState.baseDir)
                   : loader.LoadASCIIFromString(&m_model, &err, &warnText,
                                                reinterpret_cast<const char*>(doc.bytes.data()),
                                                length, fsState.baseDir);
    auto trim = [](std::string s) {
      while (!s.empty() && (s.back() == '\n' || s.back() == ' '))
        s.pop_back();
      return s;
    };
    // tinygltf reports some problems in `err` while still returning true: both are failures.
    if (!ok || !err.empty()) fail("", "tinygltf: " + trim(err.empty() ? "load failed" : err));
    size_t start = 0;
    warnText = trim(warnText);
    while (start < warnText.size()) {
      size_t end = warnText.find('\n', start);
      if (end == std::string::npos) end = warnText.size();
      if (end > start) warn("tinygltf: " + warnText.substr(start, end - start));
      start = end + 1;
    }
    for (size_t i = 0; i < imageState.failures.size() && i < m_model.images.size(); ++i) {
      if (imageState.failures[i].empty()) continue;
      warn(imageLabel(int(i)) + ": cannot be decoded (stb_image: " + imageState.failures[i] +
           "); the runtime treats it as missing");
    }
    m_imageRanges = std::move(imageState.ranges);
    m_imageFailures = std::move(imageState.failures);
    m_imageAlphas = std::move(imageState.alphas);
  }

  std::string imageLabel(int index) const {
    const tinygltf::Image& img = m_model.images[size_t(index)];
    return label("image", size_t(index), img.name) +
           (img.uri.empty() || detail::isDataUri(img.uri) ? "" : " ('" + img.uri + "')");
  }

  // One warning per file naming every extension the importer ignores: those in extensionsUsed,
  // and those a material carries without the file listing them (extensionsRequired ones are
  // refused by the schema pass).
  void warnUnsupportedExtensions() {
    std::vector<std::string> ignored;
    auto note = [&](const std::string& e) {
      if (!detail::isSupportedExtension(e) &&
          std::find(ignored.begin(), ignored.end(), e) == ignored.end()) {
        ignored.push_back(e);
      }
    };
    for (const std::string& e : m_model.extensionsUsed)
      note(e);
    for (const tinygltf::Material& m : m_model.materials)
      for (const auto& [name, value] : m.extensions)
        note(name);
    if (ignored.empty()) return;
    std::string list;
    for (const std::string& e : ignored)
      list += (list.empty() ? "" : ", ") + e;
    warn((ignored.size() == 1 ? "extension " : "extensions ") + list +
         (ignored.size() == 1 ? " is" : " are") + " used by the file but not supported; ignored");
  }

  // --- materials ----------------------------------------------------------------------------

  float factor(double value, double lo, double hi, const std::string& material, const char* field) {
    if (value < lo || value > hi) {
      const double clamped = std::clamp(value, lo, hi);
      warn(material + ": " + field + " " + fmt(value) + " is outside [" + fmt(lo) + ", " + fmt(hi) +
           "]; clamped to " + fmt(clamped));
      value = clamped;
    }
    return float(value);
  }

  // One texture reference (a glTF textureInfo): its texture, texCoord and KHR_texture_transform.
  struct TextureRef {
    int texture = -1;
    int texCoord = 0;
    const tinygltf::Value* transform = nullptr;  // the KHR_texture_transform object, if any
  };

  static const tinygltf::Value* transformOf(const tinygltf::ExtensionMap& extensions) {
    return extension(extensions, "KHR_texture_transform");
  }
  // tinygltf's TextureInfo and NormalTextureInfo.
  template <class Info>
  requires requires(const Info& i) { i.extensions; }
  static TextureRef ref(const Info& info) {
    return {info.index, info.texCoord, transformOf(info.extensions)};
  }
  // A textureInfo inside an extension (tinygltf leaves those as JSON values).
  static TextureRef ref(const tinygltf::Value& info) {
    if (!info.IsObject() || !info.Has("index")) return {};
    TextureRef r;
    r.texture = info.Get("index").GetNumberAsInt();
    if (info.Has("texCoord")) r.texCoord = info.Get("texCoord").GetNumberAsInt();
    const tinygltf::Value& ext = info.Get("extensions");
    if (ext.IsObject() && ext.Has("KHR_texture_transform") &&
        ext.Get("KHR_texture_transform").IsObject()) {
      r.transform = &ext.Get("KHR_texture_transform");
    }
    return r;
  }

  // The texture's source image (-1: none) and, into `transform`, its KHR_texture_transform
  // (docs/gltf-import.md, "Texture transforms"). Only TEXCOORD_0 is imported: a texture sampled
  // from another set (its texCoord, or the transform's texCoord override, which wins) is sampled
  // with TEXCOORD_0 instead, with a warning.
  int32_t textureImage(const TextureRef& r, const std::string& material, const char* slot,
                       formats::TextureTransform* transform = nullptr) {
    if (r.texture < 0) return -1;
    int texCoord = r.texCoord;
    if (r.transform) {
      const tinygltf::Value& t = *r.transform;
      if (transform) {
        auto pair = [&](const char* key, std::array<float, 2>& out) {
          const tinygltf::Value& a = t.Get(key);
          for (int k = 0; k < 2 && a.IsArray() && size_t(k) < a.ArrayLen(); ++k) {
            out[size_t(k)] = float(a.Get(k).GetNumberAsDouble());
          }
        };
        pair("offset", transform->offset);
        pair("scale", transform->scale);
        if (auto v = number(t, "rotation")) transform->rotation = float(*v);
      }
      if (t.Has("texCoord") && t.Get("texCoord").GetNumberAsInt() != texCoord) {
        const int set = t.Get("texCoord").GetNumberAsInt();
        if (set != 0) {
          warn(material + ": " + slot + "'s KHR_texture_transform texCoord " + std::to_string(set) +
               " overrides texCoord " + std::to_string(texCoord) +
               "; only TEXCOORD_0 is imported, so it is sampled with TEXCOORD_0");
          return textureSource(r.texture, material, slot);
        }
        texCoord = set;  // an override back to set 0 (ToyCar writes texCoord 0 explicitly)
      }
    }
    if (texCoord != 0) {
      warn(material + ": " + slot + " uses TEXCOORD_" + std::to_string(texCoord) +
           "; only TEXCOORD_0 is imported, so it is sampled with TEXCOORD_0");
    }
    return textureSource(r.texture, material, slot);
  }

  // texture index -> its source image index (the runtime loads images, not textures).
  int32_t textureSource(int texture, const std::string& material, const char* slot) {
    const tinygltf::Texture& t = m_model.textures[size_t(texture)];
    if (t.source >= 0) return t.source;
    for (const char* ext : detail::kAlternativeImageSources) {
      auto it = t.extensions.find(ext);
      if (it != t.extensions.end() && it->second.Has("source")) {
        return it->second.Get("source").GetNumberAsInt();
      }
    }
    warn(material + ": " + slot + " texture " + std::to_string(texture) +
         " has no image source; ignored");
    return -1;
  }

  // The texel ranges of the image a classification-relevant texture samples; nullptr (with a
  // warning naming the material and the image) when it could not be decoded, so the factor holds.
  const detail::ChannelRange* imageRange(int image, const std::string& material, const char* slot,
                                         const char* fallback) {
    const size_t i = size_t(image);
    if (i < m_imageRanges.size() && m_imageRanges[i]) return &*m_imageRanges[i];
    const std::string reason = i < m_imageFailures.size() && !m_imageFailures[i].empty()
                                   ? m_imageFailures[i]
                                   : std::string("not decoded");
    warn(material + ": " + slot + " " + imageLabel(image) + " cannot be decoded (" + reason +
         "); " + fallback);
    return nullptr;
  }

  static const tinygltf::Value* extension(const tinygltf::ExtensionMap& map, const char* name) {
    auto it = map.find(name);
    return it == map.end() || !it->second.IsObject() ? nullptr : &it->second;
  }
  static std::optional<double> number(const tinygltf::Value& obj, const char* key) {
    if (!obj.Has(key) || !obj.Get(key).IsNumber()) return std::nullopt;
    return obj.Get(key).GetNumberAsDouble();
  }

  void importMaterials() {
    for (size_t i = 0; i < m_model.materials.size(); ++i) {
      const tinygltf::Material& gm = m_model.materials[i];
      const std::string name = label("material", i, gm.name);
      Material m;
      m.name = gm.name.empty() ? "material " + std::to_string(i) : gm.name;
      formats::MaterialParams& p = m.params;
      const tinygltf::PbrMetallicRoughness& pbr = gm.pbrMetallicRoughness;
      static constexpr const char* kBase[] = {"baseColorFactor[0]", "baseColorFactor[1]",
                                              "baseColorFactor[2]", "baseColorFactor[3]"};
      for (size_t c = 0; c < 4 && c < pbr.baseColorFactor.size(); ++c) {
        p.baseColor[c] = factor(pbr.baseColorFactor[c], 0, 1, name, kBase[c]);
      }
      p.metallic = factor(pbr.metallicFactor, 0, 1, name, "metallicFactor");
      p.roughness = factor(pbr.roughnessFactor, 0, 1, name, "roughnessFactor");
      static constexpr const char* kEmissive[] = {"emissiveFactor[0]", "emissiveFactor[1]",
                                                  "emissiveFactor[2]"};
      for (size_t c = 0; c < 3 && c < gm.emissiveFactor.size(); ++c) {
        p.emissive[c] = factor(gm.emissiveFactor[c], 0, 1, name, kEmissive[c]);
      }
      p.doubleSided = gm.doubleSided;
      auto& transforms = p.textureTransforms;
      p.baseColorImage = textureImage(ref(pbr.baseColorTexture), name, "baseColorTexture",
                                      &transforms[formats::kSlotBaseColor]);
      p.metallicRoughnessImage =
          textureImage(ref(pbr.metallicRoughnessTexture), name, "metallicRoughnessTexture",
                       &transforms[formats::kSlotMetallicRoughness]);
      p.normalImage = textureImage(ref(gm.normalTexture), name, "normalTexture",
                                   &transforms[formats::kSlotNormal]);
      p.emissiveImage = textureImage(ref(gm.emissiveTexture), name, "emissiveTexture",
                                     &transforms[formats::kSlotEmissive]);
      importAlpha(gm, name, m);
      // glTF 2.0 spec, "Metallic-Roughness Material": the texture's G channel scales roughness,
      // its B channel metalness. Sampling (filtering, mipmaps, KHR_texture_transform) only
      // interpolates texels, so the texel range bounds every sampled value.
      if (p.metallicRoughnessImage >= 0) {
        if (const auto* r = imageRange(p.metallicRoughnessImage, name, "metallicRoughnessTexture",
                                       "roughness and metallic are taken as their factors")) {
          m.roughnessRange = p.roughness * glm::vec2(r->lo[1], r->hi[1]);
          m.metallicRange = p.metallic * glm::vec2(r->lo[2], r->hi[2]);
        }
      }
      const double kInf = std::numeric_limits<double>::max();

      if (const auto* e = extension(gm.extensions, "KHR_materials_transmission")) {
        if (auto v = number(*e, "transmissionFactor")) {
          p.transmission = factor(*v, 0, 1, name, "transmissionFactor");
        }
        p.transmissionImage =
            textureImage(ref(e->Get("transmissionTexture")), name, "transmissionTexture",
                         &transforms[formats::kSlotTransmission]);
        // KHR_materials_transmission: the texture's R channel scales transmissionFactor.
        if (p.transmissionImage >= 0) {
          if (const auto* r = imageRange(p.transmissionImage, name, "transmissionTexture",
                                         "transmission is taken as its factor")) {
            m.transmissionRange = p.transmission * glm::vec2(r->lo[0], r->hi[0]);
          }
        }
      }
      if (const auto* e = extension(gm.extensions, "KHR_materials_ior")) {
        // Schema minimum 1.0 (KHR_materials_ior); below 1 would make the medium "faster than
        // vacuum" and break the Fresnel terms.
        if (auto v = number(*e, "ior")) p.ior = factor(*v, 1, kInf, name, "ior");
      }
      if (const auto* e = extension(gm.extensions, "KHR_materials_volume")) {
        if (auto v = number(*e, "thicknessFactor")) {
          p.thickness = factor(*v, 0, kInf, name, "thicknessFactor");
        }
        if (auto v = number(*e, "attenuationDistance")) {
          if (*v > 0) {
            p.attenuationDistance = float(*v);
          } else {
            // exclusiveMinimum 0: absent means infinite, which is what we keep.
            warn(name + ": attenuationDistance " + fmt(*v) +
                 " is not > 0; treated as infinite (no absorption)");
          }
        }
        const tinygltf::Value& color = e->Get("attenuationColor");
        static constexpr const char* kAtt[] = {"attenuationColor[0]", "attenuationColor[1]",
                                               "attenuationColor[2]"};
        for (int c = 0; c < 3 && color.IsArray() && size_t(c) < color.ArrayLen(); ++c) {
          p.attenuationColor[size_t(c)] =
              factor(color.Get(c).GetNumberAsDouble(), 0, 1, name, kAtt[c]);
        }
      }
      if (const auto* e = extension(gm.extensions, "KHR_materials_specular")) {
        if (auto v = number(*e, "specularFactor")) {
          p.specularFactor = factor(*v, 0, 1, name, "specularFactor");
        }
        const tinygltf::Value& color = e->Get("specularColorFactor");
        static constexpr const char* kSpec[] = {"specularColorFactor[0]", "specularColorFactor[1]",
                                                "specularColorFactor[2]"};
        // Ratified schema: minimum 0, no maximum (F0 tints above 1 are allowed).
        for (int c = 0; c < 3 && color.IsArray() && size_t(c) < color.ArrayLen(); ++c) {
          p.specularColor[size_t(c)] =
              factor(color.Get(c).GetNumberAsDouble(), 0, kInf, name, kSpec[c]);
        }
      }
      if (const auto* e = extension(gm.extensions, "KHR_materials_emissive_strength")) {
        if (auto v = number(*e, "emissiveStrength")) {
          p.emissiveStrength = factor(*v, 0, kInf, name, "emissiveStrength");
        }
      }
      if (const auto* e = extension(gm.extensions, "KHR_materials_clearcoat")) {
        importClearcoat(*e, name, m);
      }
      if (const auto* e = extension(gm.extensions, "KHR_materials_dispersion")) {
        // Schema minimum 0; 20 / V_d, 0 = no dispersion. It only acts inside a volume
        // (KHR_materials_volume thickness > 0), which the runtime decides.
        if (auto v = number(*e, "dispersion")) {
          p.dispersion = factor(*v, 0, kInf, name, "dispersion");
        }
      }
      if (extension(gm.extensions, "KHR_materials_pbrSpecularGlossiness")) {
        warn(name +
             ": KHR_materials_pbrSpecularGlossiness is not supported; its "
             "pbrMetallicRoughness fallback is used");
      }
      m_scene.materials.push_back(std::move(m));
    }
  }

  // glTF 2.0 "Alpha Coverage": alphaMode (the schema checked the enum) and alphaCutoff (schema
  // minimum 0, no maximum; read by MASK only). A Mask or Blend material keeps its base-colour
  // texture's alpha channel for the baker's shadow rays.
  void importAlpha(const tinygltf::Material& gm, const std::string& name, Material& m) {
    formats::MaterialParams& p = m.params;
    if (gm.alphaMode == "MASK") {
      p.alphaMode = formats::AlphaMode::Mask;
    } else if (gm.alphaMode == "BLEND") {
      p.alphaMode = formats::AlphaMode::Blend;
    }
    // The package holds cutoffs in [0, 1]. A Mask cutoff above 1 (everything cut away) becomes 1
    // (only alpha-1 texels stay), with a warning; other modes never read it: clamped silently.
    p.alphaCutoff = p.alphaMode == formats::AlphaMode::Mask
                        ? factor(gm.alphaCutoff, 0, 1, name, "alphaCutoff")
                        : float(std::clamp(gm.alphaCutoff, 0.0, 1.0));
    if (p.alphaMode == formats::AlphaMode::Opaque || p.baseColorImage < 0) return;
    const size_t image = size_t(p.baseColorImage);
    if (image < m_imageAlphas.size() && m_imageAlphas[image]) {
      AlphaTexture a;
      a.alpha = m_imageAlphas[image];
      const int sampler =
          m_model.textures[size_t(gm.pbrMetallicRoughness.baseColorTexture.index)].sampler;
      if (sampler >= 0) {
        a.wrapS = wrap(m_model.samplers[size_t(sampler)].wrapS);
        a.wrapT = wrap(m_model.samplers[size_t(sampler)].wrapT);
      }
      m.alphaTexture = std::move(a);
    } else if (image < m_imageFailures.size() && !m_imageFailures[image].empty()) {
      imageRange(p.baseColorImage, name, "baseColorTexture",
                 "shadow rays read its alpha as 1 (baseColorFactor alpha only)");
    }
  }

  static Wrap wrap(int mode) {
    switch (mode) {
      case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE:
        return Wrap::ClampToEdge;
      case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT:
        return Wrap::MirroredRepeat;
      default:
        return Wrap::Repeat;
    }
  }

  // KHR_materials_clearcoat: factors in [0, 1]; clearcoatTexture R scales clearcoatFactor,
  // clearcoatRoughnessTexture G scales clearcoatRoughnessFactor (their ranges enter the
  // classification, docs/materials.md); the normal texture's scale as for normalTexture.
  void importClearcoat(const tinygltf::Value& e, const std::string& name, Material& m) {
    formats::MaterialParams& p = m.params;
    auto& transforms = p.textureTransforms;
    if (auto v = number(e, "clearcoatFactor")) {
      p.clearcoat = factor(*v, 0, 1, name, "clearcoatFactor");
    }
    if (auto v = number(e, "clearcoatRoughnessFactor")) {
      p.clearcoatRoughness = factor(*v, 0, 1, name, "clearcoatRoughnessFactor");
    }
    p.clearcoatImage = textureImage(ref(e.Get("clearcoatTexture")), name, "clearcoatTexture",
                                    &transforms[formats::kSlotClearcoat]);
    p.clearcoatRoughnessImage =
        textureImage(ref(e.Get("clearcoatRoughnessTexture")), name, "clearcoatRoughnessTexture",
                     &transforms[formats::kSlotClearcoatRoughness]);
    const tinygltf::Value& normal = e.Get("clearcoatNormalTexture");
    p.clearcoatNormalImage = textureImage(ref(normal), name, "clearcoatNormalTexture",
                                          &transforms[formats::kSlotClearcoatNormal]);
    if (p.clearcoatNormalImage >= 0) {
      if (auto v = number(normal, "scale")) p.clearcoatNormalScale = float(*v);
    }
    if (p.clearcoatImage >= 0) {
      if (const auto* r = imageRange(p.clearcoatImage, name, "clearcoatTexture",
                                     "clearcoat is taken as its factor")) {
        m.clearcoatRange = p.clearcoat * glm::vec2(r->lo[0], r->hi[0]);
      }
    }
    if (p.clearcoatRoughnessImage >= 0) {
      if (const auto* r = imageRange(p.clearcoatRoughnessImage, name, "clearcoatRoughnessTexture",
                                     "clearcoatRoughness is taken as its factor")) {
        m.clearcoatRoughnessRange = p.clearcoatRoughness * glm::vec2(r->lo[1], r->hi[1]);
      }
    }
  }

  uint32_t defaultMaterial() {
    if (m_defaultMaterial < 0) {
      // glTF 2.0 spec, "Default Material": the default material is metallic 1, roughness 1, base
      // colour 1, which formats::MaterialParams' defaults already are.
      Material m;
      m.name = "default";
      m_defaultMaterial = int(m_scene.materials.size());
      m_scene.materials.push_back(std::move(m));
    }
    return uint32_t(m_defaultMaterial);
  }

  // --- meshes -------------------------------------------------------------------------------

  void importMeshes() {
    const AccessorContext ctx{m_model, m_file};
    for (size_t i = 0; i < m_model.meshes.size(); ++i) {
      const tinygltf::Mesh& gm = m_model.meshes[i];
      Mesh mesh;
      mesh.name = gm.name.empty() ? "mesh " + std::to_string(i) : gm.name;
      const std::string meshLabel = label("mesh", i, gm.name);
      bool morphWarned = false;
      for (size_t p = 0; p < gm.primitives.size(); ++p) {
        const tinygltf::Primitive& prim = gm.primitives[p];
        if (!prim.targets.empty() && !morphWarned) {
          warn(meshLabel + ": morph targets ignored; the base shape is imported");
          morphWarned = true;
        }
        if (auto g = importPrimitive(ctx, prim, meshLabel + ", primitive " + std::to_string(p))) {
          mesh.geometries.push_back(std::move(*g));
        }
      }
      m_scene.meshes.push_back(std::move(mesh));
    }
  }

  std::optional<Geometry> importPrimitive(const AccessorContext& ctx,
                                          const tinygltf::Primitive& prim,
                                          const std::string& primLabel) {
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
        mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      // Points and lines have no area: they can neither cast caustics nor receive them.
      warn(primLabel + ": mode " + modeName(mode) + " has no triangles; primitive skipped");
      return std::nullopt;
    }
    auto posIt = prim.attributes.find("POSITION");
    if (posIt == prim.attributes.end()) {
      // glTF 2.0 spec, "Meshes / Overview": without POSITION the primitive is not rendered.
      warn(primLabel + ": no POSITION attribute; primitive skipped");
      return std::nullopt;
    }
    const int posAccessor = posIt->second;
    const tinygltf::Accessor& posAcc = m_model.accessors[size_t(posAccessor)];
    if (prim.extensions.count("KHR_draco_mesh_compression") && posAcc.bufferView < 0 &&
        !posAcc.sparse.isSparse) {
      fail(primLabel, "KHR_draco_mesh_compression is not supported (no uncompressed fallback)");
    }
    const size_t vertexCount = posAcc.count;
    // Every attribute of a primitive has one element per vertex (spec, "Meshes / Overview").
    for (const auto& [name, index] : prim.attributes) {
      const size_t count = m_model.accessors[size_t(index)].count;
      if (count != vertexCount) {
        fail(detail::accessorName(index, primLabel + ", " + name),
             "count " + std::to_string(count) + " differs from POSITION's count " +
                 std::to_string(vertexCount) + " (accessor " + std::to_string(posAccessor) + ")");
      }
    }

    Geometry g;
    const std::string posUse = primLabel + ", POSITION";
    std::vector<float> pos =
        detail::readFloatAccessor(ctx, posAccessor, 3, detail::kFormatFloat, posUse);
    for (size_t k = 0; k < pos.size(); ++k) {
      if (!std::isfinite(pos[k])) {
        fail(detail::accessorName(posAccessor, posUse),
             "vertex " + std::to_string(k / 3) + " component " + std::to_string(k % 3) + " is " +
                 fmt(double(pos[k])) + " (positions must be finite)");
      }
    }
    g.positions.resize(vertexCount);
    std::memcpy(g.positions.data(), pos.data(), pos.size() * sizeof(float));

    if (auto it = prim.attributes.find("NORMAL"); it != prim.attributes.end()) {
      g.normals = readNormals(ctx, it->second, primLabel);
    }
    if (auto it = prim.attributes.find("TEXCOORD_0"); it != prim.attributes.end()) {
      const std::string use = primLabel + ", TEXCOORD_0";
      std::vector<float> uv = detail::readFloatAccessor(
          ctx, it->second, 2,
          detail::kFormatFloat | detail::kFormatUByteNormalized | detail::kFormatUShortNormalized,
          use);
      const auto bad =
          std::find_if(uv.begin(), uv.end(), [](float v) { return !std::isfinite(v); });
      if (bad != uv.end()) {
        warn(detail::accessorName(it->second, use) + ": vertex " +
             std::to_string((bad - uv.begin()) / 2) + " has a non-finite texture coordinate; " +
             "texture coordinates dropped");
      } else {
        g.uvs.resize(vertexCount);
        std::memcpy(g.uvs.data(), uv.data(), uv.size() * sizeof(float));
      }
    }

    std::vector<uint32_t> indices;
    if (prim.indices >= 0) {
      const std::string use = primLabel + ", indices";
      indices = detail::readIndexAccessor(ctx, prim.indices, use);
      for (size_t k = 0; k < indices.size(); ++k) {
        if (indices[k] >= vertexCount) {
          fail(detail::accessorName(prim.indices, use),
               "index " + std::to_string(indices[k]) + " at element " + std::to_string(k) +
                   " is >= the vertex count " + std::to_string(vertexCount) +
                   " (POSITION accessor " + std::to_string(posAccessor) + ")");
        }
      }
    } else {
      indices.resize(vertexCount);
      for (size_t k = 0; k < vertexCount; ++k)
        indices[k] = uint32_t(k);
    }

    g.indices = triangulate(mode, indices, prim.indices >= 0, primLabel);
    if (g.indices.empty()) {
      warn(primLabel + ": no triangles after triangulation; primitive skipped");
      return std::nullopt;
    }
    compactVertices(g);
    g.material = prim.material >= 0 ? uint32_t(prim.material) : defaultMaterial();
    return g;
  }

  std::vector<glm::vec3> readNormals(const AccessorContext& ctx, int accessor,
                                     const std::string& primLabel) {
    const std::string use = primLabel + ", NORMAL";
    const std::string name = detail::accessorName(accessor, use);
    std::vector<float> n = detail::readFloatAccessor(ctx, accessor, 3, detail::kFormatFloat, use);
    std::vector<glm::vec3> normals(n.size() / 3);
    size_t nonFinite = 0, zero = 0, nonUnit = 0, firstBad = normals.size();
    for (size_t v = 0; v < normals.size(); ++v) {
      glm::vec3 x(n[3 * v], n[3 * v + 1], n[3 * v + 2]);
      if (!std::isfinite(x.x) || !std::isfinite(x.y) || !std::isfinite(x.z)) {
        ++nonFinite;
        firstBad = std::min(firstBad, v);
        continue;
      }
      const float len = glm::length(x);
      if (len < kMinNormalLength) {
        ++zero;
        firstBad = std::min(firstBad, v);
        continue;
      }
      if (std::abs(double(len) - 1.0) > kUnitTolerance) ++nonUnit;
      normals[v] = x / len;
    }
    if (nonFinite || zero) {
      std::string what = nonFinite ? std::to_string(nonFinite) + " non-finite" : "";
      if (zero) what += (what.empty() ? "" : " and ") + std::to_string(zero) + " zero-length";
      warn(name + ": " + what + " normals of " + std::to_string(normals.size()) +
           " (first at vertex " + std::to_string(firstBad) +
           "); normals dropped, mesh cleanup recomputes them");
      return {};
    }
    if (nonUnit) {
      warn(name + ": " + std::to_string(nonUnit) + " of " + std::to_string(normals.size()) +
           " normals are not unit length; renormalized");
    }
    return normals;
  }

  // glTF 2.0 spec, "Meshes / Topology Types": strip triangle i is {v_i, v_{i+1+i%2}, v_{i+2-i%2}},
  // fan triangle i is {v_{i+1}, v_{i+2}, v_0}; both keep the first triangle's winding.
  std::vector<uint32_t> triangulate(int mode, const std::vector<uint32_t>& v, bool indexed,
                                    const std::string& primLabel) {
    std::vector<uint32_t> out;
    const size_t n = v.size();
    if (mode == TINYGLTF_MODE_TRIANGLES) {
      if (n % 3 != 0) {
        fail(primLabel, "TRIANGLES with " + std::to_string(n) + " " +
                            (indexed ? "indices" : "vertices") + ", which is not a multiple of 3");
      }
      return v;
    }
    if (n < 3) return out;
    out.reserve((n - 2) * 3);
    for (size_t i = 0; i + 2 < n; ++i) {
      uint32_t a, b, c;
      if (mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
        a = v[i];
        b = v[i + 1 + i % 2];
        c = v[i + 2 - i % 2];
      } else {
        a = v[i + 1];
        b = v[i + 2];
        c = v[0];
      }
      // Strips join runs with repeated indices; those zero-area triangles carry no surface.
      if (a == b || b == c || a == c) continue;
      out.insert(out.end(), {a, b, c});
    }
    return out;
  }

  // Drops vertices no triangle references (primitives often index a shared, larger accessor),
  // keeping the survivors in their original order.
  static void compactVertices(Geometry& g) {
    std::vector<uint32_t> remap(g.positions.size(), 0);
    for (uint32_t i : g.indices)
      remap[i] = 1;
    uint32_t next = 0;
    for (uint32_t& r : remap)
      r = r ? next++ : std::numeric_limits<uint32_t>::max();
    if (next == g.positions.size()) return;
    auto apply = [&](auto& attr) {
      if (attr.empty()) return;
      std::remove_reference_t<decltype(attr)> packed(next);
      for (size_t i = 0; i < remap.size(); ++i) {
        if (remap[i] != std::numeric_limits<uint32_t>::max()) packed[remap[i]] = attr[i];
      }
      attr.swap(packed);
    };
    apply(g.positions);
    apply(g.normals);
    apply(g.uvs);
    for (uint32_t& i : g.indices)
      i = remap[i];
  }

  // --- hierarchy ------------------------------------------------------------------------------

  std::string nodeLabel(int i) const {
    return label("node", size_t(i), m_model.nodes[size_t(i)].name);
  }

  glm::dmat4 localTransform(int index) {
    const tinygltf::Node& n = m_model.nodes[size_t(index)];
    if (n.matrix.size() == 16) {
      glm::dmat4 m;
      for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r)
          m[c][r] = n.matrix[size_t(c * 4 + r)];
      }
      // glTF 2.0 spec, "Transformations": node matrices are affine (decomposable to TRS).
      if (m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0) {
        fail(nodeLabel(index), "matrix is not affine: last row is (" + fmt(m[0][3]) + ", " +
                                   fmt(m[1][3]) + ", " + fmt(m[2][3]) + ", " + fmt(m[3][3]) +
                                   "), expected (0, 0, 0, 1)");
      }
      return m;
    }
    glm::dmat4 t(1.0);
    if (n.translation.size() == 3) {
      t = glm::translate(t, glm::dvec3(n.translation[0], n.translation[1], n.translation[2]));
    }
    if (n.rotation.size() == 4) {
      // glTF stores (x, y, z, w); glm's constructor takes (w, x, y, z).
      glm::dquat q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
      const double len = glm::length(q);
      if (!(len > 1e-12)) fail(nodeLabel(index), "rotation quaternion has zero length");
      if (std::abs(len - 1.0) > kUnitTolerance) {
        warn(nodeLabel(index) + ": rotation quaternion has length " + fmt(len) + "; normalized");
      }
      t = t * glm::mat4_cast(q / len);
    }
    if (n.scale.size() == 3) t = glm::scale(t, glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
    return t;
  }

  // Each node has at most one parent and no node is its own ancestor (spec, "Nodes and Hierarchy":
  // the nodes form disjoint strict trees). Returns the parent of every node (-1 for roots).
  std::vector<int> checkHierarchy() {
    const size_t n = m_model.nodes.size();
    std::vector<int> parent(n, -1);
    for (size_t i = 0; i < n; ++i) {
      for (int c : m_model.nodes[i].children) {
        if (size_t(c) == i) fail(nodeLabel(c), "is listed as its own child");
        if (parent[size_t(c)] >= 0) {
          fail(nodeLabel(c), "has two parents, " + nodeLabel(parent[size_t(c)]) + " and " +
                                 nodeLabel(int(i)) + " (a node belongs to one tree only)");
        }
        parent[size_t(c)] = int(i);
      }
    }
    enum : uint8_t { kUnknown, kOnPath, kAcyclic };
    std::vector<uint8_t> state(n, kUnknown);
    std::vector<int> path;
    for (size_t i = 0; i < n; ++i) {
      path.clear();
      int j = int(i);
      while (j >= 0 && state[size_t(j)] == kUnknown) {
        state[size_t(j)] = kOnPath;
        path.push_back(j);
        j = parent[size_t(j)];
      }
      if (j >= 0 && state[size_t(j)] == kOnPath) {
        // path holds child -> parent links; print the cycle parent -> child, from j back to j.
        const auto start = std::find(path.begin(), path.end(), j);
        std::string cycle = nodeLabel(j);
        for (auto it = path.end(); it != start + 1;) {
          --it;
          cycle += " -> " + nodeLabel(*it);
        }
        cycle += " -> " + nodeLabel(j);
        fail(nodeLabel(j), "the node hierarchy has a cycle (parent -> child): " + cycle);
      }
      for (int p : path)
        state[size_t(p)] = kAcyclic;
    }
    return parent;
  }

  void importHierarchy() {
    const std::vector<int> parent = checkHierarchy();
    std::vector<int> roots;
    std::string sceneName;
    if (!m_model.scenes.empty()) {
      const size_t s = m_model.defaultScene >= 0 ? size_t(m_model.defaultScene) : 0;
      const tinygltf::Scene& scene = m_model.scenes[s];
      sceneName = label("scene", s, scene.name);
      for (int r : scene.nodes) {
        if (parent[size_t(r)] >= 0) {
          fail(sceneName, "lists " + nodeLabel(r) + " as a root, but it is a child of " +
                              nodeLabel(parent[size_t(r)]));
        }
        roots.push_back(r);
      }
    } else {
      // No scenes: the spec ("Scenes") leaves it to the loader; we show every tree.
      sceneName = "all root nodes (the file has no scenes)";
      for (size_t i = 0; i < parent.size(); ++i) {
        if (parent[i] < 0) roots.push_back(int(i));
      }
    }

    std::vector<std::pair<int, glm::dmat4>> stack;
    for (auto it = roots.rbegin(); it != roots.rend(); ++it)
      stack.emplace_back(*it, glm::dmat4(1.0));
    std::vector<int> lightUses(m_model.lights.size(), 0), cameraUses(m_model.cameras.size(), 0);
    while (!stack.empty()) {
      auto [index, parentWorld] = stack.back();
      stack.pop_back();
      const glm::dmat4 world = parentWorld * localTransform(index);
      visitNode(index, world, lightUses, cameraUses);
      const auto& children = m_model.nodes[size_t(index)].children;
      for (auto it = children.rbegin(); it != children.rend(); ++it)
        stack.emplace_back(*it, world);
    }
    if (m_scene.instances.empty()) warn(sceneName + ": no mesh instances");
  }

  void visitNode(int index, const glm::dmat4& world, std::vector<int>& lightUses,
                 std::vector<int>& cameraUses) {
    const tinygltf::Node& n = m_model.nodes[size_t(index)];
    const glm::mat4 worldF(world);
    for (int c = 0; c < 4; ++c) {
      for (int r = 0; r < 4; ++r) {
        if (!std::isfinite(worldF[c][r])) {
          fail(nodeLabel(index), "world transform is not finite (overflow in the hierarchy)");
        }
      }
    }
    if (n.skin >= 0) {
      warn(nodeLabel(index) + ": skin ignored; the mesh is imported in its bind pose");
    }
    if (n.mesh >= 0) addInstance(index, world);
    if (auto it = n.extensions.find("KHR_lights_punctual"); it != n.extensions.end()) {
      const int light = it->second.Get("light").GetNumberAsInt();
      addLight(index, light, world, lightUses[size_t(light)]++);
    }
    if (n.camera >= 0) addCamera(index, n.camera, world, cameraUses[size_t(n.camera)]++);
  }

  void addInstance(int index, const glm::dmat4& world) {
    const tinygltf::Node& n = m_model.nodes[size_t(index)];
    const Mesh& mesh = m_scene.meshes[size_t(n.mesh)];
    if (mesh.geometries.empty()) {
      warn(nodeLabel(index) + ": " +
           label("mesh", size_t(n.mesh), m_model.meshes[size_t(n.mesh)].name) +
           " has no triangle geometry; no instance");
      return;
    }
    const glm::dmat3 linear(world);
    const double det = glm::determinant(linear);
    const double scale = glm::length(linear[0]) * glm::length(linear[1]) * glm::length(linear[2]);
    if (!(std::abs(det) > 1e-12 * scale) || scale == 0.0) {
      // Zero scale is how animators hide objects; its triangles would all be degenerate.
      warn(nodeLabel(index) + ": world transform is singular (determinant " + fmt(det) +
           "); no instance");
      return;
    }
    Instance inst;
    inst.name = n.name.empty() ? "node " + std::to_string(index) : n.name;
    inst.mesh = uint32_t(n.mesh);
    inst.transform = glm::mat4(world);
    m_scene.instances.push_back(std::move(inst));
  }

  // A light or camera instanced by several nodes gets one entry per node; copies after the first
  // are named "<name> (<node>)" so rig overrides by name stay unambiguous for the first.
  std::string instanceName(std::string base, int node, int use) const {
    if (use == 0) return base;
    const tinygltf::Node& n = m_model.nodes[size_t(node)];
    return base + " (" + (n.name.empty() ? "node " + std::to_string(node) : n.name) + ")";
  }

  void addLight(int node, int index, const glm::dmat4& world, int use) {
    const tinygltf::Light& gl = m_model.lights[size_t(index)];
    const std::string name = label("light", size_t(index), gl.name);
    Light l;
    l.name = instanceName(gl.name.empty() ? "light " + std::to_string(index) : gl.name, node, use);
    if (gl.type == "point") {
      l.type = formats::LightType::Point;
    } else if (gl.type == "spot") {
      l.type = formats::LightType::Spot;
    } else {
      l.type = formats::LightType::Directional;
    }
    static constexpr const char* kColor[] = {"color[0]", "color[1]", "color[2]"};
    for (size_t c = 0; c < 3 && c < gl.color.size(); ++c) {
      l.color[int(c)] = factor(gl.color[c], 0, 1, name, kColor[c]);
    }
    const double kInf = std::numeric_limits<double>::max();
    l.intensity = factor(gl.intensity, 0, kInf, name, "intensity");
    // range is undefined for directional lights (KHR_lights_punctual); 0 means infinite.
    l.range =
        l.type == formats::LightType::Directional ? 0.0f : factor(gl.range, 0, kInf, name, "range");
    if (l.type == formats::LightType::Spot) {
      // KHR_lights_punctual: 0 <= innerConeAngle < outerConeAngle <= pi/2.
      double outer = gl.spot.outerConeAngle, inner = gl.spot.innerConeAngle;
      constexpr double kMinOuter = 1e-3;
      if (outer < kMinOuter || outer > kPi / 2) {
        const double fixed = std::clamp(outer, kMinOuter, kPi / 2);
        warn(name + ": outerConeAngle " + fmt(outer) + " is outside (0, pi/2]; clamped to " +
             fmt(fixed));
        outer = fixed;
      }
      if (inner < 0 || inner >= outer) {
        // inner == outer (a hard edge, common in exports) keeps a 0.1% falloff band.
        const double fixed = inner < 0 ? 0.0 : outer * (1.0 - 1e-3);
        warn(name + ": innerConeAngle " + fmt(inner) + " is outside [0, outerConeAngle " +
             fmt(outer) + "); set to " + fmt(fixed));
        inner = fixed;
      }
      l.innerConeAngle = float(inner);
      l.outerConeAngle = float(outer);
    }
    // KHR_lights_punctual: lights sit at the node's origin and point down its local -Z.
    const glm::dvec3 dir = -glm::dvec3(world[2]);
    const double len = glm::length(dir);
    if (l.type != formats::LightType::Point && !(len > 1e-12)) {
      warn(name + " on " + nodeLabel(node) + ": the node's -Z axis is degenerate; light skipped");
      return;
    }
    l.position = glm::vec3(world[3]);
    l.direction = len > 1e-12 ? glm::vec3(dir / len) : glm::vec3(0, 0, -1);
    if (size_t(index) < m_lightAngularDiameters.size() && m_lightAngularDiameters[size_t(index)]) {
      if (l.type == formats::LightType::Directional) {
        l.angularDiameter = float(*m_lightAngularDiameters[size_t(index)]);
      } else {
        warn(name +
             ": extras.angularDiameter ignored (only a directional light has one; this is "
             "a " +
             gl.type + " light)");
      }
    }
    m_scene.lights.push_back(std::move(l));
  }

  void addCamera(int node, int index, const glm::dmat4& world, int use) {
    const tinygltf::Camera& gc = m_model.cameras[size_t(index)];
    const std::string name = label("camera", size_t(index), gc.name) + " on " + nodeLabel(node);
    if (gc.type != "perspective") {
      warn(name + ": orthographic cameras are not supported; camera skipped");
      return;
    }
    const tinygltf::PerspectiveCamera& p = gc.perspective;
    std::string problem;
    if (!(p.yfov > 0 && p.yfov < kPi)) problem = "yfov " + fmt(p.yfov) + " is outside (0, pi)";
    if (!(p.znear > 0)) problem = "znear " + fmt(p.znear) + " is not > 0";
    if (p.zfar != 0 && !(p.zfar > p.znear)) {
      problem = "zfar " + fmt(p.zfar) + " is not > znear " + fmt(p.znear);
    }
    if (p.aspectRatio < 0) problem = "aspectRatio " + fmt(p.aspectRatio) + " is negative";
    // The view must be rigid: keep the node's -Z (view direction) and +Y (up), drop scale.
    const glm::dvec3 z = glm::dvec3(world[2]);
    const glm::dvec3 y0 = glm::dvec3(world[1]);
    const double zl = glm::length(z);
    glm::dvec3 y = zl > 0 ? y0 - glm::dot(y0, z) / (zl * zl) * z : glm::dvec3(0);
    if (problem.empty() && (!(zl > 1e-12) || !(glm::length(y) > 1e-12 * std::max(1.0, zl)))) {
      problem = "the node's rotation is degenerate";
    }
    if (!problem.empty()) {
      warn(name + ": " + problem + "; camera skipped");
      return;
    }
    const glm::dvec3 zn = z / zl;
    y = glm::normalize(y);
    const glm::dvec3 x = glm::cross(y, zn);
    Camera c;
    c.name = instanceName(gc.name.empty() ? "camera " + std::to_string(index) : gc.name, node, use);
    c.transform = glm::mat4(glm::dmat4(glm::dvec4(x, 0), glm::dvec4(y, 0), glm::dvec4(zn, 0),
                                       glm::dvec4(glm::dvec3(world[3]), 1)));
    c.yfov = float(p.yfov);
    c.aspect = float(p.aspectRatio);
    c.znear = float(p.znear);
    c.zfar = float(p.zfar);
    m_scene.cameras.push_back(std::move(c));
  }

  const fs::path m_file;
  Scene m_scene;
  tinygltf::Model m_model;
  int m_defaultMaterial = -1;
  std::vector<std::optional<double>> m_lightAngularDiameters;  // per glTF light, from its extras
  std::vector<std::optional<detail::ChannelRange>> m_imageRanges;  // per image, decoded ones
  std::vector<std::string> m_imageFailures;  // per image: why it cannot be decoded, or empty
  // Per image: the alpha channel a Mask/Blend base colour needs (null: not needed, or none).
  std::vector<std::shared_ptr<const TexelChannel>> m_imageAlphas;
};

}  // namespace

Scene importGltf(const std::filesystem::path& path) {
  return Importer(path).run();
}

}  // namespace caustics::bake
