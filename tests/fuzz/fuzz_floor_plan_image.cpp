// libFuzzer: floor-plan image files (PNG, PBM/PGM/PPM, binary and ASCII).
// Whatever the bytes, the decoder either gives a grid of the size it says or
// throws ImageError; a grid it gives merges into rectangles that cover
// exactly its wall pixels, and has an outline.
#include "floor_plan.hpp"
#include "floor_plan_image.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    troupe::OccupancyImage img;
    try {
        img = troupe::decode_occupancy_image(std::string(reinterpret_cast<const char*>(data), size), 0.5);
    } catch (const troupe::ImageError&) {
        return 0;
    }
    if (img.width_px <= 0 || img.height_px <= 0 ||
        img.occupied.size() != static_cast<std::size_t>(img.width_px) * static_cast<std::size_t>(img.height_px))
        std::abort();
    troupe::FloorPlanDef plan;
    plan.width_px = img.width_px;
    plan.height_px = img.height_px;
    plan.occupied = std::move(img.occupied);
    plan.size_x_m = plan.width_px * 0.05;
    plan.size_y_m = plan.height_px * 0.05;
    std::size_t covered = 0, walls = 0;
    for (const troupe::PixelRect& r : troupe::merge_occupied(plan))
        covered += static_cast<std::size_t>(r.col_end - r.col_begin) * static_cast<std::size_t>(r.row_end - r.row_begin);
    for (const std::uint8_t o : plan.occupied) walls += o;
    if (covered != walls) std::abort();
    if (walls > 0 && troupe::outline_segments(plan).size() < 4) std::abort();
    return 0;
}
