#include "message_auth.hpp"

#include "input_file.hpp"

#include <openssl/core_names.h>
#include <openssl/evp.h>
#include <openssl/params.h>
#include <sodium.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <mutex>
#include <stdexcept>
#include <sys/stat.h>
#include <unistd.h>
#include <utility>

namespace troupe {

// The key's HMAC set up once (its inner and outer pads hashed), and set up again
// for each message from that state, which costs no more than the message's own bytes.
// A secret's copies share it (robot links, the server's rooms), so a lock keeps them apart.
struct KeyedMac {
    std::mutex lock;
    EVP_MAC* mac = nullptr;
    EVP_MAC_CTX* ctx = nullptr;

    explicit KeyedMac(const std::vector<std::uint8_t>& key) {
        mac = EVP_MAC_fetch(nullptr, "HMAC", nullptr);
        ctx = mac ? EVP_MAC_CTX_new(mac) : nullptr;
        char digest[] = "SHA256";
        const OSSL_PARAM params[] = {OSSL_PARAM_construct_utf8_string(OSSL_MAC_PARAM_DIGEST, digest, 0), OSSL_PARAM_construct_end()};
        if (!ctx || EVP_MAC_init(ctx, key.data(), key.size(), params) != 1) {
            release();
            throw std::runtime_error("OpenSSL's HMAC-SHA256 could not be set up");
        }
    }
    ~KeyedMac() { release(); }
    KeyedMac(const KeyedMac&) = delete;
    KeyedMac& operator=(const KeyedMac&) = delete;

    void release() {
        EVP_MAC_CTX_free(ctx);
        EVP_MAC_free(mac);
        ctx = nullptr;
        mac = nullptr;
    }
    void of(const std::uint8_t* bytes, std::size_t size, std::uint8_t* out) {
        const std::lock_guard<std::mutex> hold(lock);
        std::size_t written = 0;
        // A null key: the key set up at construction, again.
        if (EVP_MAC_init(ctx, nullptr, 0, nullptr) != 1 || EVP_MAC_update(ctx, bytes, size) != 1 ||
            EVP_MAC_final(ctx, out, &written, TrialSecret::kMacBytes) != 1 || written != TrialSecret::kMacBytes)
            throw std::runtime_error("OpenSSL's HMAC-SHA256 failed");
    }
};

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
    s.keyed_ = std::make_shared<KeyedMac>(s.key_);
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

void TrialSecret::mac_of(const std::uint8_t* bytes, std::size_t size, std::uint8_t* out) const { keyed_->of(bytes, size, out); }

bool TrialSecret::matches(const std::uint8_t* bytes, std::size_t size, const std::uint8_t* mac) const {
    std::uint8_t expected[kMacBytes];
    mac_of(bytes, size, expected);
    return crypto_verify_32(expected, mac) == 0;
}

}  // namespace troupe
