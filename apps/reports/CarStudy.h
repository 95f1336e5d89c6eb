#pragma once
// The car's study figure (issue 24): the wheel-set error of each table
// against the standard model, per controller, tables count, speed and track,
// drawn from a finished sweep of the car (studies/car.ini:
// `vrths sweep --study studies/car.ini --out DIR`, then
// `vrths plot --run DIR`). The sweep machinery runs and records the cases
// (apps/runs/Sweep.h); this reads what it recorded. Nothing is printed.

#include <map>
#include <string>
#include <vector>

#include "apps/runs/Study.h"
#include "render/Plot.h"

namespace vrths {

/// One case of a car study as the figure needs it.
struct CarStudyCase {
    std::string irregularity;       ///< none (smooth) or a track's name
    double speedKmh = 0;            ///< run.speed_kmh
    int tables = 0;                 ///< 1, 2 or 4
    std::string controller;         ///< the tables' controller
    std::vector<double> tableNrms;  ///< each table's wheel-set NRMS error [%]; empty: no comparison
};

/// The cases of a car study from its study and each case's flattened
/// metrics (Sweep's records, flattenMetrics: `standard.tables_j.
/// wheelset_nrms_error_percent`), each case's parameters composed as the
/// sweep composes them. ConfigError (key `run`, naming source) when the
/// study's cases are not the car's.
std::vector<CarStudyCase> carStudyCases(const Study& study,
                                        const std::vector<std::map<std::string, double>>& metrics,
                                        const std::string& source);

/// One axes per (track, speed), in the cases' order: for each controller a
/// step line over the tables, each table's value as a level 0.8 wide at its
/// place (x = 1 for 1 table, 3-4 for 2, 6-9 for 4; a gap between the
/// counts), logarithmic in the error. The x axis in words (Axes::xTicks:
/// "table j" under each place, "N tables" under each count); each later
/// controller's line thinner, from the fourth on dashed, so that equal
/// errors show both; the legend once, on the top axes. A case without a
/// comparison is left out.
Figure carTablesFigure(const std::vector<CarStudyCase>& cases);

/// The x of table j (0-based) of a case on `tables` tables among the counts
/// of a study (sorted): each count's tables side by side after the smaller
/// counts', one place apart, a gap of one between counts.
double carTablePlace(const std::vector<int>& counts, int tables, int j);

/// Reads the sweep in dir (its study.ini and every case's metrics.json) and
/// writes outDir/car_tables.png and .svg (figure width x height px, 0 x 0:
/// its own); returns the paths. ConfigError (key `run`) when dir holds no
/// study of the car or no case's metrics.
std::vector<std::string> writeCarStudyFigure(const std::string& dir, const std::string& outDir, int width = 0,
                                             int height = 0);

}  // namespace vrths
