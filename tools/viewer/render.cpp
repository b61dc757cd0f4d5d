#include "render.hpp"

#include "exit_status.hpp"
#include "palette.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <string>
#include <vector>

namespace troupe::view {

namespace {

constexpr int kHeaderPx = 24;
constexpr int kMarginPx = 16;

struct Transform {
    double scale = 1.0;     // pixels per metre
    double arena_h_m = 0.0;
    double px(double x_m) const { return kMarginPx + scale * x_m; }
    double py(double y_m) const { return kHeaderPx + kMarginPx + scale * (arena_h_m - y_m); }
};

void set_rgb(cairo_t* cr, std::int32_t rgb, double alpha = 1.0) {
    cairo_set_source_rgba(cr, ((rgb >> 16) & 0xFF) / 255.0, ((rgb >> 8) & 0xFF) / 255.0, (rgb & 0xFF) / 255.0, alpha);
}

void disc(cairo_t* cr, double x, double y, double r) {
    cairo_new_path(cr);
    cairo_arc(cr, x, y, r, 0, 2 * M_PI);
}

// Extra homes, then obstacles: polygons and circles, grey with a wall-coloured outline.
void draw_obstacles_and_homes(cairo_t* cr, const troupe_lcm::world_geometry_t& g, const Transform& t) {
    const std::size_t homes = std::min({g.homes_x_min_m.size(), g.homes_x_max_m.size(), g.homes_y_min_m.size(), g.homes_y_max_m.size()});
    set_rgb(cr, kHomeRgb);
    for (std::size_t k = 0; k < homes; ++k) {
        cairo_rectangle(cr, t.px(g.homes_x_min_m[k]), t.py(g.homes_y_max_m[k]), t.scale * (g.homes_x_max_m[k] - g.homes_x_min_m[k]),
                        t.scale * (g.homes_y_max_m[k] - g.homes_y_min_m[k]));
        cairo_fill(cr);
    }
    cairo_set_line_width(cr, 1.5);
    std::size_t v = 0;
    const std::size_t vertices = std::min(g.polygon_x_m.size(), g.polygon_y_m.size());
    for (const std::int32_t count : g.polygon_vertex_counts) {
        cairo_new_path(cr);
        for (std::int32_t k = 0; k < count && v < vertices; ++k, ++v) cairo_line_to(cr, t.px(g.polygon_x_m[v]), t.py(g.polygon_y_m[v]));
        cairo_close_path(cr);
        set_rgb(cr, kObstacleRgb);
        cairo_fill_preserve(cr);
        set_rgb(cr, kWallRgb);
        cairo_stroke(cr);
    }
    const std::size_t circles = std::min({g.circle_x_m.size(), g.circle_y_m.size(), g.circle_radius_m.size()});
    for (std::size_t k = 0; k < circles; ++k) {
        disc(cr, t.px(g.circle_x_m[k]), t.py(g.circle_y_m[k]), t.scale * g.circle_radius_m[k]);
        set_rgb(cr, kObstacleRgb);
        cairo_fill_preserve(cr);
        set_rgb(cr, kWallRgb);
        cairo_stroke(cr);
    }
}

// Movable objects where the snapshot has them, in their kind's colour, boxes turned to their heading.
void draw_objects(cairo_t* cr, const troupe_lcm::world_geometry_t& g, const troupe_lcm::world_snapshot_t& s, const Transform& t) {
    const std::size_t kinds = std::min({g.object_kind_shapes.size(), g.object_kind_length_m.size(), g.object_kind_width_m.size(),
                                        g.object_kind_colors.size()});
    const std::size_t n = std::min({static_cast<std::size_t>(std::max(0, s.objects_count)), s.object_x_m.size(), s.object_y_m.size(),
                                    s.object_yaw_rad.size(), g.object_kinds.size()});
    cairo_set_line_width(cr, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(g.object_kinds[i]);
        if (g.object_kinds[i] < 0 || k >= kinds) continue;
        const double length = t.scale * g.object_kind_length_m[k], width = t.scale * g.object_kind_width_m[k];
        cairo_save(cr);
        cairo_translate(cr, t.px(s.object_x_m[i]), t.py(s.object_y_m[i]));
        cairo_rotate(cr, -s.object_yaw_rad[i]);
        cairo_new_path(cr);
        if (g.object_kind_shapes[k] == troupe_lcm::world_geometry_t::OBJECT_DISC) cairo_arc(cr, 0, 0, length / 2, 0, 2 * M_PI);
        else cairo_rectangle(cr, -length / 2, -width / 2, length, width);
        set_rgb(cr, g.object_kind_colors[k] >= 0 ? g.object_kind_colors[k] : kObjectRgb);
        cairo_fill_preserve(cr);
        set_rgb(cr, kWallRgb);
        cairo_stroke(cr);
        cairo_restore(cr);
    }
}

using Trails = std::vector<std::deque<std::pair<double, double>>>;

void draw(cairo_t* cr, const Scene& scene, const Transform& t, int width, int height, Trails& trails, int trail_len) {
    const auto& g = *scene.geometry();
    const auto& s = *scene.snapshot();
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    // Home, walls.
    set_rgb(cr, kHomeRgb);
    cairo_rectangle(cr, t.px(g.home_x_min_m), t.py(g.home_y_max_m), t.scale * (g.home_x_max_m - g.home_x_min_m),
                    t.scale * (g.home_y_max_m - g.home_y_min_m));
    cairo_fill(cr);
    set_rgb(cr, kWallRgb);
    // The floor plan's walls: filled rectangles.
    const std::size_t plan_rects = std::min({g.floor_plan_x_min_m.size(), g.floor_plan_y_min_m.size(),
                                             g.floor_plan_x_max_m.size(), g.floor_plan_y_max_m.size()});
    for (std::size_t k = 0; k < plan_rects; ++k)
        cairo_rectangle(cr, t.px(g.floor_plan_x_min_m[k]), t.py(g.floor_plan_y_max_m[k]),
                        t.scale * (g.floor_plan_x_max_m[k] - g.floor_plan_x_min_m[k]),
                        t.scale * (g.floor_plan_y_max_m[k] - g.floor_plan_y_min_m[k]));
    if (plan_rects > 0) cairo_fill(cr);
    cairo_set_line_width(cr, 2.0);
    cairo_rectangle(cr, t.px(0), t.py(g.arena_height_m), t.scale * g.arena_width_m, t.scale * g.arena_height_m);
    cairo_stroke(cr);
    for (int i = 0; i < g.walls_count; ++i) {
        cairo_move_to(cr, t.px(g.wall_x0_m[i]), t.py(g.wall_y0_m[i]));
        cairo_line_to(cr, t.px(g.wall_x1_m[i]), t.py(g.wall_y1_m[i]));
        cairo_stroke(cr);
    }
    draw_obstacles_and_homes(cr, g, t);
    // Beacons: a small diamond each, with its id.
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 9.0);
    const std::size_t beacons = std::min({g.beacon_ids.size(), g.beacon_x_m.size(), g.beacon_y_m.size()});
    for (std::size_t k = 0; k < beacons; ++k) {
        const double x = t.px(g.beacon_x_m[k]), y = t.py(g.beacon_y_m[k]), r = 4.0;
        set_rgb(cr, kBeaconRgb);
        cairo_new_path(cr);
        cairo_move_to(cr, x, y - r);
        cairo_line_to(cr, x + r, y);
        cairo_line_to(cr, x, y + r);
        cairo_line_to(cr, x - r, y);
        cairo_close_path(cr);
        cairo_fill(cr);
        cairo_move_to(cr, x + r + 1, y - r);
        cairo_show_text(cr, std::to_string(g.beacon_ids[k]).c_str());
    }
    // Trails.
    trails.resize(static_cast<std::size_t>(s.robots_count));
    cairo_set_line_width(cr, 1.0);
    for (int i = 0; i < s.robots_count; ++i) {
        auto& trail = trails[static_cast<std::size_t>(i)];
        trail.emplace_back(s.robot_x_m[i], s.robot_y_m[i]);
        while (static_cast<int>(trail.size()) > trail_len) trail.pop_front();
        if (trail.size() < 2) continue;
        set_rgb(cr, kTrailRgb);
        cairo_move_to(cr, t.px(trail.front().first), t.py(trail.front().second));
        for (const auto& [x, y] : trail) cairo_line_to(cr, t.px(x), t.py(y));
        cairo_stroke(cr);
    }
    // Pucks not home (a carried one is where its robot's gripper holds it).
    const double puck_px = std::max(2.0, t.scale * g.puck_radius_m);
    for (int p = 0; p < s.pucks_count && p < g.pucks_count; ++p) {
        if (s.puck_status[p] >= troupe_lcm::world_snapshot_t::PUCK_HOME) continue;  // home, or taken away
        set_rgb(cr, g.puck_colors[p]);
        disc(cr, t.px(s.puck_x_m[p]), t.py(s.puck_y_m[p]), puck_px);
        cairo_fill(cr);
    }
    draw_objects(cr, g, s, t);
    // Robots: body, heading, behaviour ring, name.
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, std::clamp(std::max(3.0, t.scale * g.robot_radius_m) * 0.9, 7.0, 12.0));
    for (int i = 0; i < s.robots_count; ++i) {
        // Each robot's own model's disc (the default model's for a geometry that names none).
        const auto k = static_cast<std::size_t>(i);
        const int model = k < g.robot_models.size() ? g.robot_models[k] : 0;
        const double radius_m = model > 0 && static_cast<std::size_t>(model) < g.models.size()
                                    ? g.models[static_cast<std::size_t>(model)].radius_m : g.robot_radius_m;
        const double robot_px = std::max(3.0, t.scale * radius_m);
        const double x = t.px(s.robot_x_m[i]), y = t.py(s.robot_y_m[i]), yaw = s.robot_yaw_rad[i];
        const bool attached = s.robot_status[i] == troupe_lcm::world_snapshot_t::ROBOT_ATTACHED;
        const int b = s.robot_behaviour[i];
        const std::string behaviour = b >= 0 && b < s.behaviours_count ? s.behaviour_names[static_cast<std::size_t>(b)] : "";
        set_rgb(cr, attached ? kRobotRgb : kDetachedRobotRgb);
        disc(cr, x, y, robot_px);
        cairo_fill_preserve(cr);
        set_rgb(cr, behaviour_rgb(behaviour));
        cairo_set_line_width(cr, std::max(1.5, robot_px * 0.25));
        cairo_stroke(cr);
        set_rgb(cr, kWallRgb);
        cairo_set_line_width(cr, 1.5);
        cairo_move_to(cr, x, y);
        cairo_line_to(cr, x + robot_px * std::cos(yaw), y - robot_px * std::sin(yaw));
        cairo_stroke(cr);
        if (i < g.robots_count && s.robots_count <= 64) {
            cairo_move_to(cr, x + robot_px + 2, y - robot_px);
            cairo_show_text(cr, g.robot_names[static_cast<std::size_t>(i)].c_str());
        }
    }
    // Header.
    char text[256];
    std::snprintf(text, sizeof text, "%s   step %lld   t %.1f s   Util_Final %.1f   home red %d green %d blue %d",
                  g.world.c_str(), static_cast<long long>(s.header.step), s.sim_time_s, s.util_final, s.home[0], s.home[1],
                  s.home[2]);
    set_rgb(cr, kWallRgb);
    cairo_set_font_size(cr, 13.0);
    cairo_move_to(cr, kMarginPx, 17);
    cairo_show_text(cr, text);
    (void)width;
    (void)height;
}

}  // namespace

