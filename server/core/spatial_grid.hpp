// A uniform grid over the arena for "what is near this point" queries.
//
// Rebuilt from scratch each step by a counting sort of item positions (O(n),
// no allocation once warm); queries visit the cells overlapping a square and
// report item indices in ascending order per cell, so iteration never depends
// on memory addresses.
#pragma once

#include "geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace troupe {

class SpatialGrid {
public:
    SpatialGrid(double width_m, double height_m, double cell_m)
        : cell_m_(cell_m),
          cols_(std::max(1, static_cast<int>(std::ceil(width_m / cell_m)))),
          rows_(std::max(1, static_cast<int>(std::ceil(height_m / cell_m)))),
          starts_(static_cast<std::size_t>(cols_ * rows_) + 1, 0) {}

    // positions[i] with present[i] false are left out.
    void rebuild(const std::vector<Vec2>& positions, const std::vector<std::uint8_t>& present) {
        std::fill(starts_.begin(), starts_.end(), 0);
        cell_of_.resize(positions.size());
        for (std::size_t i = 0; i < positions.size(); ++i) {
            if (!present[i]) { cell_of_[i] = -1; continue; }
            cell_of_[i] = cell_index(positions[i]);
            ++starts_[static_cast<std::size_t>(cell_of_[i]) + 1];
        }
        for (std::size_t c = 1; c < starts_.size(); ++c) starts_[c] += starts_[c - 1];
        items_.resize(static_cast<std::size_t>(starts_.back()));
        fill_.assign(starts_.begin(), starts_.end() - 1);
        for (std::size_t i = 0; i < positions.size(); ++i)
            if (cell_of_[i] >= 0) items_[static_cast<std::size_t>(fill_[static_cast<std::size_t>(cell_of_[i])]++)] = static_cast<int>(i);
    }

    // Calls visit(index) for every item whose cell overlaps the square of
    // half-side radius around centre (a superset of the disc; callers test distance).
    template <class Visit>
    void for_each_near(const Vec2& centre, double radius, Visit&& visit) const {
        const int c0 = clamp_col(static_cast<int>(std::floor((centre.x() - radius) / cell_m_)));
        const int c1 = clamp_col(static_cast<int>(std::floor((centre.x() + radius) / cell_m_)));
        const int r0 = clamp_row(static_cast<int>(std::floor((centre.y() - radius) / cell_m_)));
        const int r1 = clamp_row(static_cast<int>(std::floor((centre.y() + radius) / cell_m_)));
        for (int r = r0; r <= r1; ++r)
            for (int c = c0; c <= c1; ++c) {
                const auto cell = static_cast<std::size_t>(r * cols_ + c);
                for (int k = starts_[cell]; k < starts_[cell + 1]; ++k) visit(items_[static_cast<std::size_t>(k)]);
            }
    }

private:
    int clamp_col(int c) const { return std::clamp(c, 0, cols_ - 1); }
    int clamp_row(int r) const { return std::clamp(r, 0, rows_ - 1); }
    int cell_index(const Vec2& p) const {
        return clamp_row(static_cast<int>(std::floor(p.y() / cell_m_))) * cols_ +
               clamp_col(static_cast<int>(std::floor(p.x() / cell_m_)));
    }

    double cell_m_;
    int cols_, rows_;
    std::vector<int> starts_;  // prefix sums of items per cell
    std::vector<int> fill_;
    std::vector<int> cell_of_;
    std::vector<int> items_;
};

}  // namespace troupe
