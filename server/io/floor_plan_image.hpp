// Decodes a floor-plan image file into an occupancy grid: PNG (libpng) or
// PBM/PGM/PPM, binary or ASCII (libnetpbm). A pixel is wall when its
// luminance (0 black .. 1 white; Rec. 709 weights on the stored values of a
// colour pixel) is below the threshold; a fully transparent pixel is free.
// Bad input is an ImageError naming the problem (the loader adds file, line
// and key); the decoders never exit, and an image is bounded before any pixel
// memory is taken.
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace troupe {

class ImageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

inline constexpr int kMaxPlanSidePx = 16384;                   // each of width and height, pixels
inline constexpr std::int64_t kMaxPlanPixels = 64LL << 20;     // width * height (64 Mpx)
inline constexpr std::uintmax_t kMaxPlanFileBytes = 256u << 20;  // the image file itself

struct OccupancyImage {
    int width_px = 0;
    int height_px = 0;
    std::vector<std::uint8_t> occupied;  // row-major, row 0 = the image's top; 1 = wall
};

// The image at path (a regular file), thresholded. Throws ImageError("the floor-plan image 'path' ...").
OccupancyImage read_occupancy_image(const std::string& path, double threshold);

// The same from the file's bytes; ImageError("is not ...", "is empty ...", ...).
OccupancyImage decode_occupancy_image(const std::string& bytes, double threshold);

}  // namespace troupe
