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
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "caustics/formats/package.h"
#include "caustics/image/image.h"
#include "caustics/passes/renderer.h"
#include "caustics/scene/gpu_scene.h"
#include "render_test_scenes.h"
#include "shared/interface.h"
#include "shared/optics.h"
#include "shared/render_passes.h"
#include "shared/spectral.h"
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

// A glTF material object: grey Lambertian (metallic 0, roughness 1) of base colour albedo.
nlohmann::json diffuseMaterial(const std::string& name, float albedo) {
  return {{"name", name},
          {"pbrMetallicRoughness",
           {{"baseColorFactor", {albedo, albedo, albedo, 1}},
            {"metallicFactor", 0.0},
            {"roughnessFactor", 1.0}}}};
}

// The glTF top-level entries of the clear-coat tests' three textures, one sampler: 0 coat.png
// (the coat factor and roughness), 1 coat_normal.png, 2 base_normal.png (writeConstantPng them
// into the glTF's folder), with the extensions the materials use.
nlohmann::json coatTextures(const nlohmann::json& extensionsUsed) {
  return {{"extensionsUsed", extensionsUsed},
          {"images",
           {{{"uri", "coat.png"}}, {{"uri", "coat_normal.png"}}, {{"uri", "base_normal.png"}}}},
          {"samplers", {nlohmann::json::object()}},
          {"textures",
           {{{"source", 0}, {"sampler", 0}},
            {{"source", 1}, {"sampler", 0}},
            {{"source", 2}, {"sampler", 0}}}}};
}

// A 4x4 PNG of one colour (rgb in [0, 1], rounded to 8 bits) in dir.
void writeConstantPng(const fs::path& dir, const std::string& name, glm::vec3 rgb) {
  std::vector<uint8_t> png(4 * 4 * 3);
  for (size_t i = 0; i < png.size(); ++i)
    png[i] = uint8_t(std::lround(rgb[int(i % 3)] * 255.0f));
  ASSERT_NE(stbi_write_png((dir / name).c_str(), 4, 4, 3, png.data(), 4 * 3), 0);
}

struct Frame {
  uint32_t width = 0, height = 0;
  shader::GpuCamera camera{};
  std::vector<float> position, normal, albedo, direct, observation;
  size_t at(uint32_t x, uint32_t y) const { return 4 * (size_t(y) * width + x); }
};

