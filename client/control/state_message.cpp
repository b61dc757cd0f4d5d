#include "state_message.hpp"

namespace troupe::client {

namespace {
std::int32_t rgb_or_zero(std::optional<PuckColour> c) { return c ? rgb_of(*c) : 0; }
}  // namespace

void encode_state(const Controller& controller, const troupe_lcm::header_t& header, troupe_lcm::robot_state_t& out) {
    const Decision& d = controller.last();
    const Algorithm& a = controller.algorithm();
    out.header = header;
    out.algorithm = a.name();
    out.behaviour = std::string(name_of(d.behaviour));
    out.network_row = d.network_row;
    out.obstacle = d.conditions.obstacle;
    out.puck = d.conditions.puck;
    out.puck_color = rgb_or_zero(d.conditions.det);
    out.grasping = d.conditions.grasping;
    out.break_beam = d.conditions.break_beam;
    out.inside_home = d.conditions.inside_home;
    out.carried_color = rgb_or_zero(d.carried);
    const auto& names = a.definition().values;
    out.values_count = static_cast<std::int32_t>(names.size());
    out.value_names.assign(names.begin(), names.end());
    out.values.assign(names.size(), 0.0);
    a.report(out.values);
}

}  // namespace troupe::client
