// A floor plan's occupancy grid (world_def.hpp FloorPlanDef) as few shapes:
// merged rectangles of occupied pixels for the physics (Box2D static boxes),
// and the outline's axis-aligned edges, merged along runs, for the sensors.
// Pure functions of the grid: the same plan gives the same shapes in the same order.
#pragma once

#include "geometry.hpp"
#include "world_def.hpp"

#include <vector>

namespace troupe {

// Pixels [col_begin, col_end) x [row_begin, row_end); row 0 is the image's top.
struct PixelRect {
    int col_begin = 0;
    int col_end = 0;
    int row_begin = 0;
    int row_end = 0;
};

// Covers exactly the occupied pixels with non-overlapping rectangles: runs
// along each row, then a run continues the rectangle above it when both
// span the same columns. Ordered by top row, then left column.
// With a limit, it stops once it has made more than limit rectangles (what it has made is
// then only a count's worth: the caller refuses the plan), so a noisy image costs no more.
std::vector<PixelRect> merge_occupied(const FloorPlanDef& plan, std::size_t limit = static_cast<std::size_t>(-1));

// A pixel rectangle in the world frame (metres).
RectDef world_rect(const FloorPlanDef& plan, const PixelRect& r);

// The world x of a pixel column boundary (0..width_px) and y of a row boundary (0..height_px; 0 = top).
double column_x_m(const FloorPlanDef& plan, int col);
double row_y_m(const FloorPlanDef& plan, int row);

// The boundaries between occupied and free pixels (outside the image is free):
// horizontal edges first (top to bottom), then vertical ones (left to right),
// each merged along its run.
std::vector<Segment> outline_segments(const FloorPlanDef& plan);

// Whether a disc overlaps an occupied pixel.
bool disc_meets_plan(const FloorPlanDef& plan, const Vec2& centre, double radius_m);

// The plan's extent in the world frame: origin to origin + size.
RectDef plan_extent(const FloorPlanDef& plan);

}  // namespace troupe
