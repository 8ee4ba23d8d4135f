#include "caustics/bake/mesh_cleanup.h"

#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <tuple>

#include <gtest/gtest.h>

#include "caustics/bake/error.h"
#include "test_meshes.h"

namespace caustics::bake {
namespace {

using test::kCubeFaces;
using test::sceneWith;
using test::sharedCube;
using test::splitCube;
using test::triangleNormal;
using test::uvSphere;

bool anyWarningContains(const std::vector<std::string>& warnings, const std::string& a,
                        const std::string& b = "") {
  for (const std::string& w : warnings) {
    if (w.find(a) != std::string::npos && w.find(b) != std::string::npos) return true;
  }
  return false;
}

TEST(MeshCleanup, SplitCubeWeldsToEightPositionsAndIsClosed) {
  Scene scene = sceneWith({splitCube(true)}, /*transmission=*/1.0f);
  const CleanupReport report = cleanMeshes(scene);
  ASSERT_EQ(report.geometries.size(), 1u);
  const GeometryReport& r = report.geometries[0];
  EXPECT_EQ(r.topologyVertices, 8u);
  EXPECT_EQ(r.boundaryEdges, 0u);
  EXPECT_EQ(r.nonManifoldEdges, 0u);
  EXPECT_EQ(r.inconsistentEdges, 0u);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.consistentlyOriented);
  EXPECT_NEAR(r.signedVolume, 1.0, 1e-6);
  // The corners differ by normal and uv: the attribute weld keeps all 24.
  EXPECT_EQ(r.weldedVertices, 0u);
  EXPECT_EQ(r.outputVertices, 24u);
  EXPECT_EQ(r.outputTriangles, 12u);
  EXPECT_FALSE(r.normalsComputed);
  EXPECT_TRUE(scene.meshes[0].geometries[0].closed);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  EXPECT_TRUE(scene.warnings.empty());
}

TEST(MeshCleanup, UvSeamedSphereIsClosed) {
  Scene scene = sceneWith({uvSphere(24, 12)}, 1.0f);
  const size_t inputVertices = scene.meshes[0].geometries[0].positions.size();
  const CleanupReport report = cleanMeshes(scene);
  const GeometryReport& r = report.geometries[0];
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.boundaryEdges, 0u);
  // 2 poles + 11 rings of 24 positions.
  EXPECT_EQ(r.topologyVertices, 2u + 11u * 24u);
  // Seam and pole vertices keep their distinct uvs; the generator leaves one copy of each pole
  // unused.
  EXPECT_EQ(r.weldedVertices, 0u);
  EXPECT_EQ(r.droppedVertices, 2u);
  EXPECT_EQ(r.outputVertices, inputVertices - 2);
  // An inscribed polyhedron: a little less than the ball.
  EXPECT_LT(r.signedVolume, 4.0 / 3.0 * std::numbers::pi);
  EXPECT_GT(r.signedVolume, 0.95 * 4.0 / 3.0 * std::numbers::pi);
  EXPECT_TRUE(r.warnings.empty());
}

TEST(MeshCleanup, CubeMissingOneFaceIsOpenAndRefractiveWarns) {
  Geometry g = splitCube(true);
  g.indices.resize(g.indices.size() - 6);  // drop face 5 (-z)
  Scene glass = sceneWith({g}, 1.0f, "Glass");
  const CleanupReport report = cleanMeshes(glass);
  const GeometryReport& r = report.geometries[0];
  EXPECT_EQ(r.boundaryEdges, 4u);
  EXPECT_FALSE(r.closed);
  EXPECT_TRUE(r.consistentlyOriented);
  EXPECT_FALSE(glass.meshes[0].geometries[0].closed);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_EQ(r.warnings[0],
            "mesh 'Glass': refractive geometry 0 is open (4 boundary edges): refraction through "
            "it will be wrong");
  ASSERT_EQ(glass.warnings.size(), 1u);
  EXPECT_EQ(glass.warnings[0], r.warnings[0]);

  // The same open mesh, opaque: open is fine, no warning.
  Scene opaque = sceneWith({g}, 0.0f, "Box");
  const CleanupReport opaqueReport = cleanMeshes(opaque);
  EXPECT_EQ(opaqueReport.geometries[0].boundaryEdges, 4u);
  EXPECT_TRUE(opaqueReport.geometries[0].warnings.empty());
}

