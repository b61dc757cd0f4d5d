// Contact switches around the body's edge, as Player's bumper: each segment
// is an arc of the edge, from start_deg to end_deg counter-clockwise from the
// heading, and is pressed when something touches the body at a bearing in it.
//
// Touching: a wall (the arena's four and the interior ones) nearer to the
// body's centre than its radius plus contact_tolerance_m, another robot whose
// centre is within the sum of the radii plus the tolerance, or a puck on the
// floor (not one held by a gripper) likewise; the bearing is that of the
// nearest point of the wall, or of the other disc's centre. The tolerance
// stands for the bumper's travel and for Box2D's contact slop, so a body
// resting against a wall reads pressed. Not modelled: force, bounce, a
// bumper standing proud of the body. Cost: O(segments x contacts + walls +
// nearby robots and pucks), no allocation once warm. No noise.
#pragma once

#include "devices/device.hpp"
#include "number_key.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace troupe {

struct BumperSegment {
    double start_deg = 0.0;  // the arc on the body's edge, counter-clockwise from the heading,
    double end_deg = 0.0;    // from start_deg to end_deg (end_deg > start_deg, at most 360 more)
};

struct BumperDef {
    std::vector<BumperSegment> segments;
    double contact_tolerance_m = 0.005;  // a touch is a gap of at most this, metres
};

// The numeric keys of a devices entry of type bumper (segments and count are the loader's).
std::span<const NumberKey<BumperDef>> bumper_keys();

// count segments of equal width all around the edge, the first centred on the heading.
std::vector<BumperSegment> even_segments(int count);

// Whether bearing (radians, body frame) lies in the segment.
bool segment_holds(const BumperSegment& s, double bearing_rad);

struct BumperData {
    std::vector<std::uint8_t> pressed;    // one per segment: 1 when something touches it
    std::vector<BumperSegment> segments;  // the arcs, as defined
};

inline double reach_m(const BumperDef& b, double body_radius_m) { return body_radius_m + b.contact_tolerance_m; }
std::vector<DeviceCone> cones_of(const BumperDef& b, double body_radius_m);

void sense(const BumperDef& bumper, const SenseContext& ctx, BumperData& out);

}  // namespace troupe