// The closed glass box of the camera-inside-glass tests (|x|, |y|, |z| <= 0.5, ior 1.5, a volume;
// dispersion: KHR_materials_dispersion's 20 / V_d, 0 for none) and the diffuse wall z = -3 lit by
// a point light at (0, 0, -1.5); baked. Returns the glTF (the package beside it, .cbk).
namespace inside_glass {
constexpr float kIor = 1.5f, kAlbedo = 0.5f, kIntensity = 4.0f, kWallZ = -3.0f;
const glm::vec3 kLight(0.0f, 0.0f, -1.5f);
}  // namespace inside_glass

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
    settings.observationDepth = maxDepth;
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

  fs::path writeInsideGlass(const std::string& name, float dispersion) {
    using namespace inside_glass;
    const fs::path dir = s_dir / name;
    fs::create_directories(dir);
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
    addQuad(wall, {-3.0f, -3.0f, kWallZ}, {6, 0, 0}, {0, 6, 0}, 4);
    nlohmann::json glassExtensions = {{"KHR_materials_ior", {{"ior", kIor}}},
                                      {"KHR_materials_transmission", {{"transmissionFactor", 1.0}}},
                                      {"KHR_materials_volume", {{"thicknessFactor", 1.0}}}};
    nlohmann::json used = {"KHR_materials_ior", "KHR_materials_transmission",
                           "KHR_materials_volume"};
    if (dispersion > 0.0f) {
      glassExtensions["KHR_materials_dispersion"] = {{"dispersion", dispersion}};
      used.push_back("KHR_materials_dispersion");
    }
    const nlohmann::json materials = {
        diffuseMaterial("wall", kAlbedo),
        {{"name", "glass"},
         {"pbrMetallicRoughness", {{"metallicFactor", 0.0}, {"roughnessFactor", 0.0}}},
         {"extensions", glassExtensions}}};
    const nlohmann::json extra = {{"extensionsUsed", used}};
    const fs::path gltf =
        writeGltf(dir, name, {wall, box}, materials, {{kLight, kIntensity}}, extra);
    bakePackage(gltf, dir / (name + ".cbk"));
    return gltf;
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
  nlohmann::json bumpy = diffuseMaterial("bumpy", albedo);
  bumpy["normalTexture"] = {{"index", 0}, {"scale", scale}};
  const nlohmann::json materials = nlohmann::json::array({bumpy});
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
// refracts by Snell's law (none at normal incidence); with one specular event the pass follows
// both lobes: the transmitted one sees the wall's radiance times ior^2 (method.md (1): the
// camera's medium is glass) times the Fresnel transmittance 1 - F(cos, 1.5) (0.96 at normal
// incidence), the reflected one goes back into the box and ends (0): every pixel reads
// (1 - F) ior^2 L_wall.
TEST_F(RenderFeaturesTest, CameraInsideGlassSeesTheOutsideThroughTheFresnelTransmittance) {
  using namespace inside_glass;
  const float ior = kIor, albedo = kAlbedo, intensity = kIntensity, wallZ = kWallZ;
  const glm::vec3 light = kLight;
  const fs::path gltf = writeInsideGlass("inside_glass", 0.0f);
  const fs::path pkg = fs::path(gltf).replace_extension(".cbk");

  const uint32_t size = 48;
  const Frame f = render(gltf, pkg, passes::lookAtCameraToWorld({0, 0, 0}, {0, 0, -1}),
                         glm::radians(40.0f), size, /*maxDepth=*/1);
  const glm::vec3 eye = f.camera.position;
  int transmitted = 0;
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
      // Smooth glass is followed both ways (observation.rgen.glsl): the transmitted branch
      // carries 1 - F of the outside's n^2-scaled radiance; the reflected one (back into the box)
      // ends at the depth limit of 1.
      const float obs = f.observation[i];
      const float expected = (1.0f - fresnel) * ior * ior * wallL;
      EXPECT_NEAR(obs, expected, 0.02f * expected);
      ++transmitted;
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
  std::printf("inside glass: mean 1 - F %.4f over %d pixels\n", meanTransmittance, transmitted);
  EXPECT_NEAR(shader::fresnelDielectric(1.0f, ior), 0.04f, 1e-4f) << "F = ((n-1)/(n+1))^2";
  EXPECT_GT(meanTransmittance, 0.9);
  EXPECT_EQ(transmitted, size * size);
}

// The same box with KHR_materials_dispersion 5 (V_d = 4, exaggerated): the G-buffer surface draws
// each path's wavelength lambda (shared/spectral.h), and the path sees the wall through
// n(lambda): refracted by it, transmitted 1 - F(cos, n(lambda)), and its radiance scaled by the
// camera medium's n(lambda)^2 (method.md (1) at the path's wavelength: common/material.glsl
// volumeIor), weighted by rgbWeights(lambda). Summed over the pixels, each channel matches the
// expectation over lambda (numerical, 512 wavelengths) within 3 %; n_d^2 in its place would read
// the blue channel more than 8 % low (checked below, so the test can tell them apart).
TEST_F(RenderFeaturesTest, CameraInsideDispersiveGlassScalesByNOfLambdaSquared) {
  using namespace inside_glass;
  constexpr float kDispersion = 5.0f;
  const fs::path gltf = writeInsideGlass("inside_dispersive_glass", kDispersion);
  const fs::path pkg = fs::path(gltf).replace_extension(".cbk");
  const uint32_t size = 256;
  const Frame f = render(gltf, pkg, passes::lookAtCameraToWorld({0, 0, 0}, {0, 0, -1}),
                         glm::radians(30.0f), size, /*maxDepth=*/1);
  const glm::vec3 eye = f.camera.position;
  glm::dvec3 sum(0.0), expected(0.0), expectedNd(0.0);
  constexpr int kLambdas = 512;
  for (uint32_t y = 0; y < size; ++y) {
    for (uint32_t x = 0; x < size; ++x) {
      const size_t i = f.at(x, y);
      const glm::vec3 p(f.position[i], f.position[i + 1], f.position[i + 2]);
      ASSERT_NEAR(p.z, -0.5f, 1e-4f);
      sum += glm::dvec3(f.observation[i], f.observation[i + 1], f.observation[i + 2]);
      const glm::vec3 d = glm::normalize(p - eye);
      const glm::vec3 n(0, 0, 1);
      for (int k = 0; k < kLambdas; ++k) {
        const float lambda = shader::sampleWavelength((float(k) + 0.5f) / kLambdas);
        const float nl = shader::dispersionIor(kIor, kDispersion, lambda);
        const float cosI = -glm::dot(d, n);
        const glm::vec3 dt = glm::normalize(shader::refractDirection(d, n, nl));
        const glm::vec3 q = p + dt * ((kWallZ - p.z) / dt.z);
        const glm::vec3 l = kLight - q;
        const float dist = glm::length(l);
        const float wallL =
            shader::lambertPointLight(glm::vec3(kAlbedo), glm::vec3(kIntensity), l.z / dist, dist)
                .x;
        const glm::dvec3 w = glm::dvec3(shader::rgbWeights(lambda)) / double(kLambdas);
        const double t = double((1.0f - shader::fresnelDielectric(cosI, nl)) * wallL);
        expected += w * t * double(nl * nl);
        expectedNd += w * t * double(kIor * kIor);
      }
    }
  }
  const glm::dvec3 ratio = sum / expected, ratioNd = sum / expectedNd;
  std::printf(
      "dispersive glass: observed / E[w (1-F) n(lambda)^2 L] = %.4f %.4f %.4f "
      "(against n_d^2: %.4f %.4f %.4f)\n",
      ratio.x, ratio.y, ratio.z, ratioNd.x, ratioNd.y, ratioNd.z);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(ratio[c], 1.0, 0.03) << "channel " << c;
  EXPECT_GT(ratioNd.z, 1.08) << "n(lambda)^2 and n_d^2 must differ measurably in blue";
}

// --- alpha (glTF 2.0 §3.9.4) and KHR_texture_transform
// --------------------------------------------

// A leaf: the lens where two discs of radius 0.42 with centres 0.3 apart (along x) overlap, in
// card coordinates (x, z) around the card's centre; inside() > 0 inside, |value| the distance to
// the outline (the nearer circle's).
float leafSigned(float x, float z) {
  const float r = 0.42f, c = 0.15f;
  const float a = r - std::hypot(x - c, z), b = r - std::hypot(x + c, z);
  return std::min(a, b);
}

// A masked card (alphaMode MASK, cutoff 0.5, a 128^2 base-colour texture whose alpha is the leaf)
// at y = 1 over a diffuse floor y = 0, a point light at (0, 2, 0), the camera straight above at
// (0, 5, 0) looking down. The G-buffer sees the card where the leaf is and the floor through the
// cut-out; a floor point p is in shadow iff the card point p / 2 (on the line to the light) is
// inside the leaf, so the floor seen through the cut-out shows the leaf's shadow at twice its size:
// dark where leaf(p / 2), lit (rho I cos / (pi d^2)) elsewhere. An opaque card (the alpha
// ignored) would hide all of it.
TEST_F(RenderFeaturesTest, AMaskedLeafCardCastsALeafShapedShadow) {
  const fs::path dir = s_dir / "alpha_mask";
  fs::create_directories(dir);
  const int n = 128;
  std::vector<uint8_t> png(size_t(n) * n * 4);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      // Texel (i, j) at uv ((i + 0.5) / n, (j + 0.5) / n); the card maps uv to (x, z) = uv - 0.5.
      const float x = (float(i) + 0.5f) / n - 0.5f, z = (float(j) + 0.5f) / n - 0.5f;
      uint8_t* t = &png[(size_t(j) * n + i) * 4];
      t[0] = 60, t[1] = 160, t[2] = 60;
      t[3] = leafSigned(x, z) > 0.0f ? 255 : 0;
    }
  }
  ASSERT_NE(stbi_write_png((dir / "leaf.png").c_str(), n, n, 4, png.data(), n * 4), 0);
  const float albedo = 0.5f, intensity = 10.0f;
  const glm::vec3 light(0.0f, 2.0f, 0.0f);
  Mesh floor, card;
  floor.name = "floor";
  floor.material = 0;
  addQuad(floor, {-3, 0, 3}, {6, 0, 0}, {0, 0, -6}, 4);
  card.name = "card";
  card.material = 1;
  addQuad(card, {-0.5f, 1, -0.5f}, {1, 0, 0}, {0, 0, 1}, 2);  // uv = (x + 0.5, z + 0.5)
  const nlohmann::json materials = {diffuseMaterial("floor", albedo),
                                    {{"name", "leaf"},
                                     {"alphaMode", "MASK"},
                                     {"alphaCutoff", 0.5},
                                     {"doubleSided", true},
                                     {"pbrMetallicRoughness",
                                      {{"baseColorTexture", {{"index", 0}}},
                                       {"metallicFactor", 0.0},
                                       {"roughnessFactor", 1.0}}}}};
  const nlohmann::json extra = {{"images", {{{"uri", "leaf.png"}}}},
                                {"samplers", {nlohmann::json::object()}},
                                {"textures", {{{"source", 0}, {"sampler", 0}}}}};
  const fs::path gltf =
      writeGltf(dir, "alpha_mask", {floor, card}, materials, {{light, intensity}}, extra);
  const fs::path pkg = dir / "alpha_mask.cbk";
  bakePackage(gltf, pkg);
  const Frame f =
      render(gltf, pkg, passes::lookAtCameraToWorld({0.0f, 5.0f, 0.0f}, {0, 0, 0}, {0, 0, -1}),
             glm::radians(16.0f), 96);
  // The band of a texel and a pixel around each outline is not judged (bilinear alpha, pixel
  // footprint); everything else must be classified exactly.
  const float band = 0.025f;
  int cardSeen = 0, holeSeen = 0, shadowed = 0, lit = 0, wrong = 0;
  for (uint32_t y = 0; y < f.height; ++y) {
    for (uint32_t x = 0; x < f.width; ++x) {
      const size_t i = f.at(x, y);
      if (f.position[i + 3] <= 0.0f) continue;
      const glm::vec3 p(f.position[i], f.position[i + 1], f.position[i + 2]);
      if (p.y > 0.5f) {  // the card: only inside the leaf
        const float d = leafSigned(p.x, p.z);
        if (std::abs(d) < band) continue;
        wrong += d < 0.0f;
        ++cardSeen;
        continue;
      }
      // The floor: seen through the card only where the camera ray crosses the cut-out.
      const glm::vec2 onCard = glm::vec2(p.x, p.z) * 0.8f;  // camera at 5, card at 1
      if (std::abs(onCard.x) < 0.5f && std::abs(onCard.y) < 0.5f) {
        const float d = leafSigned(onCard.x, onCard.y);
        if (std::abs(d) < band) continue;
        wrong += d > 0.0f;  // the leaf hides this floor point from the camera
        ++holeSeen;
      }
      const glm::vec2 shadowOnCard = glm::vec2(p.x, p.z) * 0.5f;
      const bool underCard = std::abs(shadowOnCard.x) < 0.5f && std::abs(shadowOnCard.y) < 0.5f;
      const float d = underCard ? leafSigned(shadowOnCard.x, shadowOnCard.y) : -1.0f;
      if (std::abs(d) < band) continue;
      const glm::vec3 l = light - p;
      const float dist = glm::length(l);
      const float expected =
          d > 0.0f ? 0.0f
                   : shader::lambertPointLight(glm::vec3(albedo), glm::vec3(intensity),
                                               std::max(0.0f, l.y / dist), dist)
                         .x;
      SCOPED_TRACE("pixel " + std::to_string(x) + "," + std::to_string(y));
      EXPECT_NEAR(f.direct[i], expected, 0.01f * expected + 1e-4f);
      (d > 0.0f ? shadowed : lit)++;
    }
  }
  // To look at (CAUSTICS_KEEP_TEST_DIR keeps it): the leaf, and its shadow through the cut-out.
  image::Layer rgb{"", {"R", "G", "B"}, {}};
  for (size_t i = 0; i < size_t(f.width) * f.height; ++i)
    for (size_t c = 0; c < 3; ++c)
      rgb.pixels.push_back(f.direct[4 * i + c] +
                           0.5f * f.albedo[4 * i + c] * float(f.position[4 * i + 1] > 0.5f));
  image::writePng(dir / "direct.png", f.width, f.height, rgb);
  EXPECT_EQ(wrong, 0) << "pixels where the G-buffer saw the card outside the leaf or missed it";
  EXPECT_GT(cardSeen, 300);
  EXPECT_GT(holeSeen, 300);
  EXPECT_GT(shadowed, 100) << "the leaf's shadow must be seen through the cut-out";
  EXPECT_GT(lit, 300);
}

