// The viewer's colours, one list for the page (sent with the geometry) and
// for render, so a still and the live page look alike.
#pragma once

#include <cstdint>
#include <string_view>
#include <utility>

namespace troupe::view {

inline constexpr std::int32_t kHomeRgb = 0xF3E9C6;
inline constexpr std::int32_t kWallRgb = 0x202020;
inline constexpr std::int32_t kTrailRgb = 0xB0B0B0;
inline constexpr std::int32_t kRobotRgb = 0xD8D8D8;
inline constexpr std::int32_t kDetachedRobotRgb = 0xFFFFFF;
inline constexpr std::int32_t kBeaconRgb = 0x1F77B4;  // beacons: small labelled diamonds
inline constexpr std::int32_t kObstacleRgb = 0x9A9A9A;  // static obstacles, outlined in kWallRgb
inline constexpr std::int32_t kObjectRgb = 0xB08850;    // a movable object whose kind has no colour

// The study's six behaviours; any other name is drawn in kOtherBehaviourRgb.
inline constexpr std::pair<std::string_view, std::int32_t> kBehaviourRgb[] = {
    {"random_walk", 0x7F7F7F},   {"collision_avoidance", 0xFF7F0E}, {"visual_servo", 0x9467BD},
    {"grasp_puck", 0x8C564B},    {"homing", 0x17BECF},             {"drop_puck", 0xE377C2},
};
inline constexpr std::int32_t kOtherBehaviourRgb = 0x404040;

constexpr std::int32_t behaviour_rgb(std::string_view name) {
    for (const auto& [n, rgb] : kBehaviourRgb)
        if (n == name) return rgb;
    return kOtherBehaviourRgb;
}

}  // namespace troupe::view
