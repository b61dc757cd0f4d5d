// A ranger in Player's sense: a set of range beams at poses on the body, each
// a cone fov_deg wide reading the nearest thing in it between min_range_m and
// max_range_m. One model serves a Pioneer's sonar ring (16 beams of 15 deg,
// 5 m), an e-puck's infrared ring (8 short beams) and a laser-like fan.
//
// Each beam casts rays_per_beam rays evenly across its cone (a single ray on
// its centre line when 1) and reads the nearest hit: the arena's box and its
// interior walls (analytic, as the laser), other robots' discs from the robot
// grid, and, only with sees_pucks, the pucks on the floor (6 cm high: a sonar
// at 20 cm sees over them, an IR ring at 3 cm does not). A hit is clamped to
// [min_range_m, max_range_m]; a beam that sees nothing within max_range_m
// reads exactly max_range_m. Noise, when noise_sd_m > 0, is added to hits only,
// one draw per hit beam in beam order, from the device's own stream.
// Not modelled: specular reflection, cross-talk, beam-pattern side lobes,
// materials. Cost: O(beams x rays) for walls plus, per nearby disc, the beams
// whose cone it meets; no allocation once warm.
#pragma once

#include "devices/device.hpp"
#include "number_key.hpp"

#include <span>
#include <vector>

namespace troupe {

struct RangerDef {
    std::vector<DeviceMount> beams;  // each beam's pose in the device's frame (the device's `pose` moves them all)
    double fov_deg = 15.0;           // width of each beam's cone, degrees
    double min_range_m = 0.0;        // nearer hits read this, metres
    double max_range_m = 5.0;        // nothing seen within this reads exactly this, metres
    double noise_sd_m = 0.0;         // Gaussian noise on each hit, standard deviation, metres (0 = exact)
    int rays_per_beam = 5;           // rays cast across each cone
    bool sees_pucks = false;         // whether pucks on the floor reflect (a low IR ring: true; a sonar: false)
    DeviceMount mount;               // its pose on the body (robot models' `pose`)
};

// The numeric keys of a devices entry of type ranger (beams, ring and sees_pucks are the loader's).
std::span<const NumberKey<RangerDef>> ranger_keys();

// count beams evenly around a circle of radius_m, the first at first_deg, each facing outwards.
std::vector<DeviceMount> ring_beams(int count, double radius_m, double first_deg);
// One beam per bearing on a circle of radius_m, each facing outwards.
std::vector<DeviceMount> ring_beams(std::span<const double> bearings_deg, double radius_m);

struct RangerData {
    std::vector<float> ranges_m;        // one per beam, in the definition's order
    std::vector<DeviceMount> beams;     // each beam's pose on the body (mount and beam composed)
    double fov_rad = 0.0;
    double min_range_m = 0.0, max_range_m = 0.0;
};

// A beam's pose on the body: the device's mount composed with the beam's pose.
DeviceMount beam_on_body(const RangerDef& ranger, const DeviceMount& beam);

double reach_m(const RangerDef& ranger);  // max range plus the farthest beam origin from the body's centre
std::vector<DeviceCone> cones_of(const RangerDef& ranger);

void sense(const RangerDef& ranger, const SenseContext& ctx, RangerData& out);

}  // namespace troupe
