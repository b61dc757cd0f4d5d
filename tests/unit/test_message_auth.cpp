// The trial secret's MACs (proto_lcm/message_auth.hpp).
#include "message_auth.hpp"

#include <troupe_lcm/robot_cmd_t.hpp>
#include <troupe_lcm/supervisor_cmd_t.hpp>

#include <gtest/gtest.h>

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
