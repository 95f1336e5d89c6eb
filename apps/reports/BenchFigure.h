#pragma once
// The figure of `vrths bench`'s real-time case: the wake-up lateness and
// compute time of the paced 20 s chirp as histograms
// (durationHistogramFigure, render/Figures.h), titled with their p50 / p99 /
// max, the overruns and the scheduler. Nothing is printed.

#include <string>
#include <vector>

#include "apps/runs/Bench.h"

namespace vrths {

/// Writes basePath.png and .svg of b's real-time case (the directory
/// exists); returns both paths.
std::vector<std::string> writeRealtimeLatencyFigure(const BenchResult& b, const std::string& basePath);

}  // namespace vrths
