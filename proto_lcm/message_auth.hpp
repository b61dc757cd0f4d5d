// The trial's secret, and the MAC it puts on what robots and supervisors send
// (docs/PROTOCOL.md, "Authentication"): HMAC-SHA256 (OpenSSL's, which uses the
// CPU's SHA instructions where there are some; libsodium for the rest) keyed with the
// secret file's text, over the message as LCM encodes it with mac_size = 0 and
// an empty mac. The message's own fields bind the MAC to one trial, step and
// robot (robot_cmd_t, detach_t), one request (attach_request_t) or one
// sender's numbered message (supervisor_cmd_t).
//
// What the server sends robots (robot_data_t, readings_bundle_t,
// trial_status_t, attach_reply_t) has no MAC field, and one would change the
// types' fingerprints: with a secret the server sends the message's LCM bytes
// (fingerprint included) followed by their 32-byte MAC (with_mac), which LCM's
// decoders pass over; a robot with the secret takes such a message only when
// exactly those 32 bytes follow it and verify (take_signed).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace troupe {

struct KeyedMac;  // the HMAC keyed once, shared by a secret's copies (message_auth.cpp)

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

    // The message's LCM bytes into bytes, followed by their MAC when there is a secret (the datagram's payload).
    template <class Msg>
    void with_mac(const Msg& msg, std::vector<std::uint8_t>& bytes) const {
        const auto size = static_cast<std::size_t>(msg.getEncodedSize());
        bytes.resize(size + (empty() ? 0 : kMacBytes));
        msg.encode(bytes.data(), 0, static_cast<int>(size));
        if (!empty()) mac_of(bytes.data(), size, bytes.data() + size);
    }

    // What a receiver makes of a payload that should carry a MAC after the message (with_mac).
    enum class Heard {
        Taken,      // decoded, and (with a secret) exactly 32 bytes followed that verify
        Unsigned,   // with a secret: a whole message and nothing after it
        BadMac,     // with a secret: other bytes after it, or a MAC that does not verify
        Garbled,    // not a message of the type
    };
    // Decodes msg from the payload; without a secret, whatever follows the message is passed over.
    template <class Msg>
    Heard take_signed(const void* data, std::size_t size, Msg& msg) const {
        int used = -1;
        try {
            used = msg.decode(data, 0, static_cast<int>(size));
        } catch (...) {
            used = -1;
        }
        if (used < 0) return Heard::Garbled;
        if (empty()) return Heard::Taken;
        const auto n = static_cast<std::size_t>(used);
        if (n == size) return Heard::Unsigned;
        const auto* bytes = static_cast<const std::uint8_t*>(data);
        if (size - n != static_cast<std::size_t>(kMacBytes) || !matches(bytes, n, bytes + n)) return Heard::BadMac;
        return Heard::Taken;
    }

    // HMAC-SHA256 of bytes with the secret (kMacBytes into out); the secret must not be empty.
    void mac_of(const std::uint8_t* bytes, std::size_t size, std::uint8_t* out) const;
    bool matches(const std::uint8_t* bytes, std::size_t size, const std::uint8_t* mac) const;

private:
    template <class Msg>
    static std::vector<std::uint8_t> encoded(const Msg& msg) {
        std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
        msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
        return bytes;
    }
    void mac_of(const std::vector<std::uint8_t>& bytes, std::uint8_t* out) const { mac_of(bytes.data(), bytes.size(), out); }
    bool matches(const std::vector<std::uint8_t>& bytes, const std::uint8_t* mac) const {
        return matches(bytes.data(), bytes.size(), mac);
    }

    std::vector<std::uint8_t> key_;
    std::shared_ptr<KeyedMac> keyed_;  // set with key_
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
