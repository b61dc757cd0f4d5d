// Writing a file so that a reader never sees half of it and a crash never
// leaves a corrupt one: to a temporary file beside the target, flushed to
// disk, then renamed over it. Results, trial records and summaries all go
// through here; so do folders copied whole (a merged trial), file by file
// with the system's own error (a full disk is "No space left on device").
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <sys/stat.h>
#include <system_error>
#include <unistd.h>
#include <vector>

namespace troupe {

// A file or folder that could not be written (a full disk, a folder that cannot be created, ...).
class FileWriteError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Throws FileWriteError naming the path when the file cannot be written.
inline void write_file_atomically(const std::string& path, const std::string& text) {
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (f == nullptr) throw FileWriteError(path + ": cannot write: " + std::strerror(errno));
    const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0 &&
                    ::fsync(::fileno(f)) == 0;
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
        const std::string why = std::strerror(errno);
        std::remove(tmp.c_str());
        throw FileWriteError(path + ": cannot write: " + why);
    }
}

// Flushes a file or folder to disk; false (with errno) when that fails.
inline bool sync_path(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) return false;
    const bool ok = ::fsync(fd) == 0;
    const int saved = errno;
    ::close(fd);
    errno = saved;
    return ok;
}

// Copies a regular file's bytes and mode to a new file `to`, flushed to disk;
// false (with errno: ENOSPC for a full disk) when that fails.
inline bool copy_file_synced(const std::filesystem::path& from, const std::filesystem::path& to) {
    const int in = ::open(from.c_str(), O_RDONLY | O_CLOEXEC);
    if (in < 0) return false;
    struct stat st {};
    const int out = ::fstat(in, &st) == 0 ? ::open(to.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, st.st_mode & 0777) : -1;
    bool ok = out >= 0;
    char buffer[65536];
    while (ok) {
        const ssize_t got = ::read(in, buffer, sizeof buffer);
        if (got < 0 && errno == EINTR) continue;
        if (got <= 0) { ok = got == 0; break; }
        for (ssize_t done = 0; ok && done < got;) {
            const ssize_t put = ::write(out, buffer + done, static_cast<std::size_t>(got - done));
            if (put < 0 && errno == EINTR) continue;
            ok = put > 0;
            if (put == 0) errno = ENOSPC;
            if (ok) done += put;
        }
    }
    ok = ok && ::fsync(out) == 0;
    int saved = errno;
    if (out >= 0 && ::close(out) != 0 && ok) {
        ok = false;
        saved = errno;
    }
    ::close(in);
    errno = saved;
    return ok;
}

// Copies the folder from to `to`, which appears whole or not at all: the copy is
// made under temporary (a name beside `to` that readers skip), every file in it
// flushed to disk, then renamed to `to` (an existing `to` is removed first).
// On failure the temporary is removed, `to` is left as it was, and
// FileWriteError names what could not be copied and why.
inline void copy_folder_atomically(const std::filesystem::path& from, const std::filesystem::path& to,
                                   const std::filesystem::path& temporary) {
    namespace fs = std::filesystem;
    auto fail = [&](const std::string& why) {
        std::error_code ignored;
        fs::remove_all(temporary, ignored);
        throw FileWriteError("cannot copy " + from.string() + " to " + to.string() + ": " + why);
    };
    std::error_code ec;
    fs::remove_all(temporary, ec);
    if (::mkdir(temporary.c_str(), 0755) != 0) fail(temporary.string() + ": " + std::strerror(errno));
    std::vector<fs::path> folders{temporary};
    for (auto it = fs::recursive_directory_iterator(from, ec); !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
        const fs::path target = temporary / fs::relative(it->path(), from);
        const fs::file_status status = it->symlink_status(ec);
        if (ec) break;
        if (fs::is_directory(status)) {
            if (::mkdir(target.c_str(), 0755) != 0) fail(target.string() + ": " + std::strerror(errno));
            folders.push_back(target);
        } else if (fs::is_regular_file(status) && !copy_file_synced(it->path(), target)) {
            fail(target.string() + ": " + std::strerror(errno));
        }
    }
    if (ec) fail(ec.message());
    for (const fs::path& folder : folders)
        if (!sync_path(folder)) fail(folder.string() + ": " + std::strerror(errno));
    fs::remove_all(to, ec);
    if (ec) fail(ec.message());
    fs::rename(temporary, to, ec);
    if (ec) fail(ec.message());
    sync_path(to.parent_path());
}

}  // namespace troupe
