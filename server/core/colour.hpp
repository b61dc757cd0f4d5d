// The three puck colours of the study, in the order they must be foraged.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace troupe {

enum class Colour : std::uint8_t { Red = 0, Green = 1, Blue = 2 };

inline constexpr int kColourCount = 3;
inline constexpr std::array<Colour, kColourCount> kColours{Colour::Red, Colour::Green, Colour::Blue};

constexpr int index_of(Colour c) { return static_cast<int>(c); }

constexpr std::string_view name_of(Colour c) {
    constexpr std::array<std::string_view, kColourCount> names{"red", "green", "blue"};
    return names[index_of(c)];
}

// Player's blobfinder colour word, 0xRRGGBB.
constexpr std::int32_t rgb_of(Colour c) {
    constexpr std::array<std::int32_t, kColourCount> rgb{0xFF0000, 0x00FF00, 0x0000FF};
    return rgb[index_of(c)];
}

constexpr std::optional<Colour> colour_from_name(std::string_view name) {
    for (Colour c : kColours)
        if (name_of(c) == name) return c;
    return std::nullopt;
}

constexpr std::optional<Colour> colour_from_rgb(std::int32_t rgb) {
    for (Colour c : kColours)
        if (rgb_of(c) == rgb) return c;
    return std::nullopt;
}

}  // namespace troupe