// A blended pane (alphaMode BLEND, baseColor alpha 0.5, no texture) between a point light and a
// diffuse floor passes half the light: over the floor under the pane the direct light averages
// 0.5 of the unoccluded value (the any-hit test keeps the pane with probability alpha per ray);
// the camera sees the pane in half its pixels.
TEST_F(RenderFeaturesTest, AHalfTransparentPanePassesHalfTheLight) {
  const fs::path dir = s_dir / "alpha_blend";
  fs::create_directories(dir);
  const float albedo = 0.5f, intensity = 10.0f;
  const glm::vec3 light(0.0f, 2.0f, 0.0f);
  Mesh floor, pane;
  floor.name = "floor";
  addQuad(floor, {-3, 0, 3}, {6, 0, 0}, {0, 0, -6}, 4);
  pane.name = "pane";
  pane.material = 1;
  addQuad(pane, {-0.5f, 1, -0.5f}, {1, 0, 0}, {0, 0, 1}, 2);
  const nlohmann::json materials = {diffuseMaterial("floor", albedo),
                                    {{"name", "half"},
                                     {"alphaMode", "BLEND"},
                                     {"doubleSided", true},
                                     {"pbrMetallicRoughness",
                                      {{"baseColorFactor", {0.2, 0.2, 0.8, 0.5}},
                                       {"metallicFactor", 0.0},
                                       {"roughnessFactor", 1.0}}}}};
  const fs::path gltf =
      writeGltf(dir, "alpha_blend", {floor, pane}, materials, {{light, intensity}});
  const fs::path pkg = dir / "alpha_blend.cbk";
  bakePackage(gltf, pkg);
  const Frame f =
      render(gltf, pkg, passes::lookAtCameraToWorld({0.0f, 5.0f, 0.0f}, {0, 0, 0}, {0, 0, -1}),
             glm::radians(16.0f), 96);
  double ratio = 0.0;
  int under = 0, paneSeen = 0, paneRegion = 0;
  for (uint32_t y = 0; y < f.height; ++y) {
    for (uint32_t x = 0; x < f.width; ++x) {
      const size_t i = f.at(x, y);
      if (f.position[i + 3] <= 0.0f) continue;
      const glm::vec3 p(f.position[i], f.position[i + 1], f.position[i + 2]);
      const bool onPane = p.y > 0.5f;
      // Where the camera ray crosses the pane (inside 0.45 of its half-size 0.5).
      const glm::vec2 onCard = glm::vec2(p.x, p.z) * (onPane ? 1.0f : 0.8f);
      if (std::abs(onCard.x) < 0.45f && std::abs(onCard.y) < 0.45f) {
        ++paneRegion;
        paneSeen += onPane;
      }
      const glm::vec2 shadowOnCard = glm::vec2(p.x, p.z) * 0.5f;
      if (onPane || std::abs(shadowOnCard.x) > 0.45f || std::abs(shadowOnCard.y) > 0.45f) continue;
      const glm::vec3 l = light - p;
      const float dist = glm::length(l);
      const float unoccluded =
          shader::lambertPointLight(glm::vec3(albedo), glm::vec3(intensity), l.y / dist, dist).x;
      ratio += double(f.direct[i] / unoccluded);
      ++under;
    }
  }
  ASSERT_GT(under, 500);
  ASSERT_GT(paneRegion, 1000);
  EXPECT_NEAR(ratio / under, 0.5, 0.03) << under << " floor pixels under the pane";
  EXPECT_NEAR(double(paneSeen) / paneRegion, 0.5, 0.04) << paneRegion << " pixels";
}

