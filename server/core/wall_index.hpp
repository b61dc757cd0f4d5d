// A static index of the wall segments for "which walls are near this point"
// queries: a uniform grid whose cells list the segments whose bounding box
// overlaps them, built once per trial. A query visits the cells overlapping a
// square and reports each segment once (in the first cell the segment's and
// the query's cell ranges share), so it needs no scratch state and the
// sensors can ask from any thread. Reports a superset of the segments within
// reach: callers take a min or an any over them, which the order does not change.
#pragma once

#include "geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace troupe {

class WallIndex {
public:
    // Indexes walls over [0, width_m] x [0, height_m] (a segment outside lands in the border cells).
    void build(const std::vector<Segment>& walls, double width_m, double height_m);

    // The number of segments indexed: a scene whose walls changed since falls back to visiting all.
    std::size_t size() const { return spans_.size(); }

    // Calls visit(index into walls) for every segment whose bounding box meets the square of half-side reach.
    template <class Visit>
    void for_each_near(const Vec2& centre, double reach, Visit&& visit) const {
        const double r_m = reach * (1 + 1e-9) + 1e-9;  // a hair wider: rounding never drops a wall at the square's edge
        const Span q{col_of(centre.x() - r_m), col_of(centre.x() + r_m), row_of(centre.y() - r_m), row_of(centre.y() + r_m)};
        for (int r = q.row0; r <= q.row1; ++r)
            for (int c = q.col0; c <= q.col1; ++c) {
                const auto cell = static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c);
                for (int k = starts_[cell]; k < starts_[cell + 1]; ++k) {
                    const int s = items_[static_cast<std::size_t>(k)];
                    const Span& sp = spans_[static_cast<std::size_t>(s)];
                    if (c == std::max(sp.col0, q.col0) && r == std::max(sp.row0, q.row0)) visit(s);
                }
            }
    }

private:
    struct Span { int col0, col1, row0, row1; };
    int col_of(double x) const { return clamp_to(x / cell_m_, cols_); }
    int row_of(double y) const { return clamp_to(y / cell_m_, rows_); }
    static int clamp_to(double v, int n) {
        if (!(v >= 0.0)) return 0;  // also NaN
        if (v >= n) return n - 1;
        return std::min(n - 1, static_cast<int>(v));
    }

    double cell_m_ = 1.0;
    int cols_ = 1, rows_ = 1;
    std::vector<Span> spans_;   // each segment's cell range
    std::vector<int> starts_{0, 0};  // prefix sums of segments per cell
    std::vector<int> items_;
};

}  // namespace troupe
