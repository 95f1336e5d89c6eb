#include "RestRamp.h"

#include <cmath>
#include <cstdio>

#include "controllers/loop/LoopStopRequest.h"

namespace vrths {

void RestRamp::trip(long k, double t, const std::vector<double>& held, double rampTime, double Ts,
                    const std::string& reason, const std::string& why) {
    m_active = true;
    m_sample = k;
    m_held = held;
    m_samples = long(std::ceil(rampTime / Ts - 1e-9));
    m_reason = reason;
    char text[160];
    std::snprintf(text, sizeof text,
                  " at t = %.4f s (sample %ld); the target ramped from %.6g m to rest over %ld samples", t, k,
                  held.empty() ? 0.0 : held[0], m_samples);
    m_message = reason + ": " + why + text;
}

void RestRamp::step(long k, double t, double* out) const {
    const long j = k - m_sample;
    if (j >= m_samples) {
        LoopStop s;
        s.status = RunStatus::Interlock;
        s.reason = m_reason;
        s.sample = k;
        s.time = t;
        s.message = m_message;
        throw LoopStopRequest(s, m_samples == 0 && !m_held.empty() ? m_held[0] : 0.0);
    }
    for (size_t i = 0; i < m_held.size(); ++i) out[i] = m_held[i] * (1.0 - double(j) / double(m_samples));
}

JsonObject RestRamp::record() const {
    JsonObject w;
    w.set("reason", m_reason).set("sample", m_sample).set("ramp_samples", m_samples);
    return w;
}

}  // namespace vrths
