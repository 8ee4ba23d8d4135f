// The arcade band of a colonnade: a wall strip resting on the columns, pierced by one round
// (semicircular) arch per bay, extruded through the wall's depth. The bay profile (rectangle minus
// half-disc) is triangulated as a quad strip between the arch's intrados curve and the bay's
// outline, with the outline's corners on strip vertices, so no triangle cuts a corner off.
#pragma once

#include <vector>

#include "caustics/scenes/mesh.h"

namespace caustics::scenes {

struct ArcadeBandParams {
  double xBegin = 0.0;  // band extent along x; solid end pieces run from here to the first column
  double xEnd = 0.0;
  std::vector<double> columnX;  // column centre lines, strictly increasing, inside (xBegin, xEnd)
  double archRadius = 0.0;      // intrados radius; < half of every bay and < the band height
  double springY = 0.0;         // springing line (the band's underside, on the capitals)
  double topY = 0.0;
  double zCenter = 0.0;
  double depth = 0.0;
  int arcSegments = 16;  // per semicircle; a multiple of 4 (the outline's corners sit at n/4, 3n/4)
};

// Closed solid: front (-z) and back (+z) faces, one intrados per bay, the underside between the
// openings, the top and both ends. Throws std::invalid_argument on inconsistent parameters.
MeshData makeArcadeBand(const ArcadeBandParams& params);

}  // namespace caustics::scenes
