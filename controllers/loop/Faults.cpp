#include "Faults.h"

#include <algorithm>
#include <cmath>

namespace vrths {

FaultInjector::FaultInjector(const FaultParams& faults, unsigned long seed)
    // A stream of its own, so that faults leave the sensor noise unchanged.
    : m_p(faults),
      m_rng(seed ^ 0x9e3779b97f4a7c15ULL),
      m_delay(size_t(std::max(0L, faults.delaySamples)), 0.0) {}

double FaultInjector::quantize(double v, double range) const {
    if (m_p.adcBits <= 0) return v;
    const double q = 2.0 * range / std::ldexp(1.0, m_p.adcBits);
    return std::clamp(std::round(v / q) * q, -range, range);
}

void FaultInjector::sense(Measurement& y) {
    // 1. stuck channel
    if (m_p.stuckSensor != StuckSensor::None) {
        if (!m_stuck && y.t >= m_p.stuckTime - 1e-12) {
            m_stuck = true;
            m_stuckValue = y;
        }
        if (m_stuck) {
            switch (m_p.stuckSensor) {
                case StuckSensor::Displacement:
                    y.x_table = m_stuckValue.x_table;
                    break;
                case StuckSensor::Acceleration:
                    y.a_table = m_stuckValue.a_table;
                    break;
                case StuckSensor::Force:
                    y.F_actuator = m_stuckValue.F_actuator;
                    break;
                case StuckSensor::SpecimenAcceleration:
                    y.a_masses = m_stuckValue.a_masses;
                    break;
                case StuckSensor::None:
                    break;
            }
        }
    }
    // 2. ADC
    if (m_p.adcBits > 0) {
        y.x_table = quantize(y.x_table, m_p.adcDisplacementRange);
        y.a_table = quantize(y.a_table, m_p.adcAccelerationRange);
        y.F_actuator = quantize(y.F_actuator, m_p.adcForceRange);
        for (double& a : y.a_masses) a = quantize(a, m_p.adcAccelerationRange);
    }
    // 3. dropped sample: the last delivered readings again
    m_dropped = m_p.dropProbability > 0 && m_uniform(m_rng) < m_p.dropProbability;
    if (m_dropped) {
        if (!m_haveLast) {
            m_last = Measurement();
            m_last.a_masses.assign(y.a_masses.size(), 0.0);
        }
        const double t = y.t;
        y = m_last;
        y.t = t;
        return;
    }
    if (m_p.dropProbability > 0) {  // only a dropped sample needs the last readings
        m_last = y;
        m_haveLast = true;
    }
}

bool FaultInjector::controllerRuns() {
    m_overran = false;
    if (m_busy == 0) return true;
    if (--m_busy == 0) m_ready = m_pending;  // the late command arrives now
    return false;
}

void FaultInjector::submit(double command, bool overruns) {
    if (overruns) {
        m_overran = true;
        m_pending = command;
        m_busy = m_p.overrunSamples;
        return;
    }
    m_ready = command;
}

double FaultInjector::applied() {
    if (m_delay.empty()) return m_ready;
    m_delay.push_back(m_ready);
    const double u = m_delay.front();
    m_delay.pop_front();
    return u;
}

}  // namespace vrths
