// A child process: started with its output appended to a log file, in a
// process group of its own (so it and everything it starts can be signalled
// at once), waited for with a timeout, killed on destruction if still running,
// and killed by the kernel when the thread that started it dies, even of
// SIGKILL (so no server or robot outlives the runner that started it).
// Used by the experiment runner and by the scenario tests.
#pragma once

#include <csignal>
#include <chrono>
#include <cstdlib>
#include <fcntl.h>
#include <string>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>
#include <vector>

namespace troupe {

class Process {
public:
    // Starts argv[0] with its output appended to log_path. The descriptors in
    // inherit (opened close-on-exec) stay open in the child under their numbers.
    Process(const std::vector<std::string>& argv, const std::string& log_path, const std::vector<int>& inherit = {}) {
        const pid_t parent = ::getpid();
        pid_ = ::fork();
        if (pid_ == 0) {
            // SIGKILL when the parent dies; if it died before this line, at once.
            ::prctl(PR_SET_PDEATHSIG, SIGKILL);
            if (::getppid() != parent) ::_exit(127);
            ::setpgid(0, 0);
            for (const int fd : inherit) ::fcntl(fd, F_SETFD, 0);
            const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
            if (fd >= 0) { ::dup2(fd, 1); ::dup2(fd, 2); }
            std::vector<char*> args;
            for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
            args.push_back(nullptr);
            ::execv(args[0], args.data());
            ::_exit(127);
        }
        if (pid_ > 0) ::setpgid(pid_, pid_);  // also here, so a signal sent at once reaches the group
    }
    ~Process() {
        if (running()) { kill_group(SIGKILL); wait_for(std::chrono::seconds(5)); }
    }
    Process(const Process&) = delete;
    Process& operator=(const Process&) = delete;

    bool running() {
        if (exited_) return false;
        int status = 0;
        if (::waitpid(pid_, &status, WNOHANG) == pid_) record(status);
        return !exited_;
    }
    void kill(int sig) { if (!exited_) ::kill(pid_, sig); }
    // Signals the child and every process it started (its process group).
    void kill_group(int sig) { if (!exited_) ::kill(-pid_, sig); }
    pid_t pid() const { return pid_; }

    // Waits up to timeout; returns the exit code, 128+signal, or -1 if still running.
    int wait_for(std::chrono::milliseconds timeout) {
        const auto until = std::chrono::steady_clock::now() + timeout;
        while (running() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(10));
        return exited_ ? code_ : -1;
    }

private:
    void record(int status) {
        exited_ = true;
        code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    pid_t pid_ = -1;
    bool exited_ = false;
    int code_ = -1;
};

}  // namespace troupe
