#include "Batch.h"

#include <sched.h>

#include <algorithm>
#include <atomic>
#include <exception>
#include <thread>

#include "controllers/loop/Interrupt.h"

namespace vrths {

void declareSweepParameters() {
    ParamSpec save;
    save.key = "sweep.save";
    save.type = ParamType::Choice;
    save.defaultValue = "metrics";
    save.unit = "-";
    save.help =
        "vrths sweep: what is kept: summary (results.csv, summary.md), metrics (also each case's "
        "metrics.json, config.ini), all (also its timeseries.csv)";
    save.choices = {"summary", "metrics", "all"};
    declareParameter(save);
}

int availableWorkers() {
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0) return std::max(1, CPU_COUNT(&set));
    return std::max(1, int(std::thread::hardware_concurrency()));
}

std::vector<RunResult> runCases(const std::vector<Case>& cases, int workers,
                                const std::vector<RunOutput>& outputs,
                                const std::function<void(size_t, const RunResult&)>& onDone) {
    std::vector<RunResult> results(cases.size());
    std::atomic<size_t> next{0};
    const auto work = [&] {
        for (size_t i; (i = next++) < cases.size();) {
            RunResult& r = results[i];
            if (interruptSignal() != 0) {
                r.command = commandName(cases[i].command());
                r.status = "interrupted";
                r.message = std::string("not run: interrupted by ") + interruptSignalName(interruptSignal());
            } else {
                try {
                    r = cases[i].run(i < outputs.size() ? outputs[i] : RunOutput{});
                } catch (const std::exception& e) {
                    r.command = commandName(cases[i].command());
                    r.status = "error";
                    r.message = e.what();
                }
            }
            if (onDone) onDone(i, r);
        }
    };
    const size_t n = std::min(cases.size(), size_t(workers > 0 ? workers : availableWorkers()));
    std::vector<std::thread> pool;
    for (size_t w = 1; w < n; ++w) pool.emplace_back(work);
    work();  // the calling thread is a worker too
    for (auto& t : pool) t.join();
    return results;
}

}  // namespace vrths
