// The exit statuses of troupe's programs, in one place: the runner, the tests
// and docs/PROTOCOL.md read them, so no number is written twice.
#pragma once

namespace troupe {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;        // LCM could not be opened, a results file could not be written, ...
inline constexpr int kExitUsage = 2;          // a bad command line, world, parameter or experiment file; an attach refused
inline constexpr int kExitServerStopped = 3;  // troupe-server: stopped by a signal before the trial ended (results marked interrupted)
inline constexpr int kExitServerSilent = 4;   // troupe-robot: no server answered, the server fell silent, or a new trial began
inline constexpr int kExitInterrupted = 130;  // troupe-run: stopped by a signal (128 + SIGINT); the trials finished are kept

}  // namespace troupe
