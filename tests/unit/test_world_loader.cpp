// The world loader: the study's worlds load as SPEC section 6 says, and each
// class of bad input is refused with a message naming file, line and key.
#include "world_errors.hpp"
#include "world_keys.hpp"
#include "obstacle_sections.hpp"
#include "world_loader.hpp"
#include "special_files.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

using namespace troupe;

namespace {
const std::string kMinimal = R"(name: t
arena: {width_m: 4, height_m: 4}
home: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 4}
)";

// Loads text and returns the error message ("" when it loads).
std::string error_of(const std::string& text) { return test::world_error_of(text); }

void expect_error(const std::string& text, const std::string& where, const std::string& what) {
    test::expect_world_error(text, where, what);
}
}  // namespace

TEST(WorldLoader, StudyEnvironmentsMatchTheSpec) {
    const struct { const char* file; double side; int red, green, blue; } envs[] = {
        {"env1.yaml", 8.75, 8, 8, 8}, {"env2.yaml", 8.75, 14, 8, 2},
        {"env3.yaml", 8.75, 2, 8, 14}, {"env4.yaml", 17.5, 8, 8, 8}};
    for (const auto& e : envs) {
        SCOPED_TRACE(e.file);
        const WorldDef w = load_world_file(std::string(TROUPE_SOURCE_DIR) + "/worlds/" + e.file);
        EXPECT_DOUBLE_EQ(w.arena.width_m, e.side);
        EXPECT_DOUBLE_EQ(w.arena.height_m, e.side);
        EXPECT_EQ(w.pucks.size(), 24u);
        EXPECT_EQ(w.puck_totals()[0], e.red);
        EXPECT_EQ(w.puck_totals()[1], e.green);
        EXPECT_EQ(w.puck_totals()[2], e.blue);
        EXPECT_EQ(w.robots.size(), 4u);
        EXPECT_DOUBLE_EQ(w.time_step_s, 0.1);
        EXPECT_DOUBLE_EQ(w.home.x_min_m, 0.0);  // a strip along the left wall
        EXPECT_DOUBLE_EQ(w.home.y_max_m, e.side);
        for (const RobotDef& r : w.robots) EXPECT_GT(r.start.x_m, e.side / 2);  // right side
    }
}

TEST(WorldLoader, SameFileGivesTheSameLayoutEveryTime) {
    const std::string path = std::string(TROUPE_SOURCE_DIR) + "/worlds/env1.yaml";
    const WorldDef a = load_world_file(path), b = load_world_file(path);
    for (std::size_t i = 0; i < a.pucks.size(); ++i) {
        EXPECT_EQ(a.pucks[i].colour, b.pucks[i].colour);
        EXPECT_EQ(a.pucks[i].x_m, b.pucks[i].x_m);
    }
}

TEST(WorldLoader, DefaultsApplyWhenKeysAreOmitted) {
    const WorldDef w = load_world_text(kMinimal, "t.yaml");
    EXPECT_EQ(w.laser.samples, 181);
    EXPECT_DOUBLE_EQ(w.camera.fov_deg, 45.0);
    EXPECT_DOUBLE_EQ(w.camera.max_range_m, 1.2);
    EXPECT_DOUBLE_EQ(w.time_step_s, 0.1);
}

TEST(WorldLoader, ExplicitPuckListAndRobots) {
    const WorldDef w = load_world_text(kMinimal + R"(pucks:
  list: [{x_m: 2, y_m: 2, colour: blue}, {x_m: 3, y_m: 2, colour: red}]
robots: [{name: a, x_m: 3, y_m: 3, heading_deg: 90}]
)", "t.yaml");
    ASSERT_EQ(w.pucks.size(), 2u);
    EXPECT_EQ(w.pucks[0].colour, Colour::Blue);
    EXPECT_NEAR(w.robots[0].start.yaw_rad, kPi / 2, 1e-12);
}

TEST(WorldLoaderErrors, UnknownKeyIsAnErrorWithLineAndKey) {
    expect_error(kMinimal + "lazer: {samples: 10}\n", "bad.yaml:4:1: lazer", "unknown key");
    expect_error(kMinimal + "laser: {sampels: 10}\n", "laser.sampels", "unknown key");
}

TEST(WorldLoaderErrors, WrongType) {
    expect_error(kMinimal + "laser: {samples: many}\n", "laser.samples", "must be an integer");
    expect_error(kMinimal + "time_limit_s: [1, 2]\n", "time_limit_s", "must be a number");
}

