// The trial a server runs and the step it has reached, as its STATUS says: what a test
// acting as the supervisor needs before it addresses a command to the trial.
#pragma once

#include <troupe_lcm/trial_status_t.hpp>

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdint>
#include <string>

namespace troupe::test {

class StatusWatch {
public:
    explicit StatusWatch(lcm::LCM& lcm, const std::string& channel = "TROUPE/STATUS") : lcm_(lcm) {
        lcm_.subscribe(channel, &StatusWatch::on_status, this);
    }
    StatusWatch(const StatusWatch&) = delete;  // the subscription holds this object's address
    StatusWatch& operator=(const StatusWatch&) = delete;

    // Listens until a STATUS says the trial has reached `step`, or until the timeout has passed; true if it did.
    bool wait_for_step(std::int64_t step, std::chrono::milliseconds timeout = std::chrono::seconds(5)) {
        const auto until = std::chrono::steady_clock::now() + timeout;
        while (step_ < step && std::chrono::steady_clock::now() < until) lcm_.handleTimeout(20);
        return step_ >= step;
    }

    std::int64_t trial_id() const { return trial_id_; }  // 0 until a STATUS came
    std::int64_t step() const { return step_; }         // -1 until a STATUS came

private:
    void on_status(const lcm::ReceiveBuffer*, const std::string&, const troupe_lcm::trial_status_t* m) {
        trial_id_ = m->header.trial_id;
        step_ = m->header.step;
    }

    lcm::LCM& lcm_;
    std::int64_t trial_id_ = 0;
    std::int64_t step_ = -1;
};

}  // namespace troupe::test
