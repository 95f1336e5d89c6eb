#pragma once
// The parts of a run that are the car's (specimen = car, docs/MODEL.md
// section 14): the chirp of its tables, and the metrics a car run adds to
// metrics.json (docs/OUTPUTS.md, "The car").

#include <functional>

#include "models/Json.h"
#include "models/Parameters.h"
#include "models/Signals.h"
#include "models/TimeSeries.h"

namespace vrths {

/// The chirp on the car's tables: x_r,j(t) = the chirp for every table
/// (chirp.table = 0) or for table chirp.table alone, 0 for the others.
class TablesChirp : public ReferenceSource {
public:
    TablesChirp(const ChirpParams& chirp, size_t tables) : m_chirp(chirp), m_tables(tables) {}
    double reference(long, double t, const Measurement&) override { return driven(0) ? m_chirp.at(t) : 0.0; }
    size_t channels() const override { return m_tables; }
    void references(long, double t, const Measurement*, double* xr) override {
        const double x = m_chirp.at(t);
        for (size_t j = 0; j < m_tables; ++j) xr[j] = driven(j) ? x : 0.0;
    }

private:
    bool driven(size_t j) const { return m_chirp.table == 0 || size_t(m_chirp.table) == j + 1; }
    ChirpParams m_chirp;
    size_t m_tables;
};

/// Per-table J1-J3 of a car's chirp run and their worst; with chirp.table =
/// i the coupling: every other table's response against table i's (peak
/// and RMS ratios, and the RMS ratio per band of the sweep; for
/// chirp.signal = step each one's peak against the step, its time and its
/// final value; a step also gives "step", the step response of the driven
/// table, or of the worst with chirp.table = 0: models/StepMetrics.h). Adds
/// "specimen_kind", "tables", "tables_tracking" (or "coupling"), the worst
/// J1-J3 as J1_delay_ms, J2_nrms_percent, J3_peak_percent and the FEI of
/// the worst table (fei: the FEI of x_table against x_ref, which may throw
/// for a run without the chirp's band, as for the quarter vehicle).
void addCarChirpMetrics(
    JsonObject& m, const TimeSeries& ts, int tables, const ChirpParams& chirp, double Ts, double maxLag,
    const std::function<void(JsonObject&, const std::vector<double>&, const std::vector<double>&)>& fei);

/// The car's response peaks every car run reports: body bounce and pitch
/// accelerations, per table max |x_table|, |F_actuator|, |p_load|.
void addCarPeaks(JsonObject& m, const TimeSeries& ts, int tables);

/// A car vbi run's metrics: the midspans' peaks, addCarPeaks, max_F_I_N
/// (the largest axle load).
void addCarVbiMetrics(JsonObject& m, const TimeSeries& ts, int tables, int spans);

/// The car against its standard model: per table the wheel-set (platen)
/// NRMS and peak errors and delay of x_table_j, their worst (also at the top
/// of metrics.json as wheelset_nrms_error_percent, wheelset_peak_error_percent),
/// and the car body's bounce and pitch acceleration errors (NRMS and peak
/// of a_carbody and alpha_carbody); into `standard` (the comparison's
/// object) and m.
void addCarComparison(JsonObject& m, JsonObject& standard, const TimeSeries& ts, const TimeSeries& reference,
                      int tables, double Ts, double maxLag);

/// A table's column name: x_table_3 for quantity x_table, table j = 2 (0-based).
std::string tableColumn(const std::string& quantity, int table);

}  // namespace vrths
