// The trial secret's MACs (proto_lcm/message_auth.hpp).
#include "message_auth.hpp"

#include <troupe_lcm/readings_bundle_t.hpp>
#include <troupe_lcm/robot_cmd_t.hpp>
#include <troupe_lcm/robot_data_t.hpp>
#include <troupe_lcm/supervisor_cmd_t.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;
using troupe::TrialSecret;

namespace {

// A file of this test process's own (release and sanitizer builds may run side by side).
std::string scratch(const std::string& name) {
    return (fs::temp_directory_path() / ("troupe-auth-" + std::to_string(::getpid()) + "-" + name)).string();
}

// Writes text as a secret file is kept: readable by its owner only.
std::string write_secret(const std::string& name, const std::string& text) {
    const std::string path = scratch(name);
    ::unlink(path.c_str());
    std::ofstream(path) << text;
    ::chmod(path.c_str(), 0600);
    return path;
}

// The message TrialSecret::from_file refuses path with ("" when it takes it).
std::string refusal_of(const std::string& path) {
    try {
        TrialSecret::from_file(path);
    } catch (const std::runtime_error& e) {
        return e.what();
    }
    return "";
}

std::string hex_of(const std::uint8_t* bytes, std::size_t size) {
    static const char* digits = "0123456789abcdef";
    std::string hex;
    for (std::size_t k = 0; k < size; ++k) {
        hex += digits[bytes[k] >> 4];
        hex += digits[bytes[k] & 15];
    }
    return hex;
}
std::string hex_of(const std::vector<std::uint8_t>& bytes) { return hex_of(bytes.data(), bytes.size()); }

template <class Msg>
std::vector<std::uint8_t> lcm_bytes(const Msg& msg) {
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(msg.getEncodedSize()));
    msg.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    return bytes;
}

// The worked example of docs/PROTOCOL.md ("Signed server messages, byte for byte").
const std::string kExampleSecretFile = "troupe worked example secret\n";
const std::string kExampleCommandHex =
    "3616be6b66e9b0f1" "0000000000000001" "0000000000000002" "00000003" "723100" "3fd0000000000000" "0000000000000000" "00"
    "00000003" "676f00" "0000";
const std::string kExampleCommandMacHex = "3d8fdca98f77886fae3cf28a129890c80836d8192d6e623bb452af892a24a6bf";
const std::string kExampleDataHex =
    "50692a26943e2181" "0000000000000001" "0000000000000002" "00000003" "723100" "3fc999999999999a" + std::string(2 * 127, '0');
const std::string kExampleDataMacHex = "6fe2b3ddb90221865c6f20a6bb11480008ae445bd4c20a2f2dbdae76148f8ecd";

troupe_lcm::robot_cmd_t example_command() {
    troupe_lcm::robot_cmd_t cmd{};
    cmd.header = {1, 2, "r1"};
    cmd.position2d.vx_mps = 0.25;
    cmd.behaviour = "go";
    return cmd;
}

troupe_lcm::robot_data_t example_data() {
    troupe_lcm::robot_data_t data{};
    data.header = {1, 2, "r1"};
    data.sim_time_s = 0.2;
    return data;
}

troupe_lcm::robot_cmd_t a_command() {
    troupe_lcm::robot_cmd_t cmd{};
    cmd.header = {42, 7, "robot1"};
    cmd.position2d.vx_mps = 0.3;
    cmd.behaviour = "random_walk";
    return cmd;
}

}  // namespace

TEST(TrialSecret, ASignedMessageVerifiesAndAnyChangeToItDoesNot) {
    TrialSecret::write_fresh(scratch("a"));
    const TrialSecret secret = TrialSecret::from_file(scratch("a"));
    troupe_lcm::robot_cmd_t cmd = a_command();
    secret.sign(cmd);
    EXPECT_EQ(cmd.mac_size, 32);
    EXPECT_TRUE(secret.verify(cmd));
    for (auto change : std::vector<void (*)(troupe_lcm::robot_cmd_t&)>{
             [](troupe_lcm::robot_cmd_t& c) { c.header.step += 1; },     // another step: a replay
             [](troupe_lcm::robot_cmd_t& c) { c.header.trial_id += 1; },  // another trial
             [](troupe_lcm::robot_cmd_t& c) { c.header.robot = "robot2"; },
             [](troupe_lcm::robot_cmd_t& c) { c.position2d.vx_mps = 1.0; },
             [](troupe_lcm::robot_cmd_t& c) { c.mac[5] ^= 1; }}) {
        troupe_lcm::robot_cmd_t changed = cmd;
        change(changed);
        EXPECT_FALSE(secret.verify(changed));
    }
    troupe_lcm::robot_cmd_t unsigned_cmd = a_command();
    EXPECT_FALSE(secret.verify(unsigned_cmd));
    EXPECT_TRUE(TrialSecret{}.verify(unsigned_cmd)) << "without a secret everything is taken";
}

