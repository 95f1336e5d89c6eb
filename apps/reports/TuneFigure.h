#pragma once
// The figure of a tuning (`vrths tune`): the objective of every evaluation
// and the best so far (tuneConvergenceFigure, render/Figures.h), beside the
// tuning's tune.json and best.ini. Nothing is printed.

#include <string>
#include <vector>

#include "apps/runs/Pareto.h"
#include "apps/runs/Tune.h"

namespace vrths {

/// Writes dir/convergence.png and .svg of r (dir exists: runTune wrote
/// into it); returns both paths.
std::vector<std::string> writeTuneConvergence(const TuneResult& r, const std::string& dir);

/// Writes dir/pareto.png and .svg: every controller's front of its nominal
/// objective (top) and held-out 95th percentile (bottom) against the
/// command's noise (log axis), the dominated points left out; returns both
/// paths.
std::vector<std::string> writeParetoFigure(const ParetoResult& r, const std::string& dir);

/// The fronts of a pareto.json (what the figure draws: case, objective,
/// held-out count, each point's noise, nominal, p95 and dominance), for
/// `vrths plot --run DIR` of a front's directory. std::runtime_error for a
/// file that is not one.
ParetoResult paretoOfJson(const std::string& path);

}  // namespace vrths
