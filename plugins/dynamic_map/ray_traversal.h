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
  while (remaining-- > 0) {
    const int a =
        t_max[0] < t_max[1] ? (t_max[0] < t_max[2] ? 0 : 2) : (t_max[1] < t_max[2] ? 1 : 2);
    cell[a] += step[a];
    t_max[a] =
        cell[a] == target[a] ? std::numeric_limits<double>::infinity() : t_max[a] + t_delta[a];
    if (!visit(cell[0], cell[1], cell[2])) return;
  }
}

}  // namespace ins_ndt_fdie
