// A plain name: letters, digits, '_' and '-' only. Robots, experiments, an
// axis's entries and the channel prefix must be plain, since they become parts
// of LCM channel names and patterns, folder names and results' cells.
#pragma once

#include <cctype>
#include <string_view>

namespace troupe {

// True when every character of name is a letter, a digit, '_' or '-' (the empty name too: callers say "missing").
inline bool is_plain_name(std::string_view name) {
    for (unsigned char c : name)
        if (!(std::isalnum(c) || c == '_' || c == '-')) return false;
    return true;
}

}  // namespace troupe
