// The top of every troupe program: main's body runs inside run_main, so an
// exception nothing else caught (memory exhausted, an unforeseen library
// error) ends the program with "PROGRAM: what" on stderr and kExitFailure,
// never with an abort and a core dump (docs/PROTOCOL.md, "Exit statuses").
#pragma once

#include "exit_status.hpp"

#include <cstdio>
#include <exception>
#include <new>
#include <utility>

namespace troupe {

// Returns what body returns, or kExitFailure after printing why it threw.
template <class Body>
int run_main(const char* program, Body&& body) noexcept {
    try {
        try {
            return std::forward<Body>(body)();
        } catch (const std::bad_alloc&) {
            std::fprintf(stderr, "%s: out of memory\n", program);
        } catch (const std::exception& e) {
            std::fprintf(stderr, "%s: %s\n", program, e.what());
        } catch (...) {
            std::fprintf(stderr, "%s: an unexpected error (not a std::exception)\n", program);
        }
    } catch (...) {
        // what() or the print threw in turn: the status still says it failed.
    }
    return kExitFailure;
}

}  // namespace troupe