TEST(MeshCleanup, FlippedTriangleIsInconsistentlyOriented) {
  Geometry g = splitCube(true);
  std::swap(g.indices[1], g.indices[2]);  // triangle 0 flipped
  Scene scene = sceneWith({g}, 0.5f, "Prism");
  const GeometryReport r = cleanMeshes(scene).geometries[0];
  // Its three edges (two cube edges, the face diagonal) now run like their neighbours'.
  EXPECT_EQ(r.inconsistentEdges, 3u);
  EXPECT_EQ(r.boundaryEdges, 0u);
  EXPECT_FALSE(r.consistentlyOriented);
  EXPECT_FALSE(r.closed);
  EXPECT_FALSE(scene.meshes[0].geometries[0].closed);
  EXPECT_TRUE(anyWarningContains(r.warnings, "mesh 'Prism': refractive geometry 0",
                                 "inconsistently oriented (3 edges"));
}

TEST(MeshCleanup, FlippedTriangleWithoutNormalsDoesNotCrashOpenMesh) {
  Geometry g = sharedCube();
  std::swap(g.indices[1], g.indices[2]);
  Scene scene = sceneWith({g});
  const GeometryReport r = cleanMeshes(scene).geometries[0];
  EXPECT_TRUE(r.normalsComputed);
  EXPECT_EQ(r.inconsistentEdges, 3u);
  // OpenMesh refuses a face whose halfedges are taken (whichever comes last of a conflicting
  // pair); its corners fall back to their face normal.
  EXPECT_GE(r.normalFallbackTriangles, 1u);
  const Geometry& out = scene.meshes[0].geometries[0];
  ASSERT_EQ(out.normals.size(), out.positions.size());
  for (const glm::vec3& n : out.normals) {
    EXPECT_NEAR(glm::length(n), 1.0f, 1e-5f);
  }
}

TEST(MeshCleanup, NonManifoldEdgeIsCountedAndSurvives) {
  // Three triangles on the edge (0,0,0)-(1,0,0): a fin, an edge OpenMesh cannot represent.
  Geometry g;
  g.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  g.indices = {0, 1, 2, 1, 0, 3, 0, 1, 4};
  Scene scene = sceneWith({g}, 1.0f, "Fin");
  const GeometryReport r = cleanMeshes(scene).geometries[0];
  EXPECT_EQ(r.nonManifoldEdges, 1u);
  EXPECT_EQ(r.boundaryEdges, 6u);
  EXPECT_FALSE(r.closed);
  EXPECT_EQ(r.normalFallbackTriangles, 1u);
  EXPECT_EQ(r.outputTriangles, 3u);
  EXPECT_TRUE(anyWarningContains(r.warnings, "mesh 'Fin'", "1 non-manifold edges"));
}

TEST(MeshCleanup, InsideOutClosedRefractiveMeshWarns) {
  Geometry g = splitCube(true);
  for (size_t t = 0; t < g.indices.size(); t += 3) {
    std::swap(g.indices[t + 1], g.indices[t + 2]);
  }
  Scene scene = sceneWith({g}, 1.0f, "Inverted");
  const GeometryReport r = cleanMeshes(scene).geometries[0];
  EXPECT_TRUE(r.closed);
  EXPECT_NEAR(r.signedVolume, -1.0, 1e-6);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_TRUE(
      anyWarningContains(r.warnings, "mesh 'Inverted': refractive geometry 0", "inside out"));
}