TEST(TrialSecret, AnotherSecretsMacDoesNotVerify) {
    TrialSecret::write_fresh(scratch("b1"));
    TrialSecret::write_fresh(scratch("b2"));
    troupe_lcm::robot_cmd_t cmd = a_command();
    TrialSecret::from_file(scratch("b1")).sign(cmd);
    EXPECT_FALSE(TrialSecret::from_file(scratch("b2")).verify(cmd));
}

// The key is the file's text without trailing whitespace, and the MAC is plain HMAC-SHA256 over
// the LCM encoding with an empty mac: the expected value below was computed with Python's hmac
// and lcm-gen's Python types (what the Python SDK does), so both sides agree.
TEST(TrialSecret, TheMacIsHmacSha256OfTheEncodingAsPythonComputesIt) {
    write_secret("c1", "0123456789abcdef0123456789abcdef\n");
    write_secret("c2", "0123456789abcdef0123456789abcdef");
    troupe_lcm::robot_cmd_t one = a_command(), two = a_command();
    TrialSecret::from_file(scratch("c1")).sign(one);
    TrialSecret::from_file(scratch("c2")).sign(two);
    EXPECT_EQ(one.mac, two.mac);
    std::string hex;
    for (std::uint8_t byte : one.mac) {
        static const char* digits = "0123456789abcdef";
        hex += digits[byte >> 4];
        hex += digits[byte & 15];
    }
    EXPECT_EQ(hex, "f086076c804da576756acd408b6a3e3cc2a88f399aecf88a7fbdf676b6b53b52");
}

TEST(TrialSecret, AShortOrMissingSecretIsAClearError) {
    write_secret("short", "tooshort\n");
    try {
        TrialSecret::from_file(scratch("short"));
        FAIL() << "a secret of 8 bytes was taken";
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("8 bytes; at least 16"), std::string::npos) << e.what();
    }
    EXPECT_THROW(TrialSecret::from_file(scratch("no-such-file")), std::runtime_error);
}

