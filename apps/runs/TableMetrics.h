#pragma once
// The metrics of a run's tables and specimen, for any specimen on any
// number of tables (docs/OUTPUTS.md): the chirp of the tables, the
// response peaks, the comparison with the standard model, and the
// per-table tracking and coupling of numbered tables (the car: docs/MODEL.md
// section 14). Columns are named as the loop names them (LoopColumns:
// x_table on the one-table layout, x_table_j on numbered tables); a peak
// comes from the whole series or from its windows (metrics.window), so
// the same code serves a run whose rows are gone (metrics.keep_series = off).

#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "controllers/loop/Interlock.h"
#include "models/Json.h"
#include "models/Metrics.h"
#include "models/Parameters.h"
#include "models/Signals.h"
#include "models/Specimen.h"
#include "models/TimeSeries.h"

namespace vrths {

/// A signal x(k, t) as the tables' references: every table's (table = 0) or
/// table `table`'s (1-based) alone, 0 for the others' (the chirp of
/// chirp.table, an excitation of excite.table).
class DrivenTables : public ReferenceSource {
public:
    using Signal = std::function<double(long k, double t)>;
    DrivenTables(Signal x, size_t tables, long table) : m_x(std::move(x)), m_tables(tables), m_table(table) {}
    double reference(long k, double t, const Measurement&) override { return driven(0) ? m_x(k, t) : 0.0; }
    size_t channels() const override { return m_tables; }
    void references(long k, double t, const Measurement*, double* xr) override {
        const double x = m_x(k, t);
        for (size_t j = 0; j < m_tables; ++j) xr[j] = driven(j) ? x : 0.0;
    }

private:
    bool driven(size_t j) const { return m_table == 0 || size_t(m_table) == j + 1; }
    Signal m_x;
    size_t m_tables;
    long m_table;
};

/// A run evaluated window by window (metrics.window; docs/OUTPUTS.md and
/// MODEL.md section 9): each window's criteria, and for the whole run the
/// peaks of the columns and (chirp) each tracked table's J2 and J3 merged
/// from the windows, what a run with metrics.keep_series = off reports.
class RunWindows {
public:
    /// tracked: the tables evaluated (0-based; a chirp with chirp.table = i: i - 1 alone).
    RunWindows(bool tracking, LoopColumns columns, std::vector<int> tracked, double Ts, double maxLag)
        : m_tracking(tracking),
          m_columns(std::move(columns)),
          m_tracked(std::move(tracked)),
          m_merged(m_tracked.size()),
          m_Ts(Ts),
          m_maxLag(maxLag) {}

    /// Rows first..first+count-1 of ts, the next window of the run.
    void add(const TimeSeries& ts, size_t first, size_t count);

    const nlohmann::ordered_json& windows() const { return m_windows; }
    bool has(const std::string& column) const { return m_peaks.count(column) != 0; }
    /// max |column| over every row seen (0 for a column never seen).
    double peak(const std::string& column) const {
        const auto it = m_peaks.find(column);
        return it == m_peaks.end() ? 0.0 : it->second;
    }
    /// The tracked tables (0-based) and J2, J3 of the i-th over every row:
    /// the windows merged (models/Metrics.h).
    const std::vector<int>& tracked() const { return m_tracked; }
    double J2(size_t i = 0) const { return m_merged[i].J2(); }
    double J3(size_t i = 0) const { return m_merged[i].J3(); }

private:
    bool m_tracking;
    LoopColumns m_columns;
    std::vector<int> m_tracked;
    std::vector<WindowedTracking> m_merged;
    double m_Ts, m_maxLag;
    std::map<std::string, double> m_peaks;
    nlohmann::ordered_json m_windows = nlohmann::ordered_json::array();
};

/// What the metrics of a run read: its specimen and tables, and its rows,
/// the whole series or (metrics.keep_series = off) their windows, which
/// give the same peaks; J1, the FEI and what else needs the whole signals
/// are then given per window only.
struct RunRecord {
    const SpecimenDescription& specimen;
    const LoopColumns& columns;
    int tables;
    double Ts, maxLag;
    const TimeSeries& series;
    const RunWindows& windows;
    bool whole;    ///< the series holds every row
    long samples;  ///< rows recorded
    /// max |column| over the run's rows, and whether the run recorded a column.
    double peak(const std::string& column) const {
        return whole ? maxAbs(series.get(column)) : windows.peak(column);
    }
    bool has(const std::string& column) const {
        return whole ? series.column(column) >= 0 : windows.has(column);
    }
};

/// The top body's peaks: max_carbody_acceleration_m_s2 and, when it
/// pitches, max_carbody_pitch_acceleration_rad_s2 and max_carbody_pitch_rad.
void addBodyPeaks(JsonObject& m, const RunRecord& r);

/// Each table's peaks: numbered tables max_abs_x_table_per_table,
/// max_abs_F_actuator_per_table and the largest max_abs_p_load; the one
/// table's max_abs_x_table.
void addTablePeaks(JsonObject& m, const RunRecord& r);

/// A vbi run's peaks: the midspans' (when every one was recorded), the top
/// body's, the tables', max_F_I_N (the largest interface force of F_I or
/// F_I_1, F_I_2 ...) and max_train_carbody_acceleration_m_s2 (train = vehicles).
void addVbiPeaks(JsonObject& m, const RunRecord& r, int spans);

/// The FEI of x_table against x_ref into an object; it may throw for a run without the chirp's band.
using FeiWriter = std::function<void(JsonObject&, const std::vector<double>&, const std::vector<double>&)>;

/// A chirp run's metrics (docs/OUTPUTS.md), whole or windowed: J1-J3 of
/// the tracked tables (numbered tables: their worst, worst_table and
/// "tables_tracking", or the driven table's of chirp.table = i); of the
/// driven (or worst) table the FEI (none for a driven step of numbered
/// tables), a step's "step" and with chirp.table = i the "coupling"; the
/// peaks (numbered tables: also the body's and each table's).
void addChirpMetrics(JsonObject& m, const RunRecord& r, const ChirpParams& chirp, const FeiWriter& fei);

/// The run against its standard model, table by table (docs/OUTPUTS.md,
/// "standard"): the one table's figures go into `standard` as they are,
/// numbered tables' as "tables" with their worst and the top body's
/// errors; the worst wheel-set errors also at the top of m.
void addStandardComparison(JsonObject& m, JsonObject& standard, const RunRecord& r,
                           const TimeSeries& reference);

/// A numbered table's column name: x_table_3 for quantity x_table, table j = 2 (0-based).
std::string tableColumn(const std::string& quantity, int table);

}  // namespace vrths
