// Device tests of the G-buffer's normal maps, the observation pass with the camera inside glass,
// and caustics-render --deterministic (validation on: any message fails).
//
// Scenes are written as glTF + .bin into a temp folder and baked in the test. Quads are k x k
// grids; uv (a / k, b / k) runs along the quad's edges U and V; the normal is cross(U, V).
#include <gtest/gtest.h>

#include <stb_image_write.h>
#include <sys/wait.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "caustics/image/image.h"
#include "caustics/passes/renderer.h"
#include "caustics/scene/gpu_scene.h"
#include "render_test_scenes.h"
#include "shared/optics.h"
#include "shared/render_passes.h"
#include "vk_test_env.h"

namespace fs = std::filesystem;

namespace caustics::test {
namespace {

struct Mesh {
  std::string name;
  int material = 0;
  std::vector<glm::vec3> positions, normals;
  std::vector<glm::vec2> uvs;
  std::vector<uint32_t> indices;
};

// Appends the k x k grid of the quad corner + [0, 1] U + [0, 1] V, counter-clockwise seen from
// cross(U, V).
void addQuad(Mesh& m, glm::vec3 corner, glm::vec3 u, glm::vec3 v, int k) {
  const glm::vec3 n = glm::normalize(glm::cross(u, v));
  const uint32_t base = uint32_t(m.positions.size());
  for (int b = 0; b <= k; ++b) {
    for (int a = 0; a <= k; ++a) {
      m.positions.push_back(corner + u * (float(a) / k) + v * (float(b) / k));
      m.normals.push_back(n);
      m.uvs.emplace_back(float(a) / k, float(b) / k);
    }
  }
  for (int b = 0; b < k; ++b) {
    for (int a = 0; a < k; ++a) {
      const uint32_t i0 = base + uint32_t(b * (k + 1) + a), i1 = i0 + 1, i2 = i0 + uint32_t(k + 1),
                     i3 = i2 + 1;
      m.indices.insert(m.indices.end(), {i0, i1, i3, i0, i3, i2});
    }
  }
}

// Writes DIR/NAME.gltf + DIR/NAME.bin: one node per mesh, `materials` as given, point lights
// (position, intensity in cd, white), and `extra` merged into the top-level object (images,
// textures, extensionsUsed...).
fs::path writeGltf(const fs::path& dir, const std::string& name, const std::vector<Mesh>& meshes,
                   const nlohmann::json& materials,
                   const std::vector<std::pair<glm::vec3, float>>& lights,
                   const nlohmann::json& extra = nlohmann::json::object()) {
  std::vector<uint8_t> bin;
  nlohmann::json views = nlohmann::json::array(), accessors = nlohmann::json::array();
  nlohmann::json jm = nlohmann::json::array(), nodes = nlohmann::json::array();
  auto view = [&](const void* data, size_t bytes, int target) {
    while (bin.size() % 4)
      bin.push_back(0);
    const size_t at = bin.size();
    bin.resize(at + bytes);
    std::memcpy(bin.data() + at, data, bytes);
    views.push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", bytes}, {"target", target}});
    return views.size() - 1;
  };
  for (size_t i = 0; i < meshes.size(); ++i) {
    const Mesh& m = meshes[i];
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (const auto& p : m.positions) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const size_t a = accessors.size(), count = m.positions.size();
    accessors.push_back({{"bufferView", view(m.positions.data(), count * 12, 34962)},
                         {"componentType", 5126},
                         {"count", count},
                         {"type", "VEC3"},
                         {"min", {lo.x, lo.y, lo.z}},
                         {"max", {hi.x, hi.y, hi.z}}});
    accessors.push_back({{"bufferView", view(m.normals.data(), count * 12, 34962)},
                         {"componentType", 5126},
                         {"count", count},
                         {"type", "VEC3"}});
    accessors.push_back({{"bufferView", view(m.uvs.data(), count * 8, 34962)},
                         {"componentType", 5126},
                         {"count", count},
                         {"type", "VEC2"}});
    accessors.push_back({{"bufferView", view(m.indices.data(), m.indices.size() * 4, 34963)},
                         {"componentType", 5125},
                         {"count", m.indices.size()},
                         {"type", "SCALAR"}});
    jm.push_back({{"name", m.name},
                  {"primitives",
                   {{{"attributes", {{"POSITION", a}, {"NORMAL", a + 1}, {"TEXCOORD_0", a + 2}}},
                     {"indices", a + 3},
                     {"material", m.material}}}}});
    nodes.push_back({{"name", m.name}, {"mesh", i}});
  }
  nlohmann::json j = extra;
  j["asset"] = {{"version", "2.0"}};
  j["scene"] = 0;
  nlohmann::json used = j.value("extensionsUsed", nlohmann::json::array());
  used.push_back("KHR_lights_punctual");
  j["extensionsUsed"] = used;
  nlohmann::json jl = nlohmann::json::array();
  for (size_t i = 0; i < lights.size(); ++i) {
    jl.push_back({{"name", "light" + std::to_string(i)},
                  {"type", "point"},
                  {"color", {1, 1, 1}},
                  {"intensity", lights[i].second}});
    const glm::vec3 p = lights[i].first;
    nodes.push_back({{"name", "light" + std::to_string(i)},
                     {"translation", {p.x, p.y, p.z}},
                     {"extensions", {{"KHR_lights_punctual", {{"light", i}}}}}});
  }
  j["extensions"]["KHR_lights_punctual"]["lights"] = jl;
  nlohmann::json sceneNodes = nlohmann::json::array();
  for (size_t i = 0; i < nodes.size(); ++i)
    sceneNodes.push_back(i);
  j["nodes"] = nodes;
  j["scenes"] = {{{"nodes", sceneNodes}}};
  j["meshes"] = jm;
  j["materials"] = materials;
  j["accessors"] = accessors;
  j["bufferViews"] = views;
  j["buffers"] = {{{"uri", name + ".bin"}, {"byteLength", bin.size()}}};
  std::ofstream(dir / (name + ".bin"), std::ios::binary)
      .write(reinterpret_cast<const char*>(bin.data()), std::streamsize(bin.size()));
  std::ofstream(dir / (name + ".gltf")) << j.dump(1);
  return dir / (name + ".gltf");
}

struct Frame {
  uint32_t width = 0, height = 0;
  shader::GpuCamera camera{};
  std::vector<float> position, normal, albedo, direct, observation;
  size_t at(uint32_t x, uint32_t y) const { return 4 * (size_t(y) * width + x); }
};

class RenderFeaturesTest : public VulkanTest {
 protected:
  static void SetUpTestSuite() { s_dir = freshTempDir("features"); }
  static void TearDownTestSuite() {
    if (!std::getenv("CAUSTICS_KEEP_TEST_DIR")) fs::remove_all(s_dir);
  }
  void SetUp() override {
    VulkanTest::SetUp();
    if (!IsSkipped()) setenv("CAUSTICS_SPIRV_DIR", CAUSTICS_SPIRV_DIR, 1);
  }

