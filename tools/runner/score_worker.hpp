// troupe-run score: many in-process trials for a program that wants their
// scores and not their folders (a tuner). One JSON object per line on stdin
// names a trial; one JSON object per line on stdout answers it, in order.
// Nothing is written to disk. docs/TUNING.md, "The worker", has the fields.
#pragma once

#include <nlohmann/json.hpp>

#include <iosfwd>

namespace troupe::run {

// Runs the trial a request names and returns its answer; throws
// std::invalid_argument (or a file error) naming what is wrong with it.
nlohmann::json score_trial(const nlohmann::json& request);

// Answers every line of in on out until in ends; a bad line is answered with
// {"id": ..., "error": "..."} and the worker goes on. Returns the number of errors.
int serve_scores(std::istream& in, std::ostream& out);

// Every numeric world key and controller parameter key with its kind ("world"
// or "params"), unit, range, whether it is a whole number, its default and
// meaning, as JSON (troupe-run keys): what a tuner may set, read from the tables.
nlohmann::json key_tables();

}  // namespace troupe::run
