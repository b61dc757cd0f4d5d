// The sequential utility metric of SPEC section 7.
//
// Util starts at 0. For each puck deposited during step t: red adds 0, green
// adds PropRed, blue adds PropRed * PropGreen, where the proportions are those
// at the end of step t-1 (Reading), so deposits within one step do not see
// each other. A colour with no pucks at all counts as complete (fraction 1).
#pragma once

#include "colour.hpp"

#include <array>
#include <span>

namespace troupe {

class SequentialUtility {
public:
    explicit SequentialUtility(const std::array<int, kColourCount>& totals) : totals_(totals) {}

    // Records every deposit of one step; returns the Util each one added, in order.
    void record_step(std::span<const Colour> deposits, std::span<double> gains_out = {});

    double util() const { return util_; }
    // 100 * Util / (total green + total blue); 100 when there are neither (nothing to order).
    double util_final() const;
    double proportion(Colour c) const;
    int home(Colour c) const { return home_[index_of(c)]; }
    int total(Colour c) const { return totals_[index_of(c)]; }
    bool all_home() const { return home_ == totals_; }

    // The world changed during the trial (a puck added, or taken away before it
    // came home): the colour's total follows, and so do the proportions from then on.
    void add_to_total(Colour c) { ++totals_[index_of(c)]; }
    void remove_from_total(Colour c) { --totals_[index_of(c)]; }

private:
    std::array<int, kColourCount> totals_;
    std::array<int, kColourCount> home_{};
    double util_ = 0.0;
};

}  // namespace troupe
