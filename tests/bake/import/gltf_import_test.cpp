// importGltf on small glTFs written by the tests: each states its asset and the exact answer.
#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "caustics/bake/error.h"
#include "caustics/bake/import.h"
#include "test_gltf.h"

namespace caustics::bake {
namespace {

using namespace test;
using nlohmann::json;
namespace fs = std::filesystem;

constexpr float kEps = 1e-5f;

// The BakeError text of importing `path`, or "(no error)".
std::string importError(const fs::path& path) {
  try {
    importGltf(path);
  } catch (const BakeError& e) {
    return e.what();
  }
  return "(no error)";
}

void expectVec3(const glm::vec3& a, const glm::vec3& b, float eps = kEps) {
  EXPECT_NEAR(a.x, b.x, eps) << "x";
  EXPECT_NEAR(a.y, b.y, eps) << "y";
  EXPECT_NEAR(a.z, b.z, eps) << "z";
}

glm::vec3 transformPoint(const glm::mat4& m, const glm::vec3& p) {
  return glm::vec3(m * glm::vec4(p, 1.0f));
}

// --- hierarchy ---------------------------------------------------------------------------------

TEST(GltfImport, ChildOfTranslatedScaledParentGetsComposedWorldTransform) {
  TempDir dir;
  GltfBuilder b;
  const int mesh = b.addTriangleMesh("tri");
  // child: translate (1, 0, 0), rotate 90 degrees about +Y (x, y, z, w).
  const float s = std::sqrt(0.5f);
  const int child = b.addNode(
      {{"name", "child"}, {"mesh", mesh}, {"translation", {1, 0, 0}}, {"rotation", {0, s, 0, s}}});
  const int parent = b.addNode({{"name", "parent"},
                                {"children", {child}},
                                {"translation", {10, 20, 30}},
                                {"scale", {2, 2, 2}}});
  b.setScene({parent});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "h"));
  ASSERT_EQ(scene.instances.size(), 1u);
  const glm::mat4& m = scene.instances[0].transform;
  EXPECT_EQ(scene.instances[0].name, "child");
  // World = T(10,20,30) S(2) * T(1,0,0) R_y(90): origin -> (12, 20, 30); local +X -> world -Z * 2.
  expectVec3(transformPoint(m, {0, 0, 0}), {12, 20, 30});
  expectVec3(transformPoint(m, {1, 0, 0}), {12, 20, 28});
  expectVec3(transformPoint(m, {0, 1, 0}), {12, 22, 30});
}

TEST(GltfImport, MatrixNodeIsColumnMajor) {
  TempDir dir;
  GltfBuilder b;
  const int mesh = b.addTriangleMesh("tri");
  // Column-major: the last four numbers are the translation.
  const int node =
      b.addNode({{"mesh", mesh}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 6, 7, 1}}});
  b.setScene({node});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "m"));
  ASSERT_EQ(scene.instances.size(), 1u);
  expectVec3(transformPoint(scene.instances[0].transform, {1, 1, 1}), {6, 7, 8});
  EXPECT_EQ(scene.instances[0].name, "node 0");
}

TEST(GltfImport, MeshUsedByTwoNodesGivesTwoInstancesOfOneMesh) {
  TempDir dir;
  GltfBuilder b;
  const int mesh = b.addTriangleMesh("tri");
  const int a = b.addNode({{"mesh", mesh}, {"translation", {1, 0, 0}}});
  const int c = b.addNode({{"mesh", mesh}, {"translation", {-1, 0, 0}}});
  b.setScene({a, c});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "two"));
  ASSERT_EQ(scene.meshes.size(), 1u);
  ASSERT_EQ(scene.instances.size(), 2u);
  EXPECT_EQ(scene.instances[0].mesh, 0u);
  EXPECT_EQ(scene.instances[1].mesh, 0u);
  expectVec3(transformPoint(scene.instances[1].transform, {0, 0, 0}), {-1, 0, 0});
}

TEST(GltfImport, DefaultSceneIsUsedAndOtherScenesIgnored) {
  TempDir dir;
  GltfBuilder b;
  const int mesh = b.addTriangleMesh("tri");
  const int n0 = b.addNode({{"mesh", mesh}, {"name", "in scene 0"}});
  const int n1 = b.addNode({{"mesh", mesh}, {"name", "in scene 1"}});
  b.json()["scenes"] = json::array({{{"nodes", {n0}}}, {{"nodes", {n1}}}});
  b.json()["scene"] = 1;
  const Scene scene = importGltf(b.writeGltf(dir.path(), "scenes"));
  ASSERT_EQ(scene.instances.size(), 1u);
  EXPECT_EQ(scene.instances[0].name, "in scene 1");
}

TEST(GltfImport, WithoutScenesEveryRootNodeIsShown) {
  TempDir dir;
  GltfBuilder b;
  const int mesh = b.addTriangleMesh("tri");
  const int child = b.addNode({{"mesh", mesh}, {"name", "child"}});
  b.addNode({{"mesh", mesh}, {"name", "root a"}, {"children", {child}}});
  b.addNode({{"mesh", mesh}, {"name", "root b"}});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "noscene"));
  EXPECT_EQ(scene.instances.size(), 3u);
}

TEST(GltfImport, NodeWithTwoParentsIsRejectedNamingIt) {
  TempDir dir;
  GltfBuilder b;
  const int mesh = b.addTriangleMesh("tri");
  const int shared = b.addNode({{"mesh", mesh}, {"name", "shared"}});
  const int a = b.addNode({{"children", {shared}}});
  const int c = b.addNode({{"children", {shared}}});
  b.setScene({a, c});
  const std::string err = importError(b.writeGltf(dir.path(), "dag"));
  EXPECT_TRUE(containsAll(err, {"node 0 'shared'", "two parents", "node 1", "node 2"})) << err;
}

TEST(GltfImport, HierarchyCycleIsRejectedNamingTheNodes) {
  TempDir dir;
  GltfBuilder b;
  b.addNode({{"name", "a"}, {"children", {1}}});
  b.addNode({{"name", "b"}, {"children", {2}}});
  b.addNode({{"name", "c"}, {"children", {1}}});
  b.setScene({0});
  const std::string err = importError(b.writeGltf(dir.path(), "cycle"));
  // a -> b -> c -> b: node b has two parents (a and c) which is found first.
  EXPECT_TRUE(containsAll(err, {"node 1 'b'", "two parents"})) << err;

  GltfBuilder loop;
  loop.addNode({{"name", "a"}, {"children", {1}}});
  loop.addNode({{"name", "b"}, {"children", {2}}});
  loop.addNode({{"name", "c"}, {"children", {0}}});
  const std::string err2 = importError(loop.writeGltf(dir.path(), "loop"));
  EXPECT_TRUE(containsAll(err2, {"cycle", "node 0 'a'", "node 1 'b'", "node 2 'c'"})) << err2;
}

TEST(GltfImport, SceneRootThatIsAChildIsRejected) {
  TempDir dir;
  GltfBuilder b;
  const int mesh = b.addTriangleMesh("tri");
  const int child = b.addNode({{"mesh", mesh}});
  const int parent = b.addNode({{"children", {child}}});
  b.setScene({parent, child});
  const std::string err = importError(b.writeGltf(dir.path(), "root"));
  EXPECT_TRUE(containsAll(err, {"scene 0", "node 0", "child of node 1"})) << err;
}

TEST(GltfImport, ZeroScaleNodeGetsNoInstanceAndAWarning) {
  TempDir dir;
  GltfBuilder b;
  const int mesh = b.addTriangleMesh("tri");
  const int hidden = b.addNode({{"mesh", mesh}, {"name", "hidden"}, {"scale", {0, 0, 0}}});
  b.setScene({hidden});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "zero"));
  EXPECT_TRUE(scene.instances.empty());
  EXPECT_TRUE(containsAll(joinWarnings(scene), {"node 0 'hidden'", "singular"}))
      << joinWarnings(scene);
}

// --- primitives --------------------------------------------------------------------------------

