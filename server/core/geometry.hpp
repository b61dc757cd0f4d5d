// Planar geometry for the sensor models: poses, ray casts against segments
// and discs. Angles are radians, counter-clockwise from +x; lengths metres.
#pragma once

#include <Eigen/Core>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <algorithm>
#include <cmath>
#include <limits>

namespace troupe {

using Vec2 = Eigen::Vector2d;

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kNoHit = std::numeric_limits<double>::infinity();

constexpr double deg_to_rad(double deg) { return deg * (kPi / 180.0); }
constexpr double rad_to_deg(double rad) { return rad * (180.0 / kPi); }

// Wraps an angle to (-pi, pi]. The value is fmod's: for the angles sensors
// meet (a sum or difference of two wrapped angles, within four turns) the
// remainder is found without calling it, and is the same double, since
// fmod(x, y) is x for 0 <= |x| < y, and x - y is exact for y <= x < 2y (Sterbenz).
inline double wrap_angle(double a) {
    constexpr double turn = 2.0 * kPi;
    const double x = a + kPi;
    if (x >= turn && x < 2.0 * turn) a = x - turn;
    else if (x > -turn && x < turn) a = x;
    else a = std::fmod(x, turn);
    if (a <= 0.0) a += turn;
    return a - kPi;
}

// atan2(y, x) within kRoughBearingErrorRad: a polynomial for atan on [0, 1]
// (Abramowitz and Stegun 4.4.49, an error of 1.15e-5 rad with its rounded
// coefficients) placed in its octant by arithmetic rather than branches, which
// bearings in every direction would mispredict. Cheaper than atan2; for bounding
// which beams can meet a disc, never for a reading. (0, 0) gives 0.
inline constexpr double kRoughBearingErrorRad = 2e-5;
inline double rough_bearing(double y, double x) {
    const double ax = std::abs(x), ay = std::abs(y);
    const double big = std::max(ax, ay);
    if (big == 0.0) return 0.0;
    const double t = std::min(ax, ay) / big;
    const double t2 = t * t;
    double a = t * (0.9998660 + t2 * (-0.3302995 + t2 * (0.1801410 + t2 * (-0.0851330 + t2 * 0.0208351))));
    a += static_cast<double>(ay > ax) * (kPi / 2 - 2 * a);  // pi/2 - a above the diagonal
    a += static_cast<double>(x < 0.0) * (kPi - 2 * a);      // pi - a on the left
    return std::copysign(a, y);
}

// An angle within (-pi, pi] give or take rounding, for an angle within one turn of
// it; like rough_bearing, without branches, for bounds and never for a reading.
inline double rough_wrap_angle(double a) {
    constexpr double turn = 2.0 * kPi;
    a -= static_cast<double>(a > kPi) * turn;
    return a + static_cast<double>(a <= -kPi) * turn;
}

struct Pose2 {
    double x_m = 0.0;
    double y_m = 0.0;
    double yaw_rad = 0.0;

