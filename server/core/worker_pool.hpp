// A fixed set of threads that share the work of one loop at a time: the
// caller's thread and threads-1 others take chunks of an index range until
// none is left, and the call returns when every chunk is done.
//
// Determinism is the caller's part and is easy to keep: a chunk's body may
// write only what belongs to its own indices and read only what no chunk
// writes (each robot's sensing: its readings, its noise streams, and the
// scene, which nobody writes while it runs). Which thread runs a chunk then
// changes nothing, so 1, 2 or N threads give the same result bit for bit.
//
// Waiting threads spin briefly (a step of a small team is microseconds long,
// shorter than a sleep and a wake-up) and then sleep on the generation
// counter, so an idle pool costs no CPU between trials or between steps of a
// slow lock-step round.
#pragma once

#include <atomic>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <vector>

namespace troupe {

class WorkerPool {
public:
    // threads >= 1 in all, the caller's included; 1 starts no thread and runs every loop inline.
    explicit WorkerPool(int threads);
    ~WorkerPool();
    WorkerPool(const WorkerPool&) = delete;
    WorkerPool& operator=(const WorkerPool&) = delete;

    int threads() const { return static_cast<int>(workers_.size()) + 1; }

    // Calls body(begin, end) over consecutive ranges that cover [0, count), each of
    // chunk indices (the last may be shorter), spread over the pool's threads and the
    // caller's; on one thread, or when count fits one chunk, once over the whole range.
    // Returns when all are done; rethrows the first exception a body threw.
    template <class Body>
    void parallel_for(int count, int chunk, Body&& body) {
        if (count <= 0) return;
        if (chunk < 1) chunk = 1;
        if (workers_.empty() || count <= chunk) {
            body(0, count);
            return;
        }
        using Fn = std::remove_reference_t<Body>;
        run({count, chunk, const_cast<void*>(static_cast<const void*>(&body)),
             [](void* b, int begin, int end) { (*static_cast<Fn*>(b))(begin, end); }});
    }

private:
    struct Job {
        int count = 0;
        int chunk = 1;
        void* body = nullptr;
        void (*call)(void*, int, int) = nullptr;
    };

    void run(const Job& job);
    void take_chunks();
    void worker_loop();
    void stop_workers();

    std::vector<std::thread> workers_;
    Job job_;
    std::atomic<int> next_chunk_{0};
    std::atomic<int> busy_workers_{0};
    std::atomic<std::uint64_t> generation_{0};
    std::atomic<bool> stopping_{false};
    std::mutex error_mutex_;
    std::exception_ptr error_;
};

// The number of threads "all of the machine" means: the cores this process may run on (at least 1).
int machine_threads();

}  // namespace troupe
