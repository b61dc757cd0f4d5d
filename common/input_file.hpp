// Reading a file that a user names (a world, a parameter or events file, a
// secret, a recording): only a regular file of a bounded size is taken, so
// /dev/zero, a FIFO, a terminal or a folder is a clear error at once, never
// a read until memory runs out or an open that blocks for ever.
#pragma once

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fcntl.h>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace troupe {

// The bounds troupe's inputs are read with (one place, so the docs can quote them).
inline constexpr std::uintmax_t kMaxTextFileBytes = std::uintmax_t{512} << 20;  // a world, parameter, events or experiment file
inline constexpr std::uintmax_t kMaxSecretFileBytes = 4096;                     // a trial secret

struct InputFileError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

namespace detail {

inline const char* file_kind(mode_t mode) {
    if (S_ISDIR(mode)) return "a folder";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a regular file";
}

// Opens path without blocking (a FIFO with no writer would block a plain open), checks that it is
// a regular file of at most max_bytes, and returns the descriptor (the caller closes it).
inline int open_regular_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what, struct stat& st) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
    if (fd < 0) throw InputFileError(what + " '" + path + "': cannot open: " + std::strerror(errno));
    if (::fstat(fd, &st) != 0) {
        const std::string why = std::strerror(errno);
        ::close(fd);
        throw InputFileError(what + " '" + path + "': cannot stat: " + why);
    }
    if (!S_ISREG(st.st_mode)) {
        ::close(fd);
        throw InputFileError(what + " '" + path + "' is " + detail::file_kind(st.st_mode) + ", not a regular file");
    }
    if (static_cast<std::uintmax_t>(st.st_size) > max_bytes) {
        ::close(fd);
        throw InputFileError(what + " '" + path + "' is " + std::to_string(st.st_size) + " bytes; at most " +
                             std::to_string(max_bytes) + " are read");
    }
    return fd;
}

}  // namespace detail

// Throws InputFileError naming what and path unless path is a regular file of at most max_bytes.
// For files a library opens itself (an LCM log): check first, then hand over the path.
inline void check_input_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what) {
    struct stat st {};
    ::close(detail::open_regular_file(path, max_bytes, what, st));
}

// The whole of a regular file of at most max_bytes; throws InputFileError naming what and path otherwise.
// With info, also what fstat said of the file read (its owner and mode, for a secret).
inline std::string read_input_file(const std::string& path, std::uintmax_t max_bytes, const std::string& what,
                                   struct stat* info = nullptr) {
    struct stat st {};
    const int fd = detail::open_regular_file(path, max_bytes, what, st);
    if (info) *info = st;
    std::string text;
    text.reserve(static_cast<std::size_t>(st.st_size));
    char buf[65536];
    while (true) {
        const ssize_t n = ::read(fd, buf, sizeof buf);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const std::string why = std::strerror(errno);
            ::close(fd);
            throw InputFileError(what + " '" + path + "': cannot read: " + why);
        }
        if (n == 0) break;
        text.append(buf, static_cast<std::size_t>(n));
        if (text.size() > max_bytes) {  // grew while being read
            ::close(fd);
            throw InputFileError(what + " '" + path + "' is over " + std::to_string(max_bytes) + " bytes");
        }
    }
    ::close(fd);
    return text;
}

}  // namespace troupe