    Vec2 position() const { return {x_m, y_m}; }
    // The rotations are written out rather than taken from Eigen::Rotation2D: the order of
    // every multiply and add is then the source's, not that of an expression template that a
    // version of Eigen or a vector unit may evaluate otherwise, and each reading's doubles
    // (and the golden hashes built on them) rest on that order.
    // A point given in this pose's frame, expressed in the parent frame.
    Vec2 to_world(const Vec2& local) const {
        const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
        return {x_m + c * local.x() - s * local.y(), y_m + s * local.x() + c * local.y()};
    }
    // A parent-frame point expressed in this pose's frame.
    Vec2 to_local(const Vec2& world) const {
        const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
        const double dx = world.x() - x_m, dy = world.y() - y_m;
        return {c * dx + s * dy, -s * dx + c * dy};
    }
};

struct Segment {
    Vec2 a;
    Vec2 b;
};

// Distance along the unit direction dir from origin to segment s, or kNoHit.
inline double ray_segment(const Vec2& origin, const Vec2& dir, const Segment& s) {
    const Vec2 e = s.b - s.a;
    const double denom = dir.x() * e.y() - dir.y() * e.x();
    if (std::abs(denom) < 1e-12) return kNoHit;  // parallel
    const Vec2 w = s.a - origin;
    const double t = (w.x() * e.y() - w.y() * e.x()) / denom;     // along the ray
    const double u = (w.x() * dir.y() - w.y() * dir.x()) / denom; // along the segment
    if (t < 0.0 || u < 0.0 || u > 1.0) return kNoHit;
    return t;
}

// Distance along the unit direction dir from origin to the first point of the
// disc (centre, radius), or kNoHit. An origin inside the disc reads 0.
inline double ray_disc(const Vec2& origin, const Vec2& dir, const Vec2& centre, double radius) {
    const Vec2 m = origin - centre;
    const double b = m.dot(dir);
    const double c = m.squaredNorm() - radius * radius;
    if (c <= 0.0) return 0.0;
    if (b > 0.0) return kNoHit;  // pointing away
    const double disc = b * b - c;
    if (disc < 0.0) return kNoHit;
    return -b - std::sqrt(disc);
}

// Distance from origin (inside the box [0,w]x[0,h]) along the unit direction
// dir to the box's boundary: the arena's own four walls, two divisions a ray.
// Both divisions are made and the unused one discarded, without branches: a
// laser's beams fan across both signs, and which wall a beam meets was a branch
// mispredicted every few beams. The result is the branching form's, bit for bit:
// for |dir.x| > 1e-12, min(inf, (w - x) / dx) or min(inf, -x / dx) by its sign,
// then the same with y, then max(0, t).
inline double ray_box_inside(const Vec2& o, const Vec2& dir, double w, double h) {
    const double qx = (dir.x() > 0.0 ? w - o.x() : -o.x()) / dir.x();
    const double qy = (dir.y() > 0.0 ? h - o.y() : -o.y()) / dir.y();
    const double tx = std::abs(dir.x()) > 1e-12 ? std::min(kNoHit, qx) : kNoHit;
    const double t = std::abs(dir.y()) > 1e-12 ? std::min(tx, qy) : tx;
    return std::max(0.0, t);
}

// ray_box_inside for each of n directions: out[k] for dirs[k], the same doubles.
// On x86-64 two beams at a time in SSE2 registers, the choices made by masks.
inline void ray_box_inside_each(const Vec2& o, const Vec2* dirs, int n, double w, double h, double* out) {
    int k = 0;
#if defined(__SSE2__)
    const __m128d zero = _mm_setzero_pd(), inf = _mm_set1_pd(kNoHit), tiny = _mm_set1_pd(1e-12);
    const __m128d sign = _mm_set1_pd(-0.0);
    const __m128d ahead_x = _mm_set1_pd(w - o.x()), behind_x = _mm_set1_pd(-o.x());
    const __m128d ahead_y = _mm_set1_pd(h - o.y()), behind_y = _mm_set1_pd(-o.y());
    auto select = [](__m128d mask, __m128d yes, __m128d no) { return _mm_or_pd(_mm_and_pd(mask, yes), _mm_andnot_pd(mask, no)); };
    for (; k + 1 < n; k += 2) {
        const __m128d a = _mm_loadu_pd(dirs[k].data()), b = _mm_loadu_pd(dirs[k + 1].data());
        const __m128d dx = _mm_unpacklo_pd(a, b), dy = _mm_unpackhi_pd(a, b);
        const __m128d qx = _mm_div_pd(select(_mm_cmpgt_pd(dx, zero), ahead_x, behind_x), dx);
        const __m128d qy = _mm_div_pd(select(_mm_cmpgt_pd(dy, zero), ahead_y, behind_y), dy);
        // min_pd(x, y) is x < y ? x : y, and max_pd(x, y) is x > y ? x : y: std::min(y, x) and std::max(y, x).
        const __m128d tx = select(_mm_cmpgt_pd(_mm_andnot_pd(sign, dx), tiny), _mm_min_pd(qx, inf), inf);
        const __m128d t = select(_mm_cmpgt_pd(_mm_andnot_pd(sign, dy), tiny), _mm_min_pd(qy, tx), tx);
        _mm_storeu_pd(out + k, _mm_max_pd(t, zero));
    }
#endif
    for (; k < n; ++k) out[k] = ray_box_inside(o, dirs[k], w, h);
}

// True when the segment from p to q passes within radius of centre.
inline bool segment_touches_disc(const Vec2& p, const Vec2& q, const Vec2& centre, double radius) {
    const Vec2 d = q - p;
    const double len2 = d.squaredNorm();
    double t = len2 > 0.0 ? (centre - p).dot(d) / len2 : 0.0;
    t = std::clamp(t, 0.0, 1.0);
    return (p + t * d - centre).squaredNorm() < radius * radius;
}

// True when segments p-q and s cross.
inline bool segments_cross(const Vec2& p, const Vec2& q, const Segment& s) {
    const Vec2 d = q - p;
    const double len = d.norm();
    if (len <= 0.0) return false;
    return ray_segment(p, d / len, s) <= len;
}

}  // namespace troupe
