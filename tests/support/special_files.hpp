// The files no loader may read as a stream: a FIFO with no writer (an open of
// it blocks), /dev/zero (it never ends) and /dev/null (it is not an empty
// file). A loader given one must throw at once, naming what it reads.
#pragma once

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <string>

namespace troupe::test {

// Calls load(path) for a fresh FIFO, /dev/zero and /dev/null, and expects an Error that
// says "the <what> '<path>' is a ..., not a regular file" each time.
template <class Error, class Load>
void expect_special_files_refused(const std::string& what, Load&& load) {
    const std::string fifo = testing::TempDir() + "troupe-fifo-" + std::to_string(::getpid());
    ::unlink(fifo.c_str());
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0) << fifo;
    for (const std::string& path : {fifo, std::string("/dev/zero"), std::string("/dev/null")}) {
        try {
            load(path);
            ADD_FAILURE() << path << " was read as a " << what;
        } catch (const Error& e) {
            const std::string why = e.what();
            EXPECT_NE(why.find("the " + what + " '" + path + "' is a"), std::string::npos) << why;
            EXPECT_NE(why.find("not a regular file"), std::string::npos) << why;
        }
    }
    ::unlink(fifo.c_str());
}

}  // namespace troupe::test
