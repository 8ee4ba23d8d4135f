#include "scene_source.h"

#include <chrono>
#include <stdexcept>

#include "caustics/bake/baker.h"
#include "caustics/bake/import.h"
#include "caustics/formats/package_io.h"

namespace fs = std::filesystem;

namespace caustics::viewer {

std::string packageStaleness(const formats::Package& package, const fs::path& gltf) {
  if (!package.source.files.empty() &&
      fs::path(package.source.files.front().path).filename() != gltf.filename()) {
    return "it was baked from '" + package.source.files.front().path + "', not from " +
           gltf.string();
  }
  return formats::checkSourceCurrent(package.source, gltf.parent_path());
}

fs::path recordedRig(const formats::Package& package, const fs::path& gltf) {
  const auto& files = package.source.files;
  if (files.size() < 2 || fs::path(files.back().path).extension() != ".json") return {};
  return gltf.parent_path() / fs::path(files.back().path);
}

formats::Package bakePackage(const fs::path& gltf, const fs::path& rig) {
  bake::BakeOptions options;
  options.input = gltf;
  options.rig = rig;
  return bake::bakeScene(options).package;
}

LoadedPackage loadOrBake(const SceneSource& source,
                         const std::function<void(const std::string&)>& warn) {
  if (!fs::exists(source.gltf)) {
    throw std::runtime_error(source.gltf.string() + ": glTF file not found");
  }
  if (!source.rig.empty() && !fs::exists(source.rig)) {
    throw std::runtime_error(source.rig.string() + ": rig file not found");
  }
  LoadedPackage out;
  out.rig = source.rig;
  if (!source.package.empty()) {
    if (!fs::exists(source.package)) {
      throw std::runtime_error(source.package.string() + ": package file not found");
    }
    formats::Package p = formats::readPackage(source.package);
    if (out.rig.empty()) out.rig = recordedRig(p, source.gltf);
    out.staleReason = packageStaleness(p, source.gltf);
    if (out.staleReason.empty()) {
      out.package = std::move(p);
      return out;
    }
    warn("package " + source.package.string() + " is stale: " + out.staleReason +
         "; re-baking in memory (re-bake it with caustics-bake to skip this)");
    if (!out.rig.empty() && !fs::exists(out.rig)) out.rig.clear();
  }
  const auto start = std::chrono::steady_clock::now();
  out.package = bakePackage(source.gltf, out.rig);
  out.bakeSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.baked = true;
  return out;
}

BoundsFrame gltfBoundsFrame(const fs::path& gltf) {
  const bake::Scene scene = bake::importGltf(gltf);
  glm::dvec3 lo(std::numeric_limits<double>::max()), hi(-std::numeric_limits<double>::max());
  bool any = false;
  for (const bake::Instance& inst : scene.instances) {
    const glm::dmat4 m(inst.transform);
    for (const bake::Geometry& g : scene.meshes.at(inst.mesh).geometries) {
      for (const glm::vec3& p : g.positions) {
        const glm::dvec3 w = glm::dvec3(m * glm::dvec4(glm::dvec3(p), 1.0));
        lo = glm::min(lo, w);
        hi = glm::max(hi, w);
        any = true;
      }
    }
  }
  BoundsFrame f;
  if (any) {
    f.center = 0.5 * (lo + hi);
    f.radius = 0.5 * glm::length(hi - lo);
  }
  if (!(f.radius > 0.0)) f.radius = 1.0;
  return f;
}

nlohmann::json rigWithMovedLights(const nlohmann::json& base,
                                  const std::map<std::string, glm::vec3>& positions,
                                  const BoundsFrame& frame) {
  nlohmann::json rig = base.is_null() ? nlohmann::json{{"version", 1}} : base;
  const bool bounds = rig.contains("units") && rig["units"] == "bounds";
  if (!rig.contains("lights")) rig["lights"] = nlohmann::json::array();
  for (const auto& [name, world] : positions) {
    if (name.empty()) {
      throw std::invalid_argument("a light without a name cannot be moved by a rig override");
    }
    const glm::dvec3 p =
        bounds ? (glm::dvec3(world) - frame.center) / frame.radius : glm::dvec3(world);
    const nlohmann::json pos = {p.x, p.y, p.z};
    bool found = false;
    for (auto& light : rig["lights"]) {
      if (light.value("name", std::string()) == name) {
        light["position"] = pos;
        found = true;
      }
    }
    if (!found) rig["lights"].push_back({{"name", name}, {"position", pos}});
  }
  return rig;
}

}  // namespace caustics::viewer
