// b2Timer without a clock: see box2d_timers.hpp.
#include "box2d_timers.hpp"

#include <box2d/b2_timer.h>

b2Timer::b2Timer() : m_start_sec(0), m_start_usec(0) {}

void b2Timer::Reset() {}

float b2Timer::GetMilliseconds() const { return 0.0f; }

namespace troupe {

void quiet_box2d_timers() {}

}  // namespace troupe
