#include "caustics/bake/baker.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <sstream>

#include "caustics/bake/emitters.h"
#include "caustics/bake/error.h"
#include "caustics/bake/import.h"
#include "caustics/bake/morton.h"
#include "caustics/formats/package_io.h"

namespace caustics::bake {
namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

formats::Vec3 toVec3(const glm::vec3& v) {
  return {v.x, v.y, v.z};
}

formats::Mat4 toMat4(const glm::mat4& m) {
  formats::Mat4 out{};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      out[static_cast<size_t>(c * 4 + r)] = m[c][r];
  return out;
}

// Same value in VkGeometryInstanceFlagBitsKHR (TRIANGLE_FACING_CULL_DISABLE) and
// D3D12_RAYTRACING_INSTANCE_FLAGS (TRIANGLE_CULL_DISABLE): glass and mirrors are hit from both
// sides, so no instance is back-face culled.
constexpr uint32_t kInstanceFlagCullDisable = 0x1;

uint8_t instanceMask(const Scene& scene, const Instance& inst) {
  uint8_t mask = 0;
  for (const Geometry& g : scene.meshes[inst.mesh].geometries) {
    formats::MaterialClass cls = scene.materials[g.material].cls;
    if (cls != formats::MaterialClass::Specular) mask |= formats::kMaskDiffuse;
    if (cls != formats::MaterialClass::Diffuse) mask |= formats::kMaskSpecular;
  }
  return mask;
}

const char* reasonName(uint32_t bit) {
  switch (bit) {
    case formats::kReasonRough:
      return "rough";
    case formats::kReasonMetal:
      return "metal";
    case formats::kReasonTransmissive:
      return "transmissive";
    case formats::kReasonDielectricSpecular:
      return "dielectric_specular";
    case formats::kReasonDiffuseBase:
      return "diffuse_base";
    case formats::kReasonNoSpecular:
      return "no_specular";
    case formats::kReasonTextureScaled:
      return "texture_scaled";
    case formats::kReasonClearcoat:
      return "clearcoat";
    default:
      return "unknown";
  }
}

nlohmann::json reasonList(uint32_t reasons) {
  nlohmann::json list = nlohmann::json::array();
  for (uint32_t bit = 1; bit != 0 && bit <= reasons; bit <<= 1)
    if (reasons & bit) list.push_back(reasonName(bit));
  return list;
}

}  // namespace

std::string relativeToGltf(const Scene& scene, const std::filesystem::path& file) {
  // Both sides absolute: a rig given relative to the working directory must still be recorded
  // relative to the glTF's folder, which is where checkSourceCurrent resolves it.
  const std::filesystem::path base = std::filesystem::absolute(scene.gltfPath).parent_path();
  const std::filesystem::path rel =
      std::filesystem::absolute(file).lexically_normal().lexically_relative(
          base.lexically_normal());
  return (rel.empty() ? file : rel).generic_string();
}

formats::SourceIdentity sourceIdentity(const Scene& scene, const std::string& bakerVersion) {
  formats::SourceIdentity id;
  id.gltfPath = scene.gltfPath.generic_string();
  id.bakerVersion = bakerVersion;
  for (const std::filesystem::path& file : scene.sourceFiles) {
    formats::SourceFile sf;
    sf.path = relativeToGltf(scene, file);
    sf.hash = formats::hashFile(file, &sf.size);
    id.files.push_back(std::move(sf));
  }
  id.combinedHash = formats::combinedSourceHash(id.files);
  return id;
}

