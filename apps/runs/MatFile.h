#pragma once
// MAT-files of runs and sweeps (`output.mat = on`), for MATLAB and Octave:
// written with libmatio as MAT level 5, zlib compressed, which MATLAB (since
// 7) and Octave both load; not level 7.3 (HDF5), which Octave cannot read.
// The variables of a run's and a sweep's results.mat and the mapping of
// names to MATLAB's (matlabName, the later of two equal ones getting _2,
// _3, ...): docs/OUTPUTS.md, "results.mat". Files appear complete or not at
// all (PATH.part renamed); a failed write throws std::runtime_error naming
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

/// The MATLAB name of a key, column or field (docs/OUTPUTS.md).
std::string matlabName(const std::string& name);
/// The unit of a timeseries.csv column ('' when vrths does not know it).
std::string columnUnit(const std::string& column);

/// Writes a run's results.mat to path; the series only when withSeries.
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
