#include "occluder_scene.h"

#include <mutex>

#include "caustics/bake/error.h"

namespace caustics::bake::detail {
namespace {

// Embree's filter callback for alpha-tested geometry (occlusion and intersection rays alike):
// a hit where the material's alpha lets light through is rejected, so traversal goes on.
// Pure reads of immutable data: safe from any thread.
void alphaFilter(const RTCFilterFunctionNArguments* args) {
  const auto* test = static_cast<const AlphaTest*>(args->geometryUserPtr);
  for (unsigned i = 0; i < args->N; ++i) {
    if (args->valid[i] != -1) continue;
    const unsigned triangle = RTCHitN_primID(args->hit, args->N, i);
    const float u = RTCHitN_u(args->hit, args->N, i);
    const float v = RTCHitN_v(args->hit, args->N, i);
    if (test->passes(triangle, u, v)) args->valid[i] = 0;
  }
}

}  // namespace

// Embree reports errors through a C callback (possibly from its worker threads); we keep the first
// one and turn it into a BakeError at the next check, never throwing through Embree's frames.
struct OccluderScene::ErrorSink {
  std::mutex mutex;
  std::string message;
  static void callback(void* user, RTCError code, const char* text) {
    auto* sink = static_cast<ErrorSink*>(user);
    std::lock_guard lock(sink->mutex);
    if (sink->message.empty()) {
      sink->message = "RTCError " + std::to_string(static_cast<int>(code)) + ": " +
                      (text ? text : "(no message)");
    }
  }
};

OccluderScene::OccluderScene(const Scene& scene, const std::vector<WorldGeometry>& world,
                             uint32_t threads)
    : m_file(scene.gltfPath), m_errors(std::make_unique<ErrorSink>()) {
  // Embree's BVH builder uses TBB; cap it at the caller's thread count like our own workers.
  const std::string config = "threads=" + std::to_string(threads) + ",verbose=0";
  m_device.reset(rtcNewDevice(config.c_str()));
  if (!m_device) {
    throw BakeError(m_file, "Embree",
                    "rtcNewDevice(\"" + config + "\") failed: RTCError " +
                        std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))));
  }
  rtcSetDeviceErrorFunction(m_device.get(), &ErrorSink::callback, m_errors.get());

  m_scene.reset(rtcNewScene(m_device.get()));
  check("rtcNewScene");
  if (!m_scene) throw BakeError(m_file, "Embree", "rtcNewScene returned null");
  // Robust traversal: watertight triangle tests and conservative box tests, so a shadow ray
  // between two adjacent triangles cannot leak through their shared edge.
  rtcSetSceneFlags(m_scene.get(), RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(m_scene.get(), RTC_BUILD_QUALITY_MEDIUM);

  m_alphaTests.reserve(world.size());
  bool filterChecked = false;
  for (const WorldGeometry& wg : world) {
    const Geometry& g = scene.meshes[scene.instances[wg.instance].mesh].geometries[wg.geometry];
    if (g.indices.empty()) continue;
    const Material& material = scene.materials[g.material];
    const AlphaCoverage coverage = alphaCoverage(material);
    if (coverage == AlphaCoverage::Transparent) continue;
    if (coverage == AlphaCoverage::Tested && !filterChecked) {
      if (!rtcGetDeviceProperty(m_device.get(), RTC_DEVICE_PROPERTY_FILTER_FUNCTION_SUPPORTED)) {
        throw BakeError(m_file, "Embree",
                        "material '" + material.name +
                            "' needs alpha-tested shadow rays, but this Embree build has no "
                            "filter functions (EMBREE_FILTER_FUNCTION=OFF)");
      }
      filterChecked = true;
    }
    RTCGeometry geom = rtcNewGeometry(m_device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    if (!geom) check("rtcNewGeometry");
    if (coverage == AlphaCoverage::Tested) {
      m_alphaTests.push_back({&g, &material});
      rtcSetGeometryUserData(geom, &m_alphaTests.back());
      rtcSetGeometryOccludedFilterFunction(geom, &alphaFilter);
      rtcSetGeometryIntersectFilterFunction(geom, &alphaFilter);
    }
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, wg.xyz.data(), 0,
                               3 * sizeof(float), (wg.xyz.size() - 1) / 3);
    rtcSetSharedGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, g.indices.data(),
                               0, 3 * sizeof(uint32_t), g.indices.size() / 3);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(m_scene.get(), geom);
    rtcReleaseGeometry(geom);
    check("attaching a triangle mesh");
  }
  rtcCommitScene(m_scene.get());
  check("rtcCommitScene");
}

OccluderScene::~OccluderScene() = default;

void OccluderScene::check(const char* operation) const {
  std::string message;
  {
    std::lock_guard lock(m_errors->mutex);
    message = m_errors->message;
  }
  if (message.empty()) {
    const RTCError code = rtcGetDeviceError(m_device.get());
    if (code != RTC_ERROR_NONE) message = "RTCError " + std::to_string(static_cast<int>(code));
  }
  if (!message.empty()) throw BakeError(m_file, "Embree", std::string(operation) + ": " + message);
}

}  // namespace caustics::bake::detail
