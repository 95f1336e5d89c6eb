#pragma once
// SamplePacer: what the sampled loop asks of a wall clock, so that one loop
// runs either as fast as the CPU allows (no pacer: every virtual run) or
// paced at the sample rate on the real clock (apps/link/Pacer.h's
// WallClockPacer, `realtime = on`). The loop knows only this interface; the
// clock, the sleeps and the scheduler live in apps/link.
//
// Timing contract. SampledLoop::onSample(k) first calls awaitSample(k),
// which returns at (or after) sample k's instant t0 + k*T_s on the wall
// clock; the loop then senses, asks the reference, checks, controls and
// records row k. The work between two awaitSample calls — the loop at
// sample k-1 and the engine's advance of the plant to t_k — is the period's
// work, due by t0 + k*T_s. The pacer's columns of row k describe sample k's
// wake-up and that period (so they are known when row k is recorded); its
// check may stop the run at sample k (an overrun with realtime.overrun =
// stop), as an interlock does.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "Interlock.h"

namespace vrths {

class SamplePacer {
public:
    virtual ~SamplePacer() = default;
    /// Blocks until sample k's instant (k = 0, 1, 2, ... in order).
    virtual void awaitSample(long k) = 0;
    /// The names of the columns it records in every row (read once).
    virtual std::vector<std::string> columnNames() const = 0;
    /// Their values for the sample last awaited into out[0..n).
    virtual void columnValues(double* out, size_t n) const = 0;
    /// A stop it asks for at sample k (time t [s]), or none.
    virtual std::optional<LoopStop> check(long k, double t) = 0;
};

}  // namespace vrths
