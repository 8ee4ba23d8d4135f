// RAII around Embree 3: one device and one scene of all world-space triangles, for shadow rays.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <embree3/rtcore.h>

#include "alpha_test.h"
#include "caustics/bake/scene.h"

namespace caustics::bake::detail {

// One (instance, geometry) pair transformed to world space. Positions are the float triangles
// Embree intersects; sampling reads the very same floats so that a sample lies on the surface
// the shadow ray starts from.
struct WorldGeometry {
  uint32_t instance = 0;
  uint32_t geometry = 0;
  // 3 floats per vertex plus one padding float: Embree reads the last vertex with a 16-byte load.
  std::vector<float> xyz;
  glm::vec3 vertex(uint32_t i) const { return {xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2]}; }
};

class OccluderScene {
 public:
  // Every geometry with triangles becomes one Embree triangle mesh that shares `world`'s vertex
  // arrays and the scene's index arrays; both must outlive this object. Alpha coverage
  // (alpha_test.h): a Transparent material's geometries are left out, a Tested one's get an
  // Embree filter function that lets shadow rays through where the material's alpha passes.
  OccluderScene(const Scene& scene, const std::vector<WorldGeometry>& world, uint32_t threads);
  ~OccluderScene();
  OccluderScene(const OccluderScene&) = delete;
  OccluderScene& operator=(const OccluderScene&) = delete;

  RTCScene handle() const { return m_scene.get(); }
  // Throws BakeError if Embree reported an error since the last check.
  void check(const char* operation) const;

 private:
  struct ErrorSink;
  struct DeviceDeleter {
    void operator()(RTCDevice d) const { rtcReleaseDevice(d); }
  };
  struct SceneDeleter {
    void operator()(RTCScene s) const { rtcReleaseScene(s); }
  };
  std::filesystem::path m_file;
  // Declared before the device: Embree may call the sink until the device is released.
  std::unique_ptr<ErrorSink> m_errors;
  std::unique_ptr<RTCDeviceTy, DeviceDeleter> m_device;
  std::unique_ptr<RTCSceneTy, SceneDeleter> m_scene;
  // The filter functions' user data, one per alpha-tested geometry (reserved up front: Embree
  // holds pointers into it).
  std::vector<AlphaTest> m_alphaTests;
};

}  // namespace caustics::bake::detail
