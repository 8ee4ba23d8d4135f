#include "caustics/scenes/scenes.h"

#include <unistd.h>

#include <array>
#include <system_error>
#include <utility>

#include "scene_catalog.h"

namespace caustics::scenes {

namespace detail {

Material clearGlass(const std::string& name, double thickness) {
  Material m;
  m.name = name;
  m.baseColor = {1.0, 1.0, 1.0, 1.0};
  m.metallic = 0.0;
  m.roughness = 0.0;
  m.transmission = 1.0;
  m.ior = 1.5;
  m.volume = Material::Volume{thickness, std::nullopt, std::nullopt};
  m.specular = Material::Specular{};
  return m;
}

Material polishedMetal(const std::string& name, const glm::dvec3& color, double roughness) {
  Material m;
  m.name = name;
  m.baseColor = {color, 1.0};
  m.metallic = 1.0;
  m.roughness = roughness;
  return m;
}

Material diffuse(const std::string& name, const glm::dvec3& color) {
  Material m;
  m.name = name;
  m.baseColor = {color, 1.0};
  m.metallic = 0.0;
  m.roughness = 1.0;
  return m;
}

GeneratedScene finishScene(const std::string& name, GltfBuilder&& builder) {
  GeneratedScene scene;
  scene.name = name;
  scene.stats = builder.stats();
  scene.model = std::move(builder).finish();
  return scene;
}

}  // namespace detail

namespace {

constexpr std::array<std::string_view, 6> kSceneNames = {
    "glass_sphere", "metal_ring", "cornell_box", "atrium", "pool", "glass_sphere_mirror"};

}  // namespace

void validateOptions(const GeneratorOptions& options) {
  if (options.atriumTriangles == 0 || options.atriumTriangles > kMaxAtriumTriangles) {
    throw SceneError("--atrium-triangles " + std::to_string(options.atriumTriangles) +
                     " is out of range [1, " + std::to_string(kMaxAtriumTriangles) + "]");
  }
  if (options.atriumLights < kAtriumBaseLights || options.atriumLights > kMaxAtriumLights) {
    throw SceneError("--atrium-lights " + std::to_string(options.atriumLights) +
                     " is out of range [" + std::to_string(kAtriumBaseLights) + ", " +
                     std::to_string(kMaxAtriumLights) + "]");
  }
  if (!(options.glassSphereAreaLight >= 0.0 && options.glassSphereAreaLight <= 1.0)) {
    throw SceneError("--glass-sphere-area-light " + std::to_string(options.glassSphereAreaLight) +
                     " is out of range [0, 1] m");
  }
  if (options.atriumCulledLights < 0 || options.atriumCulledLights > kMaxAtriumLights) {
    throw SceneError("--atrium-culled-lights " + std::to_string(options.atriumCulledLights) +
                     " is out of range [0, " + std::to_string(kMaxAtriumLights) + "]");
  }
}

std::span<const std::string_view> sceneNames() {
  return kSceneNames;
}

GeneratedScene generateScene(std::string_view name, const GeneratorOptions& options) {
  validateOptions(options);
  if (name == "glass_sphere") return detail::buildGlassSphere(options);
  if (name == "metal_ring") return detail::buildMetalRing();
  if (name == "cornell_box") return detail::buildCornellBox();
  if (name == "atrium") return detail::buildAtrium(options);
  if (name == "pool") return detail::buildPool();
  if (name == "glass_sphere_mirror") return detail::buildGlassSphereMirror();
  std::string known;
  for (std::string_view n : kSceneNames)
    known += (known.empty() ? "" : ", ") + std::string(n);
  throw SceneError("unknown scene '" + std::string(name) + "' (known: " + known + ", all)");
}

std::filesystem::path writeScene(const GeneratedScene& scene, const std::filesystem::path& outDir) {
  namespace fs = std::filesystem;
  const fs::path sceneDir = outDir / scene.name;
  std::error_code ec;
  fs::create_directories(sceneDir, ec);
  if (ec) {
    throw SceneError("cannot create output folder '" + sceneDir.string() + "': " + ec.message());
  }
  const std::string gltfName = scene.name + ".gltf";
  const std::string binName = scene.name + ".bin";
  if (scene.model.buffers.size() != 1 || scene.model.buffers[0].uri != binName) {
    throw SceneError("scene '" + scene.name + "': expected one buffer named '" + binName + "'");
  }

  // Stage both files next to their destination (same file system, so rename is atomic), then
  // move the .bin before the .gltf that refers to it.
  const fs::path staging = sceneDir / (".staging-" + scene.name + "-" + std::to_string(::getpid()));
  fs::remove_all(staging, ec);
  fs::create_directory(staging, ec);
  if (ec) {
    throw SceneError("cannot create staging folder '" + staging.string() + "': " + ec.message());
  }
  auto cleanup = [&] {
    std::error_code ignored;
    fs::remove_all(staging, ignored);
  };
  try {
    tinygltf::TinyGLTF writer;
    const fs::path stagedGltf = staging / gltfName;
    const fs::path stagedBin = staging / binName;
    const bool ok = writer.WriteGltfSceneToFile(&scene.model, stagedGltf.string(),
                                                /*embedImages=*/false, /*embedBuffers=*/false,
                                                /*prettyPrint=*/true, /*writeBinary=*/false);
    if (!ok) throw SceneError("tinygltf failed to write '" + stagedGltf.string() + "'");
    // tinygltf does not check its writes; sizes tell a short write (e.g. a full disk).
    const uintmax_t binSize = fs::file_size(stagedBin, ec);
    if (ec || binSize != scene.model.buffers[0].data.size()) {
      throw SceneError("short write of '" + stagedBin.string() +
                       "': " + std::to_string(ec ? 0 : binSize) + " of " +
                       std::to_string(scene.model.buffers[0].data.size()) + " bytes");
    }
    const uintmax_t gltfSize = fs::file_size(stagedGltf, ec);
    if (ec || gltfSize == 0) throw SceneError("failed to write '" + stagedGltf.string() + "'");
    fs::rename(stagedBin, sceneDir / binName, ec);
    if (!ec) fs::rename(stagedGltf, sceneDir / gltfName, ec);
    if (ec) {
      throw SceneError("cannot move '" + scene.name + "' into '" + sceneDir.string() +
                       "': " + ec.message());
    }
  } catch (const fs::filesystem_error& e) {
    cleanup();
    throw SceneError(std::string("writing scene '") + scene.name + "': " + e.what());
  } catch (...) {
    cleanup();
    throw;
  }
  cleanup();
  return sceneDir / gltfName;
}

}  // namespace caustics::scenes