// KHR_texture_transform: a floor whose base-colour texture has offset (0.25, -0.1), rotation 0.6
// rad and scale (2, 1.5) renders the albedo of the same floor with no transform whose uv are the
// transformed ones (uv' = T R S uv, the extension's order), pixel for pixel.
TEST_F(RenderFeaturesTest, TextureTransformEqualsPreTransformedUvs) {
  const fs::path dir = s_dir / "texture_transform";
  fs::create_directories(dir);
  const int n = 16;
  std::vector<uint8_t> png(size_t(n) * n * 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      uint8_t* t = &png[(size_t(j) * n + i) * 3];
      t[0] = uint8_t(16 * i), t[1] = uint8_t(16 * j), t[2] = uint8_t(((i / 4 + j / 4) % 2) * 200);
    }
  ASSERT_NE(stbi_write_png((dir / "grid.png").c_str(), n, n, 3, png.data(), n * 3), 0);
  const glm::vec2 offset(0.25f, -0.1f), scale(2.0f, 1.5f);
  const float rotation = 0.6f;
  Mesh plain, mapped;
  plain.name = mapped.name = "floor";
  addQuad(plain, {-1, 0, 1}, {2, 0, 0}, {0, 0, -2}, 8);
  mapped = plain;
  for (glm::vec2& uv : mapped.uvs) {
    const glm::vec2 s = uv * scale;
    const float c = std::cos(rotation), sn = std::sin(rotation);
    uv = offset + glm::vec2(c * s.x + sn * s.y, -sn * s.x + c * s.y);
  }
  const auto material = [](const nlohmann::json& textureInfo) {
    return nlohmann::json::array({{{"name", "grid"},
                                   {"pbrMetallicRoughness",
                                    {{"baseColorTexture", textureInfo},
                                     {"metallicFactor", 0.0},
                                     {"roughnessFactor", 1.0}}}}});
  };
  const nlohmann::json textures = {{"images", {{{"uri", "grid.png"}}}},
                                   {"samplers", {nlohmann::json::object()}},
                                   {"textures", {{{"source", 0}, {"sampler", 0}}}}};
  nlohmann::json withExt = textures;
  withExt["extensionsUsed"] = {"KHR_texture_transform"};
  const nlohmann::json transformed = {{"index", 0},
                                      {"extensions",
                                       {{"KHR_texture_transform",
                                         {{"offset", {offset.x, offset.y}},
                                          {"rotation", rotation},
                                          {"scale", {scale.x, scale.y}}}}}}};
  const fs::path a =
      writeGltf(dir, "transformed", {plain}, material(transformed), {{{0, 2, 0}, 10.0f}}, withExt);
  const fs::path b = writeGltf(dir, "pretransformed", {mapped}, material({{"index", 0}}),
                               {{{0, 2, 0}, 10.0f}}, textures);
  bakePackage(a, dir / "a.cbk");
  bakePackage(b, dir / "b.cbk");
  const glm::mat4 cam = passes::lookAtCameraToWorld({0.0f, 3.0f, 1.5f}, {0, 0, 0});
  const Frame fa = render(a, dir / "a.cbk", cam, glm::radians(50.0f), 48);
  const Frame fb = render(b, dir / "b.cbk", cam, glm::radians(50.0f), 48);
  int checked = 0, varied = 0;
  for (uint32_t y = 0; y < fa.height; ++y)
    for (uint32_t x = 0; x < fa.width; ++x) {
      const size_t i = fa.at(x, y);
      if (fa.position[i + 3] <= 0.0f) continue;
      SCOPED_TRACE("pixel " + std::to_string(x) + "," + std::to_string(y));
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(fa.albedo[i + c], fb.albedo[i + c], 2e-3f);
      varied += std::abs(fa.albedo[i] - fa.albedo[fa.at(0, 0)]) > 0.05f;
      ++checked;
    }
  EXPECT_GT(checked, 700);
  EXPECT_GT(varied, checked / 4) << "the texture must vary over the floor";
}

