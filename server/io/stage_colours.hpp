// Stage's colour names (it looks them up in X11's rgb.txt): the common ones,
// X11's grayN/greyN scale, and "#rrggbb", as 0xRRGGBB. Case, spaces and
// underscores do not matter ("dark green" = "DarkGreen"). An unknown name is
// nullopt, for the caller to report with its file and line.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace troupe {

std::optional<std::uint32_t> stage_colour(const std::string& name);

}  // namespace troupe