TEST(WorldLoaderErrors, ValuesOutsideTheirRangeNameTheRange) {
    expect_error("arena: {width_m: 0, height_m: 4}\nhome: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 4}\n",
                 "bad.yaml:1:18: arena.width_m", "must be from 0.5 to 1000 m (got 0)");
    expect_error(kMinimal + "robot: {radius_m: -0.1}\n", "robot.radius_m", "must be from 0.02 to 5 m (got -0.1)");
    expect_error(kMinimal + "time_step_s: 0\n", "time_step_s", "must be from 0.001 to 1 s (got 0)");
    // The absurd values that used to load: a nanosecond step, a 1e11 m arena.
    expect_error(kMinimal + "time_step_s: 1e-9\n", "bad.yaml:4:14: time_step_s", "must be from 0.001 to 1 s (got 1e-09)");
    expect_error("arena: {width_m: 1e11, height_m: 4}\nhome: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 4}\n",
                 "arena.width_m", "must be from 0.5 to 1000 m (got 1e+11)");
    expect_error(kMinimal + "laser: {fov_deg: 360}\n", "laser.fov_deg", "must be from 1 to 359 deg");
    expect_error(kMinimal + "laser: {samples: 100000}\n", "laser.samples", "must be from 1 to 4096");
    expect_error(kMinimal + "laser: {samples: 2.5}\n", "laser.samples", "must be an integer");
    expect_error(kMinimal + "camera: {fov_deg: 180}\n", "camera.fov_deg", "must be from 1 to 179 deg");
    expect_error(kMinimal + "robot: {stall_ratio: 1.5}\n", "robot.stall_ratio", "must be from 0 to 1");
    expect_error(kMinimal + "time_limit_s: .nan\n", "time_limit_s", "must be a finite number");
}

TEST(WorldKeys, TheDocsListEveryKeyAsTheTableHasIt) {
    std::ifstream in(std::string(TROUPE_SOURCE_DIR) + "/docs/WORLDS.md");
    const std::string docs(std::istreambuf_iterator<char>(in), {});
    std::istringstream rows(world_keys_markdown());
    int n = 0;
    for (std::string row; std::getline(rows, row); ++n)
        EXPECT_NE(docs.find(row), std::string::npos) << "docs/WORLDS.md lacks (or differs from) the row\n" << row
                                                     << "\n(print them with troupe-server --world-keys)";
    EXPECT_EQ(n, static_cast<int>(world_number_keys().size() + object_kind_keys().size()));
}

TEST(WorldLoaderErrors, PuckOutsideTheArena) {
    expect_error(kMinimal + "pucks: {list: [{x_m: 5, y_m: 2, colour: red}]}\n", "pucks[0]", "outside");
}

TEST(WorldLoaderErrors, RobotOutsideTheArena) {
    expect_error(kMinimal + "robots: [{name: a, x_m: 3.9, y_m: 2}]\n", "robots[0]", "outside");
}

TEST(WorldLoaderErrors, OverlappingBodies) {
    expect_error(kMinimal + "robots: [{name: a, x_m: 2, y_m: 2}, {name: b, x_m: 2.2, y_m: 2}]\n", "robots[", "overlaps");
    expect_error(kMinimal + "robots: [{name: a, x_m: 2, y_m: 2}]\npucks: {list: [{x_m: 2.1, y_m: 2, colour: red}]}\n",
                 "pucks[0]", "overlaps robots[0]");
}

TEST(WorldLoaderErrors, HomeOutsideTheArena) {
    expect_error("arena: {width_m: 4, height_m: 4}\nhome: {x_min_m: -1, x_max_m: 1, y_min_m: 0, y_max_m: 4}\n", "home",
                 "inside the arena");
}

TEST(WorldLoaderErrors, NegativeColourCount) {
    expect_error(kMinimal + "pucks:\n  grid: {x_min_m: 1, x_max_m: 3, y_min_m: 1, y_max_m: 3, columns: 2, rows: 2}\n"
                            "  counts: {red: -1, green: 1, blue: 1}\n",
                 "pucks.counts.red", "must be >= 0");
}

TEST(WorldLoaderErrors, MoreGridPucksThanCells) {
    expect_error(kMinimal + "pucks:\n  grid: {x_min_m: 1, x_max_m: 3, y_min_m: 1, y_max_m: 3, columns: 2, rows: 2}\n"
                            "  counts: {red: 3, green: 1, blue: 1}\n",
                 "pucks.grid", "do not fit");
}

