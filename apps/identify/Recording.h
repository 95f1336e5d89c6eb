#pragma once
// Recording: the signals of an identification test read from a CSV file
// (vrths's timeseries.csv or a laboratory's own export) or given as columns
// in memory (recordingOfColumns), in SI units.
//
// Quantities and their default columns (vrths's timeseries.csv names):
//   t  time [s]                                   t
//   u  displacement command [m]                   u_cmd
//   x  measured platen displacement [m]           x_table_meas
//   a  measured platen acceleration [m/s^2]       a_table_meas   (optional)
//   F  actuator force A_p p_L [N]                 F_actuator_meas (optional)
//   p  load pressure p_L [Pa]                     (none; optional)
// `--columns t=time,u=cmd,...` renames any of them (a named column must be
// in the file; an optional one under its default name may be absent);
// A column name must be printable UTF-8 (it is printed and written into
// identified.ini and identified.json). `--units x=mm,F=kN,p=bar,...` gives the unit of a column: a unit name
// of the quantity's kind or a positive factor to SI. u_cmd at row k is the command held over [t_k, t_k+1);
// the measurements are taken at t_k.
//
// The reader is bounded for any input: lines longer than 64 KiB, more than
// 4096 columns or 2e6 rows are refused; every message names the file, the
// row (1 = the header) or the column, quotes input through oneLine (one
// short printable line), and is a ConfigError (exit status 2). Refused:
// an absent column, a short row, an empty field (a missing sample), a value
// that is not a finite number, time not increasing by a uniform step (a
// missing or repeated sample: steps within 1 % of the mean step), fewer
// than kMinimumRows rows, a constant command.

#include <map>
#include <set>
#include <string>
#include <vector>

namespace vrths {

/// How the quantities t, u, x, a, F, p are found in a file.
struct ColumnMap {
    std::map<std::string, std::string> names;  ///< quantity -> column name
    std::map<std::string, double> scale;       ///< quantity -> factor to SI (1 when absent)
    std::set<std::string> named;               ///< quantities given by --columns (must be present)
    /// The defaults, with --columns and --units text applied ("" = none).
    /// ConfigError on key "columns" or "units" naming the bad entry.
    static ColumnMap parse(const std::string& columns, const std::string& units);
    std::string describe() const;  ///< "t=t, u=u_cmd, ..." for messages and identified.json
};

/// The quantities, in the order t, u, x, a, F, p.
const std::vector<std::string>& recordingQuantities();

struct Recording {
    std::string source;                    ///< the file
    double Ts = 0;                         ///< sample period: the mean step of t [s]
    std::vector<double> t, u, x, a, F, p;  ///< SI; a, F, p empty when absent
    bool hasAcceleration() const { return !a.empty(); }
    bool hasForce() const { return !F.empty(); }
    bool hasPressure() const { return !p.empty(); }
    size_t size() const { return t.size(); }
};

/// Fewest rows accepted.
constexpr size_t kMinimumRows = 500;

/// Reads and checks a recording (see the header). ConfigError on bad input.
Recording readRecording(const std::string& path, const ColumnMap& map);

/// A recording from columns already in memory (Python's dict of NumPy
/// arrays), column name -> samples, found and scaled by the same map and
/// checked as readRecording checks a file (a named or required column
/// absent, columns of unequal length, a value not finite, fewer than
/// kMinimumRows samples, time not uniform, a constant command); `source`
/// names the record in messages. ConfigError on bad input.
Recording recordingOfColumns(const std::string& source,
                             const std::map<std::string, std::vector<double>>& columns, const ColumnMap& map);

}  // namespace vrths
