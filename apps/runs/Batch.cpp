#include "Batch.h"

#include <sched.h>

#include <algorithm>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include "controllers/loop/Interrupt.h"
#include "models/Config.h"

namespace vrths {

void declareSweepParameters() {
    declareParameter(ParamSpec::choice(
        "sweep.save", "metrics", {"summary", "metrics", "all"},
        "vrths sweep: what is kept: summary (results.csv, summary.md), metrics (also each case's "
        "metrics.json, config.ini), all (also its timeseries.csv)"));
}

int availableWorkers() {
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
    return std::max(1, int(std::thread::hardware_concurrency()));
}

void parallelFor(size_t n, int workers, const std::function<bool(size_t)>& task) {
    std::mutex mutex;  // next, stopped, failure
    size_t next = 0;
    bool stopped = false;
    std::exception_ptr failure;
    const auto work = [&] {
        for (;;) {
            size_t i = 0;
            {
                std::lock_guard<std::mutex> lock(mutex);
                if (stopped || interruptSignal() != 0 || next >= n) return;
                i = next++;
            }
            bool goOn = false;
            try {
                goOn = task(i);
            } catch (...) {
                std::lock_guard<std::mutex> lock(mutex);
                if (!failure) failure = std::current_exception();
            }
            if (!goOn) {
                std::lock_guard<std::mutex> lock(mutex);
                stopped = true;
                return;
            }
        }
    };
    const size_t threads = std::min(n, size_t(workers > 0 ? workers : availableWorkers()));
    std::vector<std::thread> pool;
    for (size_t w = 1; w < threads; ++w) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
}

}  // namespace vrths
