/** @brief Voxel traversal of a ray (Amanatides & Woo) in integer cell coordinates. */
#pragma once

#include <Eigen/Core>

#include <cmath>
#include <cstdlib>
#include <limits>

namespace ins_ndt_fdie {

/**
 * Visits the cells a segment crosses, from the cell after the one holding `from` up to and
 * including the cell holding `to` (coordinates in cell units: cell i spans [i, i + 1)).
 * visit(x, y, z) returns false to stop. At most |dx| + |dy| + |dz| cells are visited, so a
 * degenerate segment cannot loop.
 */
template <class Visit>
void traverseCells(const Eigen::Vector3d& from, const Eigen::Vector3d& to, Visit&& visit) {
  int cell[3], target[3], step[3];
  double t_max[3], t_delta[3];
  int remaining = 0;
  for (int a = 0; a < 3; ++a) {
    cell[a] = static_cast<int>(std::floor(from[a]));
    target[a] = static_cast<int>(std::floor(to[a]));
    remaining += std::abs(target[a] - cell[a]);
    const double d = to[a] - from[a];
    step[a] = d > 0.0 ? 1 : (d < 0.0 ? -1 : 0);
    if (step[a] == 0) {
      t_max[a] = t_delta[a] = std::numeric_limits<double>::infinity();
    } else {
      const double boundary = cell[a] + (step[a] > 0 ? 1.0 : 0.0);
      t_max[a] = (boundary - from[a]) / d;
      t_delta[a] = step[a] / d;
    }
  }
  // An axis that reached its target cell is never stepped again (rounding near a corner
  // cannot overshoot), so the walk ends exactly at the target.
  for (int a = 0; a < 3; ++a)
    if (cell[a] == target[a]) t_max[a] = std::numeric_limits<double>::infinity();
  // The walk on scalars (the hot loop of a scan's insertion: indexing the arrays by the axis
  // would keep them in memory).
  int x = cell[0], y = cell[1], z = cell[2];
  double tx = t_max[0], ty = t_max[1], tz = t_max[2];
  const double inf = std::numeric_limits<double>::infinity();
  while (remaining-- > 0) {
    if (tx < ty && tx < tz) {
      x += step[0];
      tx = x == target[0] ? inf : tx + t_delta[0];
    } else if (!(tx < ty) && ty < tz) {
      y += step[1];
      ty = y == target[1] ? inf : ty + t_delta[1];
    } else {
      z += step[2];
      tz = z == target[2] ? inf : tz + t_delta[2];
    }
    if (!visit(x, y, z)) return;
  }
}

}  // namespace ins_ndt_fdie
