// A closed water volume: a displaced height-field top (a sum of sine waves) over a rectangle,
// vertical sides and a flat bottom, so refraction into and out of the water is well defined.
#pragma once

#include <vector>

#include "caustics/scenes/mesh.h"

namespace caustics::scenes {

struct WaveComponent {
  double amplitude = 0.0;   // m
  double wavelength = 1.0;  // m
  double direction = 0.0;   // radians in the xz plane, from +x toward +z
  double phase = 0.0;       // radians
};

struct WaterVolumeParams {
  double xMin = -1.0, xMax = 1.0;
  double zMin = -1.0, zMax = 1.0;
  double bottomY = -1.0;
  double meanY = 0.0;
  int cellsX = 128;
  int cellsZ = 128;
  std::vector<WaveComponent> waves;
};

// h(x, z) = meanY + sum_i a_i sin(k_i (d_i . (x, z)) + phase_i), k_i = 2 pi / wavelength_i.
double waterHeight(const WaterVolumeParams& params, double x, double z);
// (dh/dx, dh/dz); the surface normal is normalize(-dh/dx, 1, -dh/dz).
glm::dvec2 waterGradient(const WaterVolumeParams& params, double x, double z);

// Closed: the top grid (analytic normals), four side strips sharing the top's boundary
// positions, and a bottom fan whose boundary matches the sides' lower edges. Throws
// std::invalid_argument if the surface dips to or below the bottom.
MeshData makeWaterVolume(const WaterVolumeParams& params);

}  // namespace caustics::scenes
