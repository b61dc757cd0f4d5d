// Simple polygons for static obstacles: area, the simplicity test the loader
// applies, and an ear-clipping triangulation that cuts a polygon (convex or
// not) into the convex pieces Box2D takes (a triangle has 3 <= 8 vertices).
// Vertices are world-frame metres in either winding; nothing here reads files.
#pragma once

#include "geometry.hpp"

#include <array>
#include <vector>

namespace troupe {

using Triangle = std::array<Vec2, 3>;

// The signed area, square metres; positive for counter-clockwise vertices.
double signed_area_m2(const std::vector<Vec2>& vertices);

// True when no two edges meet except neighbours at their shared vertex (and
// neighbours do not fold back over each other).
bool is_simple_polygon(const std::vector<Vec2>& vertices);

// Triangles covering a simple polygon exactly (their areas sum to its area),
// counter-clockwise each. Vertices in a straight line with their neighbours
// give no triangle of their own.
std::vector<Triangle> triangulate(const std::vector<Vec2>& vertices);

// The polygon's edges as segments, in vertex order (the last closes it).
std::vector<Segment> polygon_edges(const std::vector<Vec2>& vertices);

// True when p lies inside the polygon or on its boundary (crossing number).
bool polygon_contains(const std::vector<Vec2>& vertices, const Vec2& p);

// True when a disc of radius_m about p overlaps the polygon: its centre inside,
// or an edge nearer than radius_m.
bool disc_meets_polygon(const std::vector<Vec2>& vertices, const Vec2& p, double radius_m);

}  // namespace troupe
