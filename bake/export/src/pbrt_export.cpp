// exportPbrt: the scene IR as a pbrt-v4 scene file. The unit and camera matching follow
// /work/shared/pbrt-notes.md and docs/runtime.md "Units"; the full table is docs/pbrt-export.md.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "caustics/bake/emitters.h"
#include "caustics/bake/error.h"
#include "caustics/bake/pbrt_export.h"

namespace caustics::bake {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;
// The baker's default ClassifyThresholds::specularRoughness: a dielectric layer at or below it is
// exported as a coating (it reflects caustics in our runtime too); above it the runtime shades the
// base as Lambertian only, so the export does the same (docs/materials.md).
constexpr float kSpecularRoughness = 0.1f;
// KHR_materials_ior's "ior 0" (specular-glossiness mode) means an infinite index; pbrt needs a
// number.
constexpr float kMaxEta = 100.0f;
// Beer-Lambert sigma_a of a zero attenuation channel: -ln(kMinAttenuation) / distance.
constexpr float kMinAttenuation = 1e-6f;

// Shortest decimal that reads back to the same float (std::to_chars): the export round-trips.
std::string num(float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

std::string vec(const glm::vec3& v) {
  return num(v.x) + " " + num(v.y) + " " + num(v.z);
}

// pbrt strings are quoted; keep names to a safe alphabet so no escaping is ever needed.
std::string sanitize(const std::string& name) {
  std::string s;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-' || c == '.';
    s += ok ? c : '_';
  }
  return s;
}

// A comment line: no newline may end it early.
std::string comment(const std::string& text) {
  std::string s = "# ";
  for (char c : text)
    s += (c == '\n' || c == '\r') ? ' ' : c;
  return s + "\n";
}

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

struct Bounds {
  glm::vec3 min{std::numeric_limits<float>::max()};
  glm::vec3 max{std::numeric_limits<float>::lowest()};
  float diagonal() const { return max.x >= min.x ? glm::length(max - min) : 0.0f; }
};

Bounds worldBounds(const Scene& scene) {
  Bounds b;
  for (const Instance& inst : scene.instances)
    for (const Geometry& g : scene.meshes.at(inst.mesh).geometries)
      for (const glm::vec3& p : g.positions) {
        const glm::vec3 w(inst.transform * glm::vec4(p, 1.0f));
        b.min = glm::min(b.min, w);
        b.max = glm::max(b.max, w);
      }
  return b;
}

// Names of the exported material and its medium, by IR index.
struct MaterialNames {
  std::string material;
  std::string medium;  // empty: no Beer-Lambert medium
  bool emissive = false;
};

class Exporter {
 public:
  Exporter(const Scene& scene, const PbrtExportOptions& options, const fs::path& outputPath,
           const std::vector<std::optional<fs::path>>& imageFiles)
      : m_scene(scene), m_options(options), m_output(outputPath), m_images(imageFiles) {}

  PbrtExport run() {
    checkOptions();
    header();
    camera();
    m_out += "WorldBegin\n\n";
    lights();
    environment();
    materials();
    shapes();
    return {std::move(m_out), std::move(m_warnings)};
  }

 private:
  [[noreturn]] void fail(const std::string& object, const std::string& what) const {
    throw BakeError(m_scene.gltfPath, object, what);
  }

