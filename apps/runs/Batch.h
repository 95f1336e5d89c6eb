#pragma once
// Many cases at once: the one thread pool of vrths (parallelFor; a Case may
// run on any thread, Run.h). The sweep (Sweep.h: `vrths sweep` in process
// and on an MPI worker rank, Python's vrths.sweep) and the tuner stand on it.

#include <cstddef>
#include <functional>

namespace vrths {

/// Declares the sweep's config keys (sweep.save; read by `vrths sweep`); idempotent.
/// Here, below the CLI, so every program's Config (and config.ini) has them.
void declareSweepParameters();

/// The number of CPUs this process may run on (its affinity mask), at least 1.
int availableWorkers();

/// Calls task(i) for i = 0..n-1 on `workers` threads (0: availableWorkers();
/// never more than n; the calling thread is one of them), each index once,
/// handed out in increasing order. Stops handing out indices once a task
/// returns false, a task throws or a stop is requested (Interrupt.h); the
/// first exception is rethrown after every thread has finished.
void parallelFor(size_t n, int workers, const std::function<bool(size_t)>& task);

}  // namespace vrths