// The reflectance of one surface in the observation pass (issue "One glTF material model", with
// CausticsTest.ADielectricPlaneReflectsTheExactFresnelShareAtEveryAngle on the caustic side): a
// smooth dielectric plane (IOR 1.5, black base: only its specular layer) under a white sky of
// radiance 1 reflects F(theta) exactly, pixel by pixel, at every view angle from 0 to 85 degrees
// (two cameras: straight down, and grazing).
TEST_F(RenderFeaturesTest, ObservationReflectsTheExactFresnelShareAtEveryAngle) {
  const fs::path dir = s_dir / "fresnel_plane";
  fs::create_directories(dir);
  Mesh plane;
  plane.name = "plane";
  addQuad(plane, {-20, 0, 20}, {40, 0, 0}, {0, 0, -40}, 4);
  const nlohmann::json materials = {
      {{"name", "dielectric"},
       {"pbrMetallicRoughness",
        {{"baseColorFactor", {0, 0, 0, 1}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.0}}}}};
  const fs::path gltf = writeGltf(dir, "fresnel_plane", {plane}, materials, {});
  const fs::path pkg = dir / "fresnel_plane.cbk";
  bakePackage(gltf, pkg);
  formats::Package p = scene::loadPackage(gltf, pkg);
  ASSERT_NE(p.materials.at(0).cls, formats::MaterialClass::Diffuse);
  p.environment.color = {1.0f, 1.0f, 1.0f};
  scene::GpuScene sc(device(), std::move(p), gltf);
  passes::FrameSettings settings;
  settings.width = settings.height = 64;
  settings.caustics = false;
  passes::Renderer r(device(), sc, settings);
  double worst = 0.0;
  float lo = 90.0f, hi = 0.0f;
  int near0 = 0, near45 = 0, near80 = 0, checked = 0;
  for (const auto& [eye, target, fov] :
       {std::tuple{glm::vec3(0, 1, 0), glm::vec3(0.001f, 0, 0), 1.6f},
        std::tuple{glm::vec3(0, 1, 0), glm::vec3(8, 0, 0), 0.8f}}) {
    const shader::GpuCamera cam = passes::makeCamera(
        passes::lookAtCameraToWorld(eye, target, {1, 0, 0}), fov, 64, 64, 0.01f, 100.0f);
    r.renderFrame(cam, 0);
    const std::vector<float> pos = r.readImage(passes::res::kPosition),
                             obs = r.readImage(passes::res::kObservation);
    for (size_t i = 0; i < obs.size(); i += 4) {
      if (pos[i + 3] <= 0.0f) continue;
      const glm::vec3 toEye = glm::normalize(eye - glm::vec3(pos[i], pos[i + 1], pos[i + 2]));
      const float theta = glm::degrees(std::acos(toEye.y));
      if (theta > 85.0f) continue;
      const float f = shader::fresnelDielectric(toEye.y, 1.0f / 1.5f);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(obs[i + size_t(c)], f, 1e-4f + 1e-3f * f) << "theta " << theta;
        worst = std::max(worst, double(std::abs(obs[i + size_t(c)] - f) / f));
      }
      lo = std::min(lo, theta), hi = std::max(hi, theta);
      near0 += theta < 3.0f, near45 += std::abs(theta - 45.0f) < 2.0f;
      near80 += std::abs(theta - 80.0f) < 2.0f, ++checked;
    }
  }
  std::cout << "observation vs exact Fresnel: " << checked << " pixels, theta " << lo << " to "
            << hi << " degrees, largest relative error " << worst << "\n";
  EXPECT_GT(near0, 5);
  EXPECT_GT(near45, 20);
  EXPECT_GT(near80, 20);
}

