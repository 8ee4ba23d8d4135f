// Mesh cleanup with OpenMesh: weld, normals, degenerate removal, closedness checks.
//
// Per geometry, in this order (all linear time; spatial hashing, no pairwise searches):
//  1. position weld: vertices within weldTolerance * diagonal of each other share one topology
//     vertex. This position-only topology drives everything topological below, because UV and
//     normal seams split vertices without opening the surface (a UV-seamed sphere is closed).
//  2. attribute weld: vertices of one topology vertex are merged when their uvs and normals also
//     agree; all vertices of a topology vertex snap to its position, so seams cannot crack.
//  3. degenerate removal: triangles with two corners on one topology vertex, or with an area below
//     areaTolerance * diagonal^2.
//  4. topology: boundary, non-manifold and inconsistently oriented edges; the signed volume.
//  5. normals that are missing, non-finite or zero-length are recomputed, angle-weighted (Thürmer
//     & Wüthrich 1998: each face counts with its corner angle, so the result does not depend on
//     how a face is triangulated), in an OpenMesh halfedge mesh; faces around a vertex are averaged
//     only up to edges sharper than creaseAngle, and no computed normal points away from its own
//     face. Valid normals are kept (non-unit ones rescaled to unit length).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "caustics/bake/scene.h"

namespace caustics::bake {

struct CleanupOptions {
  // Vertices closer than weldTolerance * (geometry's bounding-box diagonal) share a topology
  // vertex, and are merged when their other attributes (uv, normal) agree too. Relative, so it
  // works at every scene scale. 0 welds only bit-identical positions; otherwise in [1e-12, 1e-2].
  float weldTolerance = 1e-6f;
  // Triangles whose area is below areaTolerance * diagonal^2 are dropped as degenerate.
  float areaTolerance = 1e-12f;
  // Absolute, in texture space (per component): 1e-5 is 1/12 of a texel of an 8K texture, well
  // above float noise for uvs in [-16, 16].
  float uvTolerance = 1e-5f;
  // Valid input normals closer than this angle (radians) are one attribute.
  float normalTolerance = 1e-3f;
  // Computed normals: faces meeting at a dihedral angle above this (radians) are not averaged
  // across their edge, so a cube keeps its flat faces while an 8-segment cylinder (45°) or a
  // tessellated sphere is smooth. 50° is no 360°/n, so no regular prism sits on the threshold.
  float creaseAngle = 0.87266463f;  // 50°
};

struct GeometryReport {
  std::string mesh;  // mesh name
  uint32_t geometry = 0;
  uint32_t inputVertices = 0;
  uint32_t inputTriangles = 0;
  uint32_t weldedVertices = 0;       // vertices removed by welding
  uint32_t droppedVertices = 0;      // used by no remaining triangle (unreferenced or degenerate)
  uint32_t creaseSplitVertices = 0;  // added: one vertex whose computed normals differ by crease
  uint32_t outputVertices = 0;       // inputVertices - welded - dropped + creaseSplit
  uint32_t outputTriangles = 0;
  uint32_t topologyVertices = 0;     // distinct positions (after the position weld) in use
  uint32_t degenerateTriangles = 0;  // zero-area or repeated-index triangles removed
  bool normalsComputed = false;      // normals were missing or invalid and were recomputed
  // Triangles OpenMesh's halfedge structure refused while computing normals (complex edges:
  // non-manifold or flipped neighbours); their corners got their own face normal.
  uint32_t normalFallbackTriangles = 0;
  // Topology of the position-welded mesh.
  uint32_t boundaryEdges = 0;      // used by one triangle
  uint32_t nonManifoldEdges = 0;   // used by three or more triangles
  uint32_t inconsistentEdges = 0;  // used by two triangles in the same direction
  double signedVolume = 0.0;       // object units^3; > 0 for outward normals when closed
  bool closed = false;             // no boundary or non-manifold edge, consistently oriented
  bool consistentlyOriented = true;
  std::vector<std::string> warnings;  // each names the mesh
};

struct CleanupReport {
  std::vector<GeometryReport> geometries;
  uint64_t removedTriangles = 0;
};

// Cleans every geometry in place. Refractive meshes (materials with transmission > 0) that are
// open or inconsistently oriented get a warning naming the mesh (an open glass mesh refracts
// wrongly); the warnings are appended to the report and to scene.warnings. Geometries left
// without triangles are removed, and meshes left without geometry with their instances (a
// warning naming the mesh); the report keeps the input geometry numbering.
// Throws BakeError (naming the file, mesh and geometry) for malformed geometry: an index out of
// range, an index count that is not a multiple of 3, a non-finite position or uv on a used vertex,
// attribute arrays of the wrong length, a material index out of range, or invalid options.
CleanupReport cleanMeshes(Scene& scene, const CleanupOptions& options = {});

}  // namespace caustics::bake