TEST(GltfImport, PointAndLinePrimitivesAreSkippedWithAWarningNamingThem) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}});
  const int mesh = b.addMesh(
      "mixed",
      {GltfBuilder::primitive(pos, -1, kPoints), GltfBuilder::primitive(pos, -1, kLines),
       GltfBuilder::primitive(pos, -1, kLineLoop), GltfBuilder::primitive(pos, -1, kLineStrip),
       GltfBuilder::primitive(pos, -1, kStrip), GltfBuilder::primitive(pos, -1, kFan)});
  const int lines = b.addMesh("only lines", {GltfBuilder::primitive(pos, -1, kLines)});
  b.setScene({b.addNode({{"mesh", mesh}}), b.addNode({{"mesh", lines}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "modes"));
  ASSERT_EQ(scene.meshes.size(), 2u);
  EXPECT_EQ(scene.meshes[0].geometries.size(), 2u);  // strip + fan
  EXPECT_TRUE(scene.meshes[1].geometries.empty());
  ASSERT_EQ(scene.instances.size(), 1u) << "a mesh of only lines gets no instance";
  const std::string w = joinWarnings(scene);
  EXPECT_TRUE(containsAll(
      w, {"mesh 0 'mixed', primitive 0: mode POINTS", "mesh 0 'mixed', primitive 1: mode LINES",
          "mesh 0 'mixed', primitive 2: mode LINE_LOOP",
          "mesh 0 'mixed', primitive 3: mode LINE_STRIP",
          "mesh 1 'only lines', primitive 0: mode LINES",
          "mesh 1 'only lines' has no triangle geometry"}))
      << w;
}

TEST(GltfImport, NonIndexedTrianglesGetSequentialIndices) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}});
  b.setScene({b.addNode({{"mesh", b.addMesh("m", {GltfBuilder::primitive(pos)})}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "seq"));
  const Geometry& g = scene.meshes.at(0).geometries.at(0);
  EXPECT_EQ(g.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(g.positions.size(), 6u);
  EXPECT_TRUE(g.normals.empty());
  EXPECT_TRUE(g.uvs.empty());
}

TEST(GltfImport, TriangleStripIsTriangulatedKeepingTheWinding) {
  TempDir dir;
  GltfBuilder b;
  // A zigzag strip in the XY plane; its first triangle is counter-clockwise seen from +Z.
  const std::vector<glm::vec3> v = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 2, 0}};
  const int pos = b.addVec3(v);
  b.setScene(
      {b.addNode({{"mesh", b.addMesh("strip", {GltfBuilder::primitive(pos, -1, kStrip)})}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "strip"));
  const Geometry& g = scene.meshes.at(0).geometries.at(0);
  // glTF 2.0 spec, "Topology Types": triangle i = {v_i, v_{i+1+i%2}, v_{i+2-i%2}}.
  EXPECT_EQ(g.indices, (std::vector<uint32_t>{0, 1, 2, 1, 3, 2, 2, 3, 4}));
  for (size_t t = 0; t < 3; ++t)
    EXPECT_GT(triangleNormal(g, t).z, 0.0f) << "triangle " << t;
}

TEST(GltfImport, TriangleStripDropsStitchingDegenerates) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {5, 0, 0}, {6, 0, 0}, {5, 1, 0}});
  // Two runs joined by repeated indices (the odd first run needs one extra repeat to keep the
  // parity): every triangle touching a repeat has zero area and is dropped.
  const int idx = b.addIndices16({0, 1, 2, 2, 2, 3, 3, 4, 5});
  b.setScene({b.addNode({{"mesh", b.addMesh("s", {GltfBuilder::primitive(pos, idx, kStrip)})}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "stitch"));
  const Geometry& g = scene.meshes.at(0).geometries.at(0);
  EXPECT_EQ(g.indices, (std::vector<uint32_t>{0, 1, 2, 3, 4, 5}));
  for (size_t t = 0; t < 2; ++t)
    EXPECT_GT(triangleNormal(g, t).z, 0.0f) << "triangle " << t;
}

TEST(GltfImport, TriangleFanIsTriangulatedKeepingTheWinding) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {-1, 1, 0}});
  b.setScene({b.addNode({{"mesh", b.addMesh("fan", {GltfBuilder::primitive(pos, -1, kFan)})}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "fan"));
  const Geometry& g = scene.meshes.at(0).geometries.at(0);
  // Spec: triangle i = {v_{i+1}, v_{i+2}, v_0}.
  EXPECT_EQ(g.indices, (std::vector<uint32_t>{1, 2, 0, 2, 3, 0, 3, 4, 0}));
  for (size_t t = 0; t < 3; ++t)
    EXPECT_GT(triangleNormal(g, t).z, 0.0f) << "triangle " << t;
}

TEST(GltfImport, TrianglesCountNotAMultipleOfThreeIsRejected) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}});
  b.setScene({b.addNode({{"mesh", b.addMesh("four", {GltfBuilder::primitive(pos)})}})});
  const std::string err = importError(b.writeGltf(dir.path(), "four"));
  EXPECT_TRUE(containsAll(err, {"mesh 0 'four', primitive 0", "4 vertices", "multiple of 3"}))
      << err;
}

TEST(GltfImport, IndexedPrimitiveKeepsOnlyReferencedVerticesInOrder) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{9, 9, 9}, {0, 0, 0}, {1, 0, 0}, {9, 9, 9}, {0, 1, 0}});
  const int idx = b.addIndices32({1, 2, 4});
  b.setScene({b.addNode({{"mesh", b.addMesh("m", {GltfBuilder::primitive(pos, idx)})}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "compact"));
  const Geometry& g = scene.meshes.at(0).geometries.at(0);
  ASSERT_EQ(g.positions.size(), 3u);
  EXPECT_EQ(g.indices, (std::vector<uint32_t>{0, 1, 2}));
  expectVec3(g.positions[2], {0, 1, 0});
}

TEST(GltfImport, IndexOutOfRangeNamesMeshPrimitiveAccessorAndIndex) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  const int idx = b.addIndices16({0, 1, 2, 0, 2, 7});
  b.setScene({b.addNode({{"mesh", b.addMesh("bad", {GltfBuilder::primitive(pos, idx)})}})});
  const std::string err = importError(b.writeGltf(dir.path(), "oob"));
  EXPECT_TRUE(containsAll(err, {"accessor 1", "mesh 0 'bad', primitive 0, indices", "index 7",
                                "element 5", "vertex count 3"}))
      << err;
}

TEST(GltfImport, AttributeCountMismatchIsRejected) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  const int nrm = b.addVec3({{0, 0, 1}, {0, 0, 1}});
  json prim = GltfBuilder::primitive(pos);
  prim["attributes"]["NORMAL"] = nrm;
  b.setScene({b.addNode({{"mesh", b.addMesh("m", {prim})}})});
  const std::string err = importError(b.writeGltf(dir.path(), "count"));
  EXPECT_TRUE(containsAll(err, {"accessor 1", "NORMAL", "count 2", "POSITION's count 3"})) << err;
}

TEST(GltfImport, NonFinitePositionIsRejected) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{0, 0, 0}, {1, std::nanf(""), 0}, {0, 1, 0}});
  b.setScene({b.addNode({{"mesh", b.addMesh("nan", {GltfBuilder::primitive(pos)})}})});
  const std::string err = importError(b.writeGltf(dir.path(), "nan"));
  EXPECT_TRUE(containsAll(err, {"accessor 0", "POSITION", "vertex 1 component 1", "nan"})) << err;
}