TEST(WorldLoaderErrors, BadColourAndDuplicateRobotNames) {
    expect_error(kMinimal + "pucks: {list: [{x_m: 2, y_m: 2, colour: purple}]}\n", "pucks.list[0].colour", "red, green or blue");
    expect_error(kMinimal + "robots: [{name: a, x_m: 2, y_m: 2}, {name: a, x_m: 3, y_m: 3}]\n", "robots[1].name", "used twice");
}

TEST(WorldLoaderErrors, MalformedYamlAndMissingFile) {
    expect_error("arena: {width_m: 4\n", "bad.yaml:", "not valid YAML");
    try {
        load_world_file("/nonexistent/world.yaml");
        FAIL();
    } catch (const WorldFileError& e) {
        EXPECT_NE(std::string(e.what()).find("cannot open"), std::string::npos);
    }
}

TEST(WorldLoaderErrors, MissingArenaOrHome) {
    expect_error("name: x\n", "arena", "missing");
    expect_error("arena: {width_m: 4, height_m: 4}\n", "home", "missing");
}

// Found by the fuzzers (tests/fuzz/corpus/fuzz_world_file/complex-key, fuzz_events/tagged-map-key):
// a mapping key that is not a plain name threw a YAML exception past the loader.
TEST(WorldLoaderErrors, AKeyThatIsNotAPlainNameIsAnErrorNotACrash) {
    expect_error("? :\n", "bad.yaml:1:", "a key must be a plain name");
    expect_error(kMinimal + "laser: {? [1, 2] : 3}\n", "laser", "a key must be a plain name");
    expect_error(kMinimal + "events:\n  - !!u{!1vv: 1}\n", "bad.yaml:", "");
}

// Three counts whose int sum wraps below the grid's cells passed the check and asked for 2^31 pucks.
TEST(WorldLoaderErrors, PuckCountsWhoseSumOverflowsAnIntAreRefusedNotAllocated) {
    expect_error(kMinimal + "pucks:\n  grid: {x_min_m: 1, x_max_m: 3, y_min_m: 1, y_max_m: 3, columns: 2, rows: 2}\n"
                            "  counts: {red: 2147483647, green: 1, blue: 0}\n",
                 "bad.yaml:5:", "pucks.grid: 2147483648 pucks (pucks.counts) do not fit 2 x 2 cells");
    expect_error(kMinimal + "pucks:\n  grid: {x_min_m: 1, x_max_m: 3, y_min_m: 1, y_max_m: 3, columns: 2, rows: 2}\n"
                            "  counts: {red: 2147483647, green: 2147483647, blue: 2147483647}\n",
                 "pucks.grid", "6442450941 pucks");
}

// Null (`~`, or nothing after the colon) used to mean the key's default, silently.
TEST(WorldLoaderErrors, AKeyGivenAsNullIsAnErrorNotItsDefault) {
    expect_error("name: t\narena: {width_m: ~, height_m: 4}\nhome: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 4}\n",
                 "bad.yaml:2:18: arena.width_m", "has no value (null)");
    expect_error("name: t\narena:\n  width_m:\n  height_m: 4\nhome: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 4}\n",
                 "arena.width_m", "has no value (null)");
    expect_error(kMinimal + "laser: {samples: ~}\n", "laser.samples", "has no value (null)");
    expect_error(kMinimal + "time_step_s: null\n", "time_step_s", "has no value (null)");
    expect_error("name: ~\narena: {width_m: 4, height_m: 4}\nhome: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 4}\n", "name",
                 "has no value (null)");
    expect_error(kMinimal + "robots: [{name: a, x_m: 2, y_m: 2, heading_deg: ~}]\n", "robots[0].heading_deg", "has no value (null)");
    expect_error("arena: {width_m: 4, height_m: 4}\nhome: {x_min_m: ~, x_max_m: 1, y_min_m: 0, y_max_m: 4}\n", "home.x_min_m",
                 "has no value (null)");
    expect_error(kMinimal + "events: ~\n", "events", "has no value (null)");
    expect_error(kMinimal + "camera: {occlusion: ~}\n", "camera.occlusion", "has no value (null)");
}