  // One frame without the caustic passes.
  Frame render(const fs::path& gltf, const fs::path& pkg, const glm::mat4& cameraToWorld,
               float yfov, uint32_t size, uint32_t maxDepth = 3) {
    scene::GpuScene s(device(), scene::loadPackage(gltf, pkg), gltf);
    passes::FrameSettings settings;
    settings.width = settings.height = size;
    settings.caustics = false;
    settings.maxDepth = maxDepth;
    passes::Renderer r(device(), s, settings);
    Frame f;
    f.width = f.height = size;
    f.camera = passes::makeCamera(cameraToWorld, yfov, size, size, 0.01f, 100.0f);
    r.renderFrame(f.camera, 0);
    f.position = r.readImage(passes::res::kPosition);
    f.normal = r.readImage(passes::res::kNormal);
    f.albedo = r.readImage(passes::res::kAlbedo);
    f.direct = r.readImage(passes::res::kDirect);
    f.observation = r.readImage(passes::res::kObservation);
    return f;
  }

  static inline fs::path s_dir;
};

// A diffuse plane y = 0 whose normal map is one constant texel, the tangent-space normal
// (0.3, 0.4, 0.866) with normalTexture.scale 0.8, lit by a point light above. u runs along +x and v
// along -z, so T = +x and B (toward decreasing v, glTF's +Y) = +z: the world normal is
// normalize(s t.x, t.z, s t.y) with t the decoded texel. Shading follows the tilted normal.
TEST_F(RenderFeaturesTest, NormalMapTiltsTheGbufferNormalAndTheShading) {
  const fs::path dir = s_dir / "normal_map";
  fs::create_directories(dir);
  const glm::vec3 tangentNormal(0.3f, 0.4f, 0.866f);
  const float scale = 0.8f, albedo = 0.5f, intensity = 10.0f;
  const glm::vec3 light(0.0f, 2.0f, 0.0f);
  uint8_t texel[3];
  for (int c = 0; c < 3; ++c)
    texel[c] = uint8_t(std::lround((tangentNormal[c] * 0.5f + 0.5f) * 255.0f));
  std::vector<uint8_t> png(4 * 4 * 3);
  for (size_t i = 0; i < png.size(); ++i)
    png[i] = texel[i % 3];
  ASSERT_NE(stbi_write_png((dir / "normal.png").c_str(), 4, 4, 3, png.data(), 4 * 3), 0);

  Mesh plane;
  plane.name = "plane";
  addQuad(plane, {-1, 0, 1}, {2, 0, 0}, {0, 0, -2}, 2);
  const nlohmann::json materials = {{{"name", "bumpy"},
                                     {"pbrMetallicRoughness",
                                      {{"baseColorFactor", {albedo, albedo, albedo, 1}},
                                       {"metallicFactor", 0.0},
                                       {"roughnessFactor", 1.0}}},
                                     {"normalTexture", {{"index", 0}, {"scale", scale}}}}};
  const nlohmann::json extra = {{"images", {{{"uri", "normal.png"}}}},
                                {"samplers", {nlohmann::json::object()}},
                                {"textures", {{{"source", 0}, {"sampler", 0}}}}};
  const fs::path gltf =
      writeGltf(dir, "normal_map", {plane}, materials, {{light, intensity}}, extra);
  const fs::path pkg = dir / "normal_map.cbk";
  bakePackage(gltf, pkg);

  glm::vec3 t = glm::vec3(texel[0], texel[1], texel[2]) / 255.0f * 2.0f - 1.0f;
  t = glm::normalize(t * glm::vec3(scale, scale, 1.0f));
  const glm::vec3 expected = glm::normalize(glm::vec3(t.x, t.z, t.y));
  ASSERT_GT(std::acos(expected.y), 0.35f) << "the test normal must be clearly tilted";

  const Frame f = render(gltf, pkg, passes::lookAtCameraToWorld({0.0f, 3.0f, 1.5f}, {0, 0, 0}),
                         glm::radians(50.0f), 48);
  int checked = 0, changed = 0;
  for (uint32_t y = 0; y < f.height; ++y) {
    for (uint32_t x = 0; x < f.width; ++x) {
      const size_t i = f.at(x, y);
      if (f.position[i + 3] <= 0.0f) continue;
      SCOPED_TRACE("pixel " + std::to_string(x) + "," + std::to_string(y));
      const glm::vec3 n(f.normal[i], f.normal[i + 1], f.normal[i + 2]);
      EXPECT_NEAR(n.x, expected.x, 3e-3f);
      EXPECT_NEAR(n.y, expected.y, 3e-3f);
      EXPECT_NEAR(n.z, expected.z, 3e-3f);
      const glm::vec3 p(f.position[i], f.position[i + 1], f.position[i + 2]);
      const glm::vec3 l = light - p;
      const float dist = glm::length(l);
      auto lambert = [&](glm::vec3 normal) {
        const float cosL = std::max(0.0f, glm::dot(normal, l / dist));
        return shader::lambertPointLight(glm::vec3(albedo), glm::vec3(intensity), cosL, dist).x;
      };
      const float mapped = lambert(expected), flat = lambert({0, 1, 0});
      EXPECT_NEAR(f.direct[i], mapped, 0.01f * mapped + 1e-4f);
      changed += std::abs(mapped - flat) > 0.05f * flat;
      ++checked;
    }
  }
  EXPECT_GT(checked, 600);
  EXPECT_GT(changed, checked / 2) << "the tilt must change the shading visibly";
}

// The camera at the centre of a closed glass box (|x|, |y|, |z| <= 0.5, ior 1.5, a volume) looks
// along -z through the face z = -0.5 at a diffuse wall z = -3 lit by a point light at (0, 0, -1.5).
// The G-buffer sees the face's back side, so the path leaves the glass (eta = ior): each ray
// refracts by Snell's law (none at normal incidence) and, with one specular event, either
// transmits (weight 1 by importance sampling) and sees the wall's radiance times ior^2 (method.md
// (1): the camera's medium is glass) or reflects back into the box (0). The transmitted share
// over the image is the mean Fresnel transmittance 1 - F(cos, 1.5) (0.96 at normal incidence).
TEST_F(RenderFeaturesTest, CameraInsideGlassSeesTheOutsideThroughTheFresnelTransmittance) {
  const fs::path dir = s_dir / "inside_glass";
  fs::create_directories(dir);
  const float ior = 1.5f, albedo = 0.5f, intensity = 4.0f, wallZ = -3.0f;
  const glm::vec3 light(0.0f, 0.0f, -1.5f);
  Mesh box;
  box.name = "box";
  box.material = 1;
  const int k = 2;
  addQuad(box, {0.5f, -0.5f, 0.5f}, {0, 0, -1}, {0, 1, 0}, k);   // +x
  addQuad(box, {-0.5f, -0.5f, -0.5f}, {0, 0, 1}, {0, 1, 0}, k);  // -x
  addQuad(box, {-0.5f, 0.5f, 0.5f}, {1, 0, 0}, {0, 0, -1}, k);   // +y
  addQuad(box, {-0.5f, -0.5f, -0.5f}, {1, 0, 0}, {0, 0, 1}, k);  // -y
  addQuad(box, {-0.5f, -0.5f, 0.5f}, {1, 0, 0}, {0, 1, 0}, k);   // +z
  addQuad(box, {0.5f, -0.5f, -0.5f}, {-1, 0, 0}, {0, 1, 0}, k);  // -z
  Mesh wall;
  wall.name = "wall";
  addQuad(wall, {-3.0f, -3.0f, wallZ}, {6, 0, 0}, {0, 6, 0}, 4);
  const nlohmann::json materials = {
      {{"name", "wall"},
       {"pbrMetallicRoughness",
        {{"baseColorFactor", {albedo, albedo, albedo, 1}},
         {"metallicFactor", 0.0},
         {"roughnessFactor", 1.0}}}},
      {{"name", "glass"},
       {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.0}}},
       {"extensions",
        {{"KHR_materials_ior", {{"ior", ior}}},
         {"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
         {"KHR_materials_volume", {{"thicknessFactor", 1.0}}}}}}};
  const nlohmann::json extra = {
      {"extensionsUsed",
       {"KHR_materials_ior", "KHR_materials_transmission", "KHR_materials_volume"}}};
  const fs::path gltf =
      writeGltf(dir, "inside_glass", {wall, box}, materials, {{light, intensity}}, extra);
  const fs::path pkg = dir / "inside_glass.cbk";
  bakePackage(gltf, pkg);

