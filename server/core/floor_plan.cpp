// Rectangles and outline edges of a floor plan's occupancy grid (floor_plan.hpp).
#include "floor_plan.hpp"

#include <algorithm>
#include <cmath>

namespace troupe {

std::vector<PixelRect> merge_occupied(const FloorPlanDef& plan, std::size_t limit) {
    const int w = plan.width_px, h = plan.height_px;
    std::vector<PixelRect> rects;
    // open[c]: the rectangle whose run began at column c in the row above, or -1.
    std::vector<int> open(static_cast<std::size_t>(w) + 1, -1), next(static_cast<std::size_t>(w) + 1, -1);
    std::vector<int> opened, next_opened;
    for (int row = 0; row < h; ++row) {
        int col = 0;
        while (col < w) {
            if (!plan.occupied_at(col, row)) { ++col; continue; }
            const int begin = col;
            while (col < w && plan.occupied_at(col, row)) ++col;
            const int above = open[static_cast<std::size_t>(begin)];
            int index;
            if (above >= 0 && rects[static_cast<std::size_t>(above)].col_end == col) {
                index = above;
                rects[static_cast<std::size_t>(index)].row_end = row + 1;
            } else {
                index = static_cast<int>(rects.size());
                rects.push_back({begin, col, row, row + 1});
                if (rects.size() > limit) return rects;
            }
            next[static_cast<std::size_t>(begin)] = index;
            next_opened.push_back(begin);
        }
        for (const int c : opened) open[static_cast<std::size_t>(c)] = -1;
        std::swap(open, next);
        std::swap(opened, next_opened);
        next_opened.clear();
    }
    std::sort(rects.begin(), rects.end(), [](const PixelRect& a, const PixelRect& b) {
        return a.row_begin != b.row_begin ? a.row_begin < b.row_begin : a.col_begin < b.col_begin;
    });
    return rects;
}

double column_x_m(const FloorPlanDef& plan, int col) {
    return plan.origin_x_m + plan.size_x_m * col / plan.width_px;
}

double row_y_m(const FloorPlanDef& plan, int row) {
    return plan.origin_y_m + plan.size_y_m * (plan.height_px - row) / plan.height_px;
}

RectDef world_rect(const FloorPlanDef& plan, const PixelRect& r) {
    return {column_x_m(plan, r.col_begin), column_x_m(plan, r.col_end), row_y_m(plan, r.row_end), row_y_m(plan, r.row_begin)};
}

bool disc_meets_plan(const FloorPlanDef& plan, const Vec2& centre, double radius_m) {
    const double px_x = plan.size_x_m / plan.width_px, px_y = plan.size_y_m / plan.height_px;
    const auto clamp_to = [](double v, int n) { return static_cast<int>(std::clamp(std::floor(v), 0.0, static_cast<double>(n - 1))); };
    const int c0 = clamp_to((centre.x() - radius_m - plan.origin_x_m) / px_x, plan.width_px);
    const int c1 = clamp_to((centre.x() + radius_m - plan.origin_x_m) / px_x, plan.width_px);
    const int r0 = clamp_to((plan.origin_y_m + plan.size_y_m - (centre.y() + radius_m)) / px_y, plan.height_px);
    const int r1 = clamp_to((plan.origin_y_m + plan.size_y_m - (centre.y() - radius_m)) / px_y, plan.height_px);
    for (int row = r0; row <= r1; ++row)
        for (int col = c0; col <= c1; ++col) {
            if (!plan.occupied_at(col, row)) continue;
            const RectDef r = world_rect(plan, {col, col + 1, row, row + 1});
            const double dx = std::max({r.x_min_m - centre.x(), 0.0, centre.x() - r.x_max_m});
            const double dy = std::max({r.y_min_m - centre.y(), 0.0, centre.y() - r.y_max_m});
            if (dx * dx + dy * dy < radius_m * radius_m) return true;
        }
    return false;
}

RectDef plan_extent(const FloorPlanDef& plan) {
    return {plan.origin_x_m, plan.origin_x_m + plan.size_x_m, plan.origin_y_m, plan.origin_y_m + plan.size_y_m};
}

std::vector<Segment> outline_segments(const FloorPlanDef& plan) {
    const int w = plan.width_px, h = plan.height_px;
    auto occ = [&](int col, int row) { return col >= 0 && col < w && row >= 0 && row < h && plan.occupied_at(col, row); };
    std::vector<Segment> out;
    // Horizontal edges on the boundary above row `line` (between rows line - 1 and line).
    for (int line = 0; line <= h; ++line) {
        const double y = row_y_m(plan, line);
        int col = 0;
        while (col < w) {
            if (occ(col, line - 1) == occ(col, line)) { ++col; continue; }
            const int begin = col;
            while (col < w && occ(col, line - 1) != occ(col, line)) ++col;
            out.push_back({{column_x_m(plan, begin), y}, {column_x_m(plan, col), y}});
        }
    }
    // Vertical edges on the boundary left of column `line`.
    for (int line = 0; line <= w; ++line) {
        const double x = column_x_m(plan, line);
        int row = 0;
        while (row < h) {
            if (occ(line - 1, row) == occ(line, row)) { ++row; continue; }
            const int begin = row;
            while (row < h && occ(line - 1, row) != occ(line, row)) ++row;
            out.push_back({{x, row_y_m(plan, begin)}, {x, row_y_m(plan, row)}});
        }
    }
    return out;
}

}  // namespace troupe
