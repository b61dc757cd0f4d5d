// What the world loader says of a text: the error message, or "" when it
// loads; and the check every loader test makes of it (where and what).
#pragma once

#include "world_loader.hpp"

#include <gtest/gtest.h>

#include <string>

namespace troupe::test {

inline std::string world_error_of(const std::string& text, const std::string& file = "bad.yaml") {
    try {
        load_world_text(text, file);
    } catch (const WorldFileError& e) {
        return e.what();
    }
    return "";
}

inline void expect_world_error(const std::string& text, const std::string& where, const std::string& what) {
    const std::string msg = world_error_of(text);
    EXPECT_NE(msg.find(where), std::string::npos) << "message: " << msg;
    EXPECT_NE(msg.find(what), std::string::npos) << "message: " << msg;
}

}  // namespace troupe::test