TEST(GltfImport, BadNormalsAreDroppedAndNonUnitNormalsRenormalized) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  const int zero = b.addVec3({{0, 0, 1}, {0, 0, 0}, {0, 0, 1}});
  const int longer = b.addVec3({{0, 0, 2}, {0, 0, 3}, {0, 0, 1}});
  json p0 = GltfBuilder::primitive(pos);
  p0["attributes"]["NORMAL"] = zero;
  json p1 = GltfBuilder::primitive(pos);
  p1["attributes"]["NORMAL"] = longer;
  b.setScene({b.addNode({{"mesh", b.addMesh("n", {p0, p1})}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "normals"));
  const Mesh& m = scene.meshes.at(0);
  EXPECT_TRUE(m.geometries.at(0).normals.empty());
  ASSERT_EQ(m.geometries.at(1).normals.size(), 3u);
  expectVec3(m.geometries.at(1).normals[1], {0, 0, 1});
  const std::string w = joinWarnings(scene);
  EXPECT_TRUE(containsAll(
      w, {"accessor 1 (mesh 0 'n', primitive 0, NORMAL)", "zero-length", "first at vertex 1",
          "dropped", "accessor 2 (mesh 0 'n', primitive 1, NORMAL)", "renormalized"}))
      << w;
}

TEST(GltfImport, NormalizedUnsignedByteTexcoordsAreMappedToUnitRange) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  // stride 4: two bytes of data, two of padding.
  const uint8_t uv[] = {0, 255, 7, 7, 255, 0, 7, 7, 51, 102, 7, 7};
  const int view = b.addView(uv, sizeof uv, 4);
  const int acc = b.addAccessor(view, kUByte, 3, "VEC2", 0, true);
  json prim = GltfBuilder::primitive(pos);
  prim["attributes"]["TEXCOORD_0"] = acc;
  b.setScene({b.addNode({{"mesh", b.addMesh("uv", {prim})}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "uv"));
  const Geometry& g = scene.meshes.at(0).geometries.at(0);
  ASSERT_EQ(g.uvs.size(), 3u);
  EXPECT_FLOAT_EQ(g.uvs[0].x, 0.0f);
  EXPECT_FLOAT_EQ(g.uvs[0].y, 1.0f);
  EXPECT_FLOAT_EQ(g.uvs[1].x, 1.0f);
  EXPECT_FLOAT_EQ(g.uvs[2].x, 0.2f);
  EXPECT_FLOAT_EQ(g.uvs[2].y, 0.4f);
}

TEST(GltfImport, WrongComponentTypesAreRejected) {
  TempDir dir;
  {
    GltfBuilder b;
    const uint16_t p[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const int acc = b.addAccessor(b.addView(p, sizeof p), kUShort, 3, "VEC3");
    b.setScene({b.addNode({{"mesh", b.addMesh("m", {GltfBuilder::primitive(acc)})}})});
    const std::string err = importError(b.writeGltf(dir.path(), "ushortpos"));
    EXPECT_TRUE(containsAll(err, {"accessor 0", "POSITION", "UNSIGNED_SHORT", "FLOAT"})) << err;
  }
  {
    GltfBuilder b;
    const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
    const float f[] = {0, 1, 2};
    const int idx = b.addAccessor(b.addView(f, sizeof f), kFloat, 3, "SCALAR");
    b.setScene({b.addNode({{"mesh", b.addMesh("m", {GltfBuilder::primitive(pos, idx)})}})});
    const std::string err = importError(b.writeGltf(dir.path(), "floatidx"));
    EXPECT_TRUE(containsAll(err, {"accessor 1", "indices", "FLOAT", "not allowed"})) << err;
  }
  {
    GltfBuilder b;
    const float p[] = {0, 0, 1, 0, 0, 1};
    const int acc = b.addAccessor(b.addView(p, sizeof p), kFloat, 3, "VEC2");
    b.setScene({b.addNode({{"mesh", b.addMesh("m", {GltfBuilder::primitive(acc)})}})});
    const std::string err = importError(b.writeGltf(dir.path(), "vec2pos"));
    EXPECT_TRUE(containsAll(err, {"accessor 0", "type VEC2, expected VEC3"})) << err;
  }
}

TEST(GltfImport, InterleavedByteStrideIsHonoured) {
  TempDir dir;
  GltfBuilder b;
  // position (12 bytes) + normal (12 bytes) per vertex, stride 24.
  const float data[] = {0, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 0, 1};
  const int view = b.addView(data, sizeof data, 24);
  const int pos = b.addAccessor(view, kFloat, 3, "VEC3", 0);
  const int nrm = b.addAccessor(view, kFloat, 3, "VEC3", 12);
  json prim = GltfBuilder::primitive(pos);
  prim["attributes"]["NORMAL"] = nrm;
  b.setScene({b.addNode({{"mesh", b.addMesh("i", {prim})}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "interleaved"));
  const Geometry& g = scene.meshes.at(0).geometries.at(0);
  expectVec3(g.positions[1], {1, 0, 0});
  expectVec3(g.positions[2], {0, 1, 0});
  ASSERT_EQ(g.normals.size(), 3u);
  expectVec3(g.normals[2], {0, 0, 1});
}

TEST(GltfImport, AccessorPastItsBufferViewIsRejected) {
  TempDir dir;
  GltfBuilder b;
  const float data[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const int view = b.addView(data, sizeof data);
  const int pos = b.addAccessor(view, kFloat, 3, "VEC3", 4);  // 4 + 36 > 36
  b.setScene({b.addNode({{"mesh", b.addMesh("m", {GltfBuilder::primitive(pos)})}})});
  const std::string err = importError(b.writeGltf(dir.path(), "past"));
  EXPECT_TRUE(containsAll(err, {"accessor 0", "bytes [4, 40)", "bufferView 0", "36"})) << err;
}

TEST(GltfImport, BufferViewPastItsBufferIsRejected) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  b.setScene({b.addNode({{"mesh", b.addMesh("m", {GltfBuilder::primitive(pos)})}})});
  b.json()["bufferViews"][0]["byteOffset"] = 8;  // 8 + 36 > 36
  const std::string err = importError(b.writeGltf(dir.path(), "view"));
  EXPECT_TRUE(containsAll(err, {"bufferView 0", "[8, 44)", "buffer 0", "36 bytes"})) << err;
}

TEST(GltfImport, SparseAccessorSubstitutesValues) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{0, 0, 0}, {9, 9, 9}, {0, 1, 0}});
  const uint16_t sparseIdx[] = {1, 0};
  const float sparseVal[] = {1, 0, 0};
  const int iv = b.addView(sparseIdx, 2);
  const int vv = b.addView(sparseVal, sizeof sparseVal);
  b.json()["accessors"][pos]["sparse"] = {
      {"count", 1},
      {"indices", {{"bufferView", iv}, {"componentType", kUShort}}},
      {"values", {{"bufferView", vv}}}};
  b.setScene({b.addNode({{"mesh", b.addMesh("m", {GltfBuilder::primitive(pos)})}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "sparse"));
  expectVec3(scene.meshes.at(0).geometries.at(0).positions[1], {1, 0, 0});
}

TEST(GltfImport, SparseAccessorWithoutBufferViewStartsFromZeros) {
  TempDir dir;
  GltfBuilder b;
  const uint8_t sparseIdx[] = {1, 2};
  const float sparseVal[] = {1, 0, 0, 0, 1, 0};
  const int iv = b.addView(sparseIdx, 2);
  const int vv = b.addView(sparseVal, sizeof sparseVal);
  const int pos = b.addAccessor(-1, kFloat, 3, "VEC3");
  b.json()["accessors"][pos]["sparse"] = {
      {"count", 2},
      {"indices", {{"bufferView", iv}, {"componentType", kUByte}}},
      {"values", {{"bufferView", vv}}}};
  b.setScene({b.addNode({{"mesh", b.addMesh("m", {GltfBuilder::primitive(pos)})}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "sparse0"));
  const Geometry& g = scene.meshes.at(0).geometries.at(0);
  expectVec3(g.positions[0], {0, 0, 0});
  expectVec3(g.positions[1], {1, 0, 0});
  expectVec3(g.positions[2], {0, 1, 0});

  // Indices must be strictly increasing (spec, "Sparse Accessors").
  const uint8_t badIdx[] = {2, 1};
  const int bv = b.addView(badIdx, 2);
  b.json()["accessors"][pos]["sparse"]["indices"]["bufferView"] = bv;
  const std::string err = importError(b.writeGltf(dir.path(), "sparsebad"));
  EXPECT_TRUE(containsAll(err, {"accessor 0", "sparse.indices", "strictly increasing"})) << err;
}

TEST(GltfImport, BogusHugeCountsAreRejectedBeforeAllocating) {
  TempDir dir;
  GltfBuilder b;
  const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  b.setScene({b.addNode({{"mesh", b.addMesh("m", {GltfBuilder::primitive(pos)})}})});
  b.json()["accessors"][pos]["count"] = 1u << 30;
  const std::string err = importError(b.writeGltf(dir.path(), "huge"));
  EXPECT_TRUE(containsAll(err, {"accessor 0", "bufferView 0, which has 36"})) << err;

  b.json()["accessors"][pos].erase("bufferView");
  const std::string err2 = importError(b.writeGltf(dir.path(), "huge2"));
  EXPECT_TRUE(containsAll(err2, {"accessor 0", "without a bufferView exceeds"})) << err2;
}

// --- materials ---------------------------------------------------------------------------------

TEST(GltfImport, MaterialCoreAndExtensionsAreReadAndTexturesResolvedToImages) {
  TempDir dir;
  writeFile(dir / "a.png", tinyPng());
  writeFile(dir / "b c.png", tinyPng());
  GltfBuilder b;
  json& j = b.json();
  j["images"] = json::array({{{"uri", "a.png"}}, {{"uri", "b%20c.png"}}});
  // Textures point at images in the other order, so texture index != image index.
  j["textures"] = json::array({{{"source", 1}}, {{"source", 0}}});
  const int mat =
      b.addMaterial({{"name", "glass"},
                     {"pbrMetallicRoughness",
                      {{"baseColorFactor", {0.1, 0.2, 0.3, 0.4}},
                       {"metallicFactor", 0.25},
                       {"roughnessFactor", 0.05},
                       {"baseColorTexture", {{"index", 0}}},
                       {"metallicRoughnessTexture", {{"index", 1}}}}},
                     {"normalTexture", {{"index", 1}, {"scale", 0.5}}},
                     {"emissiveFactor", {0.5, 0.6, 0.7}},
                     {"doubleSided", true},
                     {"extensions",
                      {{"KHR_materials_transmission",
                        {{"transmissionFactor", 0.9}, {"transmissionTexture", {{"index", 0}}}}},
                       {"KHR_materials_ior", {{"ior", 1.33}}},
                       {"KHR_materials_volume",
                        {{"thicknessFactor", 0.2},
                         {"attenuationDistance", 3.5},
                         {"attenuationColor", {0.9, 0.8, 0.7}}}},
                       {"KHR_materials_specular",
                        {{"specularFactor", 0.6}, {"specularColorFactor", {1.0, 0.5, 2.0}}}},
                       {"KHR_materials_emissive_strength", {{"emissiveStrength", 12.0}}}}}});
  b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri", mat)}})});
  const fs::path path = b.writeGltf(dir.path(), "mat");
  const Scene scene = importGltf(path);
  ASSERT_EQ(scene.materials.size(), 1u);
  const Material& m = scene.materials[0];
  const formats::MaterialParams& p = m.params;
  EXPECT_EQ(m.name, "glass");
  EXPECT_FLOAT_EQ(p.baseColor[0], 0.1f);
  EXPECT_FLOAT_EQ(p.baseColor[3], 0.4f);
  EXPECT_FLOAT_EQ(p.metallic, 0.25f);
  EXPECT_FLOAT_EQ(p.roughness, 0.05f);
  EXPECT_FLOAT_EQ(p.emissive[2], 0.7f);
  EXPECT_TRUE(p.doubleSided);
  EXPECT_EQ(p.baseColorImage, 1);
  EXPECT_EQ(p.metallicRoughnessImage, 0);
  EXPECT_EQ(p.normalImage, 0);
  EXPECT_EQ(p.transmissionImage, 1);
  EXPECT_FLOAT_EQ(p.transmission, 0.9f);
  EXPECT_FLOAT_EQ(p.ior, 1.33f);
  EXPECT_FLOAT_EQ(p.thickness, 0.2f);
  EXPECT_FLOAT_EQ(p.attenuationDistance, 3.5f);
  EXPECT_FLOAT_EQ(p.attenuationColor[1], 0.8f);
  EXPECT_FLOAT_EQ(p.specularFactor, 0.6f);
  EXPECT_FLOAT_EQ(p.specularColor[2], 2.0f) << "specularColorFactor has no upper bound";
  EXPECT_FLOAT_EQ(p.emissiveStrength, 12.0f);
  EXPECT_TRUE(scene.warnings.empty()) << joinWarnings(scene);

  // Source files: the glTF, its buffer, then the images (URI-decoded).
  ASSERT_EQ(scene.sourceFiles.size(), 4u);
  EXPECT_EQ(scene.sourceFiles[0], path);
  EXPECT_EQ(scene.sourceFiles[1].filename(), "mat.bin");
  EXPECT_EQ(scene.sourceFiles[2].filename(), "a.png");
  EXPECT_EQ(scene.sourceFiles[3].filename(), "b c.png");
}

TEST(GltfImport, MaterialDefaultsMatchTheGltfSpec) {
  TempDir dir;
  GltfBuilder b;
  const int mat = b.addMaterial({{"name", "plain"}});
  b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri", mat)}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "plain"));
  const formats::MaterialParams& p = scene.materials.at(0).params;
  EXPECT_FLOAT_EQ(p.metallic, 1.0f);
  EXPECT_FLOAT_EQ(p.roughness, 1.0f);
  EXPECT_FLOAT_EQ(p.baseColor[0], 1.0f);
  EXPECT_FLOAT_EQ(p.transmission, 0.0f);
  EXPECT_FLOAT_EQ(p.ior, 1.5f);
  EXPECT_FLOAT_EQ(p.attenuationDistance, 0.0f) << "0 encodes +infinity";
  EXPECT_EQ(p.baseColorImage, -1);
  EXPECT_FALSE(p.doubleSided);
}

TEST(GltfImport, OutOfRangeFactorsAreClampedWithAWarningNamingTheMaterial) {
  TempDir dir;
  GltfBuilder b;
  const int mat =
      b.addMaterial({{"name", "hot"},
                     {"pbrMetallicRoughness", {{"metallicFactor", 1.5}, {"roughnessFactor", -0.5}}},
                     {"extensions",
                      {{"KHR_materials_ior", {{"ior", 0.5}}},
                       {"KHR_materials_transmission", {{"transmissionFactor", 2}}},
                       {"KHR_materials_volume", {{"attenuationDistance", 0}}}}}});
  b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri", mat)}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "clamp"));
  const formats::MaterialParams& p = scene.materials.at(0).params;
  EXPECT_FLOAT_EQ(p.metallic, 1.0f);
  EXPECT_FLOAT_EQ(p.roughness, 0.0f);
  EXPECT_FLOAT_EQ(p.ior, 1.0f);
  EXPECT_FLOAT_EQ(p.transmission, 1.0f);
  EXPECT_FLOAT_EQ(p.attenuationDistance, 0.0f);
  const std::string w = joinWarnings(scene);
  EXPECT_TRUE(containsAll(w, {"material 0 'hot': metallicFactor 1.5", "roughnessFactor -0.5",
                              "ior 0.5", "transmissionFactor 2", "attenuationDistance 0"}))
      << w;
  EXPECT_EQ(scene.warnings.size(), 5u) << w;
}

TEST(GltfImport, PrimitivesWithoutMaterialShareOneDefaultMaterial) {
  TempDir dir;
  GltfBuilder b;
  const int red = b.addMaterial({{"name", "red"}});
  const int pos = b.addVec3({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  const int mesh = b.addMesh("m", {GltfBuilder::primitive(pos), GltfBuilder::primitive(pos),
                                   GltfBuilder::primitive(pos, -1, kTriangles, red)});
  b.setScene({b.addNode({{"mesh", mesh}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "default"));
  ASSERT_EQ(scene.materials.size(), 2u);
  EXPECT_EQ(scene.materials[1].name, "default");
  EXPECT_FLOAT_EQ(scene.materials[1].params.metallic, 1.0f);
  const Mesh& m = scene.meshes.at(0);
  EXPECT_EQ(m.geometries[0].material, 1u);
  EXPECT_EQ(m.geometries[1].material, 1u);
  EXPECT_EQ(m.geometries[2].material, 0u);
}

// --- lights and cameras ------------------------------------------------------------------------

TEST(GltfImport, PunctualLightsArePlacedAndOrientedByTheirNodes) {
  TempDir dir;
  GltfBuilder b;
  b.json()["extensionsUsed"] = {"KHR_lights_punctual"};
  b.json()["extensions"]["KHR_lights_punctual"]["lights"] = json::array({
      {{"name", "bulb"},
       {"type", "point"},
       {"color", {1, 0.5, 0.25}},
       {"intensity", 40},
       {"range", 12}},
      {{"name", "cone"},
       {"type", "spot"},
       {"intensity", 100},
       {"spot", {{"innerConeAngle", 0.2}, {"outerConeAngle", 0.6}}}},
      {{"name", "sun"}, {"type", "directional"}, {"intensity", 3}},
  });
  const float s = std::sqrt(0.5f);
  auto lightNode = [](int light, json extra) {
    extra["extensions"]["KHR_lights_punctual"]["light"] = light;
    return extra;
  };
  const int bulb = b.addNode(lightNode(0, {{"translation", {1, 2, 3}}}));
  // -90 degrees about X turns the node's -Z into world -Y.
  const int cone =
      b.addNode(lightNode(1, {{"translation", {0, 1, 0}}, {"rotation", {-s, 0, 0, s}}}));
  // +90 degrees about Y turns -Z into -X.
  const int sun = b.addNode(lightNode(2, {{"rotation", {0, s, 0, s}}, {"scale", {3, 3, 3}}}));
  const int parent = b.addNode({{"translation", {0, 5, 0}}, {"children", {bulb, cone}}});
  b.setScene({parent, sun, b.addNode({{"mesh", b.addTriangleMesh("tri")}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "lights"));
  ASSERT_EQ(scene.lights.size(), 3u);
  const Light& p = scene.lights[0];
  EXPECT_EQ(p.name, "bulb");
  EXPECT_EQ(p.type, formats::LightType::Point);
  expectVec3(p.position, {1, 7, 3});
  expectVec3(p.color, {1, 0.5f, 0.25f});
  EXPECT_FLOAT_EQ(p.intensity, 40.0f);
  EXPECT_FLOAT_EQ(p.range, 12.0f);
  const Light& c = scene.lights[1];
  EXPECT_EQ(c.type, formats::LightType::Spot);
  expectVec3(c.position, {0, 6, 0});
  expectVec3(c.direction, {0, -1, 0});
  EXPECT_FLOAT_EQ(c.innerConeAngle, 0.2f);
  EXPECT_FLOAT_EQ(c.outerConeAngle, 0.6f);
  const Light& d = scene.lights[2];
  EXPECT_EQ(d.type, formats::LightType::Directional);
  expectVec3(d.direction, {-1, 0, 0});
  EXPECT_NEAR(glm::length(d.direction), 1.0f, kEps) << "scale must not leak into the direction";
  EXPECT_TRUE(scene.warnings.empty()) << joinWarnings(scene);
}

TEST(GltfImport, SpotConeAnglesAreRepairedIntoRange) {
  TempDir dir;
  GltfBuilder b;
  b.json()["extensions"]["KHR_lights_punctual"]["lights"] = json::array({
      {{"name", "flat"},
       {"type", "spot"},
       {"spot", {{"innerConeAngle", 0.5}, {"outerConeAngle", 0.5}}}},
      {{"name", "wide"}, {"type", "spot"}, {"spot", {{"outerConeAngle", 2.0}}}},
  });
  json n0, n1;
  n0["extensions"]["KHR_lights_punctual"]["light"] = 0;
  n1["extensions"]["KHR_lights_punctual"]["light"] = 1;
  b.setScene({b.addNode(n0), b.addNode(n1)});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "cones"));
  ASSERT_EQ(scene.lights.size(), 2u);
  for (const Light& l : scene.lights) {
    EXPECT_GE(l.innerConeAngle, 0.0f) << l.name;
    EXPECT_LT(l.innerConeAngle, l.outerConeAngle) << l.name;
    EXPECT_LE(l.outerConeAngle, 1.5707964f) << l.name;
  }
  const std::string w = joinWarnings(scene);
  EXPECT_TRUE(
      containsAll(w, {"light 0 'flat': innerConeAngle 0.5", "light 1 'wide': outerConeAngle 2"}))
      << w;
}

TEST(GltfImport, LightUsedByTwoNodesGetsTwoNamedCopies) {
  TempDir dir;
  GltfBuilder b;
  b.json()["extensions"]["KHR_lights_punctual"]["lights"] =
      json::array({{{"name", "lamp"}, {"type", "point"}}});
  json n0 = {{"name", "left"}, {"translation", {-1, 0, 0}}};
  json n1 = {{"name", "right"}, {"translation", {1, 0, 0}}};
  n0["extensions"]["KHR_lights_punctual"]["light"] = 0;
  n1["extensions"]["KHR_lights_punctual"]["light"] = 0;
  b.setScene({b.addNode(n0), b.addNode(n1)});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "copies"));
  ASSERT_EQ(scene.lights.size(), 2u);
  EXPECT_EQ(scene.lights[0].name, "lamp");
  EXPECT_EQ(scene.lights[1].name, "lamp (right)");
  expectVec3(scene.lights[1].position, {1, 0, 0});
}

// --- extras: the environment, ambient and the sun's disc (docs/gltf-import.md) ----------------

TEST(GltfImport, SceneExtrasGiveTheEnvironmentRelativeToTheGltf) {
  TempDir dir;
  fs::create_directories(dir / "skies");
  writeFile(dir / "skies" / "noon.hdr", std::string("#?RADIANCE\n"));
  GltfBuilder b;
  b.setScene({b.addNode({{"name", "empty"}})});
  b.json()["scenes"][0]["extras"] = {
      {"author", "free-form extras stay free-form"},
      {"caustics",
       {{"environment",
         {{"color", {0.5, 0.25, 1.0}}, {"intensity", 2}, {"image", "skies/noon.hdr"}}},
        {"ambient", 0.03}}}};
  const Scene scene = importGltf(b.writeGltf(dir.path(), "sky"));
  expectVec3(scene.environment.color, {0.5f, 0.25f, 1.0f});
  EXPECT_EQ(scene.environment.intensity, 2.0f);
  EXPECT_EQ(scene.environment.image, dir / "skies" / "noon.hdr");
  EXPECT_NEAR(scene.environment.ambient, 0.03f, 1e-7f);
  ASSERT_FALSE(scene.sourceFiles.empty());
  EXPECT_EQ(scene.sourceFiles.back(), dir / "skies" / "noon.hdr") << "the image is a source file";

  // Without extras: no environment, no ambient (the physically based default).
  GltfBuilder plain;
  plain.setScene({plain.addNode({{"name", "empty"}})});
  const Scene dark = importGltf(plain.writeGltf(dir.path(), "dark"));
  expectVec3(dark.environment.color, {0, 0, 0});
  EXPECT_EQ(dark.environment.ambient, 0.0f);
  EXPECT_TRUE(dark.environment.image.empty());

  // An environment object without a colour is white, intensity 1.
  GltfBuilder white;
  white.setScene({white.addNode({{"name", "empty"}})});
  white.json()["scenes"][0]["extras"]["caustics"]["environment"] = json::object();
  const Scene lit = importGltf(white.writeGltf(dir.path(), "white"));
  expectVec3(lit.environment.color, {1, 1, 1});
  EXPECT_EQ(lit.environment.intensity, 1.0f);
  EXPECT_EQ(lit.environment.ambient, 0.0f);
}

TEST(GltfImport, BadCausticsExtrasAreRejectedWithTheirJsonPath) {
  TempDir dir;
  writeFile(dir / "sky.png", tinyPng());
  struct Case {
    json caustics;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {{{"ambiant", 0.1}}, {"scenes[0].extras.caustics.ambiant", "unknown key"}},
      {{{"ambient", -0.1}}, {"scenes[0].extras.caustics.ambient", "outside [0, inf)"}},
      {{{"environment", {{"image", "absent.exr"}}}},
       {"scenes[0].extras.caustics.environment.image", "file not found", "absent.exr"}},
      {{{"environment", {{"image", "sky.png"}}}},
       {"environment.image", "not an equirectangular .exr or .hdr"}},
      {{{"environment", {{"color", {1, -1, 1}}}}},
       {"scenes[0].extras.caustics.environment.color[1]", "outside"}},
      {{{"environment", {{"intensity", "bright"}}}},
       {"environment.intensity", "expected a number, got string"}},
      {{{"environment", 1}}, {"scenes[0].extras.caustics.environment", "expected an object"}},
      {json::array({1}), {"scenes[0].extras.caustics", "expected an object"}},
  };
  for (const Case& c : cases) {
    GltfBuilder b;
    b.setScene({b.addNode({{"name", "empty"}})});
    b.json()["scenes"][0]["extras"]["caustics"] = c.caustics;
    const fs::path path = b.writeGltf(dir.path(), "bad");
    const std::string err = importError(path);
    std::vector<std::string> expect = c.expect;
    expect.push_back(path.string());
    EXPECT_TRUE(containsAll(err, expect)) << c.caustics.dump() << "\n-> " << err;
  }
}

TEST(GltfImport, DirectionalLightExtrasGiveTheAngularDiameter) {
  TempDir dir;
  GltfBuilder b;
  b.json()["extensions"]["KHR_lights_punctual"]["lights"] = json::array({
      {{"name", "sun"}, {"type", "directional"}, {"extras", {{"angularDiameter", 0.0093}}}},
      {{"name", "bulb"}, {"type", "point"}, {"extras", {{"angularDiameter", 0.1}}}},
      {{"name", "plain"}, {"type", "directional"}, {"extras", "not an object: ignored"}},
  });
  std::vector<int> roots;
  for (int i = 0; i < 3; ++i) {
    json n;
    n["extensions"]["KHR_lights_punctual"]["light"] = i;
    roots.push_back(b.addNode(n));
  }
  b.setScene(roots);
  const Scene scene = importGltf(b.writeGltf(dir.path(), "sun"));
  ASSERT_EQ(scene.lights.size(), 3u);
  EXPECT_NEAR(scene.lights[0].angularDiameter, 0.0093f, 1e-9f);
  EXPECT_EQ(scene.lights[1].angularDiameter, 0.0f) << "ignored on a point light";
  EXPECT_EQ(scene.lights[2].angularDiameter, 0.0f);
  const std::string w = joinWarnings(scene);
  EXPECT_TRUE(containsAll(w, {"light 1 'bulb'", "angularDiameter ignored"})) << w;

  for (double bad : {-0.01, 1.5707963267948966, 2.0}) {
    GltfBuilder e;
    e.json()["extensions"]["KHR_lights_punctual"]["lights"] = json::array(
        {{{"name", "sun"}, {"type", "directional"}, {"extras", {{"angularDiameter", bad}}}}});
    json n;
    n["extensions"]["KHR_lights_punctual"]["light"] = 0;
    e.setScene({e.addNode(n)});
    const std::string err = importError(e.writeGltf(dir.path(), "badsun"));
    EXPECT_TRUE(containsAll(
        err, {"extensions.KHR_lights_punctual.lights[0].extras.angularDiameter", "outside [0, "}))
        << bad << " -> " << err;
  }
}

TEST(GltfImport, PerspectiveCameraIsPlacedRigidlyAndOrthographicSkipped) {
  TempDir dir;
  GltfBuilder b;
  b.json()["cameras"] = json::array({
      {{"name", "main"},
       {"type", "perspective"},
       {"perspective", {{"yfov", 0.7}, {"znear", 0.1}, {"zfar", 100}, {"aspectRatio", 1.5}}}},
      {{"name", "plan"},
       {"type", "orthographic"},
       {"orthographic", {{"xmag", 1}, {"ymag", 1}, {"znear", 0.1}, {"zfar", 10}}}},
  });
  const float s = std::sqrt(0.5f);
  // +90 degrees about Y, scaled: the camera looks down world -X.
  const int cam = b.addNode({{"camera", 0},
                             {"translation", {4, 5, 6}},
                             {"rotation", {0, s, 0, s}},
                             {"scale", {2, 3, 4}}});
  const int ortho = b.addNode({{"camera", 1}});
  b.setScene({cam, ortho});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "cams"));
  ASSERT_EQ(scene.cameras.size(), 1u);
  const Camera& c = scene.cameras[0];
  EXPECT_EQ(c.name, "main");
  EXPECT_FLOAT_EQ(c.yfov, 0.7f);
  EXPECT_FLOAT_EQ(c.znear, 0.1f);
  EXPECT_FLOAT_EQ(c.zfar, 100.0f);
  EXPECT_FLOAT_EQ(c.aspect, 1.5f);
  expectVec3(transformPoint(c.transform, {0, 0, 0}), {4, 5, 6});
  expectVec3(glm::vec3(c.transform * glm::vec4(0, 0, -1, 0)), {-1, 0, 0});
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(glm::length(glm::vec3(c.transform[k])), 1.0f, kEps);
  EXPECT_TRUE(containsAll(joinWarnings(scene), {"camera 1 'plan'", "orthographic", "skipped"}))
      << joinWarnings(scene);
}

// --- files, containers, schema ------------------------------------------------------------------

TEST(GltfImport, GlbIsDetectedByMagicNotExtension) {
  TempDir dir;
  GltfBuilder b;
  b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri")}})});
  for (const char* name : {"a.glb", "misnamed.gltf"}) {
    const fs::path path = b.writeGlb(dir.path(), name);
    const Scene scene = importGltf(path);
    ASSERT_EQ(scene.instances.size(), 1u) << name;
    EXPECT_EQ(scene.meshes.at(0).geometries.at(0).indices.size(), 3u) << name;
    EXPECT_EQ(scene.sourceFiles.size(), 1u) << "the BIN chunk is not a separate file";
  }
  // JSON text named .glb loads as JSON.
  const fs::path text = b.writeGltf(dir.path(), "text");
  fs::copy_file(text, dir / "text.glb");
  EXPECT_EQ(importGltf(dir / "text.glb").instances.size(), 1u);
}

TEST(GltfImport, TruncatedGlbIsRejected) {
  TempDir dir;
  GltfBuilder b;
  b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri")}})});
  const fs::path path = b.writeGlb(dir.path(), "t.glb");
  fs::resize_file(path, fs::file_size(path) - 10);
  const std::string err = importError(path);
  EXPECT_TRUE(containsAll(err, {"t.glb", "GLB header", "truncated"})) << err;
}

TEST(GltfImport, DataUriBuffersAreEmbeddedNotFiles) {
  TempDir dir;
  GltfBuilder b;
  b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri")}})});
  json j = b.json();
  const std::string data(reinterpret_cast<const char*>(b.bin().data()), b.bin().size());
  // base64 (RFC 4648) of the triangle buffer.
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string b64;
  for (size_t i = 0; i < data.size(); i += 3) {
    uint32_t v = uint32_t(uint8_t(data[i])) << 16;
    if (i + 1 < data.size()) v |= uint32_t(uint8_t(data[i + 1])) << 8;
    if (i + 2 < data.size()) v |= uint32_t(uint8_t(data[i + 2]));
    b64 += kAlphabet[(v >> 18) & 63];
    b64 += kAlphabet[(v >> 12) & 63];
    b64 += i + 1 < data.size() ? kAlphabet[(v >> 6) & 63] : '=';
    b64 += i + 2 < data.size() ? kAlphabet[v & 63] : '=';
  }
  j["buffers"] = json::array(
      {{{"byteLength", data.size()}, {"uri", "data:application/octet-stream;base64," + b64}}});
  writeFile(dir / "embedded.gltf", j.dump());
  const Scene scene = importGltf(dir / "embedded.gltf");
  EXPECT_EQ(scene.sourceFiles.size(), 1u);
  expectVec3(scene.meshes.at(0).geometries.at(0).positions[1], {1, 0, 0});
}

TEST(GltfImport, MissingFilesAreRejectedNamingTheObject) {
  TempDir dir;
  GltfBuilder b;
  b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri")}})});
  b.json()["images"] = json::array({{{"name", "wood"}, {"uri", "tex/missing%20wood.png"}}});
  const fs::path path = b.writeGltf(dir.path(), "miss");
  const std::string imgErr = importError(path);
  EXPECT_TRUE(containsAll(
      imgErr, {"image 0 'wood'", "tex/missing%20wood.png", "file not found", "missing wood.png"}))
      << imgErr;
  fs::remove(dir / "miss.bin");
  const std::string binErr = importError(path);
  EXPECT_TRUE(containsAll(binErr, {"buffer 0", "miss.bin", "file not found"})) << binErr;
  EXPECT_TRUE(containsAll(importError(dir / "nothing.gltf"), {"nothing.gltf"}));
}

TEST(GltfImport, UndecodableImageIsAWarningAndStillASourceFile) {
  TempDir dir;
  writeFile(dir / "junk.png", std::string("this is not an image"));
  GltfBuilder b;
  b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri")}})});
  b.json()["images"] = json::array({{{"uri", "junk.png"}}});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "junk"));
  EXPECT_TRUE(containsAll(joinWarnings(scene), {"image 0 ('junk.png')", "cannot be decoded"}))
      << joinWarnings(scene);
  ASSERT_EQ(scene.sourceFiles.size(), 3u);
  EXPECT_EQ(scene.sourceFiles[2].filename(), "junk.png");
}

TEST(GltfImport, SchemaProblemsAreRejectedWithTheirJsonPath) {
  TempDir dir;
  struct Case {
    const char* what;
    std::function<void(json&)> edit;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {"mode out of range",
       [](json& j) { j["meshes"][0]["primitives"][0]["mode"] = 7; },
       {"meshes[0].primitives[0].mode", "7"}},
      {"float where an integer is needed",
       [](json& j) { j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 0.0; },
       {"meshes[0].primitives[0].attributes.POSITION", "expected an integer"}},
      {"node mesh index out of range",
       [](json& j) { j["nodes"][0]["mesh"] = 3; },
       {"nodes[0].mesh", "out of range", "meshes has 1 entry"}},
      {"matrix and TRS",
       [](json& j) {
         j["nodes"][0]["matrix"] = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
         j["nodes"][0]["scale"] = {1, 1, 1};
       },
       {"nodes[0]", "both 'matrix'"}},
      {"unsupported required extension",
       [](json& j) { j["extensionsRequired"] = {"KHR_draco_mesh_compression"}; },
       {"extensionsRequired[0]", "KHR_draco_mesh_compression", "not supported"}},
      {"missing asset", [](json& j) { j.erase("asset"); }, {"asset", "required"}},
      {"glTF 1.0", [](json& j) { j["asset"]["version"] = "1.0"; }, {"asset.version", "1.0"}},
      {"two problems at once",
       [](json& j) {
         j["nodes"][0]["name"] = 5;
         j["accessors"][0]["count"] = 0;
       },
       {"2 glTF schema problems", "nodes[0].name", "accessors[0].count"}},
  };
  for (const Case& c : cases) {
    GltfBuilder b;
    b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri")}})});
    c.edit(b.json());
    const std::string err = importError(b.writeGltf(dir.path(), "schema"));
    EXPECT_TRUE(containsAll(err, c.expect)) << c.what << ": " << err;
    EXPECT_TRUE(containsAll(err, {"schema.gltf"})) << c.what << ": " << err;
  }
}

TEST(GltfImport, MalformedJsonIsAParseError) {
  TempDir dir;
  writeFile(dir / "broken.gltf", std::string("{\"asset\": {\"version\": \"2.0\"},"));
  const std::string err = importError(dir / "broken.gltf");
  EXPECT_TRUE(containsAll(err, {"broken.gltf", "JSON parse error"})) << err;
}

TEST(GltfImport, IgnoredExtensionsGiveOneWarningPerFileNamingThemAll) {
  TempDir dir;
  GltfBuilder b;
  // KHR_materials_anisotropy is only on the material, not listed: it is named too.
  const int mat = b.addMaterial({{"name", "paint"},
                                 {"extensions",
                                  {{"KHR_materials_anisotropy", {{"anisotropyStrength", 0.5}}},
                                   {"KHR_materials_sheen", {{"sheenColorFactor", {1, 0, 0}}}},
                                   {"KHR_materials_clearcoat", {{"clearcoatFactor", 1.0}}},
                                   {"KHR_materials_dispersion", {{"dispersion", 0.1}}}}}});
  b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri", mat)}}),
              b.addNode({{"mesh", b.addTriangleMesh("tri2", mat)}})});
  b.json()["extensionsUsed"] = {"KHR_materials_sheen",      "KHR_materials_clearcoat",
                                "KHR_materials_ior",        "KHR_texture_transform",
                                "KHR_materials_dispersion", "KHR_materials_iridescence"};
  const Scene scene = importGltf(b.writeGltf(dir.path(), "ext"));
  ASSERT_EQ(scene.warnings.size(), 1u) << joinWarnings(scene);
  const std::string& w = scene.warnings[0];
  EXPECT_TRUE(containsAll(w, {"extensions KHR_materials_sheen, KHR_materials_iridescence, "
                              "KHR_materials_anisotropy are used by the file but not supported; "
                              "ignored"}))
      << w;
  for (const char* supported : {"KHR_materials_clearcoat", "KHR_texture_transform",
                                "KHR_materials_dispersion", "KHR_materials_ior"}) {
    EXPECT_EQ(w.find(supported), std::string::npos) << supported << " is supported: " << w;
  }

  // A single one is named in the singular.
  GltfBuilder one;
  one.setScene({one.addNode({{"mesh", one.addTriangleMesh("tri")}})});
  one.json()["extensionsUsed"] = {"KHR_materials_volume_scatter"};
  const Scene s1 = importGltf(one.writeGltf(dir.path(), "one"));
  ASSERT_EQ(s1.warnings.size(), 1u) << joinWarnings(s1);
  EXPECT_TRUE(containsAll(s1.warnings[0], {"extension KHR_materials_volume_scatter is used"}))
      << s1.warnings[0];
}

TEST(GltfImport, RequiredTextureTransformClearcoatAndDispersionAreAccepted) {
  TempDir dir;
  GltfBuilder b;
  b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri")}})});
  const json required = {"KHR_texture_transform", "KHR_materials_clearcoat",
                         "KHR_materials_dispersion"};
  b.json()["extensionsUsed"] = required;
  b.json()["extensionsRequired"] = required;
  const Scene scene = importGltf(b.writeGltf(dir.path(), "required"));
  EXPECT_TRUE(scene.warnings.empty()) << joinWarnings(scene);

  // Still refused: a required extension the importer ignores, named with the file.
  b.json()["extensionsUsed"].push_back("KHR_materials_sheen");
  b.json()["extensionsRequired"].push_back("KHR_materials_sheen");
  const std::string err = importError(b.writeGltf(dir.path(), "sheen"));
  EXPECT_TRUE(containsAll(
      err, {"sheen.gltf", "extensionsRequired[3]", "KHR_materials_sheen", "not supported"}))
      << err;
}

TEST(GltfImport, AlphaModeAndCutoffAreRead) {
  TempDir dir;
  GltfBuilder b;
  b.addMaterial({{"name", "leaf"}, {"alphaMode", "MASK"}, {"alphaCutoff", 0.25}});
  b.addMaterial({{"name", "veil"},
                 {"alphaMode", "BLEND"},
                 {"pbrMetallicRoughness", {{"baseColorFactor", {1, 1, 1, 0.3}}}}});
  b.addMaterial({{"name", "plain"}});
  b.addMaterial({{"name", "never"}, {"alphaMode", "MASK"}, {"alphaCutoff", 1.5}});
  b.addMaterial({{"name", "opaque cutoff"}, {"alphaMode", "OPAQUE"}, {"alphaCutoff", 3.0}});
  std::vector<int> nodes;
  for (int m = 0; m < 5; ++m)
    nodes.push_back(b.addNode({{"mesh", b.addTriangleMesh("tri" + std::to_string(m), m)}}));
  b.setScene(nodes);
  const Scene scene = importGltf(b.writeGltf(dir.path(), "alpha"));
  ASSERT_EQ(scene.materials.size(), 5u);
  const auto& leaf = scene.materials[0].params;
  EXPECT_EQ(leaf.alphaMode, formats::AlphaMode::Mask);
  EXPECT_FLOAT_EQ(leaf.alphaCutoff, 0.25f);
  const auto& veil = scene.materials[1].params;
  EXPECT_EQ(veil.alphaMode, formats::AlphaMode::Blend);
  EXPECT_FLOAT_EQ(veil.baseColor[3], 0.3f);
  EXPECT_FLOAT_EQ(veil.alphaCutoff, 0.5f) << "glTF's default";
  EXPECT_EQ(scene.materials[2].params.alphaMode, formats::AlphaMode::Opaque);
  EXPECT_FLOAT_EQ(scene.materials[2].params.alphaCutoff, 0.5f);
  // The schema has no maximum, the package [0, 1]: a Mask cutoff above 1 is clamped with a
  // warning; another mode's cutoff is unused and clamped silently.
  EXPECT_FLOAT_EQ(scene.materials[3].params.alphaCutoff, 1.0f);
  EXPECT_FLOAT_EQ(scene.materials[4].params.alphaCutoff, 1.0f);
  ASSERT_EQ(scene.warnings.size(), 1u) << joinWarnings(scene);
  EXPECT_TRUE(containsAll(scene.warnings[0], {"material 3 'never': alphaCutoff 1.5 is outside [0, "
                                              "1]; clamped to 1"}))
      << scene.warnings[0];
  // An alphaMode glTF does not define is a schema error.
  GltfBuilder bad;
  bad.addMaterial({{"alphaMode", "SOMETIMES"}});
  bad.setScene({bad.addNode({{"mesh", bad.addTriangleMesh("tri", 0)}})});
  const std::string err = importError(bad.writeGltf(dir.path(), "badalpha"));
  EXPECT_TRUE(containsAll(err, {"badalpha.gltf", "materials[0].alphaMode", "SOMETIMES"})) << err;
}

json transformJson(double ox, double oy, double r, double sx, double sy) {
  return {{"KHR_texture_transform", {{"offset", {ox, oy}}, {"rotation", r}, {"scale", {sx, sy}}}}};
}

void expectTransform(const formats::TextureTransform& t, float ox, float oy, float r, float sx,
                     float sy, const char* slot) {
  SCOPED_TRACE(slot);
  EXPECT_FLOAT_EQ(t.offset[0], ox);
  EXPECT_FLOAT_EQ(t.offset[1], oy);
  EXPECT_FLOAT_EQ(t.rotation, r);
  EXPECT_FLOAT_EQ(t.scale[0], sx);
  EXPECT_FLOAT_EQ(t.scale[1], sy);
}

TEST(GltfImport, TextureTransformsAreReadForEveryImportedSlot) {
  TempDir dir;
  writeFile(dir / "a.png", tinyPng());
  GltfBuilder b;
  json& j = b.json();
  j["extensionsUsed"] = {"KHR_texture_transform", "KHR_materials_transmission",
                         "KHR_materials_clearcoat"};
  j["images"] = json::array({{{"uri", "a.png"}}});
  j["textures"] = json::array({{{"source", 0}}});
  auto tex = [](int k) {
    return json{{"index", 0}, {"extensions", transformJson(k, -k, 0.1 * k, 1 + k, 2 + k)}};
  };
  json normal = tex(3);
  normal["scale"] = 0.5;
  json coatNormal = tex(8);
  coatNormal["scale"] = -2.0;
  const int mat =
      b.addMaterial({{"name", "all"},
                     {"pbrMetallicRoughness",
                      {{"baseColorTexture", tex(1)}, {"metallicRoughnessTexture", tex(2)}}},
                     {"normalTexture", normal},
                     {"occlusionTexture", tex(9)},
                     {"emissiveTexture", tex(5)},
                     {"extensions",
                      {{"KHR_materials_transmission", {{"transmissionTexture", tex(4)}}},
                       {"KHR_materials_clearcoat",
                        {{"clearcoatFactor", 1.0},
                         {"clearcoatTexture", tex(6)},
                         {"clearcoatRoughnessTexture", tex(7)},
                         {"clearcoatNormalTexture", coatNormal}}}}}});
  // Only the base colour transformed; the rest stay identity.
  const int one = b.addMaterial({{"name", "one"},
                                 {"pbrMetallicRoughness", {{"baseColorTexture", tex(1)}}},
                                 {"normalTexture", {{"index", 0}}}});
  b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri", mat)}}),
              b.addNode({{"mesh", b.addTriangleMesh("tri1", one)}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "transforms"));
  EXPECT_TRUE(scene.warnings.empty()) << joinWarnings(scene);
  const formats::MaterialParams& p = scene.materials.at(0).params;
  using namespace formats;
  const std::pair<TextureSlot, int> slots[] = {
      {kSlotBaseColor, 1},          {kSlotMetallicRoughness, 2}, {kSlotNormal, 3},
      {kSlotTransmission, 4},       {kSlotEmissive, 5},          {kSlotClearcoat, 6},
      {kSlotClearcoatRoughness, 7}, {kSlotClearcoatNormal, 8}};
  for (const auto& [slot, k] : slots) {
    const float f = float(k);
    expectTransform(p.textureTransforms[slot], f, -f, 0.1f * f, 1 + f, 2 + f, toString(slot));
  }
  EXPECT_EQ(p.clearcoatNormalImage, 0);
  EXPECT_FLOAT_EQ(p.clearcoatNormalScale, -2.0f);
  const formats::MaterialParams& q = scene.materials.at(1).params;
  expectTransform(q.textureTransforms[kSlotBaseColor], 1, -1, 0.1f, 2, 3, "one: baseColor");
  for (uint32_t slot = 1; slot < kTextureSlotCount; ++slot) {
    EXPECT_EQ(q.textureTransforms[slot], TextureTransform{})
        << "slot " << toString(static_cast<TextureSlot>(slot)) << " has no transform";
  }
  // Defaults of absent properties: offset 0, rotation 0, scale 1.
  GltfBuilder partial;
  partial.json()["images"] = json::array({{{"uri", "a.png"}}});
  partial.json()["textures"] = json::array({{{"source", 0}}});
  partial.addMaterial(
      {{"pbrMetallicRoughness",
        {{"baseColorTexture",
          {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"rotation", 1.5}}}}}}}}}});
  partial.setScene({partial.addNode({{"mesh", partial.addTriangleMesh("tri", 0)}})});
  const Scene ps = importGltf(partial.writeGltf(dir.path(), "partial"));
  expectTransform(ps.materials.at(0).params.textureTransforms[kSlotBaseColor], 0, 0, 1.5f, 1, 1,
                  "rotation only");
}