TEST(WorldLoaderErrors, NamesHaveBoundedLengths) {
    const std::string arena = "arena: {width_m: 4, height_m: 4}\nhome: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 4}\n";
    EXPECT_EQ(error_of("name: " + std::string(256, 'w') + "\n" + arena), "");
    expect_error("name: " + std::string(257, 'w') + "\n" + arena, "bad.yaml:1:7: name", "is 257 bytes; a world's name has at most 256");
    // PREFIX/NAME/STATE in LCM's 63 characters: 55 under the shortest prefix (a server checks its own).
    EXPECT_EQ(error_of(kMinimal + "robots: [{name: " + std::string(55, 'r') + ", x_m: 2, y_m: 2}]\n"), "");
    expect_error(kMinimal + "robots: [{name: " + std::string(56, 'r') + ", x_m: 2, y_m: 2}]\n", "robots[0].name",
                 "is 56 characters; a robot's name has at most 55");
    expect_error(kMinimal + "events:\n  - {at_s: 1, event: robot_join, robot: " + std::string(56, 'r') + ", to: random}\n",
                 "events[0].robot", "is 56 characters; a robot's name has at most 55");
    expect_error(kMinimal + "robots: [{name: a, x_m: 2, y_m: 2}]\nevents:\n  - {at_s: 1, event: robot_fail, robot: a, source: " +
                     std::string(65, 's') + "}\n",
                 "events[0].source", "is 65 bytes; at most 64");
}

// Robots in a generated square of side n (0.5 m apart), named r0, r1, ...; extra goes at the end of the list.
std::string robot_square(int n, const std::string& extra = "") {
    std::string text = "name: big\narena: {width_m: " + std::to_string(n * 0.5 + 1) + ", height_m: " + std::to_string(n * 0.5 + 1) +
                       "}\nhome: {x_min_m: 0, x_max_m: 0.2, y_min_m: 0, y_max_m: 1}\nrobots:\n";
    for (int i = 0; i < n * n; ++i)
        text += "  - {name: r" + std::to_string(i) + ", x_m: " + std::to_string(1 + (i % n) * 0.5) + ", y_m: " +
                std::to_string(1 + (i / n) * 0.5) + "}\n";
    return text + extra;
}

// The duplicate check compared every name with every other: 100,000 robots took 80 s.
TEST(WorldLoader, AHundredThousandRobotsLoadAndADuplicateAtTheEndIsFound) {
    const int side = 317;  // 100,489 robots
    const std::string text = robot_square(side);
    const auto started = std::chrono::steady_clock::now();
    const WorldDef w = load_world_text(text, "big.yaml");
    const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    EXPECT_EQ(w.robots.size(), static_cast<std::size_t>(side * side));
    EXPECT_EQ(w.robots.back().name, "r" + std::to_string(side * side - 1));
    std::printf("loaded %zu robots in %.2f s\n", w.robots.size(), load_s);
    const std::string dup = "  - {name: r17, x_m: 0.5, y_m: " + std::to_string(side * 0.5 + 0.5) + "}\n";
    const std::string msg = error_of(robot_square(side, dup));
    EXPECT_NE(msg.find("robots[" + std::to_string(side * side) + "].name: 'r17' is used twice"), std::string::npos) << msg;
}

// Overlaps are found by a hash grid: bodies in one column at one x (a start line) and neighbours across cells.
TEST(WorldLoaderErrors, OverlapsAreFoundAlongALongColumnAndAcrossGridCells) {
    std::string column = "name: c\narena: {width_m: 100, height_m: 100}\nhome: {x_min_m: 0, x_max_m: 1, y_min_m: 0, y_max_m: 1}\nrobots:\n";
    for (int i = 0; i < 150; ++i) column += "  - {name: r" + std::to_string(i) + ", x_m: 50, y_m: " + std::to_string(2 + i * 0.5) + "}\n";
    EXPECT_EQ(error_of(column), "");
    expect_error(column + "  - {name: late, x_m: 50.1, y_m: 39.9}\n", "robots[150] (late)", "overlaps robots[76] (r76)");
    // Robots of radius 0.15 m (cells of 0.3 m) 0.22 m apart across a cell's edge, and 0.28 m apart across a corner.
    expect_error(kMinimal + "robots: [{name: a, x_m: 1.02, y_m: 2}, {name: b, x_m: 0.8, y_m: 2}]\n", "robots[1] (b)", "overlaps robots[0] (a)");
    expect_error(kMinimal + "robots: [{name: a, x_m: 1.35, y_m: 1.35}, {name: b, x_m: 1.55, y_m: 1.55}]\n", "robots[1] (b)", "overlaps robots[0] (a)");
    EXPECT_EQ(error_of(kMinimal + "robots: [{name: a, x_m: 1.02, y_m: 2}, {name: b, x_m: 0.7, y_m: 2}]\n"), "");
}

// A world file that is not a regular file was opened and read as a stream (a FIFO blocked for ever).
TEST(WorldLoaderErrors, AFifoOrADeviceIsAClearErrorAtOnce) {
    troupe::test::expect_special_files_refused<WorldFileError>("world file", [](const std::string& path) { load_world_file(path); });
}
