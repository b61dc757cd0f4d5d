// The server's handler of P/SUPERVISOR (heard on the trial's URL and on the
// monitor's): pause, resume, single steps, set a pose, schedule a world event,
// end the trial, send the geometry. With a trial secret every message but an
// anonymous SEND_GEOMETRY must carry a MAC and a number higher than its
// sender's last (against replays). Each command taken is answered by a STATUS.
#pragma once

#include "server_state.hpp"
#include "server_transport.hpp"
#include "trial_feed.hpp"

#include <troupe_lcm/supervisor_cmd_t.hpp>

#include <lcm/lcm-cpp.hpp>

#include <cstdint>
#include <string>
#include <unordered_map>

namespace troupe {

class SupervisorService {
public:
    SupervisorService(ServerState& state, ServerTransport& transport, TrialFeed& feed) : s_(state), net_(transport), feed_(feed) {}

    void on_supervisor(const lcm::ReceiveBuffer* rbuf, const std::string& chan);

private:
    void schedule_event(const troupe_lcm::world_event_t& wire);
    void set_pose(const troupe_lcm::supervisor_cmd_t& cmd);

    ServerState& s_;
    ServerTransport& net_;
    TrialFeed& feed_;
    // With a trial secret: the highest supervisor message number taken from each sender (against replays).
    std::unordered_map<std::int64_t, std::int64_t> sequence_;
};

}  // namespace troupe
