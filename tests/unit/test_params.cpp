// The controller parameter file: defaults, overrides, and its errors.
#include "param_keys.hpp"
#include "params.hpp"
#include "special_files.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

using namespace troupe::client;

namespace {
double param(const ControllerParams& p, const char* key) { return find_param_key(key)->get(p); }

std::string error_of(const std::string& text) {
    try {
        load_params_text(text, "p.yaml");
    } catch (const ParamsFileError& e) {
        return e.what();
    }
    return "";
}
}  // namespace

TEST(ControllerParams, DefaultsAreTheStudysValues) {
    const ControllerParams p = load_params_text("", "p.yaml");
    for (const auto& [key, value] : {std::pair{"timer.alarm_steps.red", 0.0}, std::pair{"timer.alarm_steps.green", 750.0},
                                     std::pair{"timer.alarm_steps.blue", 1500.0}, std::pair{"probabilistic.p_ignore.red", 0.0},
                                     std::pair{"probabilistic.p_ignore.green", 0.065}, std::pair{"probabilistic.p_ignore.blue", 0.12},
                                     std::pair{"probabilistic.p_drop.red", 0.0}, std::pair{"probabilistic.p_drop.green", 0.065},
                                     std::pair{"probabilistic.p_drop.blue", 0.12}})
        EXPECT_EQ(param(p, key), value) << key;
    EXPECT_DOUBLE_EQ(p.random_walk.turn_rate_max_dps, 20.0);
    EXPECT_EQ(p.random_walk.redraw_steps, 20);
    EXPECT_DOUBLE_EQ(p.collision_avoidance.obstacle_range_m, 0.6);
    EXPECT_EQ(p.collision_avoidance.obstacle_in, ObstacleZone::Path);
    EXPECT_DOUBLE_EQ(p.collision_avoidance.path_half_width_m, 0.2);
    EXPECT_EQ(p.collision_avoidance.steps, 15);
    EXPECT_DOUBLE_EQ(p.visual_servo.detect_range_m, 1.2);
}

TEST(ControllerParams, FileOverridesSomeKeys) {
    const ControllerParams p = load_params_text("timer: {alarm_steps: {green: 500}}\nprobabilistic: {p_drop: {blue: 0.5}}\n", "p.yaml");
    EXPECT_EQ(param(p, "timer.alarm_steps.green"), 500);
    EXPECT_EQ(param(p, "timer.alarm_steps.blue"), 1500);
    EXPECT_DOUBLE_EQ(param(p, "probabilistic.p_drop.blue"), 0.5);
}

TEST(ControllerParams, Errors) {
    EXPECT_NE(error_of("timer: {alarm: {}}\n").find("p.yaml:1:9: timer.alarm: unknown key"), std::string::npos) << error_of("timer: {alarm: {}}\n");
    EXPECT_NE(error_of("probabilistic: {p_ignore: {red: 1.5}}\n").find("probabilistic.p_ignore.red: must be from 0 to 1 (got 1.5)"),
              std::string::npos) << error_of("probabilistic: {p_ignore: {red: 1.5}}\n");
    EXPECT_NE(error_of("collision_avoidance: {steps: 0}\n").find("collision_avoidance.steps: must be from 1 to 10000 steps (got 0)"),
              std::string::npos);
    EXPECT_NE(error_of("random_walk: {forward_mps: 300}\n").find("p.yaml:1:28: random_walk.forward_mps: must be from 0 to 2 m/s"),
              std::string::npos) << error_of("random_walk: {forward_mps: 300}\n");
    EXPECT_NE(error_of("random_walk: {forward_mps: fast}\n").find("must be a number"), std::string::npos);
    EXPECT_NE(error_of("collision_avoidance: {turn_rate_min_dps: 50}\n").find("turn_rate_max_dps must be >="), std::string::npos);
    EXPECT_NE(error_of("timer: {alarm_steps: {red: -1}}\n").find("timer.alarm_steps.red: must be from 0 to 1e+07 steps"), std::string::npos);
    EXPECT_NE(error_of("timer: {alarm_steps: {red: 2.5}}\n").find("must be an integer"), std::string::npos);
    EXPECT_NE(error_of("probabilistic: {p_drop: {purple: 0.1}}\n").find("probabilistic.p_drop.purple: unknown key"), std::string::npos);
    EXPECT_NE(error_of("collision_avoidance: {obstacle_in: everywhere}\n")
                  .find("collision_avoidance.obstacle_in: must be path or field_of_view (got 'everywhere')"),
              std::string::npos);
    EXPECT_EQ(load_params_text("collision_avoidance: {obstacle_in: field_of_view}\n", "p.yaml").collision_avoidance.obstacle_in,
              ObstacleZone::FieldOfView);
}

TEST(ParamKeys, TheDocsListEveryTunableAsTheTableHasIt) {
    std::ifstream in(std::string(TROUPE_SOURCE_DIR) + "/docs/CONTROLLERS.md");
    const std::string docs(std::istreambuf_iterator<char>(in), {});
    std::istringstream rows(param_keys_markdown());
    int n = 0;
    for (std::string row; std::getline(rows, row); ++n)
        EXPECT_NE(docs.find(row), std::string::npos) << "docs/CONTROLLERS.md lacks (or differs from) the row\n" << row
                                                     << "\n(print them with troupe-robot --param-keys)";
    EXPECT_EQ(n, static_cast<int>(param_keys().size()));
    ASSERT_NE(find_param_key("probabilistic.p_drop.blue"), nullptr);
    ControllerParams p;
    find_param_key("probabilistic.p_drop.blue")->set(p, 0.3);
    EXPECT_DOUBLE_EQ(param(p, "probabilistic.p_drop.blue"), 0.3);
    EXPECT_EQ(find_param_key("no.such.key"), nullptr);
}

// Null (`~`, or nothing after the colon) used to mean the key's default, silently.
TEST(ControllerParams, AKeyGivenAsNullIsAnErrorNotItsDefault) {
    EXPECT_NE(error_of("random_walk: {forward_mps: ~}\n").find("p.yaml:1:28: random_walk.forward_mps: has no value (null)"),
              std::string::npos) << error_of("random_walk: {forward_mps: ~}\n");
    EXPECT_NE(error_of("timer:\n  alarm_steps:\n    green:\n").find("timer.alarm_steps.green: has no value (null)"), std::string::npos)
        << error_of("timer:\n  alarm_steps:\n    green:\n");
    EXPECT_NE(error_of("collision_avoidance: {obstacle_in: null}\n").find("collision_avoidance.obstacle_in: has no value"), std::string::npos);
    EXPECT_NE(error_of("home: {x_min_m: ~, x_max_m: 1, y_min_m: 0, y_max_m: 1}\n").find("home.x_min_m: has no value"), std::string::npos);
    EXPECT_EQ(error_of(""), "") << "an empty file is every default";
}

// A parameter file that is not a regular file: a FIFO blocked for ever, /dev/null passed as an empty file.
TEST(ControllerParams, AFifoOrADeviceIsAClearErrorAtOnce) {
    troupe::test::expect_special_files_refused<ParamsFileError>("parameter file", [](const std::string& path) { load_params_file(path); });
}
