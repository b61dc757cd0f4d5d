// Box2D 2.4 times every step, every island it solves and every time of impact
// with gettimeofday, only to fill the b2Profile its testbed shows. troupe never
// reads that profile (its own phase timings are StepProfile's), and at about
// 30 ns a reading those clocks were 13 % of an env1 step and 7 % of a step of
// 1,024 robots on one thread (perf, docs/PERFORMANCE.md).
//
// box2d_timers.cpp gives b2Timer's three members bodies that read no clock, so
// every b2Profile field and Box2D's time-of-impact timings read 0. libbox2d
// calls them through its procedure linkage table, and a program that defines
// them exports its definitions, so the library's calls land on them: the same
// way a program replaces operator new for libstdc++. Nothing Box2D computes
// depends on a timer; the trials' hashes are unchanged.
//
// A program gets the definitions by linking troupe_core: the Simulation calls
// quiet_box2d_timers(), which pulls box2d_timers.cpp out of the archive.
// Box2DTimers.ReadNoClockInAStep checks that they took effect. They do not
// where libbox2d binds its own calls (linked -Bsymbolic-functions, or built
// with hidden visibility), nor in a Python process that loaded libbox2d for
// another module first: there its own timers run, every result the same and
// the step slower, and that test fails to say so. A static libbox2d.a would
// clash with them at link time, loudly (Debian ships none).
#pragma once

namespace troupe {

// Does nothing; its call keeps box2d_timers.cpp in every program that steps a world.
void quiet_box2d_timers();

}  // namespace troupe