TEST(GltfImport, TextureTransformTexCoordOverrideIsAWarning) {
  TempDir dir;
  writeFile(dir / "a.png", tinyPng());
  GltfBuilder b;
  json& j = b.json();
  j["images"] = json::array({{{"uri", "a.png"}}});
  j["textures"] = json::array({{{"source", 0}}});
  // Override to set 1 (not imported): a warning naming material, slot and the set.
  b.addMaterial(
      {{"name", "atlas"},
       {"pbrMetallicRoughness",
        {{"baseColorTexture",
          {{"index", 0},
           {"extensions", {{"KHR_texture_transform", {{"texCoord", 1}, {"scale", {2, 2}}}}}}}}}}});
  // texCoord 1 overridden back to 0 (ToyCar writes the override explicitly): no warning.
  b.addMaterial({{"name", "back"},
                 {"emissiveTexture",
                  {{"index", 0},
                   {"texCoord", 1},
                   {"extensions", {{"KHR_texture_transform", {{"texCoord", 0}}}}}}}});
  b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri", 0)}}),
              b.addNode({{"mesh", b.addTriangleMesh("tri1", 1)}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "texcoord"));
  ASSERT_EQ(scene.warnings.size(), 1u) << joinWarnings(scene);
  EXPECT_TRUE(containsAll(
      scene.warnings[0], {"material 0 'atlas': baseColorTexture's KHR_texture_transform texCoord 1",
                          "only TEXCOORD_0 is imported"}))
      << scene.warnings[0];
  // The texture and its transform are still imported.
  EXPECT_EQ(scene.materials[0].params.baseColorImage, 0);
  EXPECT_FLOAT_EQ(scene.materials[0].params.textureTransforms[formats::kSlotBaseColor].scale[0],
                  2.0f);
  EXPECT_EQ(scene.materials[1].params.emissiveImage, 0);
}

