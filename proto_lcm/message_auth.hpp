// The trial's secret, and the MAC it puts on what robots and supervisors send
// (docs/PROTOCOL.md, "Authentication"): HMAC-SHA256 (libsodium) keyed with the
// secret file's text, over the message as LCM encodes it with mac_size = 0 and
// an empty mac. The message's own fields bind the MAC to one trial, step and
// robot (robot_cmd_t, detach_t), one request (attach_request_t) or one
// sender's numbered message (supervisor_cmd_t).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace troupe {

class TrialSecret {
public:
    static constexpr int kMacBytes = 32;
    static constexpr std::size_t kMinBytes = 16;

    TrialSecret() = default;  // no secret: sign() leaves MACs empty and verify() takes everything
    // Reads the key from a file (trailing whitespace dropped); throws std::runtime_error naming what is wrong.
    static TrialSecret from_file(const std::string& path);
    // The key given as text (trailing whitespace dropped); throws when shorter than kMinBytes.
    static TrialSecret from_text(std::string text, const std::string& where = "the secret");
    // A fresh random secret's text: 64 hex digits and a newline.
    static std::string fresh_text();
    // Writes a fresh random secret (fresh_text()), readable by its owner only; throws on failure.
    static void write_fresh(const std::string& path);

    bool empty() const { return key_.empty(); }

    template <class Msg>
    void sign(Msg& msg) const {
        msg.mac_size = 0;
        msg.mac.clear();
        if (empty()) return;
        msg.mac.resize(kMacBytes);
        mac_of(encoded(msg), msg.mac.data());
        msg.mac_size = kMacBytes;
    }

    // True when there is no secret, or the message's MAC is the secret's.
    template <class Msg>
    bool verify(const Msg& msg) const {
        if (empty()) return true;
        if (msg.mac_size != kMacBytes || msg.mac.size() != static_cast<std::size_t>(kMacBytes)) return false;
        Msg bare = msg;
        bare.mac_size = 0;
        bare.mac.clear();
        return matches(encoded(bare), msg.mac.data());
    }

private:
    template <class Msg>
    static std::vector<std::uint8_t> encoded(const Msg& msg) {
        std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
        msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
        return bytes;
    }
    void mac_of(const std::vector<std::uint8_t>& bytes, std::uint8_t* out) const;
    bool matches(const std::vector<std::uint8_t>& bytes, const std::uint8_t* mac) const;

    std::vector<std::uint8_t> key_;
};

// Who sends supervisor_cmd_t: a random sender id, numbers that rise with every
// message (the server refuses a number it has seen from the sender), and the MAC.
class SupervisorSigner {
public:
    explicit SupervisorSigner(TrialSecret secret = {});
    template <class Msg>
    void sign(Msg& cmd) {
        cmd.sender = sender_;
        cmd.sequence = ++sequence_;
        secret_.sign(cmd);
    }

private:
    TrialSecret secret_;
    std::int64_t sender_;
    std::int64_t sequence_ = 0;
};

}  // namespace troupe
