// The server loop: a Simulation served over LCM to robot processes.
//
// Lock-step: at step k the server publishes every attached robot's readings
// stamped k, waits until each has answered with its command for k (or its
// deadline passes: it is detached and its motors stop), then steps. Real
// time: steps at wall-clock pace times speedup with each robot's latest
// command; a command older than the watchdog stops that robot. Every message
// carries the trial id; what fails to decode, names another trial or robot,
// or answers an old step is ignored and counted. docs/PROTOCOL.md is the contract.
#pragma once

#include "server_options.hpp"
#include "trial.hpp"

#include <atomic>
#include <memory>

namespace troupe {

class ArenaServer {
public:
    ArenaServer(const WorldDef& world, ServerOptions options);
    ~ArenaServer();

    // Runs the trial to its end (or until stop is set); writes the results file.
    // Returns kExitOk when the trial ended, kExitServerStopped when stopped
    // early, kExitFailure when LCM or the results file failed (exit_status.hpp).
    int run(const std::atomic<bool>& stop);

    const Trial& trial() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

}  // namespace troupe
