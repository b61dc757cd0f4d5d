#include "message_auth.hpp"

#include "input_file.hpp"

#include <sodium.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>

namespace troupe {

namespace {

void need_sodium() {
    if (sodium_init() < 0) throw std::runtime_error("libsodium could not be initialised");
}

}  // namespace

TrialSecret TrialSecret::from_file(const std::string& path) {
    struct stat st {};
    std::string text = read_input_file(path, kMaxSecretFileBytes, "the secret file", &st);
    // As ssh treats a private key: a secret others may read, or that another user owns, is no secret.
    if (st.st_uid != ::geteuid())
        throw std::runtime_error("the secret file '" + path + "' belongs to user " + std::to_string(st.st_uid) +
                                 ", not to this process's user (" + std::to_string(::geteuid()) + "); a secret is taken only from its owner's file");
    if ((st.st_mode & (S_IRWXG | S_IRWXO)) != 0) {
        char mode[8];
        std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
        throw std::runtime_error("the secret file '" + path + "' has mode " + mode +
                                 ": others than its owner may read it, so it is refused (run chmod 600 " + path + ")");
    }
    return from_text(std::move(text), "the secret in '" + path + "'");
}

TrialSecret TrialSecret::from_text(std::string text, const std::string& where) {
    need_sodium();
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' ' || text.back() == '\t')) text.pop_back();
    if (text.size() < kMinBytes)
        throw std::runtime_error(where + " is " + std::to_string(text.size()) + " bytes; at least " + std::to_string(kMinBytes) +
                                 " are needed");
    TrialSecret s;
    s.key_.assign(text.begin(), text.end());
    return s;
}

std::string TrialSecret::fresh_text() {
    need_sodium();
    unsigned char raw[32];
    randombytes_buf(raw, sizeof raw);
    char hex[2 * sizeof raw + 1];
    sodium_bin2hex(hex, sizeof hex, raw, sizeof raw);
    return std::string(hex, 2 * sizeof raw) + "\n";
}

void TrialSecret::write_fresh(const std::string& path) {
    const std::string text = fresh_text();
    // Created anew, readable by its owner only from the first byte (no window with the umask's mode).
    ::unlink(path.c_str());
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, S_IRUSR | S_IWUSR);
    if (fd < 0) throw std::runtime_error("cannot create the secret file '" + path + "': " + std::strerror(errno));
    const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
    if (::close(fd) != 0 || !ok) throw std::runtime_error("cannot write the secret file '" + path + "'");
}

SupervisorSigner::SupervisorSigner(TrialSecret secret) : secret_(std::move(secret)) {
    need_sodium();
    randombytes_buf(&sender_, sizeof sender_);
}

void TrialSecret::mac_of(const std::uint8_t* bytes, std::size_t size, std::uint8_t* out) const {
    crypto_auth_hmacsha256_state state;
    crypto_auth_hmacsha256_init(&state, key_.data(), key_.size());
    crypto_auth_hmacsha256_update(&state, bytes, size);
    crypto_auth_hmacsha256_final(&state, out);
}

bool TrialSecret::matches(const std::uint8_t* bytes, std::size_t size, const std::uint8_t* mac) const {
    std::uint8_t expected[kMacBytes];
    mac_of(bytes, size, expected);
    return crypto_verify_32(expected, mac) == 0;
}

}  // namespace troupe
