// The scale worlds of the benchmarks (docs/PERFORMANCE.md), built in code:
// tools/bench/scale_world.py writes the same layout as a file.
#pragma once

#include "world_def.hpp"

#include <cmath>
#include <string>

namespace troupe::bench {

// N robots in an arena with env1's area per robot and 6 pucks per robot,
// robots on a lattice in the right half and pucks in the middle of the left.
inline troupe::WorldDef scale_world(int robots) {
    troupe::WorldDef w;
    w.name = "scale" + std::to_string(robots);
    const double side = 8.75 * std::sqrt(robots / 4.0);
    w.arena = {side, side};
    w.home = {0.0, side / 7, 0.0, side};
    w.time_limit_s = 1e9;
    const int per_row = static_cast<int>(std::ceil(std::sqrt(robots)));
    const double spacing = side / 2 / per_row;
    for (int i = 0; i < robots; ++i)
        w.robots.push_back({"robot" + std::to_string(i),
                            {side / 2 + (i % per_row + 0.5) * spacing, (i / per_row + 0.5) * spacing * 2, troupe::kPi}});
    const int pucks = 6 * robots;
    const int cols = static_cast<int>(std::ceil(std::sqrt(pucks)));
    w.pucks = troupe::lay_out_puck_grid({side / 7 + 0.5, side / 2 - 0.5, 0.5, side - 0.5}, cols, cols,
                                        {pucks / 3, pucks / 3, pucks - 2 * (pucks / 3)}, 1);
    return w;
}

}  // namespace troupe::bench
