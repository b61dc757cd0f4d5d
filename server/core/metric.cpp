#include "metric.hpp"

namespace troupe {

double SequentialUtility::proportion(Colour c) const {
    const int total = totals_[index_of(c)];
    return total == 0 ? 1.0 : static_cast<double>(home_[index_of(c)]) / total;
}

void SequentialUtility::record_step(std::span<const Colour> deposits, std::span<double> gains_out) {
    const double prop_red = proportion(Colour::Red);
    const double prop_green = proportion(Colour::Green);
    for (std::size_t i = 0; i < deposits.size(); ++i) {
        double gain = 0.0;
        if (deposits[i] == Colour::Green) gain = prop_red;
        if (deposits[i] == Colour::Blue) gain = prop_red * prop_green;
        util_ += gain;
        if (i < gains_out.size()) gains_out[i] = gain;
    }
    for (Colour c : deposits) ++home_[index_of(c)];
}

double SequentialUtility::util_final() const {
    const int ordered = totals_[index_of(Colour::Green)] + totals_[index_of(Colour::Blue)];
    return ordered == 0 ? 100.0 : 100.0 * util_ / ordered;
}

}  // namespace troupe
