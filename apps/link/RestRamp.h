#pragma once
// RestRamp: what a table does when its peer falls silent or goes away (the
// watchdog of docs/LINK.md): the target is held at its last value x_h at the
// trip sample k_0 and ramped linearly to rest (each table's, with several),
//     x_r[k_0 + j] = x_h (1 - j / n),   j = 0 .. n,   n = ceil(ramp_time / T_s),
// and at j = n (x_r = 0; with n = 0 at once, x_h held) the run stops as an
// interlock (LoopStopRequest, the reason and message of the trip). Shared by
// the table's end of the vrths link and the OpenFresco server.

#include <string>
#include <vector>

#include "models/Json.h"

namespace vrths {

class RestRamp {
public:
    bool active() const { return m_active; }
    /// Trips at sample k with the last target held [m]; rampTime [s], Ts [s].
    void trip(long k, double t, double held, double rampTime, double Ts, const std::string& reason,
              const std::string& why) {
        trip(k, t, std::vector<double>{held}, rampTime, Ts, reason, why);
    }
    /// Several tables' last targets held [m].
    void trip(long k, double t, const std::vector<double>& held, double rampTime, double Ts,
              const std::string& reason, const std::string& why);
    /// The target of sample k >= the trip sample; throws LoopStopRequest at the ramp's end.
    double step(long k, double t) const {
        double x = 0;
        step(k, t, &x);
        return x;
    }
    /// Every table's target of sample k into out[0 .. held.size()); throws
    /// LoopStopRequest at the ramp's end (with table 1's last value: 0, or held with no ramp).
    void step(long k, double t, double* out) const;
    /// True when step(k) is the last: the one that stops the run.
    bool endsAt(long k) const { return m_active && k - m_sample >= m_samples; }

    long tripSample() const { return m_sample; }
    long rampSamples() const { return m_samples; }
    const std::string& reason() const { return m_reason; }
    /// {"reason", "sample" (the trip's), "ramp_samples"}: metrics.json's "watchdog".
    JsonObject record() const;

private:
    bool m_active = false;
    long m_sample = 0;
    long m_samples = 0;
    std::vector<double> m_held;
    std::string m_reason, m_message;
};

}  // namespace vrths