formats::Package buildPackage(const Scene& scene, const VisibilityResult& visibility,
                              const LayoutResult& layouts) {
  formats::Package pkg;

  for (const Material& m : scene.materials)
    pkg.materials.push_back({m.name, m.cls, m.reasons, m.params});

  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    const LightVisibility& vis = visibility.lights.at(i);
    formats::LightRecord r;
    r.name = l.name;
    r.type = l.type;
    r.color = toVec3(l.color);
    r.intensity = l.intensity;
    r.range = l.range;
    r.innerConeAngle = l.innerConeAngle;
    r.outerConeAngle = l.outerConeAngle;
    r.position = toVec3(l.position);
    r.direction = toVec3(l.direction);
    r.angularDiameter = l.type == formats::LightType::Directional ? l.angularDiameter : 0.0f;
    if (l.type == formats::LightType::Area) {
      r.emitterInstance = l.emitterInstance;
      r.emitterGeometry = l.emitterGeometry;
      r.area = l.area;
      r.radius = l.radius;
      r.twoSided = l.twoSided;
    }
    r.culled = vis.cull != formats::CullReason::None;
    r.cullReason = vis.cull;
    r.specularFluxShare = vis.specularFluxShare;
    r.visibleSpecularInstances = static_cast<uint32_t>(vis.visibleInstances.size());
    pkg.lights.push_back(std::move(r));
  }

  pkg.textureArrays = layouts.textureArrays;
  pkg.lightViews = layouts.views;

  for (const SpecularInstance& s : visibility.specularInstances)
    pkg.specularInstances.push_back({s.instance, toVec3(s.boundsMin), toVec3(s.boundsMax), s.cls});

  for (size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& inst = scene.instances[i];
    pkg.instances.push_back({inst.name, inst.mesh, toMat4(inst.transform)});
    formats::AsInstanceRecord as{};
    // 3x4 row-major: row r holds the r-th row of the affine object -> world matrix.
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 4; ++c)
        as.transform[r][c] = inst.transform[c][r];
    as.instanceCustomIndex = static_cast<uint32_t>(i) & 0xFFFFFFu;
    as.mask = instanceMask(scene, inst);
    as.instanceShaderBindingTableRecordOffset = 0;
    as.flags = kInstanceFlagCullDisable;
    as.accelerationStructureReference = inst.mesh;  // the runtime patches in the BLAS address
    pkg.asInstances.push_back(as);
  }

  for (const Mesh& mesh : scene.meshes) {
    formats::MeshRecord mr;
    mr.name = mesh.name;
    for (const Geometry& g : mesh.geometries) {
      formats::GeometryRecord gr;
      gr.material = g.material;
      gr.firstVertex = static_cast<uint32_t>(pkg.vertices.size());
      gr.vertexCount = static_cast<uint32_t>(g.positions.size());
      gr.firstIndex = static_cast<uint32_t>(pkg.indices.size());
      gr.indexCount = static_cast<uint32_t>(g.indices.size());
      gr.closed = g.closed;
      glm::vec3 lo(INFINITY), hi(-INFINITY);
      for (size_t v = 0; v < g.positions.size(); ++v) {
        formats::Vertex vx;
        vx.position = toVec3(g.positions[v]);
        if (v < g.normals.size()) vx.normal = toVec3(g.normals[v]);
        if (v < g.uvs.size()) vx.uv = {g.uvs[v].x, g.uvs[v].y};
        pkg.vertices.push_back(vx);
        lo = glm::min(lo, g.positions[v]);
        hi = glm::max(hi, g.positions[v]);
      }
      if (g.positions.empty()) lo = hi = glm::vec3(0.0f);
      gr.boundsMin = toVec3(lo);
      gr.boundsMax = toVec3(hi);
      pkg.indices.insert(pkg.indices.end(), g.indices.begin(), g.indices.end());
      mr.geometries.push_back(gr);
    }
    pkg.meshes.push_back(std::move(mr));
  }

  for (const Camera& c : scene.cameras)
    pkg.cameras.push_back({c.name, toMat4(c.transform), c.yfov, c.aspect, c.znear, c.zfar});

  const Environment& env = scene.environment;
  pkg.environment.color = toVec3(env.color);
  pkg.environment.intensity = env.intensity;
  pkg.environment.image = env.image.empty() ? std::string() : relativeToGltf(scene, env.image);
  pkg.environment.ambient = env.ambient;
  return pkg;
}

