#include "robot_links.hpp"

namespace troupe {

void RobotLinks::add(const std::string& robot) {
    const int i = static_cast<int>(links_.size());
    Link link;
    link.data_channel = channels_.data(robot);
    links_.push_back(std::move(link));
    by_name_.emplace(robot, i);
    by_command_channel_.emplace(channels_.command(robot), i);
}

int RobotLinks::index_of(std::string_view robot) const {
    const auto it = by_name_.find(robot);
    return it == by_name_.end() ? -1 : it->second;
}

int RobotLinks::index_of_command_channel(std::string_view channel) const {
    const auto it = by_command_channel_.find(channel);
    return it == by_command_channel_.end() ? -1 : it->second;
}

bool RobotLinks::attach(int i, std::int64_t client_nonce, int lane, Clock::time_point now) {
    // awaiting_ counts the links that are attached and have not answered.
    Link& link = (*this)[i];
    const bool fresh = !link.attached || link.client_nonce != client_nonce;
    if (fresh) {
        if (!link.attached) ++attached_;
        else if (!link.answered) --awaiting_;
        link.answered = true;  // it takes part from the next round on: it owes nothing for this one
        link.answered_step = -1;
        if (link.attached) end_attachment(link);  // replaced by a new one
    }
    link.attached = true;
    link.client_nonce = client_nonce;
    link.lane = lane;
    if (lane < 0) link.bundled = false;  // bundles travel on a data lane only
    link.last_command = now;
    return fresh;
}

bool RobotLinks::has_ended(int i, std::int64_t nonce) const {
    return (*this)[i].ended_nonces.count(nonce) > 0;
}

void RobotLinks::end_attachment(Link& link) {
    if (keep_ended_nonces_) link.ended_nonces.insert(link.client_nonce);
}

void RobotLinks::detach(int i) {
    Link& link = (*this)[i];
    if (!link.attached) return;
    end_attachment(link);
    if (!link.answered) --awaiting_;
    link.attached = false;
    link.answered = false;
    --attached_;
}

void RobotLinks::begin_round() {
    awaiting_ = 0;
    for (Link& link : links_)
        if (link.attached) {
            link.answered = false;
            link.refused_in_round = 0;
            link.last_refusal.clear();
            ++awaiting_;
        }
}

void RobotLinks::answer(int i, std::int64_t step, Clock::time_point now) {
    Link& link = (*this)[i];
    if (!link.answered) --awaiting_;
    link.answered = true;
    link.answered_step = step;
    link.last_command = now;
}

void RobotLinks::refuse(int i, std::string why) {
    if (i < 0) return;
    Link& link = (*this)[i];
    ++link.refused_in_round;
    link.last_refusal = std::move(why);
}

}  // namespace troupe