  void checkOptions() const {
    const PbrtExportOptions& o = m_options;
    if (o.width < 1 || o.width > kPbrtMaxResolution || o.height < 1 ||
        o.height > kPbrtMaxResolution)
      fail("options", "image size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                          " is outside [1, " + std::to_string(kPbrtMaxResolution) + "]");
    if (o.spp < 1 || o.spp > kPbrtMaxSpp)
      fail("options",
           "spp " + std::to_string(o.spp) + " is outside [1, " + std::to_string(kPbrtMaxSpp) + "]");
    if (o.maxDepth < 1 || o.maxDepth > kPbrtMaxDepth)
      fail("options", "max depth " + std::to_string(o.maxDepth) + " is outside [1, " +
                          std::to_string(kPbrtMaxDepth) + "]");
    if (!(o.sppmRadius >= 0.0f) || !std::isfinite(o.sppmRadius))
      fail("options", "SPPM radius " + num(o.sppmRadius) + " must be finite and >= 0");
    if (m_scene.cameras.empty())
      fail("cameras", "the scene has no camera (add one with a rig, --rig)");
    if (o.camera >= m_scene.cameras.size())
      fail("options", "camera " + std::to_string(o.camera) + " does not exist (the scene has " +
                          std::to_string(m_scene.cameras.size()) + ")");
    if (o.filmFilename.find('"') != std::string::npos ||
        o.filmFilename.find('\n') != std::string::npos)
      fail("options", "film filename '" + o.filmFilename + "' contains a quote or newline");
  }

  void header() {
    m_out += comment("pbrt-v4 scene exported by caustics-export-pbrt from " +
                     m_scene.gltfPath.filename().string());
    m_out += comment(
        "Units (docs/pbrt-export.md): glTF photometric numbers used as radiometric "
        "RGB, no 683 lm/W factor:");
    m_out += comment(
        "  point/spot 'rgb I' = color * candela [W/sr]; distant 'rgb L' = color * lux "
        "[W/m^2]; EXR value = radiance.");
    m_out += comment(
        "Metres, right-handed (Scale -1 1 1 before LookAt); fov = the shorter image "
        "axis' full angle.");
    m_out += "\n";
    std::string film = m_options.filmFilename;
    if (film.empty()) film = m_output.stem().string() + ".exr";
    if (film.find('"') != std::string::npos) film = "out.exr";
    m_out += "ColorSpace \"srgb\"\n";
    m_out += "Film \"rgb\" \"integer xresolution\" [ " + std::to_string(m_options.width) +
             " ] \"integer yresolution\" [ " + std::to_string(m_options.height) +
             " ] \"string filename\" [ \"" + film + "\" ]\n";
    // A plain per-pixel average, as caustics-render's pixels (pbrt's default is a 1.5 gaussian).
    m_out += "PixelFilter \"box\" \"float xradius\" [ 0.5 ] \"float yradius\" [ 0.5 ]\n";
    m_out +=
        "Sampler \"zsobol\" \"integer pixelsamples\" [ " + std::to_string(m_options.spp) + " ]\n";
    if (m_options.integrator == PbrtIntegrator::Sppm) {
      float radius = m_options.sppmRadius;
      if (radius == 0.0f) radius = 0.002f * worldBounds(m_scene).diagonal();
      if (!(radius > 0.0f)) radius = 0.01f;
      m_out += "Integrator \"sppm\" \"integer maxdepth\" [ " + std::to_string(m_options.maxDepth) +
               " ] \"float radius\" [ " + num(radius) + " ]\n";
    } else {
      m_out += "Integrator \"bdpt\" \"integer maxdepth\" [ " + std::to_string(m_options.maxDepth) +
               " ]\n";
    }
    m_out += "\n";
  }

  void camera() {
    const Camera& cam = m_scene.cameras[m_options.camera];
    const glm::mat4& t = cam.transform;
    const glm::vec3 eye(t[3]);
    const glm::vec3 forward = glm::normalize(-glm::vec3(t[2]));
    const glm::vec3 up = glm::normalize(glm::vec3(t[1]));
    const glm::vec3 target = eye + forward;
    if (!finite(eye) || !finite(forward) || !finite(up) || !std::isfinite(cam.yfov))
      fail("camera " + std::to_string(m_options.camera) + " '" + cam.name + "'",
           "non-finite transform or yfov");
    // Our camera: vertical fov yfov, aspect = width / height (caustics-render takes it from the
    // image). pbrt's fov spans the shorter axis, so a portrait image gets the horizontal angle.
    const double aspect = double(m_options.width) / double(m_options.height);
    double fov = cam.yfov;
    if (aspect < 1.0) fov = 2.0 * std::atan(std::tan(0.5 * double(cam.yfov)) * aspect);
    if (cam.aspect > 0.0f && std::abs(double(cam.aspect) - aspect) > 1e-3 * aspect)
      m_warnings.push_back("camera " + std::to_string(m_options.camera) + " '" + cam.name +
                           "': glTF aspectRatio " + num(cam.aspect) + " differs from the image's " +
                           num(float(aspect)) +
                           "; the vertical fov is kept (as caustics-render does)");
    m_out += comment("camera " + std::to_string(m_options.camera) + " '" + cam.name + "': yfov " +
                     num(cam.yfov) + " rad");
    // pbrt is left-handed: mirror x so the image is not flipped left-right (pbrt-notes.md).
    m_out += "Scale -1 1 1\n";
    m_out += "LookAt " + vec(eye) + "\n       " + vec(target) + "\n       " + vec(up) + "\n";
    m_out += "Camera \"perspective\" \"float fov\" [ " + num(float(fov * 180.0 / kPi)) + " ]\n\n";
  }

  void lights() {
    for (size_t i = 0; i < m_scene.lights.size(); ++i) {
      const Light& l = m_scene.lights[i];
      const std::string object = "light " + std::to_string(i) + " '" + l.name + "'";
      const glm::vec3 radiometric = l.color * l.intensity;
      if (!finite(radiometric) || !finite(l.position) || !finite(l.direction))
        fail(object, "non-finite colour, intensity, position or direction");
      if (l.range > 0.0f && l.type != formats::LightType::Directional)
        m_warnings.push_back(object + ": range " + num(l.range) +
                             " m is not exported (pbrt lights have no range window)");
      m_out += comment(object + ": " + formats::toString(l.type) + ", " + num(l.intensity) +
                       (l.type == formats::LightType::Directional ? " lux" : " cd"));
      m_out += "AttributeBegin\n";
      const glm::vec3 dir = glm::normalize(l.direction);
      switch (l.type) {
        case formats::LightType::Point:
          m_out += "  LightSource \"point\" \"rgb I\" [ " + vec(radiometric) +
                   " ] \"point3 from\" [ " + vec(l.position) + " ]\n";
          break;
        case formats::LightType::Spot: {
          // pbrt: full intensity inside coneangle - conedeltaangle, zero outside coneangle.
          const float outerDeg = float(double(l.outerConeAngle) * 180.0 / kPi);
          const float deltaDeg = float(double(l.outerConeAngle - l.innerConeAngle) * 180.0 / kPi);
          m_out += "  LightSource \"spot\" \"rgb I\" [ " + vec(radiometric) +
                   " ] \"point3 from\" [ " + vec(l.position) + " ] \"point3 to\" [ " +
                   vec(l.position + dir) + " ]\n    \"float coneangle\" [ " + num(outerDeg) +
                   " ] \"float conedeltaangle\" [ " + num(deltaDeg) + " ]\n";
          break;
        }
        case formats::LightType::Directional:
          // "from" -> "to" is the direction light travels; L of a distant light is the
          // irradiance on a surface facing it.
          if (l.angularDiameter > 0.0f) {
            // pbrt-v4's distant light is a delta direction: the disc is not exported.
            m_out += comment("  angularDiameter " + num(l.angularDiameter) +
                             " rad not exported: pbrt-v4's distant light is a delta light");
            m_warnings.push_back(object + ": angularDiameter " + num(l.angularDiameter) +
                                 " rad is exported as a delta direction (pbrt-v4's distant "
                                 "light has no disc)");
          }
          m_out += "  LightSource \"distant\" \"rgb L\" [ " + vec(radiometric) +
                   " ] \"point3 from\" [ 0 0 0 ] \"point3 to\" [ " + vec(dir) + " ]\n";
          break;
        case formats::LightType::Area:
          // The baker makes area lights from emissive materials after this export's input
          // (docs/pbrt-export.md): here they are the emissive shapes' AreaLightSource.
          break;
      }
      m_out += "AttributeEnd\n";
    }
    m_out += "\n";
  }

  // The environment as pbrt-v4's "infinite" light; the ambient fill is not light (a comment).
  void environment() {
    const Environment& env = m_scene.environment;
    if (env.ambient > 0.0f)
      m_out += comment("ambient " + num(env.ambient) +
                       " is not exported: a non-physical fill (ambient * albedo, no visibility) "
                       "that no physically based renderer has");
    const glm::vec3 radiance = env.color * env.intensity;
    if (!finite(radiance)) fail("environment", "non-finite colour or intensity");
    if (std::max({radiance.x, radiance.y, radiance.z}) <= 0.0f) return;
    m_out += comment("environment: radiance color * intensity" +
                     std::string(env.image.empty() ? "" : " * image") + " [W/(sr m^2)]");
    if (env.image.empty()) {
      m_out += "LightSource \"infinite\" \"rgb L\" [ " + vec(radiance) + " ]\n\n";
      return;
    }
    // pbrt-v4 reads an image infinite light as an equal-area octahedral square, not an
    // equirectangular map: the file named here is the user's conversion of ours with pbrt's
    // imgtool, which reads equirect images in pbrt's convention (z up, u = atan2(y, x) / 2 pi,
    // v = acos(z) / pi).
    const std::optional<std::string> source = relativeToOutput(env.image);
    if (!source) {
      m_warnings.push_back("environment: image path '" + env.image.generic_string() +
                           "' contains a quote or newline; not exported");
      return;
    }
    fs::path converted(*source);
    converted.replace_extension(".equiarea.exr");
    const std::string target = converted.generic_string();
    m_out += comment(
        "pbrt-v4 needs an equal-area octahedral image; make it from the "
        "equirectangular one with:");
    m_out += comment("  imgtool makeequiarea " + *source + " --outfile " + target);
    m_warnings.push_back(
        "environment: convert the equirectangular image for pbrt-v4 with "
        "'imgtool makeequiarea " +
        *source + " --outfile " + target + "' (the scene names the result)");
    float scale = env.intensity * env.color.x;
    if (env.color.x != env.color.y || env.color.x != env.color.z) {
      scale = env.intensity * (env.color.x + env.color.y + env.color.z) / 3.0f;
      m_warnings.push_back("environment: color " + vec(env.color) +
                           " with an image is approximated by its mean (pbrt's scale is one "
                           "float)");
    }
    // Light space -> world: our map's direction (+y up, u = 0.5 + atan2(x, -z) / 2 pi,
    // docs/runtime.md "Environment") is pbrt's light-space (x', y', z') = (z, -x, y), so the
    // columns map x' -> +z, y' -> -x, z' -> +y (a reflection: the two azimuths turn opposite
    // ways; pbrt only applies it to directions).
    m_out += "AttributeBegin\n";
    m_out += "  ConcatTransform [ 0 0 1 0  -1 0 0 0  0 1 0 0  0 0 0 1 ]\n";
    m_out += "  LightSource \"infinite\" \"string filename\" [ \"" + target +
             "\" ] \"float scale\" [ " + num(scale) + " ]\n";
    m_out += "AttributeEnd\n\n";
  }

  // `file` relative to the output's folder (absolute when no relative path exists), as pbrt
  // resolves it; nullopt when a quote or newline would break the scene file.
  std::optional<std::string> relativeToOutput(const fs::path& file) const {
    fs::path rel = file;
    const fs::path outDir = fs::absolute(m_output).parent_path();
    std::error_code ec;
    const fs::path r = fs::relative(file, outDir, ec);
    if (!ec && !r.empty()) rel = r;
    const std::string name = rel.generic_string();
    if (name.find('"') != std::string::npos || name.find('\n') != std::string::npos)
      return std::nullopt;
    return name;
  }

  // The base-colour reflectance parameter: a texture when the glTF's image is an external file,
  // else the factor.
  std::string reflectance(size_t index, const Material& m) {
    if (m_reflectanceOf == index) return m_reflectance;  // a texture is defined once
    m_reflectanceOf = index;
    m_reflectance = reflectanceParam(index, m);
    return m_reflectance;
  }

  std::string reflectanceParam(size_t index, const Material& m) {
    const formats::MaterialParams& p = m.params;
    const glm::vec3 factor(p.baseColor[0], p.baseColor[1], p.baseColor[2]);
    if (p.baseColorImage < 0) return "\"rgb reflectance\" [ " + vec(factor) + " ]";
    const std::string object = "material " + std::to_string(index) + " '" + m.name + "'";
    const size_t image = size_t(p.baseColorImage);
    if (image >= m_images.size() || !m_images[image]) {
      m_warnings.push_back(object + ": baseColorTexture image " + std::to_string(image) +
                           " is not an external file; the base colour factor is used");
      return "\"rgb reflectance\" [ " + vec(factor) + " ]";
    }
    const std::optional<std::string> path = relativeToOutput(*m_images[image]);
    if (!path) {
      m_warnings.push_back(object + ": image path '" + m_images[image]->generic_string() +
                           "' contains a quote or newline; the base colour factor is used");
      return "\"rgb reflectance\" [ " + vec(factor) + " ]";
    }
    const std::string& name = *path;
    // pbrt's imagemap scale is one float: a tinted factor is approximated by its mean.
    float scale = factor.x;
    if (factor.x != factor.y || factor.x != factor.z) {
      scale = (factor.x + factor.y + factor.z) / 3.0f;
      m_warnings.push_back(object + ": baseColorFactor " + vec(factor) +
                           " with a texture is approximated by its mean " + num(scale));
    }
    const std::string tex = "tex" + std::to_string(index);
    m_out += "Texture \"" + tex + "\" \"spectrum\" \"imagemap\" \"string filename\" [ \"" + name +
             "\" ] \"string encoding\" [ \"sRGB\" ] \"float scale\" [ " + num(scale) + " ]\n";
    return "\"texture reflectance\" [ \"" + tex + "\" ]";
  }

  void materials() {
    m_names.resize(m_scene.materials.size());
    for (size_t i = 0; i < m_scene.materials.size(); ++i)
      material(i);
    m_out += "\n";
  }

  // glTF's BSDF = mix(dielectric, metal, metallic), dielectric = mix(base, btdf, transmission)
  // (docs/materials.md): a lobe per part, combined with pbrt "mix" materials by the same weights.
  void material(size_t index) {
    const Material& m = m_scene.materials[index];
    const formats::MaterialParams& p = m.params;
    const std::string object = "material " + std::to_string(index) + " '" + m.name + "'";
    const std::string name = std::to_string(index) + "_" + sanitize(m.name);
    MaterialNames& names = m_names[index];
    names.material = name;
    m_out += comment(object);
    const float alpha = p.roughness * p.roughness;  // glTF perceptual roughness -> GGX alpha
    const std::string rough =
        "\"float roughness\" [ " + num(alpha) + " ] \"bool remaproughness\" [ false ]";
    float eta = p.ior;
    if (eta == 0.0f || eta > kMaxEta) {
      m_warnings.push_back(object + ": ior " + num(p.ior) + " (infinite) is exported as " +
                           num(kMaxEta));
      eta = kMaxEta;
    }
    if (p.metallicRoughnessImage >= 0 || p.transmissionImage >= 0 || p.normalImage >= 0 ||
        p.emissiveImage >= 0)
      m_warnings.push_back(object +
                           ": metallicRoughness, transmission, normal and emissive textures are "
                           "not exported; their factors are used");
    names.emissive = isEmissive(p);

    const float wMetal = p.metallic;
    const float wTrans = (1.0f - p.metallic) * p.transmission;
    const float wBase = (1.0f - p.metallic) * (1.0f - p.transmission);
    struct Part {
      std::string name;
      float weight;
    };
    std::vector<Part> parts;
    const bool several = int(wMetal > 0.0f) + int(wTrans > 0.0f) + int(wBase > 0.0f) > 1;
    auto partName = [&](const char* suffix) { return several ? name + "::" + suffix : name; };

    if (wBase > 0.0f || (wMetal <= 0.0f && wTrans <= 0.0f)) {
      const std::string refl = reflectance(index, m);
      const float f0 = std::pow((eta - 1.0f) / (eta + 1.0f), 2.0f);
      const float maxSpecColor =
          std::max({p.specularColor[0], p.specularColor[1], p.specularColor[2]});
      const bool layer = p.specularFactor * std::min(f0 * maxSpecColor, 1.0f) > 0.0f &&
                         p.roughness <= kSpecularRoughness;
      const std::string n = partName("base");
      if (layer)
        m_out += "MakeNamedMaterial \"" + n + "\" \"string type\" [ \"coateddiffuse\" ] " + refl +
                 " " + rough + " \"float eta\" [ " + num(eta) + " ]\n";
      else
        m_out += "MakeNamedMaterial \"" + n + "\" \"string type\" [ \"diffuse\" ] " + refl + "\n";
      parts.push_back({n, std::max(wBase, 1e-30f)});
    }
    if (wTrans > 0.0f) {
      const std::string n = partName("transmission");
      if (p.thickness > 0.0f) {
        m_out += "MakeNamedMaterial \"" + n +
                 "\" \"string type\" [ \"dielectric\" ] \"float eta\" [ " + num(eta) + " ] " +
                 rough + "\n";
        if (p.attenuationDistance > 0.0f) {
          // KHR_materials_volume: transmittance attenuationColor at attenuationDistance, so
          // sigma_a = -ln(c) / d per channel (Beer-Lambert); no scattering.
          glm::vec3 sigma;
          for (int c = 0; c < 3; ++c)
            sigma[c] =
                -std::log(std::max(p.attenuationColor[c], kMinAttenuation)) / p.attenuationDistance;
          names.medium = "medium" + std::to_string(index) + "_" + sanitize(m.name);
          m_out += "MakeNamedMedium \"" + names.medium +
                   "\" \"string type\" [ \"homogeneous\" ] \"rgb sigma_a\" [ " + vec(sigma) +
                   " ] \"rgb sigma_s\" [ 0 0 0 ] \"float scale\" [ 1 ]\n";
        }
      } else {
        // No KHR_materials_volume thickness: glTF's thin-walled transmission.
        m_out += "MakeNamedMaterial \"" + n +
                 "\" \"string type\" [ \"thindielectric\" ] \"float eta\" [ " + num(eta) + " ]\n";
      }
      parts.push_back({n, wTrans});
    }
    if (wMetal > 0.0f) {
      const std::string n = partName("metal");
      // "reflectance": pbrt fits eta/k to this normal-incidence reflectance (glTF's F0).
      const std::string refl = reflectance(index, m);
      m_out += "MakeNamedMaterial \"" + n + "\" \"string type\" [ \"conductor\" ] " + refl + " " +
               rough + "\n";
      parts.push_back({n, wMetal});
    }
    // Fold the parts left to right: pbrt's mix picks materials[1] with probability "amount".
    std::string acc = parts[0].name;
    float accWeight = parts[0].weight;
    for (size_t k = 1; k < parts.size(); ++k) {
      const float total = accWeight + parts[k].weight;
      const std::string n = (k + 1 == parts.size()) ? name : name + "::mix" + std::to_string(k);
      m_out += "MakeNamedMaterial \"" + n +
               "\" \"string type\" [ \"mix\" ] \"string materials\" [ \"" + acc + "\" \"" +
               parts[k].name + "\" ] \"float amount\" [ " + num(parts[k].weight / total) + " ]\n";
      acc = n;
      accWeight = total;
    }
  }

  void shapes() {
    for (size_t i = 0; i < m_scene.instances.size(); ++i) {
      const Instance& inst = m_scene.instances[i];
      const Mesh& mesh = m_scene.meshes.at(inst.mesh);
      for (size_t g = 0; g < mesh.geometries.size(); ++g) {
        const Geometry& geo = mesh.geometries[g];
        const std::string object = "instance " + std::to_string(i) + " '" + inst.name +
                                   "' (mesh '" + mesh.name + "', geometry " + std::to_string(g) +
                                   ")";
        if (geo.material >= m_names.size())
          fail(object, "material " + std::to_string(geo.material) + " does not exist");
        const MaterialNames& names = m_names[geo.material];
        const Material& mat = m_scene.materials[geo.material];
        m_out += comment(object);
        m_out += "AttributeBegin\n";
        m_out += "  NamedMaterial \"" + names.material + "\"\n";
        // Inside the glass: its medium; outside: the scene's (vacuum, as the camera's).
        if (!names.medium.empty()) m_out += "  MediumInterface \"" + names.medium + "\" \"\"\n";
        if (names.emissive) {
          // Lambertian radiance emissive * emissiveStrength from the front face, both when
          // double-sided. pbrt-v4 orients a triangle by its winding and the transform's
          // handedness, as the baker does, then toward the exported vertex normals: the same
          // face wherever the glTF's normals agree with its winding.
          const glm::vec3 le = emittedRadiance(mat.params);
          m_out += "  AreaLightSource \"diffuse\" \"rgb L\" [ " + vec(le) +
                   " ] \"bool twosided\" [ " + (mat.params.doubleSided ? "true" : "false") + " ]\n";
        }
        m_out += "  ConcatTransform [";
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r) {
            const float v = inst.transform[c][r];
            if (!std::isfinite(v)) fail(object, "non-finite instance transform");
            m_out += " " + num(v);
          }
        m_out += " ]\n";
        mesh3(object, geo);
        m_out += "AttributeEnd\n";
      }
    }
  }

