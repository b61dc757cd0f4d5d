#include "network.hpp"

#include <stdexcept>

namespace troupe::client {

int BehaviourNetwork::column(const std::string& n) const {
    for (std::size_t i = 0; i < columns.size(); ++i)
        if (columns[i] == n) return static_cast<int>(i);
    return -1;
}

int select_row(const BehaviourNetwork& network, const std::vector<bool>& values) {
    for (std::size_t r = 0; r < network.rows.size(); ++r) {
        const NetworkRow& row = network.rows[r];
        bool match = true;
        for (std::size_t c = 0; c < row.needs.size() && match; ++c) {
            if (row.needs[c] == Need::True) match = values[c];
            else if (row.needs[c] == Need::False) match = !values[c];
        }
        if (match) return static_cast<int>(r);
    }
    return -1;
}

NetworkRow row(const std::string& pattern, Behaviour b, bool from_study, std::string note) {
    NetworkRow r{{}, b, from_study, std::move(note)};
    for (char ch : pattern) {
        if (ch == ' ') continue;
        if (ch == '1') r.needs.push_back(Need::True);
        else if (ch == '0') r.needs.push_back(Need::False);
        else if (ch == 'X') r.needs.push_back(Need::Any);
        else throw std::invalid_argument("network row pattern '" + pattern + "': use 1, 0 or X");
    }
    return r;
}

}  // namespace troupe::client
