// The client side of the troupe protocol for one robot, in the spirit of
// libplayerc: attach to a named robot, receive each step's complete device
// readings, send the step's command, detach.
//
// A RobotLink shares the process's LCM instances (ClientLanes) with any other
// links of the same process; whoever owns them calls ClientLanes::handle()
// and then asks each link whether fresh readings arrived. Readings are what the robot's own
// devices give (laser, blobfinder, GPS, gripper, odometry); nothing else.
#pragma once

#include "channels.hpp"
#include "client_lanes.hpp"
#include "command_bundle.hpp"
#include "device_proxies.hpp"
#include "message_auth.hpp"
#include "retransmit_timer.hpp"

#include <lcm/lcm-cpp.hpp>
#include <troupe_lcm/robot_cmd_t.hpp>
#include <troupe_lcm/robot_data_t.hpp>

#include <chrono>
#include <cstdint>
#include <string>

namespace troupe::client {

struct LinkOptions {
    std::string channel_prefix = std::string(kDefaultChannelPrefix);
    std::string robot;             // robot name from the world file
    int silence_timeout_ms = 2000; // no data for this long: the server is gone or has restarted
    TrialSecret secret;            // empty: send no MACs; else sign attach requests, commands and detaches with it
    // With a secret: how long refusals of the request's MAC are taken for someone else's doing
    // (an unsigned request with this robot's nonce) before the link gives up, a request period
    // (250 ms) short of it (its secret is then the wrong one).
    int attach_timeout_ms = 10000;
    // Ask for this robot's readings in bundles with the process's other robots (attach on
    // <prefix>/ATTACH_BUNDLED; docs/PROTOCOL.md, "Bundled readings"); only on a data lane, read by a BundleReader.
    bool bundled = false;
    // Lock-step: the command again when the next step has not come within the retransmission timeout
    // (retransmit_timer.hpp): from the measured waits for the next step, at least resend_min_us, at most
    // resend_ms (also the timeout before the first measurement), doubled for each copy.
    int resend_ms = 100;
    int resend_min_us = 20000;  // a backstop: the server's copies come first (docs/PROTOCOL.md, "Lost datagrams")
};

// With a secret: the server's messages a link dropped (docs/PROTOCOL.md, "Signed server messages").
struct ServerMessageDrops {
    std::int64_t unsigned_messages = 0;  // no MAC: a server without the secret, or a forger
    std::int64_t bad_mac = 0;            // a MAC that does not verify (or not exactly 32 bytes of one)
    std::int64_t replayed = 0;           // signed, but of another trial, robot or attachment, or older than one taken

    // Whether a message of the server, as take_signed heard it, is taken; what is not is counted.
    bool taken(TrialSecret::Heard heard) {
        switch (heard) {
            case TrialSecret::Heard::Taken: return true;
            case TrialSecret::Heard::Unsigned: ++unsigned_messages; return false;
            case TrialSecret::Heard::BadMac: ++bad_mac; return false;
            case TrialSecret::Heard::Garbled: return false;
        }
        return false;
    }
};

enum class LinkState {
    Detached,   // not attached (yet, or any more)
    Attaching,  // request sent, no reply yet
    Attached,   // readings flow
    Refused,    // the server refused the attach (unknown robot, trial over): see error()
    Finished,   // the trial ended
};

class RobotLink {
public:
    RobotLink(ClientLanes& lanes, LinkOptions options);
    RobotLink(const RobotLink&) = delete;
    RobotLink& operator=(const RobotLink&) = delete;

    // Sends an attach request, with a nonce of its own, now and again every 250 ms until answered.
    void start_attach();
    // Keeps the attach handshake going and notices a silent server; call often.
    void tick();

    LinkState state() const { return state_; }
    const std::string& error() const { return error_; }
    bool lockstep() const { return lockstep_; }
    std::int64_t trial_id() const { return trial_id_; }
    double time_step_s() const { return time_step_s_; }
    // The home region from the attach reply (world frame, metres).
    struct Home { double x_min_m = 0, x_max_m = 0, y_min_m = 0, y_max_m = 0; };
    const Home& home() const { return home_; }
    // The home regions besides home() (none in most worlds).
    const std::vector<Home>& extra_homes() const { return extra_homes_; }