TEST(MeshCleanup, DegenerateTrianglesAreRemovedAndCounted) {
  Geometry g = splitCube(true);
  const auto add = [&](glm::vec3 p) {
    g.positions.push_back(p);
    g.uvs.emplace_back(0.5f, 0.5f);
    g.normals.emplace_back(0, 0, 1);
    return static_cast<uint32_t>(g.positions.size() - 1);
  };
  // Repeated index.
  g.indices.insert(g.indices.end(), {0, 0, 1});
  // Two distinct vertices on one position (they weld), third elsewhere.
  const uint32_t twin = add(g.positions[0]);
  g.indices.insert(g.indices.end(), {0, twin, 2});
  // Zero area: three collinear points along the cube's edge x = y = 0.5.
  const uint32_t mid = add({0.5f, 0.5f, 0.0f});
  g.indices.insert(g.indices.end(), {add({0.5f, 0.5f, -0.5f}), mid, add({0.5f, 0.5f, 0.5f})});
  // Tiny area: 1e-14 of diagonal^2, below the 1e-12 default.
  g.indices.insert(g.indices.end(),
                   {add({-0.5f, 0, 0}), add({0.5f, 0, 0}), add({0.5f, 1e-14f, 0})});
  Scene scene = sceneWith({g}, 1.0f);
  const CleanupReport report = cleanMeshes(scene);
  const GeometryReport& r = report.geometries[0];
  EXPECT_EQ(r.degenerateTriangles, 4u);
  EXPECT_EQ(report.removedTriangles, 4u);
  EXPECT_EQ(r.outputTriangles, 12u);
  EXPECT_EQ(scene.meshes[0].geometries[0].indices.size(), 36u);
  EXPECT_TRUE(r.closed) << "the degenerate extras must not count as topology";
  EXPECT_EQ(r.topologyVertices, 8u);
  // Counting identity: out = in - welded - dropped + split.
  EXPECT_EQ(r.outputVertices,
            r.inputVertices - r.weldedVertices - r.droppedVertices + r.creaseSplitVertices);
  EXPECT_EQ(r.outputVertices, 24u);
}

TEST(MeshCleanup, WeldHonoursPositionAndUvTolerances) {
  // Two triangles sharing an edge by position; vertex 3/4 duplicate 1/2 with small offsets.
  const float diag = std::sqrt(2.0f);  // bbox of the quad below: (0,0,0)-(1,1,0)
  const float eps = 1e-6f * diag;
  Geometry g;
  g.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0.3f * eps, 0}, {0, 1, 0}, {1, 1, 0}};
  g.uvs = {{0, 0}, {1, 0}, {0, 1}, {1, 0}, {0, 1.5e-5f + 1.0f}, {1, 1}};
  g.indices = {0, 1, 2, 3, 5, 4};
  Scene scene = sceneWith({g});
  const GeometryReport r = cleanMeshes(scene).geometries[0];
  // 3 welds into 1 (within eps, same uv); 4 shares 2's position but its uv is 1.5e-5 away.
  EXPECT_EQ(r.weldedVertices, 1u);
  EXPECT_EQ(r.topologyVertices, 4u);
  EXPECT_EQ(r.outputVertices, 5u);
  EXPECT_EQ(r.boundaryEdges, 4u);  // the shared diagonal is interior: welded for topology
  const Geometry& out = scene.meshes[0].geometries[0];
  // The welded vertex snapped to the first one's position.
  EXPECT_EQ(out.positions[out.indices[3]], glm::vec3(1, 0, 0));

  // A position 3 eps away stays apart (and opens the diagonal).
  g.positions[3].y = 3.0f * eps;
  Scene apart = sceneWith({g});
  const GeometryReport ra = cleanMeshes(apart).geometries[0];
  EXPECT_EQ(ra.weldedVertices, 0u);
  EXPECT_EQ(ra.topologyVertices, 5u);
  EXPECT_EQ(ra.boundaryEdges, 6u);
}

