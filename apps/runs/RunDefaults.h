#pragma once
// The defaults and limits of the run kinds' options, written once for every
// front end: the CLI's options (apps/cli/Cli.cpp: their defaults, their
// help and the ranges it accepts) and Python's keyword defaults
// (apps/python) are these constants, and the run API checks the same ranges
// (Tune.h, Robustness.h). Also the one rule on the engine of the long run
// kinds, and the identification test's open-loop default.

#include <set>
#include <string>

#include "models/Config.h"

namespace vrths {

// --- defaults -------------------------------------------------------------------

/// tune --budget: runs of the objective in all.
constexpr long kTuneBudget = 120;
/// study --tuned --budget: runs of the objective per tuning.
constexpr long kStudyTunedBudget = 60;
/// study --tuned --robust: perturbed plants of each robust tuning.
constexpr long kStudyTunedRobust = 10;
/// study --tuned --held-out: perturbed plants no tuning saw, compared on.
constexpr long kHeldOutPlants = 30;
/// robustness --samples: perturbed plants.
constexpr long kRobustnessSamples = 50;
/// tune --starts: local searches from the best points of the global sample.
constexpr int kTuneStarts = 2;
/// tune --optimizer: the local search.
constexpr const char* kTuneOptimizer = "sbplx";
/// bench --repeat: runs of each whole-run case (the fastest is reported).
constexpr int kBenchRepeat = 3;

// --- limits (inclusive) -----------------------------------------------------------

constexpr long kMaxWorkers = 4096;               ///< sweep, tune, study: --workers
constexpr long kMaxRobustnessSamples = 1000000;  ///< robustness --samples
constexpr long kMinTuneBudget = 5;               ///< tune --budget (the start and a few global points)
constexpr long kMaxTuneBudget = 1000000;         ///< tune, study --tuned: --budget
constexpr long kMaxTuneRobust = 100000;          ///< tune, study --tuned: --robust
constexpr long kMaxHeldOutPlants = 100000;       ///< study --tuned --held-out
constexpr long kMaxTuneStarts = 64;              ///< tune --starts
constexpr long kMaxBenchRepeat = 100;            ///< bench --repeat

/// tune, robustness and study --tuned run many cases: on the reference
/// engine unless `engine` is among the keys the user set (`given`: the
/// command line, --config FILE, Python's explicit keys).
inline Config withReferenceEngineByDefault(Config cfg, const std::set<std::string>& given) {
    if (!given.count("engine")) cfg.set("engine", "reference");
    return cfg;
}

/// The identification test (excite, Excitation.h) is open loop on the bare
/// table: controller none and specimen off unless the user set them.
inline Config withOpenLoopBareTableByDefault(Config cfg, const std::set<std::string>& given) {
    if (!given.count("controller")) cfg.set("controller", "none");
    if (!given.count("specimen")) cfg.set("specimen", "off");
    return cfg;
}

}  // namespace vrths
