// One exit status for a bad command line in every troupe program: CLI11's
// own parse errors carry codes of their own (105, 106, 109, ...), while
// docs/PROTOCOL.md promises kExitUsage. --help and --version still exit 0.
#pragma once

#include "exit_status.hpp"

#include <CLI/CLI.hpp>

namespace troupe {

// Prints what CLI11 prints for the error (the message, or the help) and returns the status to exit with.
inline int cli_exit_status(const CLI::App& app, const CLI::ParseError& e) {
    const int cli = app.exit(e);
    return cli == static_cast<int>(CLI::ExitCodes::Success) ? kExitOk : kExitUsage;
}

}  // namespace troupe

// In place of CLI11_PARSE: parses argv, and on a bad command line returns kExitUsage from the caller.
#define TROUPE_CLI_PARSE(app, argc, argv)                      \
    try {                                                      \
        (app).parse((argc), (argv));                           \
    } catch (const CLI::ParseError& troupe_cli_error) {        \
        return ::troupe::cli_exit_status((app), troupe_cli_error); \
    }