TEST(MeshCleanup, ComputedSphereNormalsAreRadialAndSeamless) {
  Scene scene = sceneWith({uvSphere(32, 16)});
  const GeometryReport r = cleanMeshes(scene).geometries[0];
  EXPECT_TRUE(r.normalsComputed);
  EXPECT_EQ(r.creaseSplitVertices, 0u);  // 11.25° between faces: all smooth
  const Geometry& out = scene.meshes[0].geometries[0];
  ASSERT_EQ(out.normals.size(), out.positions.size());
  std::map<std::tuple<float, float, float>, glm::vec3> byPosition;
  for (size_t v = 0; v < out.positions.size(); ++v) {
    const glm::vec3 radial = glm::normalize(out.positions[v]);
    EXPECT_GT(glm::dot(out.normals[v], radial), 0.99f) << "vertex " << v;
    // Seam and pole duplicates (distinct uvs) must get the same normal: it is computed on the
    // position-welded topology.
    const auto key = std::make_tuple(out.positions[v].x, out.positions[v].y, out.positions[v].z);
    const auto [it, inserted] = byPosition.emplace(key, out.normals[v]);
    if (!inserted) {
      EXPECT_GT(glm::dot(it->second, out.normals[v]), 0.99999f) << "vertex " << v;
    }
  }
  EXPECT_LT(byPosition.size(), out.positions.size()) << "the sphere must have seam duplicates";
}

TEST(MeshCleanup, ComputedCubeNormalsMatchFaceNormals) {
  for (const bool shared : {true, false}) {
    SCOPED_TRACE(shared ? "8 shared corners" : "24 split corners, no uvs");
    Geometry g = shared ? sharedCube() : splitCube(false);
    g.uvs.clear();
    Scene scene = sceneWith({g});
    const GeometryReport r = cleanMeshes(scene).geometries[0];
    EXPECT_TRUE(r.normalsComputed);
    EXPECT_TRUE(r.closed);
    // 90° edges exceed the crease angle: each corner splits into its three faces' vertices.
    EXPECT_EQ(r.outputVertices, 24u);
    const Geometry& out = scene.meshes[0].geometries[0];
    for (size_t t = 0; t < out.indices.size() / 3; ++t) {
      const glm::dvec3 faceNormal = triangleNormal(out, t);
      for (size_t k = 0; k < 3; ++k) {
        EXPECT_GT(glm::dot(glm::dvec3(out.normals[out.indices[3 * t + k]]), faceNormal), 0.99999)
            << "triangle " << t << " corner " << k;
      }
    }
  }
}

TEST(MeshCleanup, CreaseAngleOfPiSmoothsEverything) {
  CleanupOptions options;
  options.creaseAngle = std::numbers::pi_v<float>;
  Scene scene = sceneWith({sharedCube()});
  const GeometryReport r = cleanMeshes(scene, options).geometries[0];
  EXPECT_EQ(r.outputVertices, 8u);
  const Geometry& out = scene.meshes[0].geometries[0];
  // Each corner sees three faces with a 90° angle each: the normal is the diagonal.
  for (size_t v = 0; v < out.positions.size(); ++v) {
    EXPECT_GT(glm::dot(out.normals[v], glm::normalize(out.positions[v])), 0.99999f);
  }
}

