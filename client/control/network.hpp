// A behaviour network as data: named condition columns and rows of
// "must hold / must not hold / irrelevant" that each name a behaviour.
// select_row() is the whole arbitration engine: the first row whose every
// requirement holds wins. An algorithm is a network plus the code that fills
// its columns; adding one needs no change here.
#pragma once

#include "behaviours.hpp"

#include <string>
#include <vector>

namespace troupe::client {

enum class Need : std::uint8_t { Any, True, False };  // X, 1, 0 in the study's tables

struct NetworkRow {
    std::vector<Need> needs;  // one per column
    Behaviour behaviour;
    bool from_study;          // false: troupe's row for a combination the study leaves undefined
    std::string note;
};

struct BehaviourNetwork {
    std::string name;
    std::vector<std::string> columns;
    std::vector<NetworkRow> rows;

    int column(const std::string& name) const;  // -1 when absent
};

// Index of the first row whose requirements all hold for values (one per column); -1 when none does.
int select_row(const BehaviourNetwork& network, const std::vector<bool>& values);

// Builds a row from a compact string, one character per column: '1', '0' or 'X'.
NetworkRow row(const std::string& pattern, Behaviour b, bool from_study, std::string note = "");

}  // namespace troupe::client