namespace {

nlohmann::json buildReport(const Scene& scene, const formats::Package& pkg,
                           const CleanupReport& cleanup, const nlohmann::json& timings,
                           const std::vector<std::string>& warnings) {
  using nlohmann::json;
  uint64_t triangles = 0;
  for (const formats::MeshRecord& m : pkg.meshes)
    for (const formats::GeometryRecord& g : m.geometries)
      triangles += g.indexCount / 3;

  json report;
  report["scene"] = {{"path", scene.gltfPath.generic_string()},
                     {"source_hash", pkg.source.combinedHash},
                     {"meshes", pkg.meshes.size()},
                     {"instances", pkg.instances.size()},
                     {"triangles", triangles},
                     {"vertices", pkg.vertices.size()},
                     {"cameras", pkg.cameras.size()},
                     {"specular_instances", pkg.specularInstances.size()}};

  json materials = json::array();
  auto range = [](glm::vec2 r) { return json::array({r.x, r.y}); };
  for (size_t i = 0; i < pkg.materials.size(); ++i) {
    const formats::MaterialRecord& m = pkg.materials[i];
    const Material& sm = scene.materials[i];
    const formats::MaterialParams& p = m.params;
    // The ranges are what classification read: factor times the texture's extremes.
    materials.push_back({{"name", m.name},
                         {"class", formats::toString(m.cls)},
                         {"reasons", reasonList(m.reasons)},
                         {"roughness", p.roughness},
                         {"metallic", p.metallic},
                         {"transmission", p.transmission},
                         {"roughness_range", range(sm.roughnessBounds())},
                         {"metallic_range", range(sm.metallicBounds())},
                         {"transmission_range", range(sm.transmissionBounds())},
                         {"ior", p.ior},
                         {"specular", p.specularFactor},
                         {"clearcoat_range", range(sm.clearcoatBounds())},
                         {"clearcoat_roughness_range", range(sm.clearcoatRoughnessBounds())},
                         {"alpha_mode", formats::toString(p.alphaMode)},
                         {"alpha_cutoff", p.alphaCutoff},
                         {"alpha_texture", sm.alphaTexture.has_value()},
                         {"dispersion", p.dispersion}});
  }
  report["materials"] = std::move(materials);

  json lights = json::array();
  for (size_t i = 0; i < pkg.lights.size(); ++i) {
    const formats::LightRecord& l = pkg.lights[i];
    json entry = {{"name", l.name},
                  {"type", formats::toString(l.type)},
                  {"intensity", l.intensity},
                  {"culled", l.culled},
                  {"reason", formats::toString(l.cullReason)},
                  {"specular_flux_share", l.specularFluxShare},
                  {"visible_specular_instances", l.visibleSpecularInstances}};
    if (l.type == formats::LightType::Directional) entry["angular_diameter"] = l.angularDiameter;
    if (l.type == formats::LightType::Area) {
      // Power per channel: pi L A (times 2 two-sided), L = color * intensity (docs/bake.md).
      const double perRadiance = areaLightPowerPerRadiance(scene.lights[i]);
      json power = json::array();
      for (float c : l.color)
        power.push_back(static_cast<double>(c) * static_cast<double>(l.intensity) * perRadiance);
      uint32_t views = 0;
      for (const formats::LightViewRecord& v : pkg.lightViews)
        views += v.light == i ? 1u : 0u;
      entry["emitter"] = {{"instance", l.emitterInstance},
                          {"instance_name", pkg.instances.at(l.emitterInstance).name},
                          {"geometry", l.emitterGeometry}};
      entry["area"] = l.area;
      entry["radius"] = l.radius;
      entry["two_sided"] = l.twoSided;
      entry["power"] = std::move(power);
      entry["views"] = views;
    }
    lights.push_back(std::move(entry));
  }
  report["lights"] = std::move(lights);
  const formats::EnvironmentRecord& env = pkg.environment;
  report["environment"] = {{"color", env.color},
                           {"intensity", env.intensity},
                           {"image", env.image},
                           {"ambient", env.ambient}};

  json arrays = json::array();
  for (const formats::TextureArrayRecord& a : pkg.textureArrays)
    arrays.push_back({{"resolution", a.resolution}, {"layers", a.layers}});
  json views = json::array();
  for (const formats::LightViewRecord& v : pkg.lightViews) {
    views.push_back({{"light", v.light},
                     {"light_name", pkg.lights.at(v.light).name},
                     {"projection", formats::toString(v.projection)},
                     {"resolution", v.resolution},
                     {"texture_array", v.textureArray},
                     {"layer", v.layer},
                     {"specular_instances", v.instances},
                     {"ray_budget", v.rayBudget}});
  }
  report["layouts"] = {{"texture_arrays", std::move(arrays)}, {"views", std::move(views)}};

  json meshes = json::array();
  for (const GeometryReport& g : cleanup.geometries) {
    meshes.push_back({{"name", g.mesh},
                      {"geometry", g.geometry},
                      {"welded_vertices", g.weldedVertices},
                      {"removed_triangles", g.degenerateTriangles},
                      {"normals_computed", g.normalsComputed},
                      {"closed", g.closed},
                      {"consistently_oriented", g.consistentlyOriented},
                      {"warnings", g.warnings}});
  }
  report["meshes"] = std::move(meshes);
  report["removed_triangles"] = cleanup.removedTriangles;
  report["timings_ms"] = timings;
  report["warnings"] = warnings;
  return report;
}

}  // namespace

