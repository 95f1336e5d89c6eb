#pragma once
// FaultInjector: the faults.* of the sampled loop, between the
// sensors and the controller and between the controller and the table.
// Every fault is off by default; then the injector is transparent.
//
// Sensor path, at sample k, after the sensor noise (sensors.*_rms scaled by
// faults.noise_scale):
//   1. stuck:   from the first sample with t_k >= faults.stuck_time the
//               chosen channel (displacement = the platen LVDT, acceleration
//               = the platen accelerometer, force = the load cell,
//               specimen_acceleration = every sprung-mass accelerometer)
//               repeats its reading of that sample;
//   2. ADC:     with b = faults.adc_bits > 0 every channel is rounded to the
//               nearest multiple of q = 2R/2^b and clipped to [-R, R], R the
//               channel's faults.adc_*_range;
//   3. dropped: with probability faults.drop_probability (seeded) the
//               sample's readings are lost and the loop delivers the last
//               delivered readings again (zeros before the first: the plant
//               starts at rest); y.t stays t_k.
// The recorded *_meas columns are the readings delivered to the controller.
//
// Command path. Let c[k] be the controller's output when it runs at k.
//   overrun: with probability faults.overrun_probability (seeded) an update
//            overruns its period by m = faults.overrun_samples samples: its
//            command is ready only at t_{k+m}; the table holds the previous
//            command over [t_k, t_{k+m}) and the controller, still busy,
//            misses samples k+1..k+m (it is not called; the plant is still
//            sampled and recorded). It runs again at k+m+1. With several
//            tables one controller runs them all: one draw per update, and
//            an overrun holds every table's command alike.
//   delay:   with d = faults.delay_samples the command ready at sample k is
//            applied at t_{k+d} (u[k] = ready[k-d], 0 for k < d: the table
//            starts at rest).
// Timing contract with neither fault: u[k] = c[k], as without the injector.

#include <deque>
#include <random>

#include "controllers/Controller.h"
#include "models/SafetyParams.h"

namespace vrths {

class FaultInjector {
public:
    explicit FaultInjector(const FaultParams& faults = FaultParams(), unsigned long seed = 1);

    const FaultParams& params() const { return m_p; }

    /// Sensor path of one sample: the readings the controller receives.
    Measurement sense(const Measurement& y) {
        Measurement out = y;
        sense(out);
        return out;
    }
    /// The same in place: y becomes the readings the controller receives.
    void sense(Measurement& y);
    /// True when the last sense() dropped the sample.
    bool dropped() const { return m_dropped; }

    /// Command path, step 1 (once per sample): true when the controller runs
    /// at this sample, false while an overrunning update keeps it busy.
    bool controllerRuns();
    /// Step 2, only when controllerRuns(): the controller's output c[k]
    /// (overrunning with faults.overrun_probability: drawsOverrun()).
    void submit(double command) { submit(command, drawsOverrun()); }
    /// The draw of step 2 alone: whether this update overruns. Several
    /// tables run by one controller draw once (table 1's injector) and
    /// submit every table's command with that outcome.
    bool drawsOverrun() { return m_p.overrunProbability > 0 && m_uniform(m_rng) < m_p.overrunProbability; }
    /// Step 2 with the draw made: c[k], late by faults.overrun_samples when `overruns`.
    void submit(double command, bool overruns);
    /// Step 3 (once per sample): the command applied on [t_k, t_{k+1}).
    double applied();
    /// True when the update of this sample overran.
    bool overran() const { return m_overran; }

private:
    double quantize(double v, double range) const;
    FaultParams m_p;
    std::mt19937_64 m_rng;
    std::uniform_real_distribution<double> m_uniform{0.0, 1.0};
    // sensor path
    bool m_stuck = false;
    Measurement m_stuckValue;
    Measurement m_last;
    bool m_haveLast = false;
    bool m_dropped = false;
    // command path
    long m_busy = 0;       // samples the controller still misses
    double m_pending = 0;  // the overrunning update's command
    double m_ready = 0;    // the newest command ready to apply
    bool m_overran = false;
    std::deque<double> m_delay;
};

}  // namespace vrths