    // True once per new step of readings; the readings stay valid until the next step arrives.
    bool take_readings();
    const troupe_lcm::robot_data_t& readings() const { return data_; }
    const std::string& robot() const { return opt_.robot; }
    // Readings for this robot, as decoded from its DATA or from a bundle: taken (by swap) when they are
    // this attachment's next step, else left as they are.
    void take_data(troupe_lcm::robot_data_t& msg);
    // Commands sent on the command lane go into this bundle (flushed by its owner) instead of a datagram each.
    void bundle_commands(CommandBundle& bundle) { commands_ = &bundle; }
    // What this link dropped of the server's messages (with a secret; all 0 without).
    const ServerMessageDrops& drops() const { return drops_; }
    // Milliseconds since the last readings (or since attaching).
    std::int64_t silent_ms() const;
    // How long until tick() has something to do for this link's command (a resend); a long time when nothing is pending.
    std::chrono::microseconds wake_in() const;
    // Lock-step: commands sent again because no next step came in time (not counting answers to a repeated DATA).
    std::int64_t commands_resent() const { return commands_resent_; }

    // Sends the command answering the current readings; behaviour names what
    // produced it, for the trial's record ("" to say nothing).
    void send(const Command& command, const std::string& behaviour = "");
    void detach(const std::string& reason);
    // Where this robot's STATE goes: the state lane of the attach reply, or the base URL.
    lcm::LCM& state_lcm() { return *state_lcm_; }
    // Whether the attach reply says anyone hears STATE (on lanes: only when the server records or mirrors).
    bool state_wanted() const { return state_wanted_; }

private:
    void on_reply(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    void on_data(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    void on_detach(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    void on_status(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
    void send_request();
    // A timer with no round trip measured yet, within the options' bounds.
    RetransmitTimer fresh_timer() const;
    // Lock-step, attached, the current step answered and the next not yet here.
    bool awaiting_next_step() const;

    ClientLanes& lanes_;
    lcm::LCM& lcm_;  // the base URL's
    lcm::LCM* command_lcm_;  // where CMD goes: the reply's command lane, or the base
    lcm::LCM* state_lcm_;
    bool state_wanted_ = true;
    LinkOptions opt_;
    LinkState state_ = LinkState::Detached;
    std::string error_;
    std::int64_t client_nonce_;  // the attachment's: drawn afresh for each (docs/PROTOCOL.md, "Attach")
    std::string mac_refusal_;    // with a secret: the reason of a refusal of the request's MAC, heard while attaching
    std::int64_t unsigned_replies_ = 0;  // with a secret: replies to this attachment's requests that carried no MAC
    std::int64_t status_step_ = -1;      // with a secret: the step of the newest STATUS taken (older ones are replays)
    ServerMessageDrops drops_;
    std::int64_t trial_id_ = 0;
    bool lockstep_ = true;
    double time_step_s_ = 0.1;
    Home home_;
    std::vector<Home> extra_homes_;
    troupe_lcm::robot_data_t data_{};
    troupe_lcm::robot_data_t incoming_{};  // DATA as decoded, before take_data()
    std::int64_t last_step_ = -1;
    std::int64_t first_step_ = 0;      // the reply's step: the first DATA of the attachment
    std::int64_t answered_step_ = -1;  // step of the last command sent
    bool fresh_ = false;
    std::chrono::steady_clock::time_point last_heard_{}, last_request_{}, attach_started_{}, first_mac_refusal_{},
        first_unsigned_reply_{};
    std::string cmd_channel_;
    troupe_lcm::robot_cmd_t cmd_{};
    CommandBundle* commands_ = nullptr;
    RetransmitTimer resend_timer_;
    std::chrono::steady_clock::time_point sent_at_{}, resend_due_{};
    int copies_ = 0;      // copies of the current command sent after the first (Karn: no sample then)
    int own_copies_ = 0;  // of them, those its own timer sent (at most kOwnCopies a step)
    std::int64_t commands_resent_ = 0;
};

// The wire's gripper_cmd_t action for a proxy command.
std::int8_t wire_action(GripperCommand g);

// Opens LCM at url ("" = default) and fails with a clear message when it cannot.
bool lcm_ok(lcm::LCM& lcm, const std::string& url, const std::string& program);

}  // namespace troupe::client