// KHR_materials_clearcoat at the camera's first surface (the G-buffer's coat, common/gbuffer.glsl):
// two coated planes side by side at y = 0 under a white sky of radiance 1, bases black with
// specularFactor 0 (KHR_materials_specular), so the coat's reflection is all observation sees.
// - Left (x < 0): clearcoatFactor 1 x a clearcoatTexture of R = 128/255, and a
//   clearcoatNormalTexture tilting the coat's normal (tangent space (0.2, 0.1, 0.975)); no base
//   normal map. Each pixel reads (128/255) F_c(toEye . n_coat).
// - Right (x > 0): clearcoatFactor 0.8, no coat textures, and a base normalTexture with a strong
//   tilt: the G-buffer normal tilts, the coat's does not (the extension: without
//   clearcoatNormalTexture the coat is not normal-mapped), so each pixel reads
//   0.8 F_c(toEye . (0, 1, 0)).
// F_c is the exact Fresnel at IOR 1.5 (shared/interface.h coatReflectance).
TEST_F(RenderFeaturesTest, TheClearcoatsTexturesAndNormalMapApplyAtTheGbuffer) {
  const fs::path dir = s_dir / "clearcoat_gbuffer";
  fs::create_directories(dir);
  // Tangent-space normals as their texels (0.5 + 0.5 n), and the world normal a texel decodes to
  // on these quads (u along +x, v along -z: T = +x, B = +z, N = +y).
  auto texel = [](glm::vec3 t) { return t * 0.5f + 0.5f; };
  auto worldNormal = [](glm::vec3 tex) {
    glm::vec3 t = glm::normalize(glm::round(tex * 255.0f) / 255.0f * 2.0f - 1.0f);
    return glm::normalize(glm::vec3(t.x, t.z, t.y));
  };
  const glm::vec3 coatTangent = glm::normalize(glm::vec3(0.2f, 0.1f, 0.975f));
  const glm::vec3 baseTangent = glm::normalize(glm::vec3(0.5f, -0.3f, 0.8f));
  writeConstantPng(dir, "coat.png", glm::vec3(128.0f / 255.0f, 0.0f, 0.0f));
  writeConstantPng(dir, "coat_normal.png", texel(coatTangent));
  writeConstantPng(dir, "base_normal.png", texel(baseTangent));
  const glm::vec3 coatNormal = worldNormal(texel(coatTangent));
  const glm::vec3 baseNormal = worldNormal(texel(baseTangent));
  ASSERT_GT(std::acos(coatNormal.y), glm::radians(10.0f));
  ASSERT_GT(std::acos(baseNormal.y), glm::radians(30.0f));

  Mesh left, right;
  left.name = "left";
  right.name = "right";
  right.material = 1;
  addQuad(left, {-2, 0, 2}, {2, 0, 0}, {0, 0, -4}, 2);
  addQuad(right, {0, 0, 2}, {2, 0, 0}, {0, 0, -4}, 2);
  const nlohmann::json blackBase = {
      {"baseColorFactor", {0, 0, 0, 1}}, {"metallicFactor", 0.0}, {"roughnessFactor", 1.0}};
  const nlohmann::json noSpecular = {{"specularFactor", 0.0}};
  const nlohmann::json materials = {
      {{"name", "coat_textured"},
       {"pbrMetallicRoughness", blackBase},
       {"extensions",
        {{"KHR_materials_specular", noSpecular},
         {"KHR_materials_clearcoat",
          {{"clearcoatFactor", 1.0},
           {"clearcoatTexture", {{"index", 0}}},
           {"clearcoatRoughnessFactor", 0.0},
           {"clearcoatNormalTexture", {{"index", 1}, {"scale", 1.0}}}}}}}},
      {{"name", "coat_over_bumps"},
       {"pbrMetallicRoughness", blackBase},
       {"normalTexture", {{"index", 2}}},
       {"extensions",
        {{"KHR_materials_specular", noSpecular},
         {"KHR_materials_clearcoat",
          {{"clearcoatFactor", 0.8}, {"clearcoatRoughnessFactor", 0.0}}}}}}};
  const nlohmann::json extra =
      coatTextures(nlohmann::json::array({"KHR_materials_specular", "KHR_materials_clearcoat"}));
  const fs::path gltf = writeGltf(dir, "clearcoat_gbuffer", {left, right}, materials, {}, extra);
  const fs::path pkg = dir / "clearcoat_gbuffer.cbk";
  bakePackage(gltf, pkg);
  formats::Package p = scene::loadPackage(gltf, pkg);
  ASSERT_EQ(p.materials.at(0).cls, formats::MaterialClass::Mixed);
  ASSERT_EQ(p.materials.at(1).cls, formats::MaterialClass::Mixed);
  p.environment.color = {1.0f, 1.0f, 1.0f};
  scene::GpuScene sc(device(), std::move(p), gltf);
  passes::FrameSettings settings;
  settings.width = settings.height = 48;
  settings.caustics = false;
  passes::Renderer r(device(), sc, settings);
  const glm::vec3 eye(0.0f, 3.0f, 0.0f);
  const shader::GpuCamera cam =
      passes::makeCamera(passes::lookAtCameraToWorld(eye, {0, 0, 0}, {0, 0, -1}),
                         glm::radians(60.0f), 48, 48, 0.01f, 100.0f);
  r.renderFrame(cam, 0);
  const std::vector<float> pos = r.readImage(passes::res::kPosition),
                           normal = r.readImage(passes::res::kNormal),
                           obs = r.readImage(passes::res::kObservation);
  const float coatTexel = 128.0f / 255.0f;
  int checked[2] = {0, 0};
  for (size_t i = 0; i < obs.size(); i += 4) {
    if (pos[i + 3] <= 0.0f) continue;
    const glm::vec3 q(pos[i], pos[i + 1], pos[i + 2]);
    if (std::abs(q.x) < 0.1f) continue;  // the seam: pixels straddle both materials
    const bool isLeft = q.x < 0.0f;
    const glm::vec3 toEye = glm::normalize(eye - q);
    const glm::vec3 nCoat = isLeft ? coatNormal : glm::vec3(0, 1, 0);
    const glm::vec3 reflected = glm::reflect(-toEye, nCoat);
    if (reflected.y < 0.05f) continue;  // the reflection must see the sky
    const float expected =
        shader::coatReflectance(isLeft ? coatTexel : 0.8f, glm::dot(toEye, nCoat));
    SCOPED_TRACE(std::string(isLeft ? "left" : "right") + " pixel " + std::to_string(i / 4));
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(obs[i + size_t(c)], expected, 2e-3f * expected + 1e-5f);
    const glm::vec3 n(normal[i], normal[i + 1], normal[i + 2]);
    const glm::vec3 expectedNormal = isLeft ? glm::vec3(0, 1, 0) : baseNormal;
    EXPECT_NEAR(glm::length(n - expectedNormal), 0.0f, 5e-3f) << "the base's G-buffer normal";
    ++checked[isLeft ? 0 : 1];
  }
  EXPECT_GT(checked[0], 600);
  EXPECT_GT(checked[1], 600);
}