TEST(MeshCleanup, NormalsAreAngleWeighted) {
  // Fan at the origin: T1 in z = 0 with a 90° corner (normal +z); T2 hinged on the +x edge, tilted
  // by theta = 30° (normal (0, sin θ, cos θ)) with a phi = 30° corner and a much larger area.
  // Angle weighting: n ∝ (π/2)(0, 0, 1) + (π/6)(0, sin θ, cos θ).
  const double theta = std::numbers::pi / 6, phi = std::numbers::pi / 6, r = 10.0;
  Geometry g;
  g.positions = {{0, 0, 0},
                 {1, 0, 0},
                 {0, 1, 0},
                 glm::vec3(r * glm::dvec3(std::cos(phi), -std::sin(phi) * std::cos(theta),
                                          std::sin(phi) * std::sin(theta)))};
  g.indices = {0, 1, 2, 0, 3, 1};
  Scene scene = sceneWith({g});
  const GeometryReport report = cleanMeshes(scene).geometries[0];
  ASSERT_TRUE(report.normalsComputed);
  const Geometry& out = scene.meshes[0].geometries[0];
  const glm::dvec3 n1(0, 0, 1), n2(0, std::sin(theta), std::cos(theta));
  const glm::dvec3 expected = glm::normalize(std::numbers::pi / 2 * n1 + phi * n2);
  // What an unweighted or an area-weighted average would give: the test must tell them apart.
  const glm::dvec3 unweighted = glm::normalize(n1 + n2);
  const glm::dvec3 areaWeighted = glm::normalize(0.5 * n1 + 0.5 * r * std::sin(phi) * n2);
  ASSERT_LT(glm::dot(expected, unweighted), 0.995);
  ASSERT_LT(glm::dot(expected, areaWeighted), 0.99);
  const glm::dvec3 origin = glm::dvec3(out.positions[out.indices[0]]);
  ASSERT_EQ(origin, glm::dvec3(0.0));
  const glm::dvec3 got(out.normals[out.indices[0]]);
  EXPECT_NEAR(got.x, expected.x, 1e-6);
  EXPECT_NEAR(got.y, expected.y, 1e-6);
  EXPECT_NEAR(got.z, expected.z, 1e-6);
  EXPECT_EQ(out.indices[0], out.indices[3]) << "both corners at the origin share one wedge";
}

TEST(MeshCleanup, ComputedNormalsNeverPointAwayFromTheirFace) {
  // A thin spike: 6 faces around the apex, 45° apart (under the crease angle, so one wedge), 270°
  // in all. Their angle-weighted mean points away from the first and last faces.
  Geometry g;
  g.positions.emplace_back(0, 0, 0);
  for (int i = 0; i <= 6; ++i) {
    const double theta = std::numbers::pi / 4 * i;
    g.positions.push_back(glm::vec3(glm::dvec3(10.0, std::cos(theta), std::sin(theta))));
  }
  for (uint32_t i = 1; i <= 6; ++i)
    g.indices.insert(g.indices.end(), {0, i, i + 1});
  glm::dvec3 mean(0.0);
  for (size_t t = 0; t < 6; ++t)
    mean += triangleNormal(g, t);  // equal apex angles
  ASSERT_LT(glm::dot(mean, triangleNormal(g, 0)), 0.0) << "the spike must curl past 90°";

  Scene scene = sceneWith({g});
  const GeometryReport r = cleanMeshes(scene).geometries[0];
  ASSERT_TRUE(r.normalsComputed);
  const Geometry& out = scene.meshes[0].geometries[0];
  for (size_t t = 0; t < out.indices.size() / 3; ++t) {
    for (size_t k = 0; k < 3; ++k) {
      EXPECT_GT(glm::dot(glm::dvec3(out.normals[out.indices[3 * t + k]]), triangleNormal(out, t)),
                0.0)
          << "triangle " << t << " corner " << k;
    }
  }
}

