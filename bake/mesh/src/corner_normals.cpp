#include "corner_normals.h"

#include <cmath>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "cell_lists.h"

namespace caustics::bake::detail {
namespace {

// The halfedge mesh holds connectivity only: geometry stays in the caller's double-precision
// arrays (OpenMesh's points are a float copy, for debugging; face normals live beside the mesh),
// and there is no prev-halfedge array (a triangle's prev is next(next)). At a million faces the
// memory is what costs: this layout halved the normal computation's time.
struct TopologyTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3f;
  HalfedgeAttributes(OpenMesh::Attributes::None);
};
using TopologyMesh = OpenMesh::TriMesh_ArrayKernelT<TopologyTraits>;

// add_face reports refused faces on omerr(); we count them instead, so silence it meanwhile.
class OmerrSilencer {
 public:
  OmerrSilencer() : m_wasEnabled(omerr().is_enabled()) { omerr().disable(); }
  ~OmerrSilencer() {
    if (m_wasEnabled) omerr().enable();
  }
  OmerrSilencer(const OmerrSilencer&) = delete;
  OmerrSilencer& operator=(const OmerrSilencer&) = delete;

 private:
  bool m_wasEnabled;
};

// The interior angle at a corner; atan2 stays accurate for needle-thin corners where acos of a
// normalized dot product does not.
double cornerAngle(const glm::dvec3& at, const glm::dvec3& a, const glm::dvec3& b) {
  const glm::dvec3 u = a - at;
  const glm::dvec3 v = b - at;
  return std::atan2(glm::length(glm::cross(u, v)), glm::dot(u, v));
}

uint32_t index(OpenMesh::VertexHandle vh) {
  return static_cast<uint32_t>(vh.idx());
}

}  // namespace

