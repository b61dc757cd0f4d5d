// A beacon: a marker with an id at a fixed place in the arena (a fiducial
// tag on the floor or on a wall), seen only by fiducial finders
// (devices/fiducial.hpp). It has no body: nothing collides with it, the
// laser and the blobfinder do not see it, and it is not part of the state
// hash. The world file's `beacons:` list (docs/WORLDS.md).
#pragma once

namespace troupe {

struct BeaconDef {
    int id = 0;        // positive, unique among the world's beacons
    double x_m = 0.0;  // world frame, inside the arena
    double y_m = 0.0;
};

}  // namespace troupe