TEST(MeshCleanup, ValidNormalsAreKeptAndInvalidOnesRecomputed) {
  Geometry g = uvSphere(16, 8);
  // Valid but deliberately non-radial normals (a fixed pattern), some invalid ones.
  g.normals.resize(g.positions.size());
  for (size_t v = 0; v < g.normals.size(); ++v) {
    g.normals[v] = glm::normalize(glm::vec3(std::sin(v * 1.3f), std::cos(v * 0.7f), 0.5f));
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<size_t> invalid = {20, 40, 41};
  g.normals[20] = {nan, 0, 0};
  g.normals[40] = {0, 0, 0};
  g.normals[41] = {std::numeric_limits<float>::infinity(), 1, 0};
  const Geometry input = g;
  Scene scene = sceneWith({g});
  const GeometryReport r = cleanMeshes(scene).geometries[0];
  EXPECT_TRUE(r.normalsComputed);
  const Geometry& out = scene.meshes[0].geometries[0];
  // Vertices are unique by (position, uv): find each output vertex's input vertex.
  std::map<std::tuple<float, float, float, float, float>, size_t> inputOf;
  for (size_t v = 0; v < input.positions.size(); ++v) {
    const glm::vec3 p = input.positions[v];
    inputOf[{p.x, p.y, p.z, input.uvs[v].x, input.uvs[v].y}] = v;
  }
  size_t recomputed = 0;
  for (size_t v = 0; v < out.positions.size(); ++v) {
    const glm::vec3 p = out.positions[v];
    const auto it = inputOf.find({p.x, p.y, p.z, out.uvs[v].x, out.uvs[v].y});
    ASSERT_NE(it, inputOf.end());
    const size_t in = it->second;
    if (std::find(invalid.begin(), invalid.end(), in) != invalid.end()) {
      EXPECT_GT(glm::dot(out.normals[v], glm::normalize(p)), 0.98f) << "input vertex " << in;
      ++recomputed;
    } else {
      EXPECT_EQ(out.normals[v], input.normals[in]) << "input vertex " << in;
    }
  }
  EXPECT_EQ(recomputed, invalid.size());
}

TEST(MeshCleanup, NonUnitNormalsAreRescaledNotReplaced) {
  Geometry g = splitCube(true);
  for (glm::vec3& n : g.normals) {
    n *= 3.0f;
  }
  Scene scene = sceneWith({g});
  const GeometryReport r = cleanMeshes(scene).geometries[0];
  EXPECT_FALSE(r.normalsComputed);
  const Geometry& out = scene.meshes[0].geometries[0];
  for (size_t t = 0; t < out.indices.size() / 3; ++t) {
    const glm::dvec3 faceNormal = triangleNormal(out, t);
    for (size_t k = 0; k < 3; ++k) {
      const glm::vec3 n = out.normals[out.indices[3 * t + k]];
      EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
      EXPECT_GT(glm::dot(glm::dvec3(n), faceNormal), 0.999999);
    }
  }
}

// A mesh exercising every decision: welds, a tolerance-close duplicate, an open face, degenerate
// triangles; no normals (so they are computed).
Geometry mixedMesh() {
  Geometry g = sharedCube();
  g.indices.resize(g.indices.size() - 6);  // open: 4 boundary edges
  const auto add = [&](glm::vec3 p) {
    g.positions.push_back(p);
    return static_cast<uint32_t>(g.positions.size() - 1);
  };
  // A fin on the edge (corner 1, corner 0) through a near-duplicate of corner 0 (3e-7 away,
  // below the 1.7e-6 weld distance): one non-manifold edge.
  const glm::vec3 p0 = g.positions[g.indices[0]];
  const uint32_t near0 = add(p0 + glm::vec3(0, 0, 3e-7f));
  g.indices.insert(g.indices.end(), {g.indices[1], near0, add({0.2f, 0.1f, 0.3f})});
  // A collinear (zero area) triangle along an axis-aligned edge.
  g.indices.insert(g.indices.end(),
                   {add({0.5f, 0.5f, -0.5f}), add({0.5f, 0.5f, 0.0f}), add({0.5f, 0.5f, 0.5f})});
  // A point 1e-4 of the diagonal from a corner: not welded.
  const uint32_t apart = add(p0 + glm::vec3(1.7e-4f, 0, 0));
  g.indices.insert(g.indices.end(), {apart, g.indices[1], g.indices[2]});
  return g;
}

TEST(MeshCleanup, ResultsAreScaleAndOffsetInvariant) {
  Scene reference = sceneWith({mixedMesh()});
  const GeometryReport ref = cleanMeshes(reference).geometries[0];
  const Geometry& refOut = reference.meshes[0].geometries[0];
  ASSERT_GT(ref.weldedVertices, 0u);
  ASSERT_EQ(ref.degenerateTriangles, 1u);
  ASSERT_GE(ref.nonManifoldEdges, 1u);
  ASSERT_GT(ref.topologyVertices, 9u);  // the 1e-4 point stayed apart

  struct Transform {
    float scale;
    float offset;
  };
  for (const Transform tf : {Transform{1e-3f, 0.0f}, Transform{1e4f, 0.0f}, Transform{1e4f, 1e5f},
                             Transform{1.0f, 10.0f}}) {
    SCOPED_TRACE("scale " + std::to_string(tf.scale) + ", offset " + std::to_string(tf.offset));
    Geometry g = mixedMesh();
    for (glm::vec3& p : g.positions) {
      p = p * tf.scale + glm::vec3(tf.offset);
    }
    Scene scene = sceneWith({g});
    const GeometryReport r = cleanMeshes(scene).geometries[0];
    EXPECT_EQ(r.weldedVertices, ref.weldedVertices);
    EXPECT_EQ(r.degenerateTriangles, ref.degenerateTriangles);
    EXPECT_EQ(r.topologyVertices, ref.topologyVertices);
    EXPECT_EQ(r.boundaryEdges, ref.boundaryEdges);
    EXPECT_EQ(r.nonManifoldEdges, ref.nonManifoldEdges);
    EXPECT_EQ(r.inconsistentEdges, ref.inconsistentEdges);
    EXPECT_EQ(r.closed, ref.closed);
    EXPECT_EQ(r.outputVertices, ref.outputVertices);
    EXPECT_EQ(r.outputTriangles, ref.outputTriangles);
    EXPECT_EQ(r.normalFallbackTriangles, ref.normalFallbackTriangles);
    const Geometry& out = scene.meshes[0].geometries[0];
    ASSERT_EQ(out.indices, refOut.indices);
    for (size_t v = 0; v < out.normals.size(); ++v) {
      EXPECT_GT(glm::dot(out.normals[v], refOut.normals[v]), 0.9999f) << "vertex " << v;
    }
  }
}

TEST(MeshCleanup, EmptyAndFullyDegenerateGeometries) {
  Geometry empty;
  Geometry unused;
  unused.positions = {{0, 0, 0}, {1, 0, 0}};
  Geometry allDegenerate;
  allDegenerate.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  allDegenerate.indices = {0, 1, 2, 0, 0, 1};
  Scene scene = sceneWith({empty, unused, allDegenerate}, 1.0f, "Odd");
  // A second mesh keeps its cube and loses its empty geometry; instances of both.
  Mesh good;
  good.name = "Good";
  good.geometries = {splitCube(true), Geometry{}};
  scene.meshes.push_back(good);
  scene.instances = {
      {"odd a", 0, glm::mat4(1.0f)}, {"good", 1, glm::mat4(2.0f)}, {"odd b", 0, glm::mat4(1.0f)}};
  const CleanupReport report = cleanMeshes(scene);
  ASSERT_EQ(report.geometries.size(), 5u) << "the report keeps the input numbering";
  for (size_t g = 0; g < 3; ++g) {
    const GeometryReport& r = report.geometries[g];
    EXPECT_FALSE(r.closed);
    EXPECT_EQ(r.outputVertices, 0u);
    EXPECT_EQ(r.outputTriangles, 0u);
    EXPECT_EQ(r.boundaryEdges, 0u);
  }
  EXPECT_EQ(report.geometries[1].droppedVertices, 2u);
  EXPECT_EQ(report.geometries[2].degenerateTriangles, 2u);
  EXPECT_EQ(report.removedTriangles, 2u);
  // Emptied geometries are dropped, then the mesh left without any, with its instances; the
  // remaining instance's mesh index follows its mesh.
  ASSERT_EQ(scene.meshes.size(), 1u);
  EXPECT_EQ(scene.meshes[0].name, "Good");
  ASSERT_EQ(scene.meshes[0].geometries.size(), 1u);
  EXPECT_EQ(scene.meshes[0].geometries[0].indices.size(), splitCube(true).indices.size());
  ASSERT_EQ(scene.instances.size(), 1u);
  EXPECT_EQ(scene.instances[0].name, "good");
  EXPECT_EQ(scene.instances[0].mesh, 0u);
  EXPECT_EQ(scene.instances[0].transform, glm::mat4(2.0f));
  ASSERT_EQ(scene.warnings.size(), 2u);
  EXPECT_EQ(scene.warnings[0],
            "mesh 'Odd': geometry 2 has no triangles left after removing 2 degenerate ones");
  EXPECT_EQ(scene.warnings[1],
            "mesh 'Odd': no geometry left after mesh cleanup: 2 instance(s) of it removed");
}

TEST(MeshCleanup, MalformedGeometryThrowsNamingTheMeshAndLeavesTheSceneAlone) {
  const auto expectError = [](Geometry bad, const std::string& what) {
    Scene scene = sceneWith({splitCube(true)}, 0.0f, "Good");
    Mesh badMesh;
    badMesh.name = "Bad";
    badMesh.geometries.push_back(std::move(bad));
    scene.meshes.push_back(badMesh);
    const Geometry before = scene.meshes[0].geometries[0];
    try {
      cleanMeshes(scene);
      ADD_FAILURE() << "no error for " << what;
    } catch (const BakeError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find("test.gltf"), std::string::npos) << message;
      EXPECT_NE(message.find("mesh 'Bad' (mesh 1), geometry 0"), std::string::npos) << message;
      EXPECT_NE(message.find(what), std::string::npos) << message;
    }
    EXPECT_EQ(scene.meshes[0].geometries[0].indices, before.indices) << "scene changed";
    EXPECT_EQ(scene.meshes[0].geometries[0].positions, before.positions) << "scene changed";
  };
  Geometry g = splitCube(true);
  g.indices[7] = 99;
  expectError(g, "index 7 is 99, but there are 24 vertices");
  g = splitCube(true);
  g.indices.pop_back();
  expectError(g, "index count 35 is not a multiple of 3");
  g = splitCube(true);
  g.positions[5].y = std::numeric_limits<float>::quiet_NaN();
  expectError(g, "vertex 5 has a non-finite position");
  g = splitCube(true);
  g.uvs[3].x = std::numeric_limits<float>::infinity();
  expectError(g, "vertex 3 has a non-finite uv");
  g = splitCube(true);
  g.normals.pop_back();
  expectError(g, "23 normals for 24 positions");
  g = splitCube(true);
  g.material = 4;
  expectError(g, "material 4 out of range (1 materials)");
}

