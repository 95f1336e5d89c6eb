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
#include <string>
#include <vector>

#include "controllers/loop/Interlock.h"
#include "models/Json.h"
#include "models/Parameters.h"
#include "models/Signals.h"
#include "models/Specimen.h"
#include "models/TimeSeries.h"

namespace vrths {

/// max |column| over the run's rows, and whether the run recorded a column.
using PeakOf = std::function<double(const std::string&)>;
using HasColumn = std::function<bool(const std::string&)>;

/// The chirp on the tables: x_r,j(t) = the chirp for every table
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

/// The worst of several tables' J1-J3: the largest of each, and the table
/// (0-based) of the largest J2 (the first one added while none is larger).
struct WorstTracking {
    double J1 = -HUGE_VAL, J2 = -HUGE_VAL, J3 = -HUGE_VAL;
    int table = -1;
    void add(int j, double j1, double j2, double j3);
};

/// The top body's peaks: max_carbody_acceleration_m_s2 and, when it
/// pitches, max_carbody_pitch_acceleration_rad_s2 and max_carbody_pitch_rad.
void addBodyPeaks(JsonObject& m, const SpecimenDescription& specimen, const PeakOf& peak);

/// Each table's peaks: numbered tables max_abs_x_table_per_table,
/// max_abs_F_actuator_per_table and the largest max_abs_p_load; the one
/// table's max_abs_x_table.
void addTablePeaks(JsonObject& m, const LoopColumns& columns, int tables, const PeakOf& peak);

/// A vbi run's peaks: the midspans' (when every one was recorded), the top
/// body's, the tables', max_F_I_N (the largest interface force of F_I or
/// F_I_1, F_I_2 ...) and max_train_carbody_acceleration_m_s2 (train = vehicles).
void addVbiPeaks(JsonObject& m, const SpecimenDescription& specimen, const LoopColumns& columns, int tables,
                 int spans, const PeakOf& peak, const HasColumn& has);

/// A chirp run's metrics on numbered tables (docs/OUTPUTS.md): the body's
/// and tables' peaks, the worst J1-J3 and worst_table, of the driven (or
/// worst) table the FEI (none for a driven step) and a step's "step", and
/// "tables_tracking" or, with chirp.table = i, "coupling". fei: the FEI of
/// x_table against x_ref, which may throw for a run without the chirp's band.
void addTablesChirpMetrics(
    JsonObject& m, const TimeSeries& ts, const SpecimenDescription& specimen, const LoopColumns& columns,
    int tables, const ChirpParams& chirp, double Ts, double maxLag,
    const std::function<void(JsonObject&, const std::vector<double>&, const std::vector<double>&)>& fei);

/// The run against its standard model, table by table (docs/OUTPUTS.md,
/// "standard"): the one table's figures go into `standard` as they are,
/// numbered tables' as "tables" with their worst and the top body's
/// errors; the worst wheel-set errors also at the top of m.
void addStandardComparison(JsonObject& m, JsonObject& standard, const TimeSeries& ts,
                           const TimeSeries& reference, const SpecimenDescription& specimen,
                           const LoopColumns& columns, int tables, double Ts, double maxLag);

/// A numbered table's column name: x_table_3 for quantity x_table, table j = 2 (0-based).
std::string tableColumn(const std::string& quantity, int table);

}  // namespace vrths
