#include "worker_pool.hpp"

#include <sched.h>

namespace troupe {

namespace {

// Some tens of microseconds of polling before a thread sleeps: longer than a
// small team's step, much shorter than the wait between lock-step rounds.
constexpr int kSpinsBeforeSleep = 4000;

inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
    __builtin_ia32_pause();
#endif
}

}  // namespace

int machine_threads() {
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0) {
        const int n = CPU_COUNT(&set);
        if (n > 0) return n;
    }
    const unsigned hw = std::thread::hardware_concurrency();
    return hw > 0 ? static_cast<int>(hw) : 1;
}

WorkerPool::WorkerPool(int threads) {
    try {
        for (int k = 1; k < threads; ++k) workers_.emplace_back([this] { worker_loop(); });
    } catch (...) {  // the system gave fewer threads: stop those started, then say so
        stop_workers();
        throw;
    }
}

WorkerPool::~WorkerPool() { stop_workers(); }

void WorkerPool::stop_workers() {
    stopping_.store(true, std::memory_order_release);
    generation_.fetch_add(1, std::memory_order_acq_rel);
    generation_.notify_all();
    for (std::thread& t : workers_) t.join();
}

void WorkerPool::take_chunks() {
    const int chunks = (job_.count + job_.chunk - 1) / job_.chunk;
    for (;;) {
        const int k = next_chunk_.fetch_add(1, std::memory_order_relaxed);
        if (k >= chunks) return;
        const int begin = k * job_.chunk;
        const int end = begin + job_.chunk < job_.count ? begin + job_.chunk : job_.count;
        try {
            job_.call(job_.body, begin, end);
        } catch (...) {
            const std::lock_guard<std::mutex> lock(error_mutex_);
            if (!error_) error_ = std::current_exception();
        }
    }
}

void WorkerPool::run(const Job& job) {
    job_ = job;
    next_chunk_.store(0, std::memory_order_relaxed);
    busy_workers_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);  // publishes job_ to the workers
    generation_.notify_all();
    take_chunks();
    for (int spin = 0; busy_workers_.load(std::memory_order_acquire) != 0; ++spin) {
        if (spin < kSpinsBeforeSleep) {
            cpu_relax();
        } else {
            const int busy = busy_workers_.load(std::memory_order_acquire);
            if (busy != 0) busy_workers_.wait(busy, std::memory_order_acquire);
        }
    }
    if (error_) {
        std::exception_ptr e = error_;
        error_ = nullptr;
        std::rethrow_exception(e);
    }
}

void WorkerPool::worker_loop() {
    // Generation 0 is the pool's birth: a thread that starts late must still take the first
    // job (reading the counter here could already see it, and the job would wait for it forever).
    std::uint64_t seen = 0;
    for (;;) {
        std::uint64_t now = generation_.load(std::memory_order_acquire);
        for (int spin = 0; now == seen; ++spin) {
            if (spin < kSpinsBeforeSleep) cpu_relax();
            else generation_.wait(seen, std::memory_order_acquire);
            now = generation_.load(std::memory_order_acquire);
        }
        seen = now;
        if (stopping_.load(std::memory_order_acquire)) return;
        take_chunks();
        if (busy_workers_.fetch_sub(1, std::memory_order_acq_rel) == 1) busy_workers_.notify_one();
    }
}

}  // namespace troupe