TEST(MeshCleanup, AbsurdOptionsAreRejected) {
  Scene scene = sceneWith({splitCube(true)});
  CleanupOptions options;
  options.weldTolerance = 0.5f;
  EXPECT_THROW(cleanMeshes(scene, options), BakeError);
  options = {};
  options.areaTolerance = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(cleanMeshes(scene, options), BakeError);
  options = {};
  options.creaseAngle = -1.0f;
  EXPECT_THROW(cleanMeshes(scene, options), BakeError);
  // weldTolerance 0: only bit-identical positions weld (the split cube's corners are).
  options = {};
  options.weldTolerance = 0.0f;
  EXPECT_EQ(cleanMeshes(scene, options).geometries[0].topologyVertices, 8u);
}

TEST(MeshCleanup, IsDeterministic) {
  Scene a = sceneWith({mixedMesh(), uvSphere(20, 10)});
  Scene b = a;
  cleanMeshes(a);
  cleanMeshes(b);
  for (size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a.meshes[0].geometries[i].positions, b.meshes[0].geometries[i].positions);
    EXPECT_EQ(a.meshes[0].geometries[i].normals, b.meshes[0].geometries[i].normals);
    EXPECT_EQ(a.meshes[0].geometries[i].indices, b.meshes[0].geometries[i].indices);
  }
}

}  // namespace
}  // namespace caustics::bake