TEST(GltfImport, ClearcoatAndDispersionAreRead) {
  TempDir dir;
  const std::vector<uint8_t> white = encodePng(1, 1, 3, 8, {255, 255, 255});
  writeFile(dir / "a.png", white);
  writeFile(dir / "b.png", white);
  GltfBuilder b;
  json& j = b.json();
  j["images"] = json::array({{{"uri", "a.png"}}, {{"uri", "b.png"}}});
  j["textures"] = json::array({{{"source", 1}}, {{"source", 0}}});
  b.addMaterial({{"name", "car paint"},
                 {"extensions",
                  {{"KHR_materials_clearcoat",
                    {{"clearcoatFactor", 0.8},
                     {"clearcoatRoughnessFactor", 0.05},
                     {"clearcoatTexture", {{"index", 0}}},
                     {"clearcoatRoughnessTexture", {{"index", 1}}},
                     {"clearcoatNormalTexture", {{"index", 0}, {"scale", 0.75}}}}},
                   {"KHR_materials_dispersion", {{"dispersion", 0.25}}}}}});
  b.addMaterial(
      {{"name", "hot coat"},
       {"extensions",
        {{"KHR_materials_clearcoat", {{"clearcoatFactor", 1.5}, {"clearcoatRoughnessFactor", -1}}},
         {"KHR_materials_dispersion", {{"dispersion", -2}}}}}});
  b.addMaterial({{"name", "none"}});
  b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri", 0)}}),
              b.addNode({{"mesh", b.addTriangleMesh("tri1", 1)}}),
              b.addNode({{"mesh", b.addTriangleMesh("tri2", 2)}})});
  const Scene scene = importGltf(b.writeGltf(dir.path(), "coat"));
  const formats::MaterialParams& p = scene.materials.at(0).params;
  EXPECT_FLOAT_EQ(p.clearcoat, 0.8f);
  EXPECT_FLOAT_EQ(p.clearcoatRoughness, 0.05f);
  EXPECT_EQ(p.clearcoatImage, 1);
  EXPECT_EQ(p.clearcoatRoughnessImage, 0);
  EXPECT_EQ(p.clearcoatNormalImage, 1);
  EXPECT_FLOAT_EQ(p.clearcoatNormalScale, 0.75f);
  EXPECT_FLOAT_EQ(p.dispersion, 0.25f);
  // One white texel: the ranges are the factors.
  ASSERT_TRUE(scene.materials[0].clearcoatRange.has_value());
  EXPECT_EQ(*scene.materials[0].clearcoatRange, glm::vec2(0.8f, 0.8f));
  ASSERT_TRUE(scene.materials[0].clearcoatRoughnessRange.has_value());
  EXPECT_EQ(*scene.materials[0].clearcoatRoughnessRange, glm::vec2(0.05f, 0.05f));

  const formats::MaterialParams& hot = scene.materials.at(1).params;
  EXPECT_FLOAT_EQ(hot.clearcoat, 1.0f);
  EXPECT_FLOAT_EQ(hot.clearcoatRoughness, 0.0f);
  EXPECT_FLOAT_EQ(hot.dispersion, 0.0f);
  EXPECT_EQ(hot.clearcoatImage, -1);
  const std::string w = joinWarnings(scene);
  EXPECT_TRUE(containsAll(w, {"material 1 'hot coat': clearcoatFactor 1.5 is outside [0, 1]",
                              "clearcoatRoughnessFactor -1", "dispersion -2"}))
      << w;
  EXPECT_EQ(scene.warnings.size(), 3u) << w;

  const formats::MaterialParams& none = scene.materials.at(2).params;
  EXPECT_EQ(none.clearcoat, 0.0f);
  EXPECT_EQ(none.clearcoatNormalScale, 1.0f);
  EXPECT_EQ(none.dispersion, 0.0f);
  EXPECT_FALSE(scene.materials[2].clearcoatRange);
}

