#include "polygon.hpp"

#include <cmath>
#include <numeric>

namespace troupe {

namespace {

double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

bool on_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
    return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= p.y() &&
           p.y() <= std::max(a.y(), b.y());
}

// Closed segments a-b and c-d share a point.
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
    const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
    if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
    if (d1 == 0 && on_segment(a, c, d)) return true;
    if (d2 == 0 && on_segment(b, c, d)) return true;
    if (d3 == 0 && on_segment(c, a, b)) return true;
    if (d4 == 0 && on_segment(d, a, b)) return true;
    return false;
}

// p inside the counter-clockwise triangle a, b, c or on its boundary.
bool in_triangle(const Vec2& p, const Vec2& a, const Vec2& b, const Vec2& c) {
    return cross(a, b, p) >= 0 && cross(b, c, p) >= 0 && cross(c, a, p) >= 0;
}

}  // namespace

double signed_area_m2(const std::vector<Vec2>& v) {
    double twice = 0.0;
    for (std::size_t i = 0; i < v.size(); ++i) {
        const Vec2& a = v[i];
        const Vec2& b = v[(i + 1) % v.size()];
        twice += a.x() * b.y() - b.x() * a.y();
    }
    return twice / 2;
}

bool is_simple_polygon(const std::vector<Vec2>& v) {
    const std::size_t n = v.size();
    if (n < 3) return false;
    for (std::size_t i = 0; i < n; ++i) {
        const Vec2& a = v[i];
        const Vec2& b = v[(i + 1) % n];
        if (a == b) return false;
        // The next edge must not fold back along this one.
        const Vec2& c = v[(i + 2) % n];
        if (cross(a, b, c) == 0 && (b - a).dot(c - b) < 0) return false;
        for (std::size_t j = i + 2; j < n; ++j) {
            if (i == 0 && j == n - 1) continue;  // the closing edge neighbours the first
            if (segments_meet(a, b, v[j], v[(j + 1) % n])) return false;
        }
    }
    return true;
}

std::vector<Triangle> triangulate(const std::vector<Vec2>& vertices) {
    std::vector<Vec2> v = vertices;
    if (signed_area_m2(v) < 0) std::reverse(v.begin(), v.end());
    std::vector<std::size_t> left(v.size());
    std::iota(left.begin(), left.end(), std::size_t{0});
    std::vector<Triangle> out;
    while (left.size() >= 3) {
        const std::size_t n = left.size();
        bool clipped = false;
        for (std::size_t k = 0; k < n && !clipped; ++k) {
            const Vec2& a = v[left[(k + n - 1) % n]];
            const Vec2& b = v[left[k]];
            const Vec2& c = v[left[(k + 1) % n]];
            const double turn = cross(a, b, c);
            if (turn == 0) {  // b lies on the line a-c (a simple polygon goes on through it): no triangle
                left.erase(left.begin() + static_cast<std::ptrdiff_t>(k));
                clipped = true;
                break;
            }
            if (turn < 0) continue;  // reflex: not an ear
            bool ear = true;
            for (std::size_t m = 0; m < n && ear; ++m) {
                if (m == k || m == (k + n - 1) % n || m == (k + 1) % n) continue;
                const Vec2& p = v[left[m]];
                if (p == a || p == b || p == c) continue;
                if (in_triangle(p, a, b, c)) ear = false;
            }
            if (!ear) continue;
            out.push_back({a, b, c});
            left.erase(left.begin() + static_cast<std::ptrdiff_t>(k));
            clipped = true;
        }
        if (!clipped) {  // rounding left no clean ear: take the most convex vertex
            std::size_t best = 0;
            double best_turn = -kNoHit;
            for (std::size_t k = 0; k < n; ++k) {
                const double t = cross(v[left[(k + n - 1) % n]], v[left[k]], v[left[(k + 1) % n]]);
                if (t > best_turn) { best_turn = t; best = k; }
            }
            if (best_turn > 0) out.push_back({v[left[(best + n - 1) % n]], v[left[best]], v[left[(best + 1) % n]]});
            left.erase(left.begin() + static_cast<std::ptrdiff_t>(best));
        }
    }
    return out;
}

std::vector<Segment> polygon_edges(const std::vector<Vec2>& v) {
    std::vector<Segment> out;
    for (std::size_t i = 0; i < v.size(); ++i) out.push_back({v[i], v[(i + 1) % v.size()]});
    return out;
}

bool polygon_contains(const std::vector<Vec2>& v, const Vec2& p) {
    bool inside = false;
    for (std::size_t i = 0, j = v.size() - 1; i < v.size(); j = i++) {
        const Vec2& a = v[i];
        const Vec2& b = v[j];
        if (cross(a, b, p) == 0 && on_segment(p, a, b)) return true;
        if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < (b.x() - a.x()) * (p.y() - a.y()) / (b.y() - a.y()) + a.x())
            inside = !inside;
    }
    return inside;
}

bool disc_meets_polygon(const std::vector<Vec2>& vertices, const Vec2& p, double radius_m) {
    if (polygon_contains(vertices, p)) return true;
    for (const Segment& e : polygon_edges(vertices)) {
        const Vec2 d = e.b - e.a;
        const double t = std::clamp((p - e.a).dot(d) / d.squaredNorm(), 0.0, 1.0);
        if ((e.a + t * d - p).norm() < radius_m) return true;
    }
    return false;
}

}  // namespace troupe
