#include "stage_colours.hpp"

#include <cctype>
#include <cstdlib>
#include <utility>

namespace troupe {

namespace {

// Values as X11's rgb.txt has them (its "green" is 0 255 0, not the web's 0 128 0).
constexpr std::pair<const char*, std::uint32_t> kNames[] = {
    {"red", 0xFF0000},         {"green", 0x00FF00},        {"blue", 0x0000FF},       {"black", 0x000000},
    {"white", 0xFFFFFF},       {"yellow", 0xFFFF00},       {"cyan", 0x00FFFF},       {"magenta", 0xFF00FF},
    {"orange", 0xFFA500},      {"purple", 0xA020F0},       {"brown", 0xA52A2A},      {"pink", 0xFFC0CB},
    {"gray", 0xBEBEBE},        {"grey", 0xBEBEBE},         {"darkgray", 0xA9A9A9},   {"darkgrey", 0xA9A9A9},
    {"lightgray", 0xD3D3D3},   {"lightgrey", 0xD3D3D3},    {"dimgray", 0x696969},    {"dimgrey", 0x696969},
    {"navy", 0x000080},        {"navyblue", 0x000080},     {"darkblue", 0x00008B},   {"lightblue", 0xADD8E6},
    {"skyblue", 0x87CEEB},     {"royalblue", 0x4169E1},    {"steelblue", 0x4682B4},  {"darkgreen", 0x006400},
    {"forestgreen", 0x228B22}, {"limegreen", 0x32CD32},    {"lightgreen", 0x90EE90}, {"darkred", 0x8B0000},
    {"maroon", 0xB03060},      {"gold", 0xFFD700},         {"tan", 0xD2B48C},        {"beige", 0xF5F5DC},
    {"violet", 0xEE82EE},      {"darkorange", 0xFF8C00},   {"khaki", 0xF0E68C},      {"salmon", 0xFA8072},
    {"turquoise", 0x40E0D0},   {"orchid", 0xDA70D6},       {"coral", 0xFF7F50},      {"tomato", 0xFF6347},
    {"chocolate", 0xD2691E},   {"sienna", 0xA0522D},       {"wheat", 0xF5DEB3},      {"ivory", 0xFFFFF0},
    {"darkcyan", 0x008B8B},    {"darkmagenta", 0x8B008B},  {"slategray", 0x708090}, {"slategrey", 0x708090},
};

// X11's grayN levels, N from 0 to 100 (not a plain rounding of N * 2.55: rgb.txt's own table).
constexpr std::uint8_t kGrayLevels[101] = {0,3,5,8,10,13,15,18,20,23,26,28,31,33,36,38,41,43,46,48,51,54,56,59,61,64,66,69,71,74,77,79,82,84,87,89,92,94,97,99,102,105,107,110,112,115,117,120,122,125,127,130,133,135,138,140,143,145,148,150,153,156,158,161,163,166,168,171,173,176,179,181,184,186,189,191,194,196,199,201,204,207,209,212,214,217,219,222,224,227,229,232,235,237,240,242,245,247,250,252,255};

int hex_digit(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    return -1;
}

}  // namespace

std::optional<std::uint32_t> stage_colour(const std::string& name) {
    std::string key;
    for (const char c : name)
        if (c != ' ' && c != '_') key += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (key.size() == 7 && key[0] == '#') {
        std::uint32_t v = 0;
        for (std::size_t i = 1; i < 7; ++i) {
            const int d = hex_digit(key[i]);
            if (d < 0) return std::nullopt;
            v = v << 4 | static_cast<std::uint32_t>(d);
        }
        return v;
    }
    for (const auto& [n, v] : kNames)
        if (key == n) return v;
    // grayN / greyN, N from 0 to 100.
    for (const char* prefix : {"gray", "grey"}) {
        const std::string p(prefix);
        if (key.size() > p.size() && key.size() <= p.size() + 3 && key.compare(0, p.size(), p) == 0) {
            int n = 0;
            for (std::size_t i = p.size(); i < key.size(); ++i) {
                if (!std::isdigit(static_cast<unsigned char>(key[i]))) return std::nullopt;
                n = n * 10 + (key[i] - '0');
            }
            if (n > 100) return std::nullopt;
            const std::uint32_t level = kGrayLevels[n];
            return level << 16 | level << 8 | level;
        }
    }
    return std::nullopt;
}

}  // namespace troupe