// The ray-traced G-buffer (FrameSettings::gbuffer = RayTraced, gbuffer.rgen) writes the texels the
// raster one writes (common/gbuffer_encode.glsl for both), on shipped scenes from their cameras and
// on a normal-mapped, clear-coated plane (the coat's texture, its normal map and the base's normal
// map), over two frames of a moving camera (motion vectors). Per pixel: the same surface (position
// within 1e-4 of the view depth, the same material and side), normal and coat normal within
// 0.3 degrees, albedo, material and coat within half-float rounding, motion within 0.01 px.
// Silhouette pixels may differ (the rasterizer's fill rule against the ray's exact hit): at most
// 0.5 % of a view.
TEST_F(RenderFeaturesTest, TheRayTracedGbufferWritesTheRastersTexels) {
  // The coated plane: base normal map tilted, coat normal map tilted another way, coat texture.
  const fs::path dir = s_dir / "rt_gbuffer";
  fs::create_directories(dir);
  writeConstantPng(dir, "coat.png", {0.7f, 0.3f, 0.0f});
  writeConstantPng(dir, "coat_normal.png", glm::vec3(0.2f, 0.1f, 0.975f) * 0.5f + 0.5f);
  writeConstantPng(dir, "base_normal.png", glm::vec3(-0.4f, 0.3f, 0.866f) * 0.5f + 0.5f);
  Mesh plane;
  plane.name = "plane";
  addQuad(plane, {-2, 0, 2}, {4, 0, 0}, {0, 0, -4}, 3);
  const nlohmann::json materials = {
      {{"name", "coated"},
       {"pbrMetallicRoughness",
        {{"baseColorFactor", {0.6, 0.4, 0.2, 1}},
         {"metallicFactor", 0.0},
         {"roughnessFactor", 0.7}}},
       {"normalTexture", {{"index", 2}, {"scale", 0.9}}},
       {"extensions",
        {{"KHR_materials_clearcoat",
          {{"clearcoatFactor", 1.0},
           {"clearcoatTexture", {{"index", 0}}},
           {"clearcoatRoughnessFactor", 0.5},
           {"clearcoatRoughnessTexture", {{"index", 0}}},
           {"clearcoatNormalTexture", {{"index", 1}, {"scale", 1.0}}}}}}}}};
  const nlohmann::json extra = coatTextures(nlohmann::json::array({"KHR_materials_clearcoat"}));
  const fs::path coated = writeGltf(dir, "coated", {plane}, materials, {{{0, 2, 0}, 5.0f}}, extra);
  bakePackage(coated, dir / "coated.cbk");

  struct Case {
    fs::path gltf, pkg;
    bool packageCamera;
  };
  std::vector<Case> cases;
  for (const char* name : {"glass_sphere", "cornell_box"}) {
    const fs::path gltf =
        fs::path(CAUSTICS_SOURCE_DIR) / "scenes" / name / (std::string(name) + ".gltf");
    const fs::path pkg = dir / (std::string(name) + ".cbk");
    bakePackage(gltf, pkg);
    cases.push_back({gltf, pkg, true});
  }
  cases.push_back({coated, dir / "coated.cbk", false});

  constexpr uint32_t kW = 64, kH = 48;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.gltf.filename().string());
    const formats::Package package = scene::loadPackage(c.gltf, c.pkg);
    glm::mat4 cameraToWorld;
    float yfov = glm::radians(50.0f);
    if (c.packageCamera) {
      cameraToWorld = glm::make_mat4(package.cameras.at(0).transform.data());
      yfov = package.cameras.at(0).yfov;
    } else {
      cameraToWorld = passes::lookAtCameraToWorld({0.3f, 2.5f, 1.8f}, {0, 0, 0});
    }
    // Frame 1 at the pose, frame 2 moved sideways and turned a little: motion vectors.
    const glm::mat4 moved = glm::translate(cameraToWorld, glm::vec3(0.05f, 0.02f, 0.0f)) *
                            glm::rotate(glm::mat4(1.0f), 0.02f, glm::vec3(0, 1, 0));
    struct Images {
      std::vector<float> position, normal, albedo, material, motion, coat;
    };
    auto gbuffer = [&](passes::GbufferMode mode) {
      scene::GpuScene sc(device(), formats::Package(package), c.gltf);
      passes::FrameSettings settings;
      settings.width = kW;
      settings.height = kH;
      settings.caustics = false;
      settings.gbuffer = mode;
      passes::Renderer r(device(), sc, settings);
      r.renderFrame(passes::makeCamera(cameraToWorld, yfov, kW, kH, 0.01f, 100.0f), 0);
      r.renderFrame(passes::makeCamera(moved, yfov, kW, kH, 0.01f, 100.0f), 1);
      Images im;
      im.position = r.readImage(passes::res::kPosition);
      im.normal = r.readImage(passes::res::kNormal);
      im.albedo = r.readImage(passes::res::kAlbedo);
      im.material = r.readImage(passes::res::kMaterial);
      im.motion = r.readImage(passes::res::kMotion);
      if (formats::hasClearcoat(package)) im.coat = r.readImage(passes::res::kCoat);
      return im;
    };
    const Images ras = gbuffer(passes::GbufferMode::Raster);
    const Images ray = gbuffer(passes::GbufferMode::RayTraced);
    int surfaces = 0, differ = 0, moving = 0;
    double worstAngle = 0.0;
    for (size_t i = 0; i < size_t(kW) * kH * 4; i += 4) {
      const bool bgA = ras.position[i + 3] <= 0.0f, bgB = ray.position[i + 3] <= 0.0f;
      if (bgA && bgB) continue;
      const glm::vec3 pa(ras.position[i], ras.position[i + 1], ras.position[i + 2]);
      const glm::vec3 pb(ray.position[i], ray.position[i + 1], ray.position[i + 2]);
      const bool same = bgA == bgB && ras.normal[i + 3] == ray.normal[i + 3] &&
                        ras.albedo[i + 3] == ray.albedo[i + 3] &&
                        glm::length(pa - pb) <= 1e-4f * std::max(1.0f, ras.position[i + 3]);
      ++surfaces;
      if (!same) {
        ++differ;
        continue;
      }
      const glm::vec3 na(ras.normal[i], ras.normal[i + 1], ras.normal[i + 2]);
      const glm::vec3 nb(ray.normal[i], ray.normal[i + 1], ray.normal[i + 2]);
      const double angle =
          std::acos(std::min(1.0, double(glm::dot(glm::normalize(na), glm::normalize(nb)))));
      worstAngle = std::max(worstAngle, angle);
      EXPECT_LT(angle, glm::radians(0.3)) << "pixel " << i / 4;
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(ras.albedo[i + size_t(k)], ray.albedo[i + size_t(k)], 1.5f / 255.0f);
        EXPECT_NEAR(ras.material[i + size_t(k)], ray.material[i + size_t(k)], 2e-3f);
      }
      EXPECT_EQ(ras.material[i + 3], ray.material[i + 3]);
      for (int k = 0; k < 2; ++k)
        EXPECT_NEAR(ras.motion[i + size_t(k)], ray.motion[i + size_t(k)], 0.01f)
            << "pixel " << i / 4;
      moving += std::abs(ras.motion[i]) > 0.1f;
      if (!ras.coat.empty()) {
        EXPECT_NEAR(ras.coat[i], ray.coat[i], 2e-3f);
        EXPECT_NEAR(ras.coat[i + 1], ray.coat[i + 1], 2e-3f);
        const glm::vec3 ca = shader::octDecode({ras.coat[i + 2], ras.coat[i + 3]});
        const glm::vec3 cb = shader::octDecode({ray.coat[i + 2], ray.coat[i + 3]});
        EXPECT_GT(glm::dot(ca, cb), std::cos(glm::radians(0.3f))) << "coat normal, pixel " << i / 4;
      }
    }
    std::printf(
        "ray-traced vs raster G-buffer, %s: %d surface pixels, %d differ (silhouettes), "
        "largest normal angle %.3f deg, %d moving\n",
        c.gltf.filename().c_str(), surfaces, differ, glm::degrees(worstAngle), moving);
    EXPECT_GT(surfaces, int(kW * kH) / 4);
    EXPECT_LE(differ, int(kW * kH) / 200 + 2);
    EXPECT_GT(moving, surfaces / 2) << "the second frame's camera moved";
  }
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
