#include "TableMetrics.h"

#include <algorithm>
#include <cmath>

#include "models/Metrics.h"
#include "models/StepMetrics.h"

namespace vrths {

std::string tableColumn(const std::string& quantity, int table) {
    return quantity + "_" + std::to_string(table + 1);
}

void WorstTracking::add(int j, double j1, double j2, double j3) {
    if (table < 0) table = j;
    J1 = std::max(J1, j1);
    if (j2 > J2) {
        J2 = j2;
        table = j;
    }
    J3 = std::max(J3, j3);
}

namespace {

/// The specimen's top body (the highest level: the car body of both
/// vehicles), or null for the bare table.
const SpecimenBody* topBody(const SpecimenDescription& specimen) {
    const SpecimenBody* top = nullptr;
    for (const SpecimenBody& b : specimen.bodies)
        if (!top || b.level > top->level) top = &b;
    return top;
}

}  // namespace

void addBodyPeaks(JsonObject& m, const SpecimenDescription& specimen, const PeakOf& peak) {
    const SpecimenBody* top = topBody(specimen);
    if (!top) return;
    m.set("max_carbody_acceleration_m_s2", peak("a_" + top->name));
    if (!top->pitches) return;
    m.set("max_carbody_pitch_acceleration_rad_s2", peak("alpha_" + top->name));
    m.set("max_carbody_pitch_rad", peak("theta_" + top->name));
}

void addTablePeaks(JsonObject& m, const LoopColumns& columns, int tables, const PeakOf& peak) {
    if (!columns.numbered) {
        m.set("max_abs_x_table", peak("x_table"));
        return;
    }
    std::vector<double> x, F;
    double p = 0;
    for (int j = 0; j < tables; ++j) {
        x.push_back(peak(columns.table("x_table", size_t(j))));
        F.push_back(peak(columns.table("F_actuator", size_t(j))));
        p = std::max(p, peak(columns.table("p_load", size_t(j))));
    }
    m.set("max_abs_x_table_per_table", x).set("max_abs_F_actuator_per_table", F);
    m.set("max_abs_p_load", p);
}

void addVbiPeaks(JsonObject& m, const SpecimenDescription& specimen, const LoopColumns& columns, int tables,
                 int spans, const PeakOf& peak, const HasColumn& has) {
    std::vector<double> mid;
    bool every = true;
    for (int s = 0; s < spans; ++s) {
        const std::string name = "midspan_" + std::to_string(s + 1);
        every = every && has(name);
        if (every) mid.push_back(peak(name));
    }
    if (every) m.set("max_midspan_deflection_m", mid);
    addBodyPeaks(m, specimen, peak);
    addTablePeaks(m, columns, tables, peak);
    // Another substructure (hooks.substructure) may record fewer of the bridge's columns.
    std::vector<std::string> forces;
    if (has("F_I")) forces.push_back("F_I");
    for (int i = 1; has("F_I_" + std::to_string(i)); ++i) forces.push_back("F_I_" + std::to_string(i));
    double F = 0;
    for (const auto& name : forces) F = std::max(F, peak(name));
    if (!forces.empty()) m.set("max_F_I_N", F);
    if (has("a_train_carbody_max")) m.set("max_train_carbody_acceleration_m_s2", peak("a_train_carbody_max"));
}

void addStandardComparison(JsonObject& m, JsonObject& standard, const TimeSeries& ts,
                           const TimeSeries& reference, const SpecimenDescription& specimen,
                           const LoopColumns& columns, int tables, double Ts, double maxLag) {
    nlohmann::ordered_json per = nlohmann::ordered_json::array();
    double nrms = -HUGE_VAL, peak = -HUGE_VAL;
    int worst = 0;
    for (int j = 0; j < tables; ++j) {
        const std::string column = columns.table("x_table", size_t(j));
        const auto xm = ts.get(column), xs = reference.get(column);
        JsonObject o;
        if (columns.numbered) o.set("table", j + 1);
        const double e2 = nrmsJ2(xm, xs), e3 = peakJ3(xm, xs);
        o.set("wheelset_nrms_error_percent", e2).set("wheelset_peak_error_percent", e3);
        o.set("wheelset_delay_ms", delayJ1(xm, xs, Ts, maxLag))
            .set("max_abs_x_wheelset_standard_m", maxAbs(xs));
        if (e2 > nrms) {
            nrms = e2;
            worst = j;
        }
        peak = std::max(peak, e3);
        if (!columns.numbered)  // the one table's figures are the comparison's own
            for (const auto& [key, value] : o.json().items()) standard.set(key, value);
        per.push_back(o.json());
    }
    if (columns.numbered) {
        standard.set("tables", per);
        standard.set("wheelset_nrms_error_percent", nrms).set("wheelset_peak_error_percent", peak);
        standard.set("worst_table", worst + 1);
        const SpecimenBody* top = topBody(specimen);
        const auto body = [&](const std::string& column, const char* name) {
            const auto a = ts.get(column), b = reference.get(column);
            standard.set(std::string(name) + "_nrms_error_percent", nrmsJ2(a, b));
            standard.set(std::string(name) + "_peak_error_percent", peakJ3(a, b));
            m.set(std::string(name) + "_nrms_error_percent", nrmsJ2(a, b));
        };
        if (top) body("a_" + top->name, "carbody_acceleration");
        if (top && top->pitches) body("alpha_" + top->name, "carbody_pitch_acceleration");
    }
    m.set("wheelset_nrms_error_percent", nrms).set("wheelset_peak_error_percent", peak);
}

void addTablesChirpMetrics(
    JsonObject& m, const TimeSeries& ts, const SpecimenDescription& specimen, const LoopColumns& columns,
    int tables, const ChirpParams& chirp, double Ts, double maxLag,
    const std::function<void(JsonObject&, const std::vector<double>&, const std::vector<double>&)>& fei) {
    if (ts.rows() < 2) return;
    const auto peak = [&ts](const std::string& column) { return maxAbs(ts.get(column)); };
    addBodyPeaks(m, specimen, peak);
    addTablePeaks(m, columns, tables, peak);
    int i = int(chirp.table) - 1;  // the driven table, or the worst of all driven
    if (chirp.table == 0) {
        // Every table follows the chirp: its J1-J3, the worst of each.
        nlohmann::ordered_json per = nlohmann::ordered_json::array();
        WorstTracking worst;
        for (int j = 0; j < tables; ++j) {
            const auto xm = ts.get(tableColumn("x_table", j)), xd = ts.get(tableColumn("x_ref", j));
            const double J1 = delayJ1(xm, xd, Ts, maxLag), J2 = nrmsJ2(xm, xd), J3 = peakJ3(xm, xd);
            per.push_back(nlohmann::ordered_json{
                {"table", j + 1}, {"J1_delay_ms", J1}, {"J2_nrms_percent", J2}, {"J3_peak_percent", J3}});
            worst.add(j, J1, J2, J3);
        }
        m.set("J1_delay_ms", worst.J1).set("J2_nrms_percent", worst.J2).set("J3_peak_percent", worst.J3);
        m.set("worst_table", worst.table + 1);
        m.set("tables_tracking", per);
        i = worst.table;
    }
    const auto xi = ts.get(tableColumn("x_table", i)), xd = ts.get(tableColumn("x_ref", i));
    if (chirp.table > 0) {
        m.set("J1_delay_ms", delayJ1(xi, xd, Ts, maxLag)).set("J2_nrms_percent", nrmsJ2(xi, xd));
        m.set("J3_peak_percent", peakJ3(xi, xd)).set("worst_table", i + 1);
    }
    const bool step = chirp.signal == ChirpSignal::Step;
    if (chirp.table == 0 || !step) fei(m, xi, xd);
    m.set("max_abs_x_ref", maxAbs(xd)).set("max_abs_x_table", maxAbs(xi));
    if (step) m.set("step", stepJson(stepResponseToReference(xi, xd, Ts)));
    if (chirp.table == 0) return;
    // How much every other table moves. A step: its peak and when, and where
    // it ends (0 for the statically determinate car: a table's static offset
    // loads no other, docs/MODEL.md 14.3). A sweep: the peak and RMS ratios,
    // also per band (equal time slices, each named by its mean frequency).
    const size_t bands = 10, n = xi.size() / bands;
    std::vector<double> bandHz;
    for (size_t b = 0; b < bands; ++b) {
        const double t = (double(b) + 0.5) * double(n) * Ts;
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
    for (int j = 0; j < tables; ++j) {
        if (j == i) continue;
        const auto xj = ts.get(tableColumn("x_table", j));
        nlohmann::ordered_json o;
        o["table"] = j + 1;
        if (step) {
            size_t at = 0;
            for (size_t k = 0; k < xj.size(); ++k)
                if (std::abs(xj[k]) > std::abs(xj[at])) at = k;
            o["max_abs_x_table_m"] = std::abs(xj[at]);
            o["peak_ratio"] = std::abs(xj[at]) / chirp.amplitude;
            o["peak_time_s"] = double(at) * Ts;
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
    m.set("coupling", c);
}

}  // namespace vrths