TEST(TrialSecret, AFreshSecretIsReadableByItsOwnerOnlyAndNewEachTime) {
    TrialSecret::write_fresh(scratch("d1"));
    TrialSecret::write_fresh(scratch("d2"));
    struct stat st {};
    ASSERT_EQ(::stat(scratch("d1").c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u);
    std::ifstream a(scratch("d1")), b(scratch("d2"));
    std::string ka, kb;
    a >> ka;
    b >> kb;
    EXPECT_EQ(ka.size(), 64u);
    EXPECT_NE(ka, kb);
}

TEST(SupervisorSigner, NumbersRiseAndEverySignedMessageVerifies) {
    TrialSecret::write_fresh(scratch("e"));
    const TrialSecret secret = TrialSecret::from_file(scratch("e"));
    troupe::SupervisorSigner signer(secret);
    troupe_lcm::supervisor_cmd_t a{}, b{};
    signer.sign(a);
    signer.sign(b);
    EXPECT_EQ(a.sender, b.sender);
    EXPECT_LT(a.sequence, b.sequence);
    EXPECT_TRUE(secret.verify(a));
    EXPECT_TRUE(secret.verify(b));
}

// /dev/zero was read until memory ran out, and a FIFO blocked for ever.
TEST(TrialSecret, AFifoADeviceOrAnOversizedFileIsRefusedAtOnce) {
    const std::string fifo = scratch("fifo");
    ::unlink(fifo.c_str());
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    EXPECT_NE(refusal_of(fifo).find("the secret file '" + fifo + "' is a FIFO, not a regular file"), std::string::npos) << refusal_of(fifo);
    EXPECT_NE(refusal_of("/dev/zero").find("'/dev/zero' is a character device"), std::string::npos) << refusal_of("/dev/zero");
    EXPECT_NE(refusal_of("/dev/null").find("'/dev/null' is a character device"), std::string::npos);
    const std::string big = write_secret("big", std::string(5000, 'k'));
    EXPECT_NE(refusal_of(big).find("is 5000 bytes; at most 4096 are read"), std::string::npos) << refusal_of(big);
    ::unlink(fifo.c_str());
}

// As ssh refuses a private key others can read: a secret readable by the group or the world is no secret.
TEST(TrialSecret, ASecretOthersMayReadIsRefusedWithTheChmodThatMendsIt) {
    const std::string path = write_secret("open", "0123456789abcdef0123456789abcdef\n");
    EXPECT_EQ(refusal_of(path), "");
    for (const mode_t mode : {0644, 0640, 0604, 0660, 0602}) {
        ASSERT_EQ(::chmod(path.c_str(), mode), 0);
        char octal[8];
        std::snprintf(octal, sizeof octal, "%04o", static_cast<unsigned>(mode));
        const std::string why = refusal_of(path);
        EXPECT_NE(why.find("the secret file '" + path + "' has mode " + octal), std::string::npos) << why;
        EXPECT_NE(why.find("(run chmod 600 " + path + ")"), std::string::npos) << why;
    }
    ASSERT_EQ(::chmod(path.c_str(), 0400), 0);
    EXPECT_EQ(refusal_of(path), "") << "read-only for its owner is fine";
}

// A file another user owns is refused even with mode 0600 (root's own files, seen by a non-root test, are the case at hand).
TEST(TrialSecret, ASecretOwnedByAnotherUserIsRefused) {
    if (::geteuid() == 0) {
        const std::string path = write_secret("theirs", "0123456789abcdef0123456789abcdef\n");
        ASSERT_EQ(::chown(path.c_str(), 65534, 65534), 0);
        const std::string why = refusal_of(path);
        EXPECT_NE(why.find("belongs to user 65534, not to this process's user (0)"), std::string::npos) << why;
    } else {
        // /etc/passwd is root's, and world-readable: the owner is what is refused first.
        EXPECT_NE(refusal_of("/etc/passwd").find("belongs to user 0"), std::string::npos) << refusal_of("/etc/passwd");
    }
}

// The document's worked example for a command: the bytes the MAC is taken over (mac_size = 0, no
// mac) and the MAC, from the secret file's bytes less the trailing newline.
TEST(WorkedExample, TheCommandsBytesAndMacAreTheDocuments) {
    const TrialSecret secret = TrialSecret::from_text(kExampleSecretFile);
    troupe_lcm::robot_cmd_t cmd = example_command();
    EXPECT_EQ(hex_of(lcm_bytes(cmd)), kExampleCommandHex);
    secret.sign(cmd);
    EXPECT_EQ(hex_of(cmd.mac), kExampleCommandMacHex);
    // Sent, the message carries mac_size = 32 and the MAC in place of the last two bytes' 0.
    EXPECT_EQ(hex_of(lcm_bytes(cmd)), kExampleCommandHex.substr(0, kExampleCommandHex.size() - 4) + "0020" + kExampleCommandMacHex);
    // Only trailing spaces, tabs, CRs and LFs are dropped from the file's bytes; nothing else is changed.
    troupe_lcm::robot_cmd_t same = example_command(), other = example_command();
    TrialSecret::from_text("troupe worked example secret \t\r\n").sign(same);
    TrialSecret::from_text(" troupe worked example secret").sign(other);
    EXPECT_EQ(same.mac, cmd.mac);
    EXPECT_NE(other.mac, cmd.mac) << "a leading space is part of the key";
}

// The document's worked example for a DATA: the datagram's payload is the message's bytes, its
// fingerprint first, then their MAC.
TEST(WorkedExample, TheDataPayloadIsTheMessageThenItsMacAsTheDocumentSays) {
    const TrialSecret secret = TrialSecret::from_text(kExampleSecretFile);
    std::vector<std::uint8_t> payload;
    secret.with_mac(example_data(), payload);
    ASSERT_EQ(payload.size(), 166u + 32u);
    EXPECT_EQ(hex_of(payload.data(), 166), kExampleDataHex);
    EXPECT_EQ(hex_of(payload.data() + 166, 32), kExampleDataMacHex);
    // Without a secret the payload is the message alone, as ever.
    std::vector<std::uint8_t> bare;
    TrialSecret{}.with_mac(example_data(), bare);
    EXPECT_EQ(hex_of(bare), kExampleDataHex);
}

// LCM's generated C++ decoder reads a message and passes over what follows it: a client that
// knows nothing of the MAC decodes a signed DATA as before.
TEST(SignedServerMessages, TheGeneratedDecoderPassesOverTheMacAfterTheMessage) {
    const TrialSecret secret = TrialSecret::from_text(kExampleSecretFile);
    std::vector<std::uint8_t> payload;
    secret.with_mac(example_data(), payload);
    troupe_lcm::robot_data_t decoded{};
    EXPECT_EQ(decoded.decode(payload.data(), 0, static_cast<int>(payload.size())), 166);
    EXPECT_EQ(decoded.header.robot, "r1");
    EXPECT_EQ(decoded.header.step, 2);
    EXPECT_EQ(decoded.sim_time_s, 0.2);
}

TEST(SignedServerMessages, AReceiverWithTheSecretTakesOnlyAMessageFollowedByExactlyItsMac) {
    using Heard = TrialSecret::Heard;
    const TrialSecret secret = TrialSecret::from_text(kExampleSecretFile);
    std::vector<std::uint8_t> payload;
    secret.with_mac(example_data(), payload);
    troupe_lcm::robot_data_t msg{};
    EXPECT_EQ(secret.take_signed(payload.data(), payload.size(), msg), Heard::Taken);
    EXPECT_EQ(msg.header.robot, "r1");
    // The message alone: unsigned.
    EXPECT_EQ(secret.take_signed(payload.data(), 166, msg), Heard::Unsigned);
    // A MAC cut short, one byte too many, a bit of the message or of the MAC changed: a bad MAC.
    EXPECT_EQ(secret.take_signed(payload.data(), payload.size() - 1, msg), Heard::BadMac);
    std::vector<std::uint8_t> longer = payload;
    longer.push_back(0);
    EXPECT_EQ(secret.take_signed(longer.data(), longer.size(), msg), Heard::BadMac);
    for (std::size_t at : {std::size_t{20}, std::size_t{170}}) {
        std::vector<std::uint8_t> changed = payload;
        changed[at] ^= 1;
        EXPECT_EQ(secret.take_signed(changed.data(), changed.size(), msg), Heard::BadMac) << "byte " << at;
    }
    // Signed with another secret: a bad MAC.
    std::vector<std::uint8_t> other;
    TrialSecret::from_text("another secret of the same length").with_mac(example_data(), other);
    EXPECT_EQ(secret.take_signed(other.data(), other.size(), msg), Heard::BadMac);
    // Not a robot_data_t at all (another type's fingerprint, or a few bytes): garbled.
    std::vector<std::uint8_t> command;
    secret.with_mac(example_command(), command);
    EXPECT_EQ(secret.take_signed(command.data(), command.size(), msg), Heard::Garbled);
    EXPECT_EQ(secret.take_signed(payload.data(), 5, msg), Heard::Garbled);
    // Without a secret everything that decodes is taken, signed or not.
    EXPECT_EQ(TrialSecret{}.take_signed(payload.data(), payload.size(), msg), Heard::Taken);
    EXPECT_EQ(TrialSecret{}.take_signed(payload.data(), 166, msg), Heard::Taken);
}

// A bundle is signed as a whole, the robots' readings inside it with it.
TEST(SignedServerMessages, ABundleIsSignedAsAWhole) {
    using Heard = TrialSecret::Heard;
    const TrialSecret secret = TrialSecret::from_text(kExampleSecretFile);
    troupe_lcm::readings_bundle_t bundle{};
    bundle.trial_id = 1;
    bundle.step = 2;
    bundle.robots_count = 2;
    bundle.robots = {example_data(), example_data()};
    bundle.robots[1].header.robot = "r2";
    std::vector<std::uint8_t> payload;
    secret.with_mac(bundle, payload);
    troupe_lcm::readings_bundle_t heard{};
    ASSERT_EQ(secret.take_signed(payload.data(), payload.size(), heard), Heard::Taken);
    EXPECT_EQ(heard.robots[1].header.robot, "r2");
    // The second robot's name, r2 made r3: a whole bundle still, but not the one signed.
    const std::string name = "r2";
    const auto at = std::search(payload.begin(), payload.end(), name.begin(), name.end());
    ASSERT_NE(at, payload.end());
    at[1] = '3';
    EXPECT_EQ(secret.take_signed(payload.data(), payload.size(), heard), Heard::BadMac);
}