  void mesh3(const std::string& object, const Geometry& geo) {
    if (geo.indices.size() % 3 != 0 || geo.indices.empty())
      fail(object, std::to_string(geo.indices.size()) + " indices, not a positive multiple of 3");
    m_out += "  Shape \"trianglemesh\"\n    \"integer indices\" [";
    for (size_t k = 0; k < geo.indices.size(); ++k) {
      if (geo.indices[k] >= geo.positions.size())
        fail(object, "index " + std::to_string(geo.indices[k]) + " >= vertex count " +
                         std::to_string(geo.positions.size()));
      m_out += (k % 24 == 0 ? "\n      " : " ") + std::to_string(geo.indices[k]);
    }
    m_out += " ]\n    \"point3 P\" [";
    for (size_t k = 0; k < geo.positions.size(); ++k) {
      if (!finite(geo.positions[k])) fail(object, "vertex " + std::to_string(k) + " is not finite");
      m_out += (k % 4 == 0 ? "\n      " : "  ") + vec(geo.positions[k]);
    }
    m_out += " ]\n";
    if (geo.normals.size() == geo.positions.size()) {
      m_out += "    \"normal N\" [";
      for (size_t k = 0; k < geo.normals.size(); ++k)
        m_out += (k % 4 == 0 ? "\n      " : "  ") + vec(geo.normals[k]);
      m_out += " ]\n";
    }
    if (geo.uvs.size() == geo.positions.size()) {
      // glTF's v = 0 is the image's top row, pbrt's the bottom.
      m_out += "    \"point2 uv\" [";
      for (size_t k = 0; k < geo.uvs.size(); ++k)
        m_out +=
            (k % 6 == 0 ? "\n      " : "  ") + num(geo.uvs[k].x) + " " + num(1.0f - geo.uvs[k].y);
      m_out += " ]\n";
    }
  }

  const Scene& m_scene;
  const PbrtExportOptions& m_options;
  fs::path m_output;
  const std::vector<std::optional<fs::path>>& m_images;
  std::string m_out;
  std::vector<std::string> m_warnings;
  std::vector<MaterialNames> m_names;
  size_t m_reflectanceOf = std::numeric_limits<size_t>::max();
  std::string m_reflectance;
};

}  // namespace

PbrtExport exportPbrt(const Scene& scene, const PbrtExportOptions& options,
                      const fs::path& outputPath,
                      const std::vector<std::optional<fs::path>>& imageFiles) {
  return Exporter(scene, options, outputPath, imageFiles).run();
}

}  // namespace caustics::bake
