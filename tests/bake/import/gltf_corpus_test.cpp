// importGltf on files made by others: Debian's assimp-testmodels (a negative corpus: each file is
// broken in one known way) and the project's shared real-world assets. Both skip when absent.
#include <cstdlib>

#include <gtest/gtest.h>

#include "caustics/bake/error.h"
#include "caustics/bake/import.h"
#include "test_gltf.h"

namespace caustics::bake {
namespace {

using test::containsAll;
using test::joinWarnings;
namespace fs = std::filesystem;

const fs::path kAssimpDir = "/usr/share/assimp/models/glTF2";

fs::path assimpFile(const std::string& relative) {
  return kAssimpDir / relative;
}

// Shared assets live beside the repository (…/shared/assets); CAUSTICS_ASSETS_DIR overrides.
fs::path assetsDir() {
  if (const char* env = std::getenv("CAUSTICS_ASSETS_DIR")) return env;
  return fs::path(CAUSTICS_SOURCE_DIR) / ".." / "shared" / "assets";
}

#define SKIP_WITHOUT(path)                                              \
  if (!fs::exists(path)) {                                              \
    GTEST_SKIP() << (path).string()                                     \
                 << " is absent (install assimp-testmodels or provide " \
                    "the shared assets)";                               \
  }

std::string importError(const fs::path& path) {
  try {
    importGltf(path);
  } catch (const BakeError& e) {
    return e.what();
  }
  return "(no error)";
}

struct NegativeCase {
  const char* file;
  // What is wrong in the file, as the message must name it.
  std::vector<std::string> expect;
};

void PrintTo(const NegativeCase& c, std::ostream* os) {
  *os << c.file;
}

class AssimpNegative : public testing::TestWithParam<NegativeCase> {};

TEST_P(AssimpNegative, IsRejectedNamingTheProblem) {
  const fs::path path = assimpFile(GetParam().file);
  SKIP_WITHOUT(path);
  const std::string err = importError(path);
  EXPECT_TRUE(containsAll(err, GetParam().expect)) << err;
  EXPECT_TRUE(containsAll(err, {path.string()})) << "the message names the file: " << err;
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, AssimpNegative,
    testing::Values(
        // Index 255 (first element) into 24 vertices.
        NegativeCase{"IndexOutOfRange/IndexOutOfRange.gltf",
                     {"accessor 0 (mesh 0 'Mesh', primitive 0, indices)", "index 255", "element 0",
                      "vertex count 24"}},
        // Every index is 65535 (the restart value) into 24 vertices.
        NegativeCase{"IndexOutOfRange/AllIndicesOutOfRange.gltf",
                     {"accessor 0 (mesh 0 'Mesh', primitive 0, indices)", "index 65535"}},
        // BoxTextured0.bin is not shipped next to the glTF.
        NegativeCase{"MissingBin/BoxTextured.gltf",
                     {"buffer 0 ('BoxTextured0.bin')", "file not found"}},
        // meshes[0].primitives is an object.
        NegativeCase{"wrongTypes/badArray.gltf",
                     {"meshes[0].primitives", "expected an array, got object"}},
        // An extension value that is a string.
        NegativeCase{"wrongTypes/badExtension.gltf",
                     {"materials[0].pbrMetallicRoughness.baseColorTexture.extensions."
                      "KHR_texture_transform",
                      "expected an object, got string"}},
        // normalTexture.scale is a string (and normalTexture lacks its index).
        NegativeCase{"wrongTypes/badNumber.gltf",
                     {"materials[0].normalTexture.scale", "expected a number, got string",
                      "materials[0].normalTexture.index", "required"}},
        // pbrMetallicRoughness is an array.
        NegativeCase{"wrongTypes/badObject.gltf",
                     {"materials[0].pbrMetallicRoughness", "expected an object, got array"}},
        // scenes[0].name is a number.
        NegativeCase{"wrongTypes/badString.gltf",
                     {"scenes[0].name", "expected a string, got integer 42"}},
        // A texture index of -1.
        NegativeCase{
            "wrongTypes/badUint.gltf",
            {"materials[0].pbrMetallicRoughness.baseColorTexture.index", "-1", "out of range"}},
        // "scene": "hello".
        NegativeCase{"SchemaFailures/sceneWrongType.gltf",
                     {"scene: expected an integer, got string \"hello\""}},
        // POSITION x components are +-inf.
        NegativeCase{
            "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb",
            {"accessor 2 (mesh 0 'Mesh', primitive 0, POSITION)", "vertex 0 component 0 is -inf"}},
        // TruncatedCube draws TRIANGLES from 35 vertices.
        NegativeCase{"IncorrectVertexArrays/Cube.gltf",
                     {"mesh 1 'TruncatedCube', primitive 0", "35 vertices", "multiple of 3"}},
        // node 0 -> node 1 -> node 0.
        NegativeCase{"RecursiveNodes/RecursiveNodes.gltf", {"cycle", "node 0 -> node 1 -> node 0"}},
        // "scene": 0 without any scenes.
        NegativeCase{"TestNoRootNode/NoScene.gltf",
                     {"scene: 0 is out of range (scenes has 0 entries)"}}),
    [](const testing::TestParamInfo<NegativeCase>& param) {
      std::string name = fs::path(param.param.file).stem().string() + "_" +
                         fs::path(param.param.file).parent_path().string();
      for (char& c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      }
      return name;
    });

TEST(AssimpCorpus, BoxBadNormalsIsRepairedWithAWarning) {
  const fs::path path = assimpFile("BoxBadNormals-glTF-Binary/BoxBadNormals.glb");
  SKIP_WITHOUT(path);
  const Scene scene = importGltf(path);
  ASSERT_EQ(scene.meshes.size(), 1u);
  const Geometry& g = scene.meshes[0].geometries.at(0);
  EXPECT_EQ(g.indices.size(), 36u);
  EXPECT_EQ(g.positions.size(), 24u);
  EXPECT_TRUE(g.normals.empty()) << "zero-length normals: dropped for mesh cleanup to recompute";
  EXPECT_TRUE(containsAll(joinWarnings(scene), {"accessor 1 (mesh 0 'Mesh', primitive 0, NORMAL)",
                                                "zero-length", "dropped"}))
      << joinWarnings(scene);
}

TEST(AssimpCorpus, CamerasKeepsThePerspectiveOneAndSkipsOrthographic) {
  const fs::path path = assimpFile("cameras/Cameras.gltf");
  SKIP_WITHOUT(path);
  const Scene scene = importGltf(path);
  ASSERT_EQ(scene.cameras.size(), 1u);
  EXPECT_FLOAT_EQ(scene.cameras[0].yfov, 0.7f);
  EXPECT_FLOAT_EQ(scene.cameras[0].znear, 0.01f);
  EXPECT_FLOAT_EQ(scene.cameras[0].zfar, 100.0f);
  EXPECT_FLOAT_EQ(scene.cameras[0].transform[3][2], 3.0f);
  EXPECT_TRUE(containsAll(joinWarnings(scene), {"camera 1", "orthographic"}))
      << joinWarnings(scene);
}

TEST(AssimpCorpus, SceneWithoutNodesImportsEmptyWithAWarning) {
  const fs::path path = assimpFile("TestNoRootNode/SceneWithoutNodes.gltf");
  SKIP_WITHOUT(path);
  const Scene scene = importGltf(path);
  EXPECT_TRUE(scene.instances.empty());
  EXPECT_TRUE(containsAll(joinWarnings(scene), {"scene 0", "no mesh instances"}));
}

// glTF-Asset-Generator's Mesh_PrimitiveMode set: 00-03 are points/lines (no triangles), 04-06
// strip/fan/list, 07-15 indexed variants with every index component type. Every triangle mode
// draws the same 1x1 square of two triangles facing +Z.
TEST(AssimpCorpus, AssetGeneratorPrimitiveModes) {
  const fs::path dir = assimpFile("glTF-Asset-Generator/Mesh_PrimitiveMode");
  SKIP_WITHOUT(dir);
  int triangleFiles = 0, lineFiles = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".gltf") continue;
    SCOPED_TRACE(entry.path().filename().string());
    const Scene scene = importGltf(entry.path());
    size_t triangles = 0;
    for (const Mesh& m : scene.meshes) {
      for (const Geometry& g : m.geometries) {
        triangles += g.indices.size() / 3;
        for (size_t t = 0; t < g.indices.size() / 3; ++t) {
          EXPECT_GT(test::triangleNormal(g, t).z, 0.0f) << "triangle " << t << " faces -Z";
        }
      }
    }
    if (triangles == 0) {
      ++lineFiles;
      EXPECT_TRUE(containsAll(joinWarnings(scene), {"primitive 0: mode", "skipped"}))
          << joinWarnings(scene);
    } else {
      ++triangleFiles;
      EXPECT_EQ(triangles, 2u);
    }
  }
  EXPECT_GT(triangleFiles, 0);
  EXPECT_GT(lineFiles, 0);
}

