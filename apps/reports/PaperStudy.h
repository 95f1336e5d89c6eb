#pragma once
// The paper's study (`vrths study`, later Python's vrths.study): the chirp
// tracking test (Fig. 6) and the vehicle-bridge RTHS (Fig. 7) with the
// controllers outer, drc and dob, and the standard model, each a case of
// the run API run in this process into DIR/<run>; then the figures of
// render/Figures.h from what was recorded, optionally the best-against-best
// comparison (compareTuned, apps/runs/Tune.h, into DIR/tuned), and
// DIR/report.md: the runs and their exit statuses, the metrics of every run
// that wrote metrics.json, the tuned comparisons, the figures and the
// problems met.
//
// Runs stop early on bad input (the same configuration would fail every
// run) and on a stop request (controllers/loop/Interrupt.h). A run that
// fails, a figure that cannot be drawn or a recording that cannot be read
// is recorded in the result, never thrown; only a bad output directory
// (ConfigError on key `out`, before anything is written) and a failed
// write of report.md throw. Nothing is printed: progress goes to the
// callbacks.

#include <functional>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "apps/runs/ExitStatus.h"
#include "apps/runs/Pareto.h"
#include "apps/runs/Run.h"
#include "apps/runs/RunDefaults.h"
#include "apps/runs/Tune.h"
#include "models/Config.h"

namespace vrths {

/// What the study is asked to do beyond the configuration of its runs.
struct PaperStudyOptions {
    /// Size of every figure [px]; 0 x 0: each figure's own.
    int figureWidth = 0, figureHeight = 0;
    /// The options the study was started with, quoted in report.md's first
    /// paragraph (`--chirp.duration` `4` ...); empty: none.
    std::vector<std::string> invocation;
    /// Comment lines at the head of every run's config.ini (the plug-ins).
    std::string configHeader;
    /// Also best against best: every controller tuned (compareTuned) for the
    /// chirp and the vbi case, on the reference engine unless `engine` is in
    /// givenKeys (withReferenceEngineByDefault).
    bool tuned = false;
    long budget = kStudyTunedBudget;  ///< runs of the objective per tuning
    long robust = kStudyTunedRobust;  ///< perturbed plants of each robust tuning
    long heldOut = kHeldOutPlants;    ///< perturbed plants no tuning saw, compared on
    int workers = 0;                  ///< threads of a tuning (0: availableWorkers())
    /// With tuned: also each case's fronts against the command's noise
    /// (traceFronts, this many bounds; 0: none) and the equal-margin row.
    int pareto = 0;
    double margin = 60;               ///< the equal-margin row's phase-margin bound [deg]
    std::set<std::string> givenKeys;  ///< the keys the user set (command line, --config, Python)
};

/// One run of the study.
struct PaperStudyRun {
    std::string name;  ///< its directory under the study's (chirp_drc, vbi_standard, ...)
    CaseCommand command = CaseCommand::Chirp;
    std::string controller;            ///< outer, drc, dob, or kStandardController
    std::optional<ExitStatus> status;  ///< none: not run (the study stopped before it)
};

/// Progress of a study, each callback optional and called on the caller's
/// thread in this order: run before each run (index from 0 of count), then
/// warning for each of its case's warnings, failed when it did not end with
/// kExitOk (message: the one line of failureOf when it threw, else ""); figure
/// after each figure written (its base name, under the study's directory);
/// tuned with compareTuned's progress lines; tuning(done, total) after each
/// evaluation of the tunings (--tuned), counted over all of them.
struct PaperStudyProgress {
    std::function<void(size_t index, size_t count, const PaperStudyRun& run)> run;
    std::function<void(const std::string& text)> warning;
    std::function<void(const PaperStudyRun& run, const std::string& message)> failed;
    std::function<void(const std::string& name)> figure;
    std::function<void(const std::string& text)> tuned;
    std::function<void(long done, long total)> tuning;
};

struct PaperStudyResult {
    std::string dir;                    ///< the study's directory
    std::vector<PaperStudyRun> runs;    ///< in the order run: chirp_*, vbi_standard, vbi_*
    std::vector<std::string> figures;   ///< base names written (.png and .svg each)
    std::vector<std::string> problems;  ///< recordings, figures, metrics or tunings that failed
    std::vector<TunedComparison> tuned;
    std::vector<ParetoResult>
        fronts;  ///< chirp then vbi, with options.pareto  ///< chirp then vbi, when asked for and not failed
    std::string report;  ///< the path of report.md
    /// Runs that ended with kExitOk.
    long runsOk() const;
    /// kExitOk when every run ran and ended ok and there is no problem, else kExitError.
    ExitStatus exitStatus() const;
};

/// Runs the study into `dir` (created) with cfg's parameters, each run with
/// its own controller (and the vbi runs compared with the standard model).
PaperStudyResult runPaperStudy(const Config& cfg, const PaperStudyOptions& options, const std::string& dir,
                               const PaperStudyProgress& progress = {});

}  // namespace vrths
