// The generator's output: deterministic bytes, checked-in files current, and per-scene structure
// (well-formed meshes, closed glass, lights, materials, cameras) read back through tinygltf.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <ostream>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "caustics/scenes/scenes.h"
#include "gltf_util.h"
#include "mesh_checks.h"

namespace caustics::scenes {
namespace {

namespace fs = std::filesystem;
using test::loadGltf;
using test::readAccessor;

const fs::path kCheckedIn = fs::path(CAUSTICS_SOURCE_DIR) / "scenes";

class TempDir {
 public:
  explicit TempDir(const std::string& tag)
      : m_path(fs::temp_directory_path() /
               ("caustics_scenes_" + tag + "_" + std::to_string(::getpid()))) {
    fs::remove_all(m_path);
    fs::create_directories(m_path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(m_path, ec);
  }
  const fs::path& path() const { return m_path; }

 private:
  fs::path m_path;
};

std::string readBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary | std::ios::ate);
  if (!in) return "<missing " + p.string() + ">";
  std::string bytes(static_cast<size_t>(in.tellg()), '\0');
  in.seekg(0);
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return bytes;
}

void writeAll(const fs::path& dir) {
  for (std::string_view name : sceneNames())
    writeScene(generateScene(name, {}), dir);
}

TEST(SceneGenerator, TwoRunsWriteIdenticalBytes) {
  TempDir a("det_a");
  TempDir b("det_b");
  writeAll(a.path());
  writeAll(b.path());
  for (std::string_view n : sceneNames()) {
    const std::string name(n);
    for (const std::string ext : {".gltf", ".bin"}) {
      const fs::path rel = fs::path(name) / (name + ext);
      const std::string first = readBytes(a.path() / rel);
      ASSERT_GT(first.size(), 0u) << rel;
      EXPECT_TRUE(first == readBytes(b.path() / rel)) << rel << " differs between two runs";
    }
    // Only the two files: the staging folder is gone.
    EXPECT_EQ(std::distance(fs::directory_iterator(a.path() / name), fs::directory_iterator{}), 2)
        << name;
  }
}

TEST(SceneGenerator, CheckedInScenesMatchTheGenerator) {
  TempDir fresh("current");
  writeAll(fresh.path());
  for (std::string_view n : sceneNames()) {
    const std::string name(n);
    for (const std::string ext : {".gltf", ".bin"}) {
      const fs::path rel = fs::path(name) / (name + ext);
      EXPECT_TRUE(readBytes(fresh.path() / rel) == readBytes(kCheckedIn / rel))
          << "scenes/" << rel.string()
          << " is not the generator's current output: regenerate with "
             "`build/bin/caustics-scenegen --out scenes` and check the files in";
    }
  }
}

TEST(SceneGenerator, RejectsBadOptionsAndNames) {
  GeneratorOptions o;
  o.atriumLights = kAtriumBaseLights - 1;
  EXPECT_THROW(validateOptions(o), SceneError);
  o.atriumLights = kMaxAtriumLights + 1;
  EXPECT_THROW(validateOptions(o), SceneError);
  o = {};
  o.atriumTriangles = 0;
  EXPECT_THROW(validateOptions(o), SceneError);
  o.atriumTriangles = kMaxAtriumTriangles + 1;
  EXPECT_THROW(generateScene("atrium", o), SceneError);
  EXPECT_THROW(generateScene("no_such_scene", {}), SceneError);
}

TEST(SceneGenerator, UnwritableOutputIsAnErrorAndWritesNothing) {
  TempDir dir("unwritable");
  // A regular file where the scene's folder should go.
  const fs::path blocker = dir.path() / "glass_sphere";
  std::ofstream(blocker) << "x";
  EXPECT_THROW(writeScene(generateScene("glass_sphere", {}), dir.path()), SceneError);
  EXPECT_EQ(readBytes(blocker), "x");
}

// --- per-scene structure --------------------------------------------------------------------

struct Expectation {
  std::string name;
  std::map<std::string, int> lightTypes;  // type -> count
  size_t minTriangles;
  int transmissiveNodes;
  int metalNodes;
};

// gtest prints parameters; show the scene name rather than raw bytes.
void PrintTo(const Expectation& e, std::ostream* os) {
  *os << e.name;
}

const std::vector<Expectation>& expectations() {
  static const std::vector<Expectation> e = {
      {"glass_sphere", {{"point", 1}}, 10'000, 1, 0},
      {"metal_ring", {{"spot", 1}}, 4'000, 0, 1},
      {"cornell_box", {{"point", 1}}, 5'000, 1, 1},
      {"atrium", {{"directional", 1}, {"point", 2}, {"spot", 1}}, 100'000, 4, 2},
      {"pool", {{"directional", 1}}, 40'000, 1, 0},
      {"glass_sphere_mirror", {{"point", 1}}, 10'000, 1, 1},
  };
  return e;
}

const tinygltf::Value* materialExtension(const tinygltf::Material& m, const std::string& ext) {
  const auto it = m.extensions.find(ext);
  return it == m.extensions.end() ? nullptr : &it->second;
}

bool isTransmissive(const tinygltf::Model& m, int material) {
  if (material < 0) return false;
  const tinygltf::Value* t = materialExtension(m.materials.at(static_cast<size_t>(material)),
                                               "KHR_materials_transmission");
  return t && test::numberOr(*t, "transmissionFactor", 0.0) > 0.0;
}

bool isMetal(const tinygltf::Model& m, int material) {
  return material >= 0 &&
         m.materials.at(static_cast<size_t>(material)).pbrMetallicRoughness.metallicFactor >= 0.9;
}

int nodeMaterial(const tinygltf::Model& m, const tinygltf::Node& n) {
  return m.meshes.at(static_cast<size_t>(n.mesh)).primitives.at(0).material;
}

class SceneStructure : public ::testing::TestWithParam<Expectation> {
 protected:
  void SetUp() override {
    const std::string& name = GetParam().name;
    m_model = loadGltf(kCheckedIn / name / (name + ".gltf"));
  }
  tinygltf::Model m_model;
};

TEST_P(SceneStructure, UsesOneExternalBufferNamedAfterTheScene) {
  ASSERT_EQ(m_model.buffers.size(), 1u);
  EXPECT_EQ(m_model.buffers[0].uri, GetParam().name + ".bin");
  EXPECT_EQ(m_model.asset.version, "2.0");
  EXPECT_EQ(m_model.scenes.size(), 1u);
  EXPECT_EQ(m_model.defaultScene, 0);
  EXPECT_EQ(m_model.scenes[0].nodes.size(), m_model.nodes.size());
}

TEST_P(SceneStructure, MeshesAreWellFormedTriangleLists) {
  size_t triangles = 0;
  for (const tinygltf::Node& node : m_model.nodes) {
    if (node.mesh < 0) continue;
    const tinygltf::Mesh& mesh = m_model.meshes.at(static_cast<size_t>(node.mesh));
    for (const tinygltf::Primitive& p : mesh.primitives) {
      SCOPED_TRACE("mesh " + mesh.name);
      ASSERT_EQ(p.mode, TINYGLTF_MODE_TRIANGLES);
      ASSERT_TRUE(p.attributes.count("POSITION") && p.attributes.count("NORMAL") &&
                  p.attributes.count("TEXCOORD_0"));
      ASSERT_GE(p.indices, 0);
      ASSERT_GE(p.material, 0);
      const auto positions = readAccessor<glm::vec3>(m_model, p.attributes.at("POSITION"));
      const auto normals = readAccessor<glm::vec3>(m_model, p.attributes.at("NORMAL"));
      const auto uvs = readAccessor<glm::vec2>(m_model, p.attributes.at("TEXCOORD_0"));
      const tinygltf::Accessor& indexAccessor =
          m_model.accessors.at(static_cast<size_t>(p.indices));
      ASSERT_EQ(indexAccessor.componentType, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
      const auto indices = readAccessor<uint32_t>(m_model, p.indices);
      ASSERT_EQ(normals.size(), positions.size());
      ASSERT_EQ(uvs.size(), positions.size());
      ASSERT_EQ(indices.size() % 3, 0u);
      for (uint32_t i : indices)
        ASSERT_LT(i, positions.size());
      glm::vec3 lo(INFINITY);
      glm::vec3 hi(-INFINITY);
      for (size_t i = 0; i < positions.size(); ++i) {
        ASSERT_TRUE(std::isfinite(positions[i].x) && std::isfinite(positions[i].y) &&
                    std::isfinite(positions[i].z))
            << "position " << i;
        ASSERT_TRUE(std::isfinite(uvs[i].x) && std::isfinite(uvs[i].y)) << "uv " << i;
        ASSERT_NEAR(glm::length(glm::dvec3(normals[i])), 1.0, 1e-5) << "normal " << i;
        lo = glm::min(lo, positions[i]);
        hi = glm::max(hi, positions[i]);
      }
      const tinygltf::Accessor& pa =
          m_model.accessors.at(static_cast<size_t>(p.attributes.at("POSITION")));
      ASSERT_EQ(pa.minValues.size(), 3u);
      ASSERT_EQ(pa.maxValues.size(), 3u);
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(pa.minValues[c], double(lo[c]));
        EXPECT_EQ(pa.maxValues[c], double(hi[c]));
      }
      EXPECT_EQ(test::windingMismatches(positions, normals, indices), 0u)
          << "triangles whose winding disagrees with their normals";
      triangles += indices.size() / 3;
    }
  }
  EXPECT_GE(triangles, GetParam().minTriangles);
}

TEST_P(SceneStructure, TransmissiveMeshesAreClosedAndOutwardOriented) {
  int transmissive = 0;
  int metal = 0;
  for (const tinygltf::Node& node : m_model.nodes) {
    if (node.mesh < 0) continue;
    const int material = nodeMaterial(m_model, node);
    if (isMetal(m_model, material)) ++metal;
    if (!isTransmissive(m_model, material)) continue;
    ++transmissive;
    SCOPED_TRACE("node " + node.name);
    const tinygltf::Primitive& p = m_model.meshes.at(static_cast<size_t>(node.mesh)).primitives[0];
    test::TriangleSoup soup{readAccessor<glm::vec3>(m_model, p.attributes.at("POSITION")),
                            readAccessor<uint32_t>(m_model, p.indices)};
    const test::Topology t = test::analyzeTopology(soup);
    EXPECT_EQ(t.boundaryOrNonManifoldEdges, 0u) << "edges not shared by exactly two triangles";
    EXPECT_EQ(t.misorientedEdges, 0u) << "inconsistently wound edges";
    EXPECT_EQ(t.degenerateTriangles, 0u);
    EXPECT_EQ(t.eulerCharacteristic, 2) << "not a single sphere-like shell";
    EXPECT_GT(test::signedVolume(soup), 0.0) << "inward-facing";
  }
  EXPECT_EQ(transmissive, GetParam().transmissiveNodes);
  EXPECT_EQ(metal, GetParam().metalNodes);
}

TEST_P(SceneStructure, LightsHaveTheExpectedTypesAndSaneValues) {
  std::map<std::string, int> types;
  std::set<std::string> names;
  for (const test::WorldLight& l : test::worldLights(m_model)) {
    ++types[l.type];
    EXPECT_TRUE(names.insert(l.name).second) << "duplicate light name " << l.name;
    EXPECT_GT(l.intensity, 0.0) << l.name;
    if (l.type == "directional") {
      EXPECT_LT(l.direction.y, -0.5) << l.name << " is not overhead";
    }
    if (l.type == "spot") {
      EXPECT_GE(l.innerCone, 0.0);
      EXPECT_LT(l.innerCone, l.outerCone);
      EXPECT_LE(l.outerCone, 0.5 * std::numbers::pi);
    }
  }
  EXPECT_EQ(types, GetParam().lightTypes);
  EXPECT_EQ(m_model.lights.size(), names.size()) << "every light is placed by exactly one node";
}

TEST_P(SceneStructure, ExtensionsUsedListsExactlyWhatIsUsed) {
  std::set<std::string> used;
  for (const tinygltf::Material& m : m_model.materials) {
    for (const auto& [name, value] : m.extensions)
      used.insert(name);
  }
  if (!m_model.lights.empty()) used.insert("KHR_lights_punctual");
  const std::set<std::string> declared(m_model.extensionsUsed.begin(),
                                       m_model.extensionsUsed.end());
  EXPECT_EQ(declared, used);
  EXPECT_TRUE(m_model.extensionsRequired.empty());
}

TEST_P(SceneStructure, SpecularMaterialsCarryTheirExtensions) {
  for (const tinygltf::Material& m : m_model.materials) {
    SCOPED_TRACE("material " + m.name);
    const auto& pbr = m.pbrMetallicRoughness;
    if (const tinygltf::Value* t = materialExtension(m, "KHR_materials_transmission")) {
      EXPECT_EQ(test::numberOr(*t, "transmissionFactor", 0.0), 1.0);
      EXPECT_EQ(pbr.metallicFactor, 0.0);
      EXPECT_EQ(pbr.roughnessFactor, 0.0);
      const tinygltf::Value* ior = materialExtension(m, "KHR_materials_ior");
      ASSERT_NE(ior, nullptr);
      const double n = test::numberOr(*ior, "ior", 0.0);
      EXPECT_TRUE(n == 1.5 || n == 1.33) << n;
      const tinygltf::Value* volume = materialExtension(m, "KHR_materials_volume");
      ASSERT_NE(volume, nullptr) << "a solid, not a thin wall";
      EXPECT_GT(test::numberOr(*volume, "thicknessFactor", 0.0), 0.0);
      EXPECT_NE(materialExtension(m, "KHR_materials_specular"), nullptr);
    } else if (pbr.metallicFactor >= 0.9) {
      EXPECT_EQ(pbr.metallicFactor, 1.0);
      EXPECT_LE(pbr.roughnessFactor, 0.05) << "a polished metal";
    } else {
      EXPECT_EQ(pbr.metallicFactor, 0.0);
      EXPECT_EQ(pbr.roughnessFactor, 1.0) << "a diffuse receiver";
      EXPECT_TRUE(m.extensions.empty());
    }
    for (double c : pbr.baseColorFactor) {
      EXPECT_GE(c, 0.0);
      EXPECT_LE(c, 1.0);
    }
  }
}

// Camera 0 frames every specular object: inside its field of view (16:9) and not hidden.
TEST_P(SceneStructure, FirstCameraSeesEverySpecularObject) {
  ASSERT_GE(m_model.cameras.size(), 1u);
  for (const tinygltf::Camera& c : m_model.cameras) {
    EXPECT_EQ(c.type, "perspective");
    EXPECT_GT(c.perspective.yfov, 0.0);
    EXPECT_LT(c.perspective.yfov, std::numbers::pi);
    EXPECT_GT(c.perspective.znear, 0.0);
    EXPECT_GT(c.perspective.zfar, c.perspective.znear);
  }
  const tinygltf::Node* cameraNode = nullptr;
  for (const tinygltf::Node& n : m_model.nodes) {
    if (n.camera == 0) cameraNode = &n;
  }
  ASSERT_NE(cameraNode, nullptr);
  ASSERT_EQ(cameraNode->rotation.size(), 4u);
  const glm::dmat4 view = test::nodeMatrix(*cameraNode);
  const glm::dvec3 eye(view[3]);
  const glm::dvec3 forward = -glm::normalize(glm::dvec3(view[2]));
  const glm::dvec3 up = glm::normalize(glm::dvec3(view[1]));
  const glm::dvec3 right = glm::normalize(glm::dvec3(view[0]));
  const double tanY = std::tan(0.5 * m_model.cameras[0].perspective.yfov);
  const double tanX = tanY * 16.0 / 9.0;

  const std::vector<test::WorldTriangle> tris = test::worldTriangles(m_model);
  for (size_t ni = 0; ni < m_model.nodes.size(); ++ni) {
    const tinygltf::Node& node = m_model.nodes[ni];
    if (node.mesh < 0) continue;
    const int material = nodeMaterial(m_model, node);
    if (!isTransmissive(m_model, material) && !isMetal(m_model, material)) continue;
    SCOPED_TRACE("node " + node.name);
    glm::dvec3 lo(INFINITY);
    glm::dvec3 hi(-INFINITY);
    for (const test::WorldTriangle& t : tris) {
      if (t.node != static_cast<int>(ni)) continue;
      for (const glm::dvec3& p : {t.a, t.b, t.c}) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
      }
    }
    const glm::dvec3 centre = 0.5 * (lo + hi);
    const glm::dvec3 d = centre - eye;
    const double depth = glm::dot(d, forward);
    ASSERT_GT(depth, 0.0) << "behind the camera";
    EXPECT_LT(std::abs(glm::dot(d, up)) / depth, tanY);
    EXPECT_LT(std::abs(glm::dot(d, right)) / depth, tanX);
    // Nothing else stands between the camera and the object's bounding sphere.
    const double boundRadius = 0.5 * glm::length(hi - lo);
    const test::Hit hit = test::castRay(tris, eye, glm::normalize(d));
    ASSERT_NE(hit.triangle, nullptr);
    EXPECT_TRUE(hit.triangle->node == static_cast<int>(ni) || hit.t >= glm::length(d) - boundRadius)
        << "occluded by node " << m_model.nodes[static_cast<size_t>(hit.triangle->node)].name;
  }
}

INSTANTIATE_TEST_SUITE_P(AllScenes, SceneStructure, ::testing::ValuesIn(expectations()),
                         [](const ::testing::TestParamInfo<Expectation>& param) {
                           return param.param.name;
                         });

// --- atrium scaling ---------------------------------------------------------------------------

TEST(Atrium, DefaultHasFourLightsAndAtLeast100kTriangles) {
  const GeneratedScene s = generateScene("atrium", {});
  EXPECT_GE(s.stats.triangles, 100'000u);
  EXPECT_LE(s.stats.triangles, 150'000u);
  EXPECT_EQ(s.stats.lights, 4u);
}

TEST(Atrium, TriangleTargetScalesTessellation) {
  GeneratorOptions o;
  o.atriumTriangles = 1'000'000;
  const GeneratedScene big = generateScene("atrium", o);
  EXPECT_GE(big.stats.triangles, 1'000'000u);
  EXPECT_LE(big.stats.triangles, 1'030'000u) << "tessellation overshoots the target";
  // A tiny target falls back to the coarsest tessellation, which a larger target may also get.
  o.atriumTriangles = 1'000;
  const GeneratedScene small = generateScene("atrium", o);
  EXPECT_GE(small.stats.triangles, 1'000u);
  EXPECT_LT(small.stats.triangles, generateScene("atrium", {}).stats.triangles);
}

TEST(Atrium, ExtraLightsAreDistinctAisleLights) {
  GeneratorOptions o;
  o.atriumLights = 16;
  const GeneratedScene s = generateScene("atrium", o);
  const std::vector<test::WorldLight> lights = test::worldLights(s.model);
  ASSERT_EQ(lights.size(), 16u);
  int directional = 0;
  std::set<std::array<double, 3>> positions;
  for (const test::WorldLight& l : lights) {
    if (l.type == "directional") {
      ++directional;
      continue;
    }
    EXPECT_TRUE(positions.insert({l.position.x, l.position.y, l.position.z}).second)
        << l.name << " shares a position";
    // Inside the building's shell (between the end walls, the aisle walls, under the roof).
    EXPECT_LT(std::abs(l.position.z), 4.5) << l.name;
    EXPECT_GT(l.position.y, 0.0) << l.name;
    if (l.name.rfind("aisle_", 0) == 0) {
      EXPECT_LT(std::abs(l.position.x), 8.0) << l.name;
    }
  }
  EXPECT_EQ(directional, 1);
  o.atriumLights = kMaxAtriumLights;
  EXPECT_EQ(generateScene("atrium", o).stats.lights, static_cast<size_t>(kMaxAtriumLights));
}

}  // namespace
}  // namespace caustics::scenes
