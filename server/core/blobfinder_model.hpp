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
#pragma once

#include "readings.hpp"
#include "rng.hpp"
#include "sensor_scene.hpp"
#include "world_def.hpp"

namespace troupe {

void see_blobs(const CameraDef& camera, const PuckModelDef& puck, const SensorScene& scene, int self,
               const Pose2& pose, Stream* noise, BlobfinderData& out);

}  // namespace troupe
