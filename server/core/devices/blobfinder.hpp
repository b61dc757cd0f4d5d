// The colour camera as a blobfinder: one blob per visible puck.
//
// A puck is reported when its centre lies within the camera's horizontal field
// of view and within max_range_m of the camera (the robot's centre), and, with
// occlusion on, when the line of sight to its centre crosses no interior wall,
// no other robot's disc and no other puck's disc. Pucks held by a gripper are
// never reported (Reading: the carried puck is not seen, and a puck in another
// robot's gripper cannot be taken). The arena's own walls cannot occlude: the
// arena is convex. Blob geometry follows a pinhole camera: the puck's angular
// width and its height seen from camera.height_m give the bounding box.
// Movable objects whose kind has a colour are reported too, as blobs of that
// colour (object >= 0), sized by the object's extent across the line of sight
// and reaching from the floor to the image's middle row; any object, obstacle
// circle or polygon edge hides what lies behind it.
// A model has at most one: it is robot_data_t's `blobfinder`.
#pragma once

#include "colour.hpp"
#include "devices/device.hpp"

#include <cstdint>
#include <vector>

namespace troupe {

struct CameraDef {
    double fov_deg = 45.0;         // horizontal field of view, degrees
    double max_range_m = 1.2;      // pucks farther than this are not reported, metres
    int image_width_px = 320;      // image width, pixels
    int image_height_px = 240;     // image height, pixels
    double height_m = 0.25;        // camera height above the floor, metres
    bool occlusion = true;         // walls, robots and nearer pucks hide pucks behind them
    double range_noise_sd_m = 0.0; // Gaussian noise on reported range, metres
    DeviceMount mount;             // its pose on the body (robot models' `pose`)
};

struct Blob {
    Colour colour = Colour::Red;
    int area_px = 0;
    int x_px = 0, y_px = 0;                           // centroid
    int left_px = 0, right_px = 0, top_px = 0, bottom_px = 0;  // bounding box, inclusive
    double range_m = 0.0;
    double bearing_rad = 0.0;  // robot frame, CCW (left) positive
    int object = -1;                 // a movable object's blob: its index (colour is then unused)
    std::int32_t object_rgb = 0;     // and its kind's colour, 0xRRGGBB
};

// The blob's colour word on the wire, 0xRRGGBB: a puck's colour or an object kind's.
inline std::int32_t rgb_of(const Blob& b) { return b.object >= 0 ? b.object_rgb : rgb_of(b.colour); }

struct BlobfinderData {
    int width_px = 0, height_px = 0;  // 0 x 0: the robot has no camera
    std::vector<Blob> blobs;  // nearest first
};

inline double reach_m(const CameraDef& camera) { return camera.max_range_m; }
std::vector<DeviceCone> cones_of(const CameraDef& camera);

void sense(const CameraDef& camera, const SenseContext& ctx, BlobfinderData& out);

}  // namespace troupe
