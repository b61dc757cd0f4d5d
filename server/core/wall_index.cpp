// Building the wall index (wall_index.hpp): a counting sort of segments into cells.
#include "wall_index.hpp"

namespace troupe {

namespace {
constexpr double kMinCellM = 0.5;
constexpr double kMaxCells = 1 << 18;  // a huge arena gets wider cells, not a huge table
}  // namespace

void WallIndex::build(const std::vector<Segment>& walls, double width_m, double height_m) {
    const double w = std::max(width_m, kMinCellM), h = std::max(height_m, kMinCellM);
    cell_m_ = std::max({1.0, std::sqrt(w * h / kMaxCells), std::max(w, h) / 4096});
    const std::size_t most_entries = std::max<std::size_t>(std::size_t{1} << 22, 16 * walls.size());
    std::size_t cells = 0;
    for (;;) {  // long diagonal segments fill many cells: widen the cells until the table stays small
        cols_ = std::max(1, static_cast<int>(std::ceil(w / cell_m_)));
        rows_ = std::max(1, static_cast<int>(std::ceil(h / cell_m_)));
        cells = static_cast<std::size_t>(cols_) * static_cast<std::size_t>(rows_);
        spans_.clear();
        spans_.reserve(walls.size());
        std::size_t entries = 0;
        for (const Segment& s : walls) {
            const Span sp{col_of(std::min(s.a.x(), s.b.x())), col_of(std::max(s.a.x(), s.b.x())),
                          row_of(std::min(s.a.y(), s.b.y())), row_of(std::max(s.a.y(), s.b.y()))};
            spans_.push_back(sp);
            entries += static_cast<std::size_t>(sp.col1 - sp.col0 + 1) * static_cast<std::size_t>(sp.row1 - sp.row0 + 1);
        }
        if (entries <= most_entries || cells == 1) break;
        cell_m_ *= 2;
    }
    starts_.assign(cells + 1, 0);
    for (const Span& sp : spans_)
        for (int r = sp.row0; r <= sp.row1; ++r)
            for (int c = sp.col0; c <= sp.col1; ++c) ++starts_[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c) + 1];
    for (std::size_t c = 1; c < starts_.size(); ++c) starts_[c] += starts_[c - 1];
    items_.assign(static_cast<std::size_t>(starts_.back()), 0);
    std::vector<int> fill(starts_.begin(), starts_.end() - 1);
    for (std::size_t i = 0; i < spans_.size(); ++i) {
        const Span& sp = spans_[i];
        for (int r = sp.row0; r <= sp.row1; ++r)
            for (int c = sp.col0; c <= sp.col1; ++c)
                items_[static_cast<std::size_t>(fill[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols_) + static_cast<std::size_t>(c)]++)] = static_cast<int>(i);
    }
}

}  // namespace troupe
