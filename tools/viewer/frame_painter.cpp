// The drawing of frame_painter.hpp: one Cairo ARGB32 image surface, kept
// while the size stays, painted white and drawn on whole for every frame
// (nothing of an earlier frame shows through but the trails the painter keeps).
#include "frame_painter.hpp"

#include "palette.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace troupe::view {

namespace {

void set_rgb(cairo_t* cr, std::int32_t rgb, double alpha = 1.0) {
    cairo_set_source_rgba(cr, ((rgb >> 16) & 0xFF) / 255.0, ((rgb >> 8) & 0xFF) / 255.0, (rgb & 0xFF) / 255.0, alpha);
}

void disc(cairo_t* cr, double x, double y, double r) {
    cairo_new_path(cr);
    cairo_arc(cr, x, y, r, 0, 2 * M_PI);
}

// Extra homes, then obstacles: polygons and circles, grey with a wall-coloured outline.
void draw_obstacles_and_homes(cairo_t* cr, const troupe_lcm::world_geometry_t& g, const FrameLayout& t) {
    const std::size_t homes = std::min({g.homes_x_min_m.size(), g.homes_x_max_m.size(), g.homes_y_min_m.size(), g.homes_y_max_m.size()});
    set_rgb(cr, kHomeRgb);
    for (std::size_t k = 0; k < homes; ++k) {
        cairo_rectangle(cr, t.px(g.homes_x_min_m[k]), t.py(g.homes_y_max_m[k]), t.px_per_m * (g.homes_x_max_m[k] - g.homes_x_min_m[k]),
                        t.px_per_m * (g.homes_y_max_m[k] - g.homes_y_min_m[k]));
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
        disc(cr, t.px(g.circle_x_m[k]), t.py(g.circle_y_m[k]), t.px_per_m * g.circle_radius_m[k]);
        set_rgb(cr, kObstacleRgb);
        cairo_fill_preserve(cr);
        set_rgb(cr, kWallRgb);
        cairo_stroke(cr);
    }
}

// Movable objects where the snapshot has them, in their kind's colour, boxes turned to their heading.
void draw_objects(cairo_t* cr, const troupe_lcm::world_geometry_t& g, const troupe_lcm::world_snapshot_t& s, const FrameLayout& t) {
    const std::size_t kinds = std::min({g.object_kind_shapes.size(), g.object_kind_length_m.size(), g.object_kind_width_m.size(),
                                        g.object_kind_colors.size()});
    const std::size_t n = std::min({static_cast<std::size_t>(std::max(0, s.objects_count)), s.object_x_m.size(), s.object_y_m.size(),
                                    s.object_yaw_rad.size(), g.object_kinds.size()});
    cairo_set_line_width(cr, 1.0);
    for (std::size_t i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(g.object_kinds[i]);
        if (g.object_kinds[i] < 0 || k >= kinds) continue;
        const double length = t.px_per_m * g.object_kind_length_m[k], width = t.px_per_m * g.object_kind_width_m[k];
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

// The whole picture, over whatever the surface held; each robot's trail gets its position (at most trail_len kept).
void draw_frame(cairo_t* cr, const Scene& scene, const FrameLayout& t, std::vector<std::deque<std::pair<double, double>>>& trails,
                int trail_len) {
    const auto& g = *scene.geometry();
    const auto& s = *scene.snapshot();
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_paint(cr);
    // Home, walls.
    set_rgb(cr, kHomeRgb);
    cairo_rectangle(cr, t.px(g.home_x_min_m), t.py(g.home_y_max_m), t.px_per_m * (g.home_x_max_m - g.home_x_min_m),
                    t.px_per_m * (g.home_y_max_m - g.home_y_min_m));
    cairo_fill(cr);
    set_rgb(cr, kWallRgb);
    // The floor plan's walls: filled rectangles.
    const std::size_t plan_rects = std::min({g.floor_plan_x_min_m.size(), g.floor_plan_y_min_m.size(),
                                             g.floor_plan_x_max_m.size(), g.floor_plan_y_max_m.size()});
    for (std::size_t k = 0; k < plan_rects; ++k)
        cairo_rectangle(cr, t.px(g.floor_plan_x_min_m[k]), t.py(g.floor_plan_y_max_m[k]),
                        t.px_per_m * (g.floor_plan_x_max_m[k] - g.floor_plan_x_min_m[k]),
                        t.px_per_m * (g.floor_plan_y_max_m[k] - g.floor_plan_y_min_m[k]));
    if (plan_rects > 0) cairo_fill(cr);
    cairo_set_line_width(cr, 2.0);
    cairo_rectangle(cr, t.px(0), t.py(g.arena_height_m), t.px_per_m * g.arena_width_m, t.px_per_m * g.arena_height_m);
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
    const double puck_px = std::max(2.0, t.px_per_m * g.puck_radius_m);
    for (int p = 0; p < s.pucks_count && p < g.pucks_count; ++p) {
        if (s.puck_status[p] >= troupe_lcm::world_snapshot_t::PUCK_HOME) continue;  // home, or taken away
        set_rgb(cr, g.puck_colors[p]);
        disc(cr, t.px(s.puck_x_m[p]), t.py(s.puck_y_m[p]), puck_px);
        cairo_fill(cr);
    }
    draw_objects(cr, g, s, t);
    // Robots: body, heading, behaviour ring, name.
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, std::clamp(std::max(3.0, t.px_per_m * g.robot_radius_m) * 0.9, 7.0, 12.0));
    for (int i = 0; i < s.robots_count; ++i) {
        // Each robot's own model's disc (the default model's for a geometry that names none).
        const auto k = static_cast<std::size_t>(i);
        const int model = k < g.robot_models.size() ? g.robot_models[k] : 0;
        const double radius_m = model > 0 && static_cast<std::size_t>(model) < g.models.size()
                                    ? g.models[static_cast<std::size_t>(model)].radius_m : g.robot_radius_m;
        const double robot_px = std::max(3.0, t.px_per_m * radius_m);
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
}

}  // namespace

FrameLayout frame_layout(const troupe_lcm::world_geometry_t& g, int width_px) {
    if (width_px < kMinFrameWidthPx || width_px > kMaxFrameWidthPx)
        throw std::invalid_argument("frame width " + std::to_string(width_px) + " px: it must be " +
                                    std::to_string(kMinFrameWidthPx) + " to " + std::to_string(kMaxFrameWidthPx));
    if (!std::isfinite(g.arena_width_m) || !std::isfinite(g.arena_height_m) || g.arena_width_m <= 0 || g.arena_height_m <= 0)
        throw std::invalid_argument("the geometry's arena (" + std::to_string(g.arena_width_m) + " x " +
                                    std::to_string(g.arena_height_m) + " m) is not a positive, finite size");
    FrameLayout f;
    f.width_px = width_px / 2 * 2;
    f.px_per_m = (f.width_px - 2.0 * kMarginPx) / g.arena_width_m;
    f.arena_height_m = g.arena_height_m;
    const double height = std::ceil(kHeaderPx + 2.0 * kMarginPx + f.px_per_m * g.arena_height_m);
    if (height > 32764.0)  // Cairo's largest image is 32767 px a side (the height is made even, plus 2)
        throw std::invalid_argument("an arena of " + std::to_string(g.arena_width_m) + " x " + std::to_string(g.arena_height_m) +
                                    " m drawn " + std::to_string(f.width_px) + " px wide would be too tall for an image");
    f.height_px = static_cast<int>(height) / 2 * 2 + 2;
    return f;
}

struct FramePainter::Surface {
    cairo_surface_t* surface = nullptr;
    cairo_t* cr = nullptr;
    int width_px = 0, height_px = 0;
    ~Surface() {
        if (cr != nullptr) cairo_destroy(cr);
        if (surface != nullptr) cairo_surface_destroy(surface);
    }
};

FramePainter::FramePainter(int trail_frames) : trail_frames_(trail_frames) {
    if (trail_frames < 1) throw std::invalid_argument("trail_frames " + std::to_string(trail_frames) + ": it must be at least 1");
}

FramePainter::~FramePainter() = default;

void FramePainter::make_surface(int width_px, int height_px) {
    if (surface_ && surface_->width_px == width_px && surface_->height_px == height_px) return;
    auto s = std::make_unique<Surface>();
    s->surface = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width_px, height_px);
    s->cr = cairo_create(s->surface);
    s->width_px = width_px;
    s->height_px = height_px;
    if (cairo_surface_status(s->surface) != CAIRO_STATUS_SUCCESS || cairo_status(s->cr) != CAIRO_STATUS_SUCCESS)
        throw std::runtime_error("cannot make a " + std::to_string(width_px) + " x " + std::to_string(height_px) +
                                 " px image: " + cairo_status_to_string(cairo_surface_status(s->surface)));
    surface_ = std::move(s);
}

void FramePainter::draw(const Scene& scene, const FrameLayout& layout) {
    if (!scene.has_geometry() || !scene.snapshot())
        throw std::invalid_argument(std::string("nothing to draw yet: the scene has no ") +
                                    (scene.has_geometry() ? "world snapshot" : "geometry"));
    make_surface(layout.width_px, layout.height_px);
    draw_frame(surface_->cr, scene, layout, trails_, trail_frames_);
    cairo_surface_flush(surface_->surface);
}

RgbFrame FramePainter::paint(const Scene& scene, int width_px) {
    if (!scene.has_geometry()) throw std::invalid_argument("nothing to draw yet: the scene has no geometry");
    draw(scene, frame_layout(*scene.geometry(), width_px));
    return rgb();
}

RgbFrame FramePainter::rgb() const {
    RgbFrame out;
    if (!surface_) return out;
    out.width_px = surface_->width_px;
    out.height_px = surface_->height_px;
    out.rgb.resize(static_cast<std::size_t>(out.width_px) * static_cast<std::size_t>(out.height_px) * 3);
    const unsigned char* data = cairo_image_surface_get_data(surface_->surface);
    const int stride = cairo_image_surface_get_stride(surface_->surface);
    std::uint8_t* to = out.rgb.data();
    for (int row = 0; row < out.height_px; ++row) {
        const unsigned char* from = data + static_cast<std::ptrdiff_t>(row) * stride;
        for (int col = 0; col < out.width_px; ++col, from += 4, to += 3) {
            // ARGB32 is a native-endian 32-bit word, alpha in the top byte; every pixel is opaque
            // (the frame is painted white first), so its premultiplied colour is its colour.
            std::uint32_t argb = 0;
            std::memcpy(&argb, from, 4);
            to[0] = static_cast<std::uint8_t>(argb >> 16);
            to[1] = static_cast<std::uint8_t>(argb >> 8);
            to[2] = static_cast<std::uint8_t>(argb);
        }
    }
    return out;
}

bool FramePainter::write_png(const std::string& path) const {
    return surface_ && cairo_surface_write_to_png(surface_->surface, path.c_str()) == CAIRO_STATUS_SUCCESS;
}

bool FramePainter::write_bgra(std::FILE* out) const {
    if (!surface_) return false;
    const unsigned char* data = cairo_image_surface_get_data(surface_->surface);
    const int stride = cairo_image_surface_get_stride(surface_->surface);
    const auto width = static_cast<std::size_t>(surface_->width_px);
    for (int row = 0; row < surface_->height_px; ++row)
        if (std::fwrite(data + static_cast<std::ptrdiff_t>(row) * stride, 4, width, out) != width) return false;
    return true;
}

}  // namespace troupe::view
