#include "world_def.hpp"

#include "rng.hpp"

#include <utility>

namespace troupe {

std::vector<RobotModel> WorldDef::models() const {
    std::vector<RobotModel> all;
    all.reserve(robot_models.size() + 1);
    RobotModel study{kDefaultModelName, robot_model, {}};
    study.devices.laser = laser;
    study.devices.blobfinder = camera;
    study.devices.gripper = gripper;
    all.push_back(std::move(study));
    all.insert(all.end(), robot_models.begin(), robot_models.end());
    return all;
}

int WorldDef::model_index(const std::string& model_name) const {
    if (model_name == kDefaultModelName) return 0;
    for (std::size_t i = 0; i < robot_models.size(); ++i)
        if (robot_models[i].name == model_name) return static_cast<int>(i) + 1;
    return -1;
}

std::vector<PuckDef> lay_out_puck_grid(const RectDef& region, int columns, int rows,
                                       const std::array<int, kColourCount>& counts,
                                       std::uint64_t shuffle_seed) {
    std::vector<Colour> colours;
    for (Colour c : kColours) colours.insert(colours.end(), static_cast<std::size_t>(counts[index_of(c)]), c);

    // Fisher-Yates with the file's seed: the same layout for every trial.
    Stream shuffle(shuffle_seed, "world/puck-shuffle");
    for (std::size_t i = colours.size(); i > 1; --i) std::swap(colours[i - 1], colours[shuffle.below(i)]);

    const double dx = (region.x_max_m - region.x_min_m) / columns;
    const double dy = (region.y_max_m - region.y_min_m) / rows;
    std::vector<PuckDef> pucks;
    pucks.reserve(colours.size());
    for (std::size_t i = 0; i < colours.size(); ++i) {
        const int col = static_cast<int>(i) % columns;
        const int row = static_cast<int>(i) / columns;
        pucks.push_back({region.x_min_m + (col + 0.5) * dx, region.y_min_m + (row + 0.5) * dy, colours[i]});
    }
    return pucks;
}

}  // namespace troupe