BakeResult bakeScene(const BakeOptions& options) {
  const auto tTotal = Clock::now();
  constexpr int kStages = 9;
  auto stage = [&](int i, std::string_view name) {
    if (options.progress) options.progress(i, kStages, name);
  };
  nlohmann::json timings = nlohmann::json::object();
  auto timed = [&](int i, const char* name, auto&& fn) {
    stage(i, name);
    const auto t0 = Clock::now();
    fn();
    timings[name] = msSince(t0);
  };

  Scene scene;
  timed(0, "import", [&] { scene = importGltf(options.input); });
  timed(1, "rig", [&] {
    if (!options.rig.empty()) applyRig(scene, options.rig);
  });
  CleanupReport cleanup;
  timed(2, "cleanup", [&] { cleanup = cleanMeshes(scene, options.cleanup); });
  timed(3, "classify", [&] { classifyMaterials(scene, options.classify); });
  timed(4, "morton", [&] { mortonSortTriangles(scene); });
  // After cleanup (which may drop geometries and instances) and Morton order: the emitter
  // indices are the package's.
  timed(5, "area_lights", [&] { addAreaLights(scene); });

  std::vector<std::string> warnings = scene.warnings;
  if (scene.lights.empty())
    warnings.push_back(options.input.string() +
                       ": the scene has no lights: nothing to cull or lay out (add lights with "
                       "--rig)");

  VisibilityResult visibility;
  timed(6, "visibility", [&] { visibility = computeVisibility(scene, options.visibility); });
  LayoutResult layouts;
  timed(7, "layout", [&] { layouts = fitLayouts(scene, visibility, options.layout); });

  BakeResult result;
  timed(8, "package", [&] {
    result.package = buildPackage(scene, visibility, layouts);
    result.package.source = sourceIdentity(scene, kBakerVersion);
  });
  timings["total"] = msSince(tTotal);
  result.report = buildReport(scene, result.package, cleanup, timings, warnings);
  result.warnings = std::move(warnings);
  return result;
}

std::string depfileText(const std::filesystem::path& output,
                        const std::vector<std::filesystem::path>& dependencies) {
  // Make's rules: spaces are escaped with '\', '$' doubles, '#' is escaped.
  auto escape = [](const std::string& s) {
    std::string out;
    for (char ch : s) {
      if (ch == ' ' || ch == '#' || ch == '\\') out += '\\';
      if (ch == '$') out += '$';
      out += ch;
    }
    return out;
  };
  std::string text = escape(output.generic_string()) + ":";
  for (const std::filesystem::path& d : dependencies)
    text += " \\\n  " + escape(d.generic_string());
  text += "\n";
  return text;
}

std::string reportSummary(const nlohmann::json& report) {
  std::ostringstream os;
  const auto& s = report.at("scene");
  os << "  scene      " << s.at("path").get<std::string>() << ": " << s.at("triangles")
     << " triangles, " << s.at("meshes") << " meshes, " << s.at("instances") << " instances ("
     << report.at("removed_triangles") << " degenerate triangles removed)\n";
  std::array<int, 3> counts{0, 0, 0};
  for (const auto& m : report.at("materials")) {
    const std::string cls = m.at("class").get<std::string>();
    counts[cls == "specular" ? 1 : cls == "mixed" ? 2 : 0]++;
  }
  os << "  materials  " << counts[1] << " specular, " << counts[2] << " mixed, " << counts[0]
     << " diffuse\n";
  int culled = 0, area = 0;
  std::string culledNames;
  for (const auto& l : report.at("lights")) {
    area += l.at("type").get<std::string>() == "area" ? 1 : 0;
    if (!l.at("culled").get<bool>()) continue;
    ++culled;
    culledNames +=
        (culledNames.empty() ? "" : ", ") +
        ("'" + l.at("name").get<std::string>() + "' (" + l.at("reason").get<std::string>() + ")");
  }
  os << "  lights     " << report.at("lights").size() << " (" << area << " area, " << culled
     << " culled" << (culled ? ": " + culledNames : std::string()) << ")\n";
  const auto& env = report.at("environment");
  std::ostringstream radiance;  // color x intensity, as the runtime multiplies them
  radiance << "(" << env.at("color").at(0).get<double>() << ", "
           << env.at("color").at(1).get<double>() << ", " << env.at("color").at(2).get<double>()
           << ") x " << env.at("intensity").get<double>();
  bool black = !(env.at("intensity").get<double>() > 0.0);
  if (!black) {
    black = true;
    for (const auto& c : env.at("color"))
      black = black && !(c.get<double>() > 0.0);
  }
  const std::string image = env.at("image").get<std::string>();
  const double ambient = env.at("ambient").get<double>();
  os << "  environment "
     << (black ? std::string("none") : (image.empty() ? "constant" : image) + " " + radiance.str())
     << ", ambient " << ambient << (ambient > 0.0 ? " (non-physical fill)" : "") << "\n";
  const auto& layouts = report.at("layouts");
  uint64_t rays = 0;
  for (const auto& v : layouts.at("views"))
    rays += v.at("ray_budget").get<uint64_t>();
  os << "  layouts    " << layouts.at("views").size() << " views in "
     << layouts.at("texture_arrays").size() << " texture arrays (";
  bool first = true;
  for (const auto& a : layouts.at("texture_arrays")) {
    os << (first ? "" : ", ") << a.at("resolution") << "^2 x" << a.at("layers");
    first = false;
  }
  os << "), " << rays << " rays per frame\n";
  os << "  warnings   " << report.at("warnings").size() << "\n";
  os << "  time       "
     << static_cast<int64_t>(std::lround(report.at("timings_ms").at("total").get<double>()))
     << " ms\n";
  return os.str();
}

}  // namespace caustics::bake
