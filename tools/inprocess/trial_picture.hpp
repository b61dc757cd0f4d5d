// A live trial in this process drawn as troupe-view render draws a recorded
// one (tools/viewer/frame_painter.hpp), as RGB bytes: the picture behind a
// Python environment's render_mode="rgb_array".
//
// It takes the viewer's own path, so the picture is the one a recording of
// the same trial renders to: a TrialFeed (server/io/trial_feed.hpp) whose
// outlet hands each message, encoded as on the wire, to a view::Scene, which
// a FramePainter draws. The feed is no hook of the trial, so nothing is
// encoded while no frame is asked for; each frame asks it for a STATUS and a
// WORLD snapshot of the trial as it is. GEOMETRY goes at the first frame,
// and again only when the world has grown (a robot joined, a puck was added),
// since the picture needs each robot's name and each puck's colour. Behaviour
// rings come from the snapshot's behaviour names: no robot's STATE is needed.
//
// Here, not in tools/viewer: the viewer knows the wire types only, and this
// knows the Trial; tools/inprocess is where trials meet their observers. It
// is a library of its own (troupe::trial_picture), so that what links the
// in-process engine alone (troupe-run, the benchmarks) links no Cairo.
#pragma once

#include "frame_painter.hpp"
#include "scene.hpp"
#include "trial.hpp"
#include "trial_feed.hpp"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace troupe {

class TrialPicture {
public:
    static constexpr int kDefaultTrailFrames = 50;  // as troupe-view render's clips

    // Draws trial, which must outlive the picture. trail_frames (at least 1): how far back a
    // robot's trail reaches, in frames asked for (1: none). Throws std::invalid_argument below 1.
    explicit TrialPicture(const Trial& trial, int trail_frames = kDefaultTrailFrames);
    TrialPicture(const TrialPicture&) = delete;
    TrialPicture& operator=(const TrialPicture&) = delete;

    // The trial as it is now, drawn about width_px wide: the width made even, the height and the
    // world-to-pixel transform as docs/VIEWER.md ("Stills and clips") gives them. Throws
    // std::invalid_argument for a width outside 64..4096 px, naming it.
    view::RgbFrame rgb(int width_px);

private:
    // The feed's messages into the scene, as the viewer takes them off the wire.
    class SceneOutlet final : public TrialFeed::Outlet {
    public:
        SceneOutlet(const Trial& trial, view::Scene& scene) : trial_(trial), scene_(scene) {}
        void publish(const std::string& c, const troupe_lcm::world_geometry_t& m) override { take(c, m); }
        void publish(const std::string& c, const troupe_lcm::trial_status_t& m) override { take(c, m); }
        void publish(const std::string& c, const troupe_lcm::world_snapshot_t& m) override { take(c, m); }
        bool records() const override { return false; }
        void record(const std::string&, const troupe_lcm::world_snapshot_t&) override {}
        // As a recording of a trial in one process says: every robot attached, nothing refused.
        TrialFeed::DriverFacts facts() const override;
        void mark_attached(std::vector<std::uint8_t>& attached) const override { attached.assign(attached.size(), 1); }

    private:
        template <class Msg>
        void take(const std::string& channel, const Msg& msg);

        const Trial& trial_;
        view::Scene& scene_;
        std::vector<std::uint8_t> bytes_;  // the last message encoded (kept: no allocation per frame)
    };

    const Trial& trial_;
    view::Scene scene_;
    SceneOutlet outlet_;
    TrialFeed feed_;
    view::FramePainter painter_;
    std::size_t geometry_robots_ = 0, geometry_pucks_ = 0;  // the world's, when GEOMETRY last went
    bool geometry_sent_ = false;
};

}  // namespace troupe
