#pragma once
// The trade-off of tuning, not one point (`vrths tune --pareto N`, `vrths
// study --tuned --pareto N`; docs/MODEL.md section 13, "The trade-off"): each
// controller's front of its objective (J2 of the chirp, the wheel-set NRMS of
// the vbi run) against the command's noise, traced by epsilon-constraint
// tunings, each front point then run on held-out perturbed plants (its median
// and 95th percentile); and the controllers tuned under one common
// phase-margin bound. The noise bounds (eps_0 = +inf, then N - 1 log-spaced
// over one decade below the noisiest unconstrained tuning) are the same for
// every controller, so that point i of every front is a comparison at equal
// noise. Runs in this process; progress goes to the callback.

#include <functional>
#include <string>
#include <vector>

#include "Tune.h"

namespace vrths {

/// One tuning of a front: its bound, its best and how that best fares.
struct FrontPoint {
    std::string bound;          ///< the constraint ("" = none)
    double noiseBound = NAN;    ///< eps [m] (+inf = none)
    double commandNoise = NAN;  ///< the best's command_noise_rms [m]
    double phaseMarginDeg = NAN;
    /// Nominal objective, held-out median / p95, trips, config, tuned and
    /// what was active at the best (TuneResult::active of its tuning).
    TunedRow row;
    bool dominated = false;  ///< another point has less noise and a lower nominal objective
};

struct ParetoFront {
    std::string controller;
    std::vector<FrontPoint> points;  ///< in the order of the bounds (eps_0 = none first)
    FrontPoint equalMargin;          ///< tuned under phaseMarginBound
    /// Every tuning of the front as a table lists them: points, then equalMargin.
    std::vector<const FrontPoint*> rows() const {
        std::vector<const FrontPoint*> r;
        for (const FrontPoint& p : points) r.push_back(&p);
        r.push_back(&equalMargin);
        return r;
    }
};

struct ParetoResult {
    CaseCommand runCase = CaseCommand::Chirp;
    std::string objective, metric;
    std::vector<double> noiseBounds;  ///< eps_0..eps_N-1 (eps_0 = +inf)
    double phaseMarginBound = 60;     ///< [deg]
    long heldOut = 0, heldOutFirst = 1001, budget = 0;
    std::vector<ParetoFront> fronts;
    double wallSeconds = 0;
    JsonObject json;  ///< pareto.json
};

/// The fronts of `controllers` on cfg's case (o: the tunings' options; its
/// own constraints apply to every tuning too) with `points` (2..12) noise
/// bounds and `heldOut` held-out plants; phase margin bound [deg] for the
/// equal-margin row. dir (optional): pareto.json, pareto.csv and each
/// tuning's files in DIR/<controller>_<i>/. ConfigError before anything
/// runs for bad points/heldOut. progress(text) after each tuning;
/// evaluations(done, total, best) after each evaluation, done counted over
/// all the tunings (total: points + 1 per controller of o.budget each), best
/// the current tuning's.
ParetoResult traceFronts(const Config& cfg, const std::vector<std::string>& controllers, const TuneOptions& o,
                         int points, long heldOut, double phaseMarginBound, const std::string& dir,
                         const std::function<void(const std::string&)>& progress = {},
                         const TuneProgress& evaluations = {});

/// The evaluations traceFronts runs in all: points + 1 tunings per
/// controller of o.budget each.
long frontEvaluations(const TuneOptions& o, size_t controllers, int points);

}  // namespace vrths
