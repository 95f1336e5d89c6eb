#include "Interlock.h"

#include <cmath>
#include <cstdio>

#include "SampledLoop.h"

namespace vrths {

namespace {

LoopStop trip(const char* reason, const std::string& quantity, long k, double t, double value,
              double threshold) {
    LoopStop s;
    s.status = RunStatus::Interlock;
    s.reason = reason;
    s.quantity = quantity;
    s.sample = k;
    s.time = t;
    s.value = value;
    s.threshold = threshold;
    s.message = describeStop(s);
    return s;
}

}  // namespace

std::string describeStop(const LoopStop& s) {
    char buf[256];
    if (!s.quantity.empty() && std::isfinite(s.threshold))
        std::snprintf(buf, sizeof buf, "%s: |%s| = %.6g exceeds %.6g at t = %.4f s", s.reason.c_str(),
                      s.quantity.c_str(), std::abs(s.value), s.threshold, s.time);
    else if (!s.quantity.empty())
        std::snprintf(buf, sizeof buf, "%s: %s = %g at t = %.4f s", s.reason.c_str(), s.quantity.c_str(),
                      s.value, s.time);
    else
        std::snprintf(buf, sizeof buf, "%s at t = %.4f s", s.reason.c_str(), s.time);
    return buf;
}

std::optional<LoopStop> Interlock::check(long k, const PlantSample& s, const double* x_ref,
                                         const LoopColumns& columns) {
    const auto named = [](const std::vector<std::string>& names, size_t i, const char* prefix) {
        return i < names.size() ? names[i] : prefix + std::string("mass") + std::to_string(i + 1);
    };
    const size_t tables = s.numTables();
    // Numerical failure first: a NaN compares false with every threshold.
    for (size_t j = 0; j < tables; ++j) {
        const TableSample t = s.table(j);
        const std::pair<const char*, double> table[] = {{"x_table", t.x_table},
                                                        {"v_table", t.v_table},
                                                        {"a_table", t.a_table},
                                                        {"p_load", t.p_load},
                                                        {"F_actuator", t.F_actuator}};
        for (const auto& q : table)
            if (!std::isfinite(q.second))
                return trip("numerical.non_finite", columns.table(q.first, j), k, s.t, q.second, NAN);
    }
    for (size_t i = 0; i < s.x_masses.size(); ++i)
        if (!std::isfinite(s.x_masses[i]))
            return trip("numerical.non_finite", named(columns.displacements, i, "x_"), k, s.t, s.x_masses[i],
                        NAN);
    for (size_t i = 0; i < s.a_masses.size(); ++i)
        if (!std::isfinite(s.a_masses[i]))
            return trip("numerical.non_finite", named(columns.accelerations, i, "a_"), k, s.t, s.a_masses[i],
                        NAN);
    for (const auto& e : s.extras)
        if (!std::isfinite(e.second)) return trip("numerical.non_finite", e.first, k, s.t, e.second, NAN);
    for (size_t j = 0; j < tables; ++j)
        if (!std::isfinite(x_ref[j]))
            return trip("numerical.non_finite", columns.table("x_ref", j), k, s.t, x_ref[j], NAN);

    const LimitParams& l = m_limits;
    const auto over = [](double value, double limit) { return limit > 0 && std::abs(value) > limit; };
    for (size_t j = 0; j < tables; ++j) {
        const TableSample t = s.table(j);
        const auto name = [&](const char* q) { return columns.table(q, j); };
        if (over(t.x_table, l.stroke))
            return trip("limits.stroke", name("x_table"), k, s.t, t.x_table, l.stroke);
        if (over(t.v_table, l.velocity))
            return trip("limits.velocity", name("v_table"), k, s.t, t.v_table, l.velocity);
        if (over(t.F_actuator, l.force))
            return trip("limits.force", name("F_actuator"), k, s.t, t.F_actuator, l.force);
        if (over(t.p_load, l.pressure))
            return trip("limits.pressure", name("p_load"), k, s.t, t.p_load, l.pressure);
        const double error = t.x_table - x_ref[j];
        if (over(error, l.trackingError))
            return trip("limits.tracking_error", name("x_table") + " - " + name("x_ref"), k, s.t, error,
                        l.trackingError);
    }
    for (size_t i = 0; i < s.a_masses.size(); ++i) {
        const std::string name = named(columns.accelerations, i, "a_");
        if (name.rfind("a_", 0) == 0 && over(s.a_masses[i], l.specimenAcceleration))
            return trip("limits.specimen_acceleration", name, k, s.t, s.a_masses[i], l.specimenAcceleration);
    }
    m_saturatedRun.resize(tables, 0);
    for (size_t j = 0; j < tables; ++j) {
        long& run = m_saturatedRun[j];
        run = s.table(j).valveSaturated ? run + 1 : 0;
        if (l.valveSaturationSamples > 0 && run > l.valveSaturationSamples)
            return trip("limits.valve_saturation_samples", columns.table("valve_saturated_run", j), k, s.t,
                        double(run), double(l.valveSaturationSamples));
    }
    return std::nullopt;
}

}  // namespace vrths
