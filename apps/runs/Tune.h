#pragma once
// Tuning of a table controller (`vrths tune`): a bounded derivative-free
// search over the controller's tunable coordinates (ControllerInfo::tunables,
// controllers/Tunable.h) for the lowest objective of a chirp or vbi case,
// every point run through the run API in this process: the configured
// values and a Latin-hypercube sample of the box, then NLopt local searches
// from the best of them (docs/MODEL.md section 13, "Search").
// The objective is a function of the configuration only (the sensor noise is
// seeded, the perturbed plants are fixed draws), so the search is
// deterministic and independent of the number of threads, and best.ini run
// again reproduces the best objective exactly. A point whose run trips an
// interlock, fails or cannot be designed is a bad point: recorded with its
// status, given the value kBadPoint, never an error of the search.
//
// Nothing is printed; progress goes to the callback. Outputs (RunOutput::dir
// set), written at the end (also after a stop request): tune.json and best.ini
// (docs/OUTPUTS.md).

#include <functional>
#include <set>
#include <string>
#include <vector>

#include "Run.h"
#include "RunDefaults.h"
#include "controllers/Tunable.h"

namespace vrths {

/// `--constraint NAME<=X` or `NAME>=X`: a bound on a figure of each point
/// (docs/MODEL.md section 13), a numeric metrics.json field of the nominal
/// run (objective names too: J2, wheelset_nrms...) or a margin of the
/// point's design: phase_margin_deg, gain_margin_db, delay_margin_ms,
/// sensitivity_peak_db (controllers/LoopAnalysis.h).
struct TuneConstraint {
    std::string text;  ///< as given
    std::string name;  ///< the figure
    bool atMost = true;
    double bound = 0;
    /// Parses "NAME<=X" / "NAME>=X"; ConfigError on key "constraint".
    static TuneConstraint parse(const std::string& text);
    /// Whether figure meets the bound (NaN never does; an infinite margin
    /// meets a lower bound).
    bool met(double figure) const { return atMost ? figure <= bound : figure >= bound; }
};

/// `--penalty NAME=W`: W times the figure NAME (as a constraint's) added to
/// the objective (a weighted sum).
struct TunePenalty {
    std::string text, name;
    double weight = 0;
    /// Parses "NAME=W"; ConfigError on key "penalty".
    static TunePenalty parse(const std::string& text);
};

/// What a search is asked to do.
struct TuneOptions {
    /// chirp, vbi or seismic (apps/runs/Seismic.h: its loop on the configured
    /// frame and record; objectives J1 .. J9 are its benchmark.J1 .. J9, the
    /// default J2; robust draws the benchmark's plants).
    CaseCommand runCase = CaseCommand::Chirp;
    /// J1 (|J1|), J2, J3 (chirp), wheelset_nrms, wheelset_peak (vbi), or any
    /// numeric metrics.json field by its dotted name; "" = J2 (chirp),
    /// wheelset_nrms (vbi).
    std::string objective;
    std::vector<std::string> params;  ///< tunable names; empty = all of the controller's
    long budget = kTuneBudget;        ///< runs of the objective in all (kMinTuneBudget..kMaxTuneBudget)
    /// > 0: the objective is the 95th percentile over this many perturbed
    /// plants (Robustness.h's draws 1..N; a draw that trips counts as +inf).
    long robust = 0;
    int starts = kTuneStarts;                ///< local searches (1..kMaxTuneStarts)
    int workers = 0;                         ///< threads (0: availableWorkers())
    std::string optimizer = kTuneOptimizer;  ///< local: sbplx | bobyqa | neldermead | cobyla
    /// Bounds on figures of a point, an exterior penalty on the objective;
    /// the best meets them all when a point does (docs/MODEL.md section 13).
    std::vector<TuneConstraint> constraints;
    std::vector<TunePenalty> penalties;  ///< weighted figures added to the objective
};

/// The objective value of a bad point (tripped, failed, not designable).
constexpr double kBadPoint = 1e10;

/// One evaluated point.
struct TuneEvaluation {
    std::string stage;           ///< start | global | local-1, local-2, ...
    std::vector<double> values;  ///< the coordinates, in TuneResult::params' order
    double objective = NAN;      ///< what the search minimizes (with penalties); NaN for a bad point
    double value = NAN;  ///< the objective's figure alone (= objective without constraints, penalties)
    std::vector<double> figures;       ///< each constraint's, then each penalty's figure (nominal plant)
    bool feasible = true;              ///< every constraint satisfied
    RunStatus status = RunStatus::Ok;  ///< Ok, Interlock, Failed, Interrupted
    std::string message;               ///< why, when not ok
};

struct TuneResult {
    RunStatus status = RunStatus::Ok;  ///< Ok or Interrupted
    std::string controller, engine, objective, metric;
    CaseCommand runCase = CaseCommand::Chirp;
    long robust = 0, budget = 0;
    std::vector<TunableParam> params;         ///< the searched coordinates
    std::vector<double> lower, upper;         ///< their bounds at the case's sample rate
    std::vector<TuneEvaluation> evaluations;  ///< in a fixed order: start, global, local-1, ...
    long best = -1;                           ///< index of the lowest objective (-1: no good point)
    /// The best point's objective on the nominal plant (= its objective
    /// unless robust): what `vrths chirp|vbi --config best.ini` reports.
    double bestNominal = NAN;
    std::string optimizer;
    std::vector<std::string> stopReasons;  ///< one per local search
    double wallSeconds = 0;
    std::vector<TuneConstraint> constraints;
    std::vector<TunePenalty> penalties;
    /// What decided the best point: the constraints near their bound (or
    /// violated) and the coordinates on the box, e.g. "phase_margin_deg>=45",
    /// "outer.poles.frequency at upper bound 125".
    std::vector<std::string> active;
    /// searchConverged of the best: when false, an empty `active` shows no
    /// optimum, only where the budget ran out.
    bool converged = false;
    Config bestConfig;    ///< the configuration of the best point
    std::string bestIni;  ///< best.ini
    JsonObject json;      ///< tune.json
    ExitStatus exitStatus() const { return exitStatusFor(status); }
};

/// (evaluations done, budget, best objective so far), from the threads that
/// run the points.
using TuneProgress = std::function<void(long done, long budget, double best)>;

/// A box to search: per coordinate its scale and bounds (lower < upper; > 0 for Log).
struct TuneBox {
    std::vector<TuneScale> scale;
    std::vector<double> lower, upper;
};

/// What a search of a box did.
struct TuneSearch {
    std::vector<TuneEvaluation> evaluations;  ///< start, global, local-1, ... (fixed order)
    long globalPoints = 0;                    ///< the Latin-hypercube points
    std::vector<std::string> stopReasons;     ///< one per local search
};

/// Whether best was found by a local search (stage "local-N") that ended by
/// its own tolerance (stopReasons[N-1] success, ftol, xtol or stopval
/// reached), not by its budget: TuneResult::converged.
bool searchConverged(const TuneEvaluation& best, const std::vector<std::string>& stopReasons);

/// The search of runTune on any objective (docs/MODEL.md section 13) with the
/// budget, starts, optimizer and workers of o: evaluate(values, stage) is
/// called from several threads at once and returns the point's evaluation
/// (objective NaN for a bad point). start is clamped into the box. A stop
/// request (Interrupt.h) ends the search early.
TuneSearch searchBox(
    const TuneBox& box, const std::vector<double>& start, const TuneOptions& o, unsigned long seed,
    const std::function<TuneEvaluation(const std::vector<double>&, const std::string&)>& evaluate,
    const TuneProgress& progress = {});

/// Validates cfg and the options first (ConfigError, nothing written: a
/// controller with nothing to tune on key "controller", unknown names on
/// "params", "objective", budgets, the optimizer), then searches. best.ini
/// holds the keys in `given` (those the user set), the controller, the
/// engine and every key not at its default.
TuneResult runTune(const Config& cfg, const std::set<std::string>& given, const TuneOptions& options,
                   const RunOutput& out = {}, const TuneProgress& progress = {});

/// The metrics.json field an objective name means (J2 -> J2_nrms_percent,
/// ...); other names are returned as they are.
std::string objectiveMetric(const std::string& objective);
/// The same in runCase's metrics.json: the seismic case's J1 .. J9 are its
/// benchmark.J1 .. J9.
std::string objectiveMetric(const std::string& objective, CaseCommand runCase);

/// The objective's name: o.objective as given, or runCase's default (J2 for
/// the chirp and the seismic case, wheelset_nrms for vbi).
std::string objectiveName(const TuneOptions& o, CaseCommand runCase);

/// One row of a best-against-best comparison: a controller at one setting,
/// run on the nominal plant and on held-out perturbed plants.
struct TunedRow {
    std::string controller;
    std::string settings;  ///< paper | tuned | tuned-robust
    double nominal = NAN;  ///< the objective on the nominal plant
    /// Over the held-out plants (draws heldOutFirst.., never used by a
    /// tuning): median and 95th percentile (a trip counts as +inf), trips.
    double heldOutMedian = NAN, heldOutP95 = NAN;
    long heldOutTrips = 0;
    Config config;  ///< the settings' configuration
    /// The tuned coordinates (name, value) of a tuning's best; empty for paper.
    std::vector<std::pair<std::string, double>> tuned;
    /// What decided a tuning's best (TuneResult::active); empty for paper.
    std::vector<std::string> active;
};

struct TunedComparison {
    CaseCommand runCase = CaseCommand::Chirp;
    std::string objective, metric, engine;
    long budget = 0, robust = 0, heldOut = 0, heldOutFirst = 1001;
    std::vector<TunedRow> rows;       ///< per controller: paper, tuned, tuned-robust
    std::vector<TuneResult> tunings;  ///< per controller: the nominal then the robust tuning
    double wallSeconds = 0;
};

/// The row of tuning t's best (t.best >= 0) under the label `settings`: its
/// configuration, tuned coordinates and active constraints.
TunedRow tunedRowOf(const TuneResult& t, const std::string& settings);

/// Fills row's nominal objective (metric of row.config's case) and its
/// median, 95th percentile and trips over the held-out plants first ..
/// first + heldOut - 1 (a trip counts as +inf), on `workers` threads.
void measureTunedRow(TunedRow& row, CaseCommand runCase, const std::string& metric, long heldOut, long first,
                     int workers);

/// Best against best: each controller at the configured (paper's) settings,
/// tuned on the nominal plant (o with robust = 0) and tuned robustly (o.robust
/// draws 1..N), all three then run on the nominal plant and on `heldOut`
/// other perturbed plants (draws heldOutFirst .. heldOutFirst + heldOut - 1,
/// the robustness command's law and spreads). dir (optional): each tuning's
/// files in DIR/<case>_<controller>_{tuned,tuned-robust}/. progress(text)
/// after each tuning; evaluations(done, total, best) after each evaluation,
/// done counted over all the tunings (total: two per controller of
/// o.budget each), best the current tuning's.
TunedComparison compareTuned(const Config& cfg, CaseCommand runCase,
                             const std::vector<std::string>& controllers, const TuneOptions& o, long heldOut,
                             const std::string& dir = "",
                             const std::function<void(const std::string&)>& progress = {},
                             const TuneProgress& evaluations = {});

}  // namespace vrths