  const uint32_t size = 48;
  const Frame f = render(gltf, pkg, passes::lookAtCameraToWorld({0, 0, 0}, {0, 0, -1}),
                         glm::radians(40.0f), size, /*maxDepth=*/1);
  const glm::vec3 eye = f.camera.position;
  int transmitted = 0, reflected = 0;
  double meanTransmittance = 0.0;
  for (uint32_t y = 0; y < size; ++y) {
    for (uint32_t x = 0; x < size; ++x) {
      const size_t i = f.at(x, y);
      SCOPED_TRACE("pixel " + std::to_string(x) + "," + std::to_string(y));
      const glm::vec3 p(f.position[i], f.position[i + 1], f.position[i + 2]);
      ASSERT_NEAR(p.z, -0.5f, 1e-4f) << "every pixel sees the inside of the face z = -0.5";
      ASSERT_EQ(f.albedo[i + 3], 0.0f) << "the G-buffer sees the face's back side";
      EXPECT_NEAR(f.normal[i + 2], 1.0f, 1e-3f) << "the normal faces the camera";
      const glm::vec3 d = glm::normalize(p - eye);
      const glm::vec3 n(0, 0, 1);  // the incident side
      const float cosI = -glm::dot(d, n);
      const float fresnel = shader::fresnelDielectric(cosI, ior);
      meanTransmittance += 1.0 - double(fresnel);
      const glm::vec3 dt = glm::normalize(shader::refractDirection(d, n, ior));
      const glm::vec3 q = p + dt * ((wallZ - p.z) / dt.z);
      const glm::vec3 l = light - q;
      const float dist = glm::length(l);
      const float wallL =
          shader::lambertPointLight(glm::vec3(albedo), glm::vec3(intensity), l.z / dist, dist).x;
      const float obs = f.observation[i];
      if (obs == 0.0f) {
        ++reflected;
        continue;
      }
      ++transmitted;
      EXPECT_NEAR(obs, ior * ior * wallL, 0.02f * ior * ior * wallL);
      EXPECT_EQ(f.direct[i], 0.0f) << "clear glass has no diffuse part";
      if (x == size / 2 && y == size / 2) {
        // Near normal incidence the outside is seen where the straight ray meets the wall.
        const glm::vec3 straight = p + d * ((wallZ - p.z) / d.z);
        EXPECT_LT(glm::length(q - straight), 0.02f);
      }
    }
  }
  const double pixels = double(size) * size;
  meanTransmittance /= pixels;
  const double share = transmitted / pixels;
  const double sigma = std::sqrt(meanTransmittance * (1.0 - meanTransmittance) / pixels);
  std::printf("inside glass: transmitted share %.4f, mean 1 - F %.4f (sigma %.4f)\n", share,
              meanTransmittance, sigma);
  EXPECT_NEAR(shader::fresnelDielectric(1.0f, ior), 0.04f, 1e-4f) << "F = ((n-1)/(n+1))^2";
  EXPECT_GT(meanTransmittance, 0.9);
  EXPECT_NEAR(share, meanTransmittance, 4.0 * sigma + 1e-3);
  EXPECT_GT(reflected, 0) << "Fresnel reflection back into the box must occur";
}

// --- caustics-render --deterministic ----------------------------------------------------------

// With the caustic passes, --deterministic (fixed-point accumulation) gives bit-identical EXRs for
// a seed, whatever the device's float atomics do.
TEST_F(RenderFeaturesTest, CliDeterministicCausticRendersAreBitIdentical) {
  const fs::path gltf = fs::path(CAUSTICS_SOURCE_DIR) / "scenes/glass_sphere/glass_sphere.gltf";
  const fs::path dir = s_dir / "deterministic";
  fs::create_directories(dir);
  const fs::path pkg = dir / "glass_sphere.cbk";
  bakePackage(gltf, pkg);
  const fs::path a = dir / "a.exr", b = dir / "b.exr", t = dir / "t.json";
  const std::string base = gltf.string() + " --package " + pkg.string() +
                           " --width 48 --height 48 --map-res 64 --seed 11 --deterministic --out ";
  std::string out;
  ASSERT_EQ(runRender(base + a.string() + " --timings " + t.string(), &out), 0) << out;
  ASSERT_EQ(runRender(base + b.string(), &out), 0) << out;
  const image::Image ia = expectBitIdenticalExrLayers(a, b);
  EXPECT_EQ(readBytes(a), readBytes(b)) << "the EXR files differ";
  double caustic = 0.0;
  for (float v : ia.layer("caustics_illumination").pixels)
    caustic += double(v);
  EXPECT_GT(caustic, 0.0) << "the caustic passes must have deposited light";
  const nlohmann::json j = nlohmann::json::parse(readBytes(t));
  EXPECT_EQ(j.at("settings").at("deterministic"), true);
  EXPECT_GT(j.at("rays_traced").get<double>(), 0.0);
}

}  // namespace
}  // namespace caustics::test
