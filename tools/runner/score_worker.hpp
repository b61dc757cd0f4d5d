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

// As JSON (troupe-run keys), read from the tables: "keys", every numeric world
// key and controller parameter key with its kind ("world" or "params"), unit,
// range, whether it is a whole number, its default, meaning and the algorithm
// it belongs to (null: the world's or every algorithm's), what a tuner may set;
// and "algorithms", the table of algorithms in its order, each with its name,
// title, summary, keys and the names of the values it reports.
nlohmann::json key_tables();

}  // namespace troupe::run
