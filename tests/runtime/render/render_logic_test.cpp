// Render logic without a GPU: package -> GPU record conversions, the camera, base64, resources.
#include <gtest/gtest.h>

#include <cmath>

#include "caustics/passes/pass.h"
#include "caustics/passes/renderer.h"
#include "caustics/scene/gpu_scene.h"
#include "gltf_images.h"

namespace caustics::test {
namespace {

TEST(RenderLogic, SpotLightKeepsConesAndRadiometricIntensity) {
  formats::LightRecord l;
  l.type = formats::LightType::Spot;
  l.color = {1.0f, 0.5f, 0.25f};
  l.intensity = 8.0f;
  l.innerConeAngle = 0.2f;
  l.outerConeAngle = 0.6f;
  l.direction = {0.0f, -2.0f, 0.0f};
  l.culled = true;
  const shader::GpuLight g = scene::toGpuLight(l);
  EXPECT_EQ(g.type, shader::kLightSpot);
  EXPECT_FLOAT_EQ(g.intensity.y, 4.0f);
  EXPECT_FLOAT_EQ(g.cosInnerCone, std::cos(0.2f));
  EXPECT_FLOAT_EQ(g.cosOuterCone, std::cos(0.6f));
  EXPECT_FLOAT_EQ(g.direction.y, -1.0f) << "direction is normalized";
  EXPECT_EQ(g.culled, 1u);
}

TEST(RenderLogic, MaterialMapsImagesToTexturesAndScalesEmission) {
  formats::MaterialRecord m;
  m.cls = formats::MaterialClass::Mixed;
  m.params.emissive = {1.0f, 2.0f, 3.0f};
  m.params.emissiveStrength = 2.0f;
  m.params.metallicRoughnessImage = 1;
  m.params.normalImage = 5;  // beyond the map: no texture
  const shader::GpuMaterial g = scene::toGpuMaterial(m, {-1, 7});
  EXPECT_EQ(g.metallicRoughnessTexture, 7);
  EXPECT_EQ(g.normalTexture, -1);
  EXPECT_EQ(g.baseColorTexture, -1);
  EXPECT_FLOAT_EQ(g.emissive.z, 6.0f);
  EXPECT_EQ(g.materialClass, shader::kMaterialMixed);
}

TEST(RenderLogic, CameraProjectsWithVulkanDepthAndRowZeroAtTheTop) {
  const glm::mat4 toWorld = passes::lookAtCameraToWorld({0, 0, 5}, {0, 0, 0});
  const shader::GpuCamera c = passes::makeCamera(toWorld, 1.0f, 200, 100, 0.5f, 50.0f);
  auto clip = [&](glm::vec3 p) { return c.viewProj * glm::vec4(p, 1.0f); };
  const glm::vec4 nearPoint = clip({0, 0, 4.5f}), farPoint = clip({0, 0, -45.0f});
  EXPECT_NEAR(nearPoint.z / nearPoint.w, 0.0f, 1e-5f);
  EXPECT_NEAR(farPoint.z / farPoint.w, 1.0f, 1e-5f);
  // A point above the axis lands in the top half (NDC y < 0 in Vulkan = row 0 side).
  const glm::vec4 up = clip({0, 1, 0});
  EXPECT_LT(up.y / up.w, 0.0f);
  // The top edge of the frustum at distance 5: y = 5 tan(0.5).
  const glm::vec4 edge = clip({0, 5.0f * std::tan(0.5f), 0});
  EXPECT_NEAR(edge.y / edge.w, -1.0f, 1e-5f);
  const glm::vec4 right = clip({5.0f * std::tan(0.5f) * 2.0f, 0, 0});
  EXPECT_NEAR(right.x / right.w, 1.0f, 1e-5f) << "aspect 2";
  EXPECT_THROW(passes::makeCamera(toWorld, 1.0f, 1, 1, 1.0f, 0.5f), std::invalid_argument);
}

TEST(RenderLogic, Base64DecodesDataUris) {
  const std::vector<uint8_t> v = scene::decodeBase64("aGVsbG8=");
  EXPECT_EQ(std::string(v.begin(), v.end()), "hello");
  EXPECT_THROW(scene::decodeBase64("a*b"), std::runtime_error);
}

TEST(RenderLogic, FrameResourcesNameWhatIsMissing) {
  passes::FrameResources r;
  vk::Buffer b;
  r.set("camera", b);
  EXPECT_TRUE(r.has("camera"));
  EXPECT_FALSE(r.has("direct"));
  try {
    r.image("camera");
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'camera'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("buffer"), std::string::npos) << e.what();
  }
}

TEST(RenderLogic, InstancesGetTheirMeshGeometriesAndNormalMatrix) {
  formats::Package p;
  p.meshes.resize(2);
  p.meshes[0].geometries.resize(2);
  p.meshes[1].geometries.resize(3);
  formats::InstanceRecord a;
  a.mesh = 1;
  a.transform = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 2, 0, 1, 2, 3, 1};
  p.instances = {a};
  p.asInstances.resize(1);
  p.asInstances[0].mask = formats::kMaskSpecular;
  const auto inst = scene::toGpuInstances(p);
  ASSERT_EQ(inst.size(), 1u);
  EXPECT_EQ(inst[0].firstGeometry, 2u);
  EXPECT_EQ(inst[0].geometryCount, 3u);
  EXPECT_EQ(inst[0].mask, uint32_t(formats::kMaskSpecular));
  EXPECT_FLOAT_EQ(inst[0].normalToWorld[0][0], 0.5f);
  EXPECT_FLOAT_EQ(inst[0].objectToWorld[3][2], 3.0f);
  EXPECT_EQ(scene::toGpuGeometries(p).size(), 5u);
  p.instances[0].mesh = 9;
  EXPECT_THROW(scene::toGpuInstances(p), std::runtime_error);
}

}  // namespace
}  // namespace caustics::test