int render(LogIndex& log, const std::string& prefix, const RenderOptions& o) {
    Scene scene(prefix);
    log.load(0, scene);
    const auto& g = *scene.geometry();
    const int width = std::max(64, o.width_px) / 2 * 2;
    Transform t;
    t.scale = (width - 2.0 * kMarginPx) / g.arena_width_m;
    t.arena_h_m = g.arena_height_m;
    const int height = static_cast<int>(std::ceil(kHeaderPx + 2.0 * kMarginPx + t.scale * g.arena_height_m)) / 2 * 2 + 2;

    const std::string ext = std::filesystem::path(o.out).extension().string();
    const bool still = ext == ".png";
    if (!still && ext != ".mp4" && ext != ".gif") {
        std::fprintf(stderr, "troupe-view render: --out must end in .png, .mp4 or .gif (got '%s')\n", o.out.c_str());
        return troupe::kExitUsage;
    }
    cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height);
    cairo_t* cr = cairo_create(surface);
    Trails trails;
    int status = 0;
    if (still) {
        const std::size_t i = log.at_time(o.from_s);
        log.load(i, scene);
        draw(cr, scene, t, width, height, trails, 1);
        cairo_surface_flush(surface);
        if (cairo_surface_write_to_png(surface, o.out.c_str()) != CAIRO_STATUS_SUCCESS) {
            std::fprintf(stderr, "troupe-view render: cannot write %s\n", o.out.c_str());
            status = 1;
        } else {
            std::printf("troupe-view render: %s: step %lld, %d x %d px\n", o.out.c_str(),
                        static_cast<long long>(log.snapshots()[i].step), width, height);
        }
    } else {
        const double end = o.to_s < 0 ? log.snapshots().back().sim_time_s : std::min(o.to_s, log.snapshots().back().sim_time_s);
        const std::string filter = ext == ".gif" ? " -vf \"split[a][b];[a]palettegen[p];[b][p]paletteuse\"" : " -pix_fmt yuv420p";
        const std::string cmd = "ffmpeg -loglevel error -y -f rawvideo -pix_fmt bgra -s " + std::to_string(width) + "x" +
                                std::to_string(height) + " -r " + std::to_string(o.fps) + " -i -" + filter + " '" + o.out + "'";
        FILE* pipe = ::popen(cmd.c_str(), "w");
        if (pipe == nullptr) {
            std::fprintf(stderr, "troupe-view render: cannot start ffmpeg\n");
            status = 1;
        } else {
            const double dt = o.speed / o.fps;
            long frames = 0;
            for (double now = o.from_s; now <= end + 1e-9 && status == 0; now += dt, ++frames) {
                log.load(log.at_time(now), scene);
                draw(cr, scene, t, width, height, trails, o.trail_frames);
                cairo_surface_flush(surface);
                const unsigned char* data = cairo_image_surface_get_data(surface);
                const int stride = cairo_image_surface_get_stride(surface);
                for (int row = 0; row < height && status == 0; ++row)
                    if (std::fwrite(data + row * stride, 4, static_cast<std::size_t>(width), pipe) != static_cast<std::size_t>(width))
                        status = 1;
            }
            if (::pclose(pipe) != 0) status = 1;
            if (status != 0) std::fprintf(stderr, "troupe-view render: ffmpeg failed writing %s\n", o.out.c_str());
            else std::printf("troupe-view render: %s: %ld frames, %d x %d px, %.1f fps\n", o.out.c_str(), frames, width, height, o.fps);
        }
    }
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
    return status;
}

}  // namespace troupe::view
