// The fiducial finder (Player's fiducial interface): the id, range and
// bearing of every beacon and every other robot it can see.
//
// A target is seen when its centre lies within min_range_m..max_range_m of
// the finder (its pose on the body) and within fov_deg about the finder's
// heading; with occlusion on, also when the line of sight from the finder to
// the target's centre crosses no interior wall and no other robot's disc (the
// finder's own robot and the target itself never hide it; the arena is
// convex, so its own walls cannot). Pucks lie below the markers and hide
// nothing. A robot reads as its fiducial_id (robots[] in the world file;
// default its index + 1) and reports its heading relative to the finder's;
// a beacon has no orientation (0). A robot never sees itself. Range and
// bearing take seeded Gaussian noise from the device's own stream, range
// first then bearing, item by item in order of true range; the items come
// nearest first by the range reported. Beacons are few and fixed: each is
// tested (O(beacons)); robots come from the grid.
// A model may carry several: robot_data_t's `fiducials`, in the model's order.
#pragma once

#include "devices/device.hpp"
#include "number_key.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace troupe {

struct FiducialDef {
    double min_range_m = 0.0;           // nearer targets are not reported, metres
    double max_range_m = 5.0;           // farther targets are not reported, metres
    double fov_deg = 180.0;             // field of view, centred on the finder's heading, degrees
    bool occlusion = true;              // interior walls and other robots hide what is behind them
    double range_noise_sd_m = 0.0;      // Gaussian noise on range, standard deviation, metres (0 = exact)
    double bearing_noise_sd_deg = 0.0;  // Gaussian noise on bearing, standard deviation, degrees (0 = exact)
    DeviceMount mount;                  // its pose on the body (robot models' `pose`)

    bool noisy() const { return range_noise_sd_m > 0.0 || bearing_noise_sd_deg > 0.0; }
};

// The numeric keys of a `type: fiducial` entry (occlusion is a boolean, read beside them).
std::span<const NumberKey<FiducialDef>> fiducial_keys();

enum class FiducialKind : std::uint8_t { Beacon = 1, Robot = 2 };

struct FiducialItem {
    int id = 0;
    FiducialKind kind = FiducialKind::Beacon;
    double range_m = 0.0;          // from the finder to the target's centre
    double bearing_rad = 0.0;      // finder frame, CCW (left) positive, in (-pi, pi]
    double orientation_rad = 0.0;  // a robot's heading relative to the finder's, CCW positive; a beacon's is 0
};

struct FiducialData {
    double min_range_m = 0.0, max_range_m = 0.0, fov_rad = 0.0;  // the finder's, as configured
    std::vector<FiducialItem> items;  // nearest first
};

inline double reach_m(const FiducialDef& fiducial) { return fiducial.max_range_m; }
std::vector<DeviceCone> cones_of(const FiducialDef& fiducial);

// Fills out for the robot ctx.self (exact when ctx.noise is null).
void sense(const FiducialDef& fiducial, const SenseContext& ctx, FiducialData& out);

}  // namespace troupe
