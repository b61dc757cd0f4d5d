// troupe-view --replay and render name a log (tools/viewer/log_index.hpp):
// a device, a FIFO or a file that is not an LCM log is refused at once, with
// its name, never read for ever or waited on.
#include "log_index.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

namespace {

// The error LogIndex gives for path, and how long it took to give it.
std::string refusal(const std::string& path, double& seconds) {
    const auto start = std::chrono::steady_clock::now();
    std::string what;
    try {
        troupe::view::LogIndex log(path, "TROUPE");
    } catch (const std::exception& e) {
        what = e.what();
    }
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return what;
}

std::string scratch(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("troupe-log-index-" + std::to_string(::getpid()) + "-" + name)).string();
}

}  // namespace

TEST(ViewerLogIndex, ADeviceOrAFifoIsRefusedAtOnce) {
    double s = 0;
    const std::string zero = refusal("/dev/zero", s);
    EXPECT_NE(zero.find("/dev/zero"), std::string::npos) << zero;
    EXPECT_NE(zero.find("character device"), std::string::npos) << zero;
    EXPECT_LT(s, 1.0);
    const std::string fifo = scratch("fifo");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    const std::string why = refusal(fifo, s);
    std::filesystem::remove(fifo);
    EXPECT_NE(why.find("FIFO"), std::string::npos) << why;
    EXPECT_LT(s, 1.0);
}

TEST(ViewerLogIndex, AFileOfZerosOrTextIsNotALog) {
    for (const auto& [name, byte] : {std::pair<const char*, char>{"zeros", '\0'}, {"text", 'x'}}) {
        const std::string path = scratch(name);
        {
            std::FILE* f = std::fopen(path.c_str(), "wb");
            ASSERT_NE(f, nullptr);
            const std::string block(1 << 20, byte);
            for (int i = 0; i < 8; ++i) std::fwrite(block.data(), 1, block.size(), f);
            std::fclose(f);
        }
        double s = 0;
        const std::string why = refusal(path, s);
        std::filesystem::remove(path);
        EXPECT_NE(why.find("not an LCM log"), std::string::npos) << why;
        EXPECT_LT(s, 1.0) << name;
    }
}

TEST(ViewerLogIndex, IndexingStopsWhenAsked) {
    // A log's first event, then 8 MB that LCM's reader would scan to the end.
    const std::string path = scratch("stop");
    {
        std::FILE* f = std::fopen(path.c_str(), "wb");
        ASSERT_NE(f, nullptr);
        const unsigned char sync[4] = {0xED, 0xA1, 0xDA, 0x01};
        std::fwrite(sync, 1, 4, f);
        const std::string block(1 << 20, '\0');
        for (int i = 0; i < 8; ++i) std::fwrite(block.data(), 1, block.size(), f);
        std::fclose(f);
    }
    const std::atomic<bool> stop{true};
    std::string why;
    try {
        troupe::view::LogIndex log(path, "TROUPE", &stop);
    } catch (const troupe::view::LogInterrupted& e) {
        why = e.what();
    }
    std::filesystem::remove(path);
    EXPECT_NE(why.find("stopped"), std::string::npos) << why;
}