// --- the shared assets ------------------------------------------------------------------------

struct AssetStats {
  size_t triangles = 0;
  size_t transmissive = 0;
};

AssetStats stats(const Scene& scene) {
  AssetStats s;
  for (const Mesh& m : scene.meshes) {
    for (const Geometry& g : m.geometries)
      s.triangles += g.indices.size() / 3;
  }
  for (const Material& m : scene.materials)
    s.transmissive += m.params.transmission > 0 ? 1 : 0;
  return s;
}

std::vector<fs::path> sharedAssets() {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& model : fs::directory_iterator(assetsDir(), ec)) {
    if (!model.is_directory()) continue;
    // <model>/glTF*/<file> and, for single-file assets, <model>/<file>.
    std::vector<fs::path> dirs = {model.path()};
    for (const auto& sub : fs::directory_iterator(model.path(), ec)) {
      if (sub.is_directory() && sub.path().filename().string().rfind("glTF", 0) == 0) {
        dirs.push_back(sub.path());
      }
    }
    for (const fs::path& d : dirs) {
      for (const auto& f : fs::directory_iterator(d, ec)) {
        const std::string ext = f.path().extension().string();
        if (f.is_regular_file() && (ext == ".gltf" || ext == ".glb")) out.push_back(f.path());
      }
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(SharedAssets, EveryAssetImports) {
  const fs::path dir = assetsDir();
  SKIP_WITHOUT(dir);
  const std::vector<fs::path> files = sharedAssets();
  ASSERT_FALSE(files.empty()) << "no .gltf/.glb under " << dir;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    Scene scene;
    try {
      scene = importGltf(file);
    } catch (const BakeError& e) {
      ADD_FAILURE() << e.what();
      continue;
    }
    const AssetStats s = stats(scene);
    EXPECT_GT(s.triangles, 0u);
    EXPECT_FALSE(scene.instances.empty());
    EXPECT_EQ(scene.sourceFiles.front(), file);
    for (const fs::path& f : scene.sourceFiles)
      EXPECT_TRUE(fs::is_regular_file(f)) << f;
    for (const Instance& inst : scene.instances)
      ASSERT_LT(inst.mesh, scene.meshes.size());
    for (const Mesh& m : scene.meshes) {
      for (const Geometry& g : m.geometries) {
        ASSERT_LT(g.material, scene.materials.size());
        ASSERT_EQ(g.indices.size() % 3, 0u);
        for (uint32_t i : g.indices)
          ASSERT_LT(i, g.positions.size());
        ASSERT_TRUE(g.normals.empty() || g.normals.size() == g.positions.size());
        ASSERT_TRUE(g.uvs.empty() || g.uvs.size() == g.positions.size());
      }
    }
    const std::string model = file.parent_path().filename().string().rfind("glTF", 0) == 0
                                  ? file.parent_path().parent_path().filename().string()
                                  : file.parent_path().filename().string();
    if (model == "LightsPunctualLamp") {
      EXPECT_EQ(scene.lights.size(), 5u);
      for (const Light& l : scene.lights)
        EXPECT_EQ(l.type, formats::LightType::Point);
    } else {
      EXPECT_TRUE(scene.lights.empty()) << "only the lamp ships its own lights";
    }
    if (model == "TransmissionTest" || model == "TransmissionRoughnessTest" ||
        model == "AttenuationTest") {
      EXPECT_GT(s.transmissive, 0u);
    }
    if (model == "ToyCar") {
      EXPECT_EQ(scene.cameras.size(), 8u) << "ToyCar ships 8 cameras";
    }
    if (model == "SponzaLOD4-GeometryOnly") {
      EXPECT_EQ(scene.materials.size(), 1u);
      EXPECT_EQ(scene.materials.at(0).name, "default");
    }
  }
}

}  // namespace
}  // namespace caustics::bake
