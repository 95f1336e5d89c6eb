#pragma once
// MAT-files of runs and sweeps (`output.mat = on`), for MATLAB and Octave:
// written with libmatio (Debian's libmatio-dev) as MAT level 5, zlib
// compressed, which MATLAB (every version since 7) and Octave both load;
// level 7.3 (HDF5) is not used because Octave does not read MATLAB's 7.3
// files. A level-5 variable holds at most 2^31 bytes: 268 million samples of
// one column, about 75 hours at 1 kHz.
//
// A run's DIR/results.mat (docs/OUTPUTS.md, "results.mat"):
//   kind      'run'
//   columns   the timeseries.csv column names in file order (cell, N x 1)
//   <column>  each column as an R x 1 double vector, named as in
//             timeseries.csv (t, x_ref, x_table, ...); none when the run
//             writes no timeseries.csv
//   units     struct: <column> -> its unit as text ('m', 'm/s^2', 'Pa', ...,
//             '-' dimensionless, '' a signal whose unit vrths does not know)
//   metrics   struct: metrics.json (objects -> structs, numbers -> double,
//             null -> NaN, true/false -> logical, text -> char, arrays of
//             numbers -> 1 x K double, of objects -> struct arrays)
//   config    struct: every configuration key -> its value (numbers -> double,
//             lists -> 1 x K double, choices and text -> char)
//   standard  vbi --compare-standard: the standard model's columns as a struct
// A sweep's DIR/results.mat: kind 'sweep', columns (results.csv's header),
// and each column of results.csv as an N x 1 variable (one row per case):
// double for numbers (NaN where a case has no value), a cell of char for text
// (case, status, a text axis).
//
// Names. A MATLAB name is a letter followed by letters, digits and '_', at
// most 63 characters, and not a keyword. matlabName maps a name to one:
// every other character ('.', '-', ...) becomes '_' (table.kp -> table_kp,
// as Python's keyword names), a name not starting with a letter gets an 'x'
// in front, a keyword (case, end, ...) a '_' behind, and a name that is then
// longer than 63 characters is cut. When two names of one struct (or of the
// file's variables, among them kind, columns, units, metrics, config and
// standard) map to the same MATLAB name, the later one gets _2, _3, ...;
// `columns` keeps the original names in order. Files appear complete or not
// at all (PATH.part renamed); a failed write throws std::runtime_error naming
// the file.

#include <string>
#include <vector>

#include "Run.h"
#include "models/Config.h"

namespace vrths {

/// Whether cfg asks for MAT-files (output.mat = on, a key of
/// models/Parameters: every run reads it).
bool writesMat(const Config& cfg);
/// The MAT-file's name in a run's or a sweep's directory.
extern const char* const kMatFileName;  // "results.mat"

/// The MATLAB name of a key, column or field (see the header).
std::string matlabName(const std::string& name);
/// The unit of a timeseries.csv column ('' when vrths does not know it).
std::string columnUnit(const std::string& column);

/// Writes a run's results.mat (see the header) to path; the series only when withSeries.
void writeRunMat(const std::string& path, const RunResult& result, const Config& cfg, bool withSeries);

/// A column of a table: numbers (NaN: none), or text.
struct MatColumn {
    std::string name;
    bool isText = false;
    std::vector<double> numbers;
    std::vector<std::string> text;
};
/// Writes a table (a sweep's results.csv) as kind 'sweep', columns, and one variable per column.
void writeTableMat(const std::string& path, const std::vector<MatColumn>& columns);

}  // namespace vrths