TEST(GltfImport, MistypedTransformClearcoatAndDispersionAreSchemaErrors) {
  TempDir dir;
  struct Case {
    const char* what;
    json material;
    std::vector<std::string> expect;
  };
  const std::vector<Case> cases = {
      {"offset of 3",
       {{"emissiveTexture",
         {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"offset", {0, 0, 0}}}}}}}}},
       {"materials[0].emissiveTexture.extensions.KHR_texture_transform.offset", "expected 2"}},
      {"rotation string",
       {{"normalTexture",
         {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"rotation", "90"}}}}}}}},
       {"KHR_texture_transform.rotation", "expected a number"}},
      {"negative texCoord",
       {{"pbrMetallicRoughness",
         {{"baseColorTexture",
           {{"index", 0}, {"extensions", {{"KHR_texture_transform", {{"texCoord", -1}}}}}}}}}},
       {"KHR_texture_transform.texCoord", "-1 is outside"}},
      {"clearcoat factor string",
       {{"extensions", {{"KHR_materials_clearcoat", {{"clearcoatFactor", "1"}}}}}},
       {"materials[0].extensions.KHR_materials_clearcoat.clearcoatFactor", "expected a number"}},
      {"clearcoat texture index",
       {{"extensions", {{"KHR_materials_clearcoat", {{"clearcoatTexture", {{"index", 5}}}}}}}},
       {"KHR_materials_clearcoat.clearcoatTexture.index", "out of range"}},
      {"dispersion array",
       {{"extensions", {{"KHR_materials_dispersion", {{"dispersion", {0.1}}}}}}},
       {"materials[0].extensions.KHR_materials_dispersion.dispersion", "expected a number"}},
  };
  writeFile(dir / "a.png", tinyPng());
  for (const Case& c : cases) {
    GltfBuilder b;
    b.json()["images"] = json::array({{{"uri", "a.png"}}});
    b.json()["textures"] = json::array({{{"source", 0}}});
    b.addMaterial(c.material);
    b.setScene({b.addNode({{"mesh", b.addTriangleMesh("tri", 0)}})});
    const std::string err = importError(b.writeGltf(dir.path(), "typed"));
    EXPECT_TRUE(containsAll(err, c.expect)) << c.what << ": " << err;
    EXPECT_TRUE(containsAll(err, {"typed.gltf"})) << c.what << ": " << err;
  }
}

}  // namespace
}  // namespace caustics::bake
