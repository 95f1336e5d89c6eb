#include "TableMetrics.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "Run.h"
#include "models/FrequencyMetrics.h"
#include "models/Metrics.h"
#include "models/StepMetrics.h"

namespace vrths {

std::string tableColumn(const std::string& quantity, int table) {
    return quantity + "_" + std::to_string(table + 1);
}

namespace {

/// The worst of several tables' J1-J3: the largest of each, and the table
/// (0-based) of the largest J2 (the first one added while none is larger).
struct WorstTracking {
    double J1 = -HUGE_VAL, J2 = -HUGE_VAL, J3 = -HUGE_VAL;
    int table = -1;
    void add(int j, double j1, double j2, double j3) {
        if (table < 0 || j2 > J2) table = j;
        J1 = std::max(J1, j1);
        J2 = std::max(J2, j2);
        J3 = std::max(J3, j3);
    }
};

/// The specimen's top body (the highest level: the car body of both
/// vehicles), or null for the bare table.
const SpecimenBody* topBody(const SpecimenDescription& specimen) {
    const SpecimenBody* top = nullptr;
    for (const SpecimenBody& b : specimen.bodies)
        if (!top || b.level > top->level) top = &b;
    return top;
}

}  // namespace

void addBodyPeaks(JsonObject& m, const RunRecord& r) {
    const SpecimenBody* top = topBody(r.specimen);
    if (!top) return;
    m.set("max_carbody_acceleration_m_s2", r.peak("a_" + top->name));
    if (!top->pitches) return;
    m.set("max_carbody_pitch_acceleration_rad_s2", r.peak("alpha_" + top->name));
    m.set("max_carbody_pitch_rad", r.peak("theta_" + top->name));
}

void addTablePeaks(JsonObject& m, const RunRecord& r) {
    if (!r.columns.numbered) {
        m.set("max_abs_x_table", r.peak("x_table"));
        return;
    }
    std::vector<double> x, F;
    double p = 0;
    for (int j = 0; j < r.tables; ++j) {
        x.push_back(r.peak(r.columns.table("x_table", size_t(j))));
        F.push_back(r.peak(r.columns.table("F_actuator", size_t(j))));
        p = std::max(p, r.peak(r.columns.table("p_load", size_t(j))));
    }
    m.set("max_abs_x_table_per_table", x).set("max_abs_F_actuator_per_table", F);
    m.set("max_abs_p_load", p);
}

void addVbiPeaks(JsonObject& m, const RunRecord& r, int spans) {
    std::vector<double> mid;
    bool every = true;
    for (int s = 0; s < spans; ++s) {
        const std::string name = "midspan_" + std::to_string(s + 1);
        every = every && r.has(name);
        if (every) mid.push_back(r.peak(name));
    }
    if (every) m.set("max_midspan_deflection_m", mid);
    addBodyPeaks(m, r);
    addTablePeaks(m, r);
    // Another substructure (hooks.substructure) may record fewer of the bridge's columns.
    std::vector<std::string> forces;
    if (r.has("F_I")) forces.push_back("F_I");
    for (int i = 1; r.has("F_I_" + std::to_string(i)); ++i) forces.push_back("F_I_" + std::to_string(i));
    double F = 0;
    for (const auto& name : forces) F = std::max(F, r.peak(name));
    if (!forces.empty()) m.set("max_F_I_N", F);
    if (r.has("a_train_carbody_max"))
        m.set("max_train_carbody_acceleration_m_s2", r.peak("a_train_carbody_max"));
}

void addStandardComparison(JsonObject& m, JsonObject& standard, const RunRecord& r,
                           const TimeSeries& reference) {
    nlohmann::ordered_json per = nlohmann::ordered_json::array();
    double nrms = -HUGE_VAL, peak = -HUGE_VAL;
    int worst = 0;
    for (int j = 0; j < r.tables; ++j) {
        const std::string column = r.columns.table("x_table", size_t(j));
        const auto xm = r.series.get(column), xs = reference.get(column);
        JsonObject o;
        if (r.columns.numbered) o.set("table", j + 1);
        const double e2 = nrmsJ2(xm, xs), e3 = peakJ3(xm, xs);
        o.set("wheelset_nrms_error_percent", e2).set("wheelset_peak_error_percent", e3);
        o.set("wheelset_delay_ms", delayJ1(xm, xs, r.Ts, r.maxLag))
            .set("max_abs_x_wheelset_standard_m", maxAbs(xs));
        if (e2 > nrms) {
            nrms = e2;
            worst = j;
        }
        peak = std::max(peak, e3);
        if (!r.columns.numbered)  // the one table's figures are the comparison's own
            for (const auto& [key, value] : o.json().items()) standard.set(key, value);
        per.push_back(o.json());
    }
    if (r.columns.numbered) {
        standard.set("tables", per);
        standard.set("wheelset_nrms_error_percent", nrms).set("wheelset_peak_error_percent", peak);
        standard.set("worst_table", worst + 1);
        const SpecimenBody* top = topBody(r.specimen);
        const auto body = [&](const std::string& column, const char* name) {
            const auto a = r.series.get(column), b = reference.get(column);
            standard.set(std::string(name) + "_nrms_error_percent", nrmsJ2(a, b));
            standard.set(std::string(name) + "_peak_error_percent", peakJ3(a, b));
            m.set(std::string(name) + "_nrms_error_percent", nrmsJ2(a, b));
        };
        if (top) body("a_" + top->name, "carbody_acceleration");
        if (top && top->pitches) body("alpha_" + top->name, "carbody_pitch_acceleration");
    }
    m.set("wheelset_nrms_error_percent", nrms).set("wheelset_peak_error_percent", peak);
}

namespace {

/// How much every other table moves when table i alone follows the chirp.
/// A step: its peak and when, and where it ends (0 for the statically
/// determinate car: a table's static offset loads no other, docs/MODEL.md
/// 14.3). A sweep: the peak and RMS ratios, also per band (equal time
/// slices, each named by its mean frequency).
JsonObject coupling(const RunRecord& r, const ChirpParams& chirp, int i, const std::vector<double>& xi) {
    const bool step = chirp.signal == ChirpSignal::Step;
    const size_t bands = 10, n = xi.size() / bands;
    std::vector<double> bandHz;
    for (size_t b = 0; b < bands; ++b) {
        const double t = (double(b) + 0.5) * double(n) * r.Ts;
        const double tau = std::fmod(t, chirp.duration);
        bandHz.push_back(chirp.f0 + (chirp.f1 - chirp.f0) * tau / chirp.duration);
    }
    const auto rms = [](const std::vector<double>& x, size_t from, size_t count) {
        double s = 0;
        for (size_t k = from; k < from + count; ++k) s += x[k] * x[k];
        return std::sqrt(s / double(count));
    };
    JsonObject c;
    c.set("driven_table", i + 1);
    if (step)
        c.set("signal", "step").set("step_m", chirp.amplitude).set("final_x_table_m", xi.back());
    else
        c.set("band_frequency_hz", bandHz);
    nlohmann::ordered_json others = nlohmann::ordered_json::array();
    for (int j = 0; j < r.tables; ++j) {
        if (j == i) continue;
        const auto xj = r.series.get(r.columns.table("x_table", size_t(j)));
        nlohmann::ordered_json o;
        o["table"] = j + 1;
        if (step) {
            size_t at = 0;
            for (size_t k = 0; k < xj.size(); ++k)
                if (std::abs(xj[k]) > std::abs(xj[at])) at = k;
            o["max_abs_x_table_m"] = std::abs(xj[at]);
            o["peak_ratio"] = std::abs(xj[at]) / chirp.amplitude;
            o["peak_time_s"] = double(at) * r.Ts;
            o["final_x_table_m"] = xj.back();
        } else {
            o["max_abs_x_table_m"] = maxAbs(xj);
            o["peak_ratio"] = maxAbs(xj) / maxAbs(xi);
            o["rms_ratio"] = rms(xj, 0, xj.size()) / rms(xi, 0, xi.size());
            std::vector<double> band;
            for (size_t b = 0; b < bands; ++b) band.push_back(rms(xj, b * n, n) / rms(xi, b * n, n));
            o["band_rms_ratio"] = band;
        }
        others.push_back(o);
    }
    c.set("tables", others);
    return c;
}

}  // namespace

void addChirpMetrics(JsonObject& m, const RunRecord& r, const ChirpParams& chirp, const FeiWriter& fei) {
    if (r.samples < 2) return;
    const bool numbered = r.columns.numbered, step = chirp.signal == ChirpSignal::Step;
    if (numbered) {
        addBodyPeaks(m, r);
        addTablePeaks(m, r);
    }
    const std::vector<int>& tracked = r.windows.tracked();
    const auto column = [&r](const char* quantity, int j) {
        return r.series.get(r.columns.table(quantity, size_t(j)));
    };
    // J1 (of whole rows only), J2 and J3 of the n-th tracked table.
    const auto errors = [&](size_t n) {
        if (!r.whole) return TrackingErrors{NAN, r.windows.J2(n), r.windows.J3(n)};
        const auto xm = column("x_table", tracked[n]), xd = column("x_ref", tracked[n]);
        return TrackingErrors{delayJ1(xm, xd, r.Ts, r.maxLag), nrmsJ2(xm, xd), peakJ3(xm, xd)};
    };
    const auto setErrors = [&r](JsonObject& o, const TrackingErrors& e) {
        if (r.whole) o.set("J1_delay_ms", e.J1);
        o.set("J2_nrms_percent", e.J2).set("J3_peak_percent", e.J3);
    };
    int i = tracked.front();  // the table whose figures are the run's: the driven one, or the worst
    if (!numbered || (r.whole && chirp.table > 0)) {
        setErrors(m, errors(0));
        if (numbered) m.set("worst_table", i + 1);
    } else {
        nlohmann::ordered_json per = nlohmann::ordered_json::array();
        WorstTracking worst;
        for (size_t n = 0; n < tracked.size(); ++n) {
            const TrackingErrors e = errors(n);
            JsonObject o;
            o.set("table", tracked[n] + 1);
            setErrors(o, e);
            per.push_back(o.json());
            worst.add(tracked[n], e.J1, e.J2, e.J3);
        }
        setErrors(m, {worst.J1, worst.J2, worst.J3});
        m.set("worst_table", worst.table + 1).set("tables_tracking", per);
        i = worst.table;
    }
    std::vector<double> xi, xd;
    if (r.whole) {
        xi = column("x_table", i), xd = column("x_ref", i);
        if (!numbered || chirp.table == 0 || !step) fei(m, xi, xd);
        if (!numbered) m.set("tracking_indicator_m2", trackingIndicator(xi, xd));
    }
    m.set("max_abs_x_ref", r.peak(r.columns.table("x_ref", size_t(i))));
    m.set("max_abs_x_table", r.peak(r.columns.table("x_table", size_t(i))));
    if (!numbered) m.set("max_abs_p_load", r.peak("p_load"));
    if (!r.whole) return;
    if (step) m.set("step", stepJson(stepResponseToReference(xi, xd, r.Ts)));
    if (numbered && chirp.table > 0) m.set("coupling", coupling(r, chirp, i, xi));
}

void RunWindows::add(const TimeSeries& ts, size_t first, size_t count) {
    const auto column = [&](const std::string& name) {
        const int c = ts.column(name);
        std::vector<double> x(count);
        for (size_t i = 0; i < count; ++i) x[i] = ts.at(first + i, c);
        return x;
    };
    const auto mean = [](const std::vector<double>& x) {
        return std::accumulate(x.begin(), x.end(), 0.0) / double(x.size());
    };
    for (size_t c = 0; c < ts.columns().size(); ++c) {
        double& peak = m_peaks[ts.columns()[c]];
        for (size_t i = 0; i < count; ++i) peak = std::max(peak, std::abs(ts.at(first + i, int(c))));
    }
    nlohmann::ordered_json w;
    w["t_start_s"] = ts.at(first, 0);
    w["t_end_s"] = ts.at(first + count - 1, 0);
    w["samples"] = long(count);
    std::vector<std::vector<double>> xm, xd;
    for (size_t i = 0; i < m_tracked.size(); ++i) {
        xm.push_back(column(m_columns.table("x_table", size_t(m_tracked[i]))));
        if (!m_tracking) continue;
        xd.push_back(column(m_columns.table("x_ref", size_t(m_tracked[i]))));
        m_merged[i].add(xm[i], xd[i]);
    }
    if (count < 2) return;  // a run's last sample alone (k = repeat * T / Ts) is no window
    nlohmann::ordered_json tables = nlohmann::ordered_json::array();
    WorstTracking worst;
    for (size_t i = 0; i < m_tracked.size(); ++i) {
        nlohmann::ordered_json o;
        if (m_columns.numbered) o["table"] = m_tracked[i] + 1;
        if (m_tracking) {
            const double J1 = delayJ1(xm[i], xd[i], m_Ts, m_maxLag), J2 = nrmsJ2(xm[i], xd[i]);
            const double J3 = peakJ3(xm[i], xd[i]);
            o["J1_delay_ms"] = J1;
            o["J2_nrms_percent"] = J2;
            o["J3_peak_percent"] = J3;
            o["mean_x_table_m"] = mean(xm[i]);
            o["mean_x_ref_m"] = mean(xd[i]);
            std::vector<double> e(count);
            for (size_t k = 0; k < count; ++k) e[k] = xm[i][k] - xd[i][k];
            o["mean_error_m"] = mean(e);
            worst.add(m_tracked[i], J1, J2, J3);
        } else {
            o["mean_x_table_m"] = mean(xm[i]);
            o["max_abs_x_table_m"] = maxAbs(xm[i]);
        }
        tables.push_back(o);
    }
    if (!m_columns.numbered) {
        w.update(tables[0]);  // the one table's criteria are the window's own
    } else {
        if (m_tracking) {
            w["J1_delay_ms"] = worst.J1;
            w["J2_nrms_percent"] = worst.J2;
            w["J3_peak_percent"] = worst.J3;
        }
        w["tables"] = tables;
    }
    m_windows.push_back(std::move(w));
}

}  // namespace vrths