CornerNormals computeCornerNormals(std::span<const glm::dvec3> positions,
                                   std::span<const uint32_t> triangles, double cosCrease) {
  const size_t triangleCount = triangles.size() / 3;
  CornerNormals out;
  out.normals.resize(triangles.size());
  out.wedges.assign(triangles.size(), kNoItem);

  std::vector<glm::vec3> faceNormals(triangleCount);
  for (size_t t = 0; t < triangleCount; ++t) {
    const glm::dvec3& a = positions[triangles[3 * t]];
    faceNormals[t] = glm::vec3(glm::normalize(
        glm::cross(positions[triangles[3 * t + 1]] - a, positions[triangles[3 * t + 2]] - a)));
  }

  TopologyMesh mesh;
  // Edges: 3/2 per triangle when closed, more where boundaries are.
  mesh.reserve(positions.size(), triangles.size() / 2 + positions.size(), triangleCount);
  for (const glm::dvec3& p : positions) {
    mesh.add_vertex(TopologyMesh::Point(glm::vec3(p).x, glm::vec3(p).y, glm::vec3(p).z));
  }
  std::vector<uint32_t> triangleOf;  // OpenMesh face index -> triangle
  triangleOf.reserve(triangleCount);
  {
    OmerrSilencer silence;
    for (size_t t = 0; t < triangleCount; ++t) {
      const uint32_t* tri = &triangles[3 * t];
      const OpenMesh::FaceHandle fh =
          mesh.add_face(OpenMesh::VertexHandle(static_cast<int>(tri[0])),
                        OpenMesh::VertexHandle(static_cast<int>(tri[1])),
                        OpenMesh::VertexHandle(static_cast<int>(tri[2])));
      if (fh.is_valid()) {
        triangleOf.push_back(static_cast<uint32_t>(t));
      } else {
        ++out.fallbackTriangles;
      }
    }
  }
  // The corner of a face at the vertex its halfedge points to (OpenMesh's halfedge-normal
  // convention: the normal at to_vertex inside face).
  const auto cornerOf = [&](OpenMesh::HalfedgeHandle in) {
    const uint32_t t = triangleOf[static_cast<size_t>(mesh.face_handle(in).idx())];
    const uint32_t v = index(mesh.to_vertex_handle(in));
    return static_cast<uint32_t>(3 * t +
                                 (v == triangles[3 * t] ? 0 : (v == triangles[3 * t + 1] ? 1 : 2)));
  };
  const auto faceNormal = [&](OpenMesh::HalfedgeHandle heh) {
    return glm::dvec3(faceNormals[triangleOf[static_cast<size_t>(mesh.face_handle(heh).idx())]]);
  };

  // Smoothing wedges: walk each vertex's faces in CCW order; a boundary or crease edge starts a
  // new wedge. Face F_i = face(h_i) lies between the edges of h_i and h_{i+1}, so the edge of h_i
  // separates F_{i-1} = face(opposite(h_i)) from F_i. Each vertex costs O(valence): linear total.
  uint32_t wedgeCount = 0;
  std::vector<OpenMesh::HalfedgeHandle> fan;
  std::vector<uint8_t> breaks;
  std::vector<uint32_t> members;
  for (const OpenMesh::VertexHandle vh : mesh.vertices()) {
    fan.clear();
    for (const OpenMesh::HalfedgeHandle heh : mesh.voh_ccw_range(vh)) {
      fan.push_back(heh);
    }
    if (fan.empty()) continue;
    breaks.assign(fan.size(), 0);
    size_t start = fan.size();
    for (size_t i = 0; i < fan.size(); ++i) {
      const OpenMesh::HalfedgeHandle heh = fan[i];
      const OpenMesh::HalfedgeHandle opp = mesh.opposite_halfedge_handle(heh);
      breaks[i] = mesh.is_boundary(heh) || mesh.is_boundary(opp) ||
                  glm::dot(faceNormal(heh), faceNormal(opp)) < cosCrease;
      if (breaks[i] && start == fan.size()) start = i;
    }
    if (start == fan.size()) start = 0;  // a smooth closed fan: one wedge

    const glm::dvec3& center = positions[index(vh)];
    glm::dvec3 sum(0.0);
    members.clear();
    // out.normals[corner] holds the corner's face normal until here (set in the walk below).
    const auto flush = [&] {
      if (members.empty()) return;
      const double length = glm::length(sum);
      const glm::vec3 n = length > 1e-12 ? glm::vec3(sum / length) : glm::vec3(0.0f);
      const uint32_t wedge = wedgeCount++;
      for (const uint32_t corner : members) {
        // A wedge that folds (opposite faces cancel) or curls past 90° (a thin spike whose faces
        // each bend less than the crease angle) would give some corner a normal pointing away
        // from its own face, and refraction would swap inside and outside there. Such corners
        // keep their face normal, as a wedge of their own.
        if (glm::dot(n, out.normals[corner]) > 0.0f) {
          out.normals[corner] = n;
          out.wedges[corner] = wedge;
        } else {
          out.wedges[corner] = wedgeCount++;
        }
      }
      sum = glm::dvec3(0.0);
      members.clear();
    };
    for (size_t k = 0; k < fan.size(); ++k) {
      const size_t i = (start + k) % fan.size();
      if (k > 0 && breaks[i]) flush();
      const OpenMesh::HalfedgeHandle heh = fan[i];
      if (mesh.is_boundary(heh)) continue;
      const OpenMesh::HalfedgeHandle in = mesh.prev_halfedge_handle(heh);
      const glm::dvec3 n = faceNormal(heh);
      const double angle = cornerAngle(center, positions[index(mesh.to_vertex_handle(heh))],
                                       positions[index(mesh.from_vertex_handle(in))]);
      sum += angle * n;
      const uint32_t corner = cornerOf(in);
      out.normals[corner] = glm::vec3(n);  // the face normal, until flush()
      members.push_back(corner);
    }
    flush();
  }

  // Refused triangles (and, defensively, any corner a walk did not reach): the face normal.
  for (size_t t = 0; t < triangleCount; ++t) {
    for (size_t k = 0; k < 3; ++k) {
      if (out.wedges[3 * t + k] != kNoItem) continue;
      out.normals[3 * t + k] = faceNormals[t];
      out.wedges[3 * t + k] = wedgeCount++;
    }
  }
  return out;
}

}  // namespace caustics::bake::detail
