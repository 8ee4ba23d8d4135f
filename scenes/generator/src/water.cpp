#include "caustics/scenes/water.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace caustics::scenes {

namespace {

double waveNumber(const WaveComponent& w) {
  return 2.0 * std::numbers::pi / w.wavelength;
}

void validate(const WaterVolumeParams& p) {
  auto fail = [](const std::string& what) { throw std::invalid_argument("water volume: " + what); };
  if (!(p.xMin < p.xMax && p.zMin < p.zMax)) fail("empty rectangle");
  if (p.cellsX < 1 || p.cellsZ < 1) fail("cells < 1");
  double amplitudeSum = 0.0;
  for (const WaveComponent& w : p.waves) {
    if (!(w.wavelength > 0.0)) fail("wavelength <= 0");
    amplitudeSum += std::abs(w.amplitude);
  }
  if (!(p.meanY - amplitudeSum > p.bottomY)) {
    fail("surface (mean " + std::to_string(p.meanY) + ", amplitudes " +
         std::to_string(amplitudeSum) + ") reaches the bottom " + std::to_string(p.bottomY));
  }
}

}  // namespace

double waterHeight(const WaterVolumeParams& params, double x, double z) {
  double h = params.meanY;
  for (const WaveComponent& w : params.waves) {
    const double along = std::cos(w.direction) * x + std::sin(w.direction) * z;
    h += w.amplitude * std::sin(waveNumber(w) * along + w.phase);
  }
  return h;
}

glm::dvec2 waterGradient(const WaterVolumeParams& params, double x, double z) {
  glm::dvec2 g(0.0);
  for (const WaveComponent& w : params.waves) {
    const glm::dvec2 d(std::cos(w.direction), std::sin(w.direction));
    const double k = waveNumber(w);
    g += w.amplitude * k * std::cos(k * (d.x * x + d.y * z) + w.phase) * d;
  }
  return g;
}

MeshData makeWaterVolume(const WaterVolumeParams& p) {
  validate(p);
  const int nx = p.cellsX;
  const int nz = p.cellsZ;
  auto xAt = [&](int i) { return lerpIndex(p.xMin, p.xMax, i, nx); };
  auto zAt = [&](int j) { return lerpIndex(p.zMin, p.zMax, j, nz); };

  // Top surface positions, computed once and shared by the sides' upper edges.
  std::vector<glm::dvec3> top(static_cast<size_t>((nx + 1) * (nz + 1)));
  auto topAt = [&](int i, int j) -> glm::dvec3& {
    return top[static_cast<size_t>(j * (nx + 1) + i)];
  };
  for (int j = 0; j <= nz; ++j) {
    for (int i = 0; i <= nx; ++i) {
      topAt(i, j) = {xAt(i), waterHeight(p, xAt(i), zAt(j)), zAt(j)};
    }
  }

  MeshData mesh;
  const glm::dvec3 up(0.0, 1.0, 0.0);
  const uint32_t topBase = static_cast<uint32_t>(mesh.vertexCount());
  for (int j = 0; j <= nz; ++j) {
    for (int i = 0; i <= nx; ++i) {
      const glm::dvec3& q = topAt(i, j);
      const glm::dvec2 g = waterGradient(p, q.x, q.z);
      mesh.addVertex(q, {-g.x, 1.0, -g.y},
                     {static_cast<double>(i) / nx, static_cast<double>(j) / nz});
    }
  }
  for (int j = 0; j < nz; ++j) {
    for (int i = 0; i < nx; ++i) {
      const uint32_t a = topBase + static_cast<uint32_t>(j * (nx + 1) + i);
      const uint32_t b = a + 1;
      const uint32_t d = a + static_cast<uint32_t>(nx + 1);
      const uint32_t c = d + 1;
      mesh.addTriangleFacing(a, c, b, up);
      mesh.addTriangleFacing(a, d, c, up);
    }
  }

  // Sides: a strip per edge from the top boundary straight down to the bottom.
  auto side = [&](const glm::dvec3& outward, int count, auto topPoint) {
    std::vector<uint32_t> upper;
    std::vector<uint32_t> lower;
    for (int s = 0; s <= count; ++s) {
      const glm::dvec3 q = topPoint(s);
      const double u = static_cast<double>(s) / count;
      upper.push_back(mesh.addVertex(q, outward, {u, q.y - p.bottomY}));
      lower.push_back(mesh.addVertex({q.x, p.bottomY, q.z}, outward, {u, 0.0}));
    }
    for (int s = 0; s < count; ++s) {
      mesh.addTriangleFacing(lower[s], lower[s + 1], upper[s + 1], outward);
      mesh.addTriangleFacing(lower[s], upper[s + 1], upper[s], outward);
    }
  };
  side({0.0, 0.0, -1.0}, nx, [&](int s) { return topAt(s, 0); });
  side({0.0, 0.0, 1.0}, nx, [&](int s) { return topAt(s, nz); });
  side({-1.0, 0.0, 0.0}, nz, [&](int s) { return topAt(0, s); });
  side({1.0, 0.0, 0.0}, nz, [&](int s) { return topAt(nx, s); });

  // Bottom: a fan from the centre over the boundary loop (every side vertex), facing down.
  const glm::dvec3 down(0.0, -1.0, 0.0);
  auto bottomUv = [&](double x, double z) {
    return glm::dvec2((x - p.xMin) / (p.xMax - p.xMin), (z - p.zMin) / (p.zMax - p.zMin));
  };
  std::vector<uint32_t> loop;
  auto pushLoop = [&](double x, double z) {
    loop.push_back(mesh.addVertex({x, p.bottomY, z}, down, bottomUv(x, z)));
  };
  for (int i = 0; i < nx; ++i)
    pushLoop(xAt(i), p.zMin);
  for (int j = 0; j < nz; ++j)
    pushLoop(p.xMax, zAt(j));
  for (int i = nx; i > 0; --i)
    pushLoop(xAt(i), p.zMax);
  for (int j = nz; j > 0; --j)
    pushLoop(p.xMin, zAt(j));
  const double cx = 0.5 * (p.xMin + p.xMax);
  const double cz = 0.5 * (p.zMin + p.zMax);
  const uint32_t centre = mesh.addVertex({cx, p.bottomY, cz}, down, bottomUv(cx, cz));
  for (size_t q = 0; q < loop.size(); ++q) {
    mesh.addTriangleFacing(centre, loop[q], loop[(q + 1) % loop.size()], down);
  }
  return mesh;
}

}  // namespace caustics::scenes
