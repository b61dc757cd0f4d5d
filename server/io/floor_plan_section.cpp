// Reading `floor_plan:` (floor_plan_section.hpp).
#include "floor_plan_section.hpp"

#include "floor_plan.hpp"
#include "floor_plan_image.hpp"
#include "world_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

namespace troupe {

FloorPlanDef read_floor_plan(const StrictYamlReader<WorldFileError>& r, const YAML::Node& n, const std::string& world_path) {
    using Reader = StrictYamlReader<WorldFileError>;
    r.only_keys(n, "floor_plan", {"image", "size_m", "origin_m", "threshold"});
    FloorPlanDef plan;
    if (!n["size_m"].IsDefined()) r.fail(n, "floor_plan.size_m", "missing (size_m: [width_m, height_m], what the whole image spans)");
    const auto [sx, sy] = r.point(n["size_m"], "floor_plan.size_m");
    for (const double v : {sx, sy})
        if (!(v > 0.0) || v > kMaxPlanSizeM)
            r.fail(n["size_m"], "floor_plan.size_m", "each must be > 0 and at most " + Reader::num(kMaxPlanSizeM) + " m (got " +
                                                         Reader::num(sx) + ", " + Reader::num(sy) + ")");
    plan.size_x_m = sx;
    plan.size_y_m = sy;
    if (n["origin_m"].IsDefined()) {
        const auto [ox, oy] = r.point(n["origin_m"], "floor_plan.origin_m");
        if (std::abs(ox) > kMaxPlanSizeM || std::abs(oy) > kMaxPlanSizeM)
            r.fail(n["origin_m"], "floor_plan.origin_m", "each must be within +-" + Reader::num(kMaxPlanSizeM) + " m");
        plan.origin_x_m = ox;
        plan.origin_y_m = oy;
    }
    const double threshold = r.get<double>(n, "floor_plan", "threshold", 0.5);
    if (!(threshold >= 0.0 && threshold <= 1.0))
        r.fail(n["threshold"], "floor_plan.threshold", "must be from 0 (black) to 1 (white) (got " + Reader::num(threshold) + ")");

    const YAML::Node image = n["image"];
    if (!image.IsDefined()) r.fail(n, "floor_plan.image", "missing (a PNG, PBM, PGM or PPM file, relative to the world file's folder)");
    const std::string name = r.as<std::string>(image, "floor_plan.image");
    if (name.empty()) r.fail(image, "floor_plan.image", "is empty (give the image file's path)");
    std::filesystem::path path(name);
    if (path.is_relative()) path = std::filesystem::path(world_path).parent_path() / path;
    OccupancyImage grid;
    try {
        grid = read_occupancy_image(path.string(), threshold);
    } catch (const ImageError& e) {
        r.fail(image, "floor_plan.image", e.what());
    }
    plan.width_px = grid.width_px;
    plan.height_px = grid.height_px;
    plan.occupied = std::move(grid.occupied);
    const double px_x = plan.size_x_m / plan.width_px, px_y = plan.size_y_m / plan.height_px;
    if (px_x < kMinPlanPixelM || px_y < kMinPlanPixelM)
        r.fail(n["size_m"], "floor_plan.size_m", "gives " + Reader::num(px_x) + " x " + Reader::num(px_y) + " m pixels (" +
                                                     std::to_string(plan.width_px) + " x " + std::to_string(plan.height_px) +
                                                     " px); a pixel must be at least " + Reader::num(kMinPlanPixelM) + " m a side");
    if (merge_occupied(plan, kMaxPlanRects).size() > kMaxPlanRects)
        r.fail(image, "floor_plan.image", "'" + name + "' makes more wall rectangles than a floor plan may make, " +
                                              std::to_string(kMaxPlanRects) + " (is it dithered or noisy? draw walls as solid dark areas)");
    return plan;
}

}  // namespace troupe
