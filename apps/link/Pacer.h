#pragma once
// WallClockPacer: the sampled loop paced at the wall clock (`realtime = on`),
// the SamplePacer of controllers/loop/SamplePacer.h.
//
// Clock and sleeps. t0 is CLOCK_MONOTONIC when sample 0 is awaited; sample
// k's instant is s_k = t0 + round(k T_s) in whole nanoseconds (so the
// schedule never drifts, whatever happened before), and awaitSample(k)
// sleeps with clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, s_k) unless
// s_k has passed. Per sample k >= 1 (row k of timeseries.csv) [s]:
//   wake_lateness  w_k = wake-up time - s_k                     (>= 0)
//   compute_time   c_k = e_k - wake-up time of sample k-1, the period's work
//                  (the loop at sample k-1 and the plant's advance to t_k),
//                  e_k the time awaitSample(k) was entered
//   slack          d_k = s_k - e_k       (< 0: an overrun, the work passed its deadline)
// Row 0 has no period before it: its three values are 0 and are not counted.
// overruns = samples with d_k < 0; missed samples = samples with w_k >= T_s
// (their whole slot passed before the loop could take them; an absolute
// schedule then runs the samples after an overrun back to back until it
// has caught up, it never skips one). realtime.overrun = stop: check() of
// the first overrunning sample returns the interlock realtime.overrun (that
// row is recorded, the previous command held, exit 3).
//
// Priority. realtime.priority > 0 asks for SCHED_FIFO at that priority for
// the calling thread (the one that runs the loop; the CSV writer thread
// stays where it is) and mlockall(MCL_CURRENT | MCL_FUTURE); what the system
// granted or refused, and why, is in outcome() and in metrics.json. The
// pacer gives both back (the previous policy, munlockall) when destroyed.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "DurationHistogram.h"
#include "LinkParams.h"
#include "controllers/loop/SamplePacer.h"
#include "models/Json.h"

namespace vrths {

/// CLOCK_MONOTONIC now [ns] and [s].
int64_t monotonicNanoseconds();
double monotonicSeconds();

/// What realtime.priority asked the system for and what it got.
struct SchedulingOutcome {
    long requested = 0;         ///< realtime.priority (0: nothing asked)
    bool fifo = false;          ///< SCHED_FIFO granted
    bool memoryLocked = false;  ///< mlockall granted
    std::string policy;         ///< the thread's policy during the run ("SCHED_FIFO 80", "SCHED_OTHER")
    std::vector<std::string> refusals;  ///< one line per refusal, with the system's reason
};

/// The columns of row k the pacer records (names in SamplePacer order).
extern const char* const kPacerColumns[3];  ///< wake_lateness, compute_time, slack

class WallClockPacer : public SamplePacer {
public:
    /// Ts: the sample period [s]. Asks for the priority at once (from the
    /// thread that will run the loop).
    WallClockPacer(double Ts, const RealtimeParams& params);
    ~WallClockPacer() override;
    WallClockPacer(const WallClockPacer&) = delete;
    WallClockPacer& operator=(const WallClockPacer&) = delete;

    void awaitSample(long k) override;
    std::vector<std::string> columnNames() const override;
    void columnValues(double* out, size_t n) const override;
    std::optional<LoopStop> check(long k, double t) override;

    const SchedulingOutcome& outcome() const { return m_outcome; }
    long overruns() const { return m_overruns; }
    long missedSamples() const { return m_missed; }
    const DurationHistogram& lateness() const { return m_lateness; }
    const DurationHistogram& compute() const { return m_compute; }
    const DurationHistogram& slack() const { return m_slack; }
    /// metrics.json's "realtime" object.
    JsonObject metrics() const;

private:
    int64_t scheduledAt(long k) const;

    double m_Ts;
    RealtimeParams m_params;
    SchedulingOutcome m_outcome;
    int m_previousPolicy = 0;
    int m_previousPriority = 0;
    int64_t m_t0 = 0;
    int64_t m_lastWake = 0;
    double m_w = 0, m_c = 0, m_d = 0;  // the values of the sample last awaited [s]
    long m_awaited = 0;
    long m_overruns = 0, m_missed = 0;
    DurationHistogram m_lateness, m_compute, m_slack;
};

}  // namespace vrths
