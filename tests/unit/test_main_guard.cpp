// run_main (common/main_guard.hpp), the top of every troupe program: whatever
// main's body throws ends in a message naming the program and kExitFailure,
// and what the body returns is the exit status otherwise.
#include "main_guard.hpp"

#include <gtest/gtest.h>

#include <new>
#include <stdexcept>
#include <string>

namespace {

// The status run_main returns for body, and what it printed on stderr.
template <class Body>
std::pair<int, std::string> run(Body body) {
    testing::internal::CaptureStderr();
    const int status = troupe::run_main("troupe-test", body);
    return {status, testing::internal::GetCapturedStderr()};
}

}  // namespace

TEST(MainGuard, TheBodysOwnStatusPassesThrough) {
    EXPECT_EQ(run([] { return 3; }).first, 3);
    EXPECT_EQ(run([] { return troupe::kExitOk; }).second, "");
}

TEST(MainGuard, MemoryExhaustedIsAMessageAndStatusOneNotAnAbort) {
    const auto [status, text] = run([]() -> int { throw std::bad_alloc(); });
    EXPECT_EQ(status, troupe::kExitFailure);
    EXPECT_EQ(text, "troupe-test: out of memory\n");
}

TEST(MainGuard, AnyStdExceptionIsPrintedWithTheProgramsName) {
    const auto [status, text] = run([]() -> int { throw std::length_error("a list too long for memory"); });
    EXPECT_EQ(status, troupe::kExitFailure);
    EXPECT_EQ(text, "troupe-test: a list too long for memory\n");
}

TEST(MainGuard, SomethingThatIsNoStdExceptionIsCaughtToo) {
    const auto [status, text] = run([]() -> int { throw 42; });
    EXPECT_EQ(status, troupe::kExitFailure);
    EXPECT_NE(text.find("troupe-test: an unexpected error"), std::string::npos) << text;
}
