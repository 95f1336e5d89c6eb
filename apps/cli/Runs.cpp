#include "Runs.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <set>

#include "LinkCommands.h"
#include "RenderCommands.h"
#include "RunSupport.h"
#include "apps/reports/TuneFigure.h"
#include "apps/runs/Pareto.h"
#include "apps/runs/Robustness.h"
#include "apps/runs/Tune.h"
#include "controllers/loop/Interrupt.h"
#include "models/Metrics.h"

namespace vrths {

namespace {

/// Runs a case into the command's output directory with progress on stderr.
RunResult runInto(const Case& c, const CommandLine& cl, const std::string& dir) {
    for (const auto& w : c.warnings()) warn(w);
    RunOutput out;
    out.dir = dir;
    out.configHeader = pluginHeader(cl);
    Progress progress;
    RunResult r = c.run(out, progress.callback());
    progress.finish();
    // What the run itself found (realtime.priority refused): after the case's own.
    for (size_t i = c.warnings().size(); i < r.warnings.size(); ++i) warn(r.warnings[i]);
    return r;
}

/// A car run's table (metrics.json table_scale, table_force_capacity_N,
/// max_abs_F_actuator_N): the scale it ran with and its force margin.
void printCarTable(const nlohmann::ordered_json& m) {
    if (!m.contains("table_scale")) return;
    const bool isAuto = m.at("table_scale_auto").get<bool>();
    const double capacity = m.at("table_force_capacity_N").get<double>();
    std::printf("table.scale %g%s: capacity A_p*p_s %.1f kN per table", m.at("table_scale").get<double>(),
                isAuto ? " (auto: 2 per wheel set on the platen)" : "", 1e-3 * capacity);
    if (m.contains("max_abs_F_actuator_N"))
        std::printf(", peak actuator force %.2f kN = %.1f %% of it",
                    1e-3 * m.at("max_abs_F_actuator_N").get<double>(),
                    100.0 * m.at("force_capacity_fraction").get<double>());
    std::printf("\n");
}

}  // namespace

ExitStatus listControllersCommand(const CommandLine& cl) {
    if (cl.tunables) {  // what `vrths tune --params` may name, with the bounds at the configured rate
        const double rateHz = cl.config.getReal("control.rate_hz");
        std::printf("%-12s %-28s %-7s %12s %12s %5s  %s\n", "controller", "tunable", "scale", "lower",
                    "upper", "unit", "what");
        for (const auto& c : ControllerRegistry::instance().all())
            for (const auto& t : c.tunables)
                std::printf("%-12s %-28s %-7s %12g %12g %5s  %s\n", c.name.c_str(), t.name.c_str(),
                            t.scale == TuneScale::Log ? "log" : "linear", t.lower, t.upperAt(rateHz),
                            t.unit.c_str(), t.help.c_str());
        return kExitOk;
    }
    for (const auto& c : ControllerRegistry::instance().all())
        std::printf("%-12s %s%s\n", c.name.c_str(), c.description.c_str(),
                    c.usesSpecimen ? " [uses specimen knowledge]" : "");
    for (const StandardModelInfo& s : standardModels()) std::printf("%-12s %s\n", s.name, s.description);
    return kExitOk;
}

ExitStatus designCommand(const CommandLine& cl) {
    std::printf("%s\n", designOf(cl.config).str().c_str());
    return kExitOk;
}

namespace {

/// What a chirp's summary says of its tracking: J1-J3 for the sweep; for a
/// step (chirp.signal = step) its rise time, overshoot, settling time and
/// steady-state error instead (J1-J3 stay in metrics.json); with one of the
/// car's tables driven (chirp.table), each other table's peak ratio, the
/// coupling the run measures.
std::string chirpFigures(const nlohmann::ordered_json& m, const Config& cfg) {
    const auto field = [&m](const char* key) { return m.contains(key) ? numberOf(m.at(key)) : NAN; };
    std::string text;
    if (m.contains("step")) {
        const auto& s = m.at("step");
        const auto of = [&s](const char* key) { return numberOf(s.at(key)); };
        const nlohmann::ordered_json* coupling = m.contains("coupling") ? &m.at("coupling") : nullptr;
        text = "step " + figure("%g", 1e3 * cfg.getReal("chirp.amplitude")) + " mm" +
               (coupling ? " on table " + std::to_string(coupling->at("driven_table").get<long>()) : "") +
               ": rise " + figure("%.1f", 1e3 * of("rise_time_s")) + " ms, overshoot " +
               figure("%.2f", of("overshoot_percent")) + " %, settling " +
               figure("%.3f", of("settling_time_s")) + " s, steady-state error " +
               figure("%.2f", 1e6 * of("steady_state_error_m")) + " um";
    } else if (m.contains("J1_delay_ms")) {
        text = "J1 " + figure("%.2f", field("J1_delay_ms")) + " ms";
    } else {  // without the whole series (metrics.keep_series = off) J1 is per window only
        text = "J1 per window";
    }
    if (!m.contains("step"))
        text += ", J2 " + figure("%.2f", field("J2_nrms_percent")) + " %, J3 " +
                figure("%.2f", field("J3_peak_percent")) + " %";
    if (m.contains("coupling")) {
        const auto& c = m.at("coupling");
        const bool step = c.contains("signal") && c.at("signal") == "step";
        text += step ? ", coupling (peak against the step):"
                     : ", coupling (peak against table " + std::to_string(c.at("driven_table").get<long>()) +
                           "'s):";
        for (const auto& t : c.at("tables")) {
            text += " table " + std::to_string(t.at("table").get<long>()) + " " +
                    threeDigits(100 * numberOf(t.at("peak_ratio"))) + " %";
            if (step) text += " at " + figure("%.3f", numberOf(t.at("peak_time_s"))) + " s";
            text += ",";
        }
        text.pop_back();
    }
    return text;
}

}  // namespace

ExitStatus runChirpCommand(const CommandLine& cl) {
    const Case c = Case::chirp(cl.config);  // validates everything before writing anything
    std::optional<RenderOptions> render;
    if (cl.render) render = renderOptionsFromCommandLine(cl);  // validated before any output
    const std::string dir = outputDir(cl);
    const RunResult r = runInto(c, cl, dir);
    if (r.status != RunStatus::Ok) return reportStop(r.command, r, dir);
    const auto& m = r.metrics.json();
    std::printf("chirp %s/%s: %s%s, %ld samples, %.2f s wall -> %s\n", c.controllerName().c_str(),
                r.run.stats.engine.c_str(), chirpFigures(m, c.config()).c_str(), pacingSummary(m).c_str(),
                r.run.samples, r.run.stats.wallSeconds, dir.c_str());
    printCarTable(m);
    return render ? renderRunDirectory(*render, dir) : kExitOk;
}

ExitStatus runVbiCommand(const CommandLine& cl) {
    if (!cl.link.empty()) return vbiLinkCommand(cl);  // the substructure against a served table
    const Case c = Case::vbi(cl.config, cl.compareStandard);
    std::optional<RenderOptions> render;
    if (cl.render) render = renderOptionsFromCommandLine(cl);  // validated before any output
    const std::string dir = outputDir(cl);
    const RunResult r = runInto(c, cl, dir);
    if (r.run.stats.status != RunStatus::Ok || r.status == RunStatus::Interrupted)
        return reportStop(r.command, r, dir);
    if (r.status != RunStatus::Ok) {
        std::fprintf(stderr, "vrths: the standard model for --compare-standard stopped (%s)\n",
                     statusName(r.status));
        return r.exitStatus();
    }
    const TimeSeries& ts = r.series();
    const auto& m = r.metrics.json();
    // --compare-standard: the wheel set's error against the standard model
    // (the car: its worst table's, and which).
    std::string standard;
    if (m.contains("standard") && m.at("standard").contains("wheelset_nrms_error_percent")) {
        const auto& s = m.at("standard");
        const bool car = s.contains("worst_table");
        const long worstTable = car ? s.at("worst_table").get<long>() : 0;
        const auto& worst = car ? s.at("tables").at(size_t(worstTable - 1)) : s;
        const auto percent = [&worst](const char* key) { return figure("%.2f", numberOf(worst.at(key))); };
        standard = car ? ", wheel sets vs standard: worst table " + std::to_string(worstTable) + " NRMS "
                       : std::string(", wheel set vs standard: NRMS ");
        standard += percent("wheelset_nrms_error_percent") + " %, peak " +
                    percent("wheelset_peak_error_percent") + " %";
    }
    std::printf("vbi %s/%s: %.0f km/h, %ld samples, max midspan %.3f mm%s%s, %.2f s wall -> %s\n",
                c.controllerName().c_str(), r.run.stats.engine.c_str(), c.config().getReal("run.speed_kmh"),
                long(ts.rows()), ts.rows() ? 1e3 * maxAbs(ts.get("midspan_1")) : 0.0, standard.c_str(),
                pacingSummary(m).c_str(), r.run.stats.wallSeconds, dir.c_str());
    printCarTable(r.metrics.json());
    return render ? renderRunDirectory(*render, dir) : kExitOk;
}

ExitStatus runRobustnessCommand(const CommandLine& cl) {
    const Config& cfg = cl.config;  // on the reference engine unless given (the command table's defaults)
    const CaseCommand runCase = cl.caseKind;
    const std::string caseName = commandName(runCase);
    RunOutput out;
    out.dir = outputDir(cl);
    out.configHeader = "# vrths robustness --samples " + std::to_string(cl.samples) + " --case " + caseName +
                       "\n" + pluginHeader(cl);
    Progress progress;
    const auto step = [&progress](long i, long n) { progress.step("robustness", i, n, "perturbed plants"); };
    const RobustnessResult r = runRobustness(cfg, runCase, cl.samples, out, step);
    progress.finish();
    for (const auto& w : r.warnings) warn(w);
    const SpreadParams& spreads = r.spreads;
    const bool seismic = runCase == CaseCommand::Seismic;
    const std::string what = seismic ? "seismic " + cfg.getString("seismic.record") + ", partition " +
                                           cfg.getString("seismic.partition") + ", actuator.model " +
                                           cfg.getString("actuator.model")
                             : runCase == CaseCommand::Vbi ? "vehicle-bridge vs standard model"
                                                           : "chirp";
    std::printf("robustness: %s, %s (specimen %s), %ld perturbed plants, %s engine, run.seed %lu\n",
                r.controller.c_str(), what.c_str(),
                seismic      ? cfg.getString("specimen").c_str()
                : r.specimen ? "on"
                             : "off",
                r.draws, r.engine.c_str(), r.seed);
    if (r.spring || r.benchmarkActuator) {
        const auto& sigma = r.summary.json()["normal_sigmas"];
        std::printf("normal draws (+- sigma):");
        for (const auto& [key, value] : sigma.items())
            std::printf(" %s %g", key.c_str(), value.get<double>());
        std::printf("\n");
    }
    if (!r.benchmarkActuator || !r.spring)
        std::printf(
            "spreads (uniform +-): bulk modulus %g, platen mass %g, leakage %g, valve gain %g, vehicle "
            "masses "
            "%g, stiffnesses %g, dampings %g\n",
            spreads.bulkModulus, spreads.platenMass, spreads.leakage, spreads.valveGain,
            spreads.vehicleMasses, spreads.vehicleStiffnesses, spreads.vehicleDampings);
    std::printf("%-22s %10s %10s %10s %10s %10s\n", "metric", "nominal", "mean", "median", "p95", "worst");
    for (const RobustnessRow& row : r.rows)
        std::printf("%-22s %10.3f %10.3f %10.3f %10.3f %10.3f\n", row.label, row.nominal, row.s.mean,
                    row.s.median, row.s.p95, row.s.worst);
    std::printf("interlock trips: %ld of %ld", r.trips, r.draws);
    for (const auto& [reason, n] : r.tripReasons) std::printf(" (%s: %ld)", reason.c_str(), n);
    std::printf("\n-> %s (%.1f s wall)\n", out.dir.c_str(), r.wallSeconds);
    if (r.status != RunStatus::Ok)
        std::fprintf(stderr,
                     "vrths: robustness interrupted after %ld of %ld samples (results so far kept in %s)\n",
                     r.draws, cl.samples, out.dir.c_str());
    return r.exitStatus();
}

namespace {

/// Prints a front's table: each tuning's bound, the best's noise, margin,
/// nominal objective and held-out p95, and what was active.
void printFronts(const ParetoResult& r) {
    std::printf("%-8s %-34s %12s %9s %12s %12s  %s\n", "", "bound", "noise [um]", "PM [deg]",
                (r.objective + " nom").c_str(), (r.objective + " p95").c_str(), "active at the best");
    for (const ParetoFront& f : r.fronts) {
        for (const FrontPoint* p : f.rows()) {
            std::string active;
            for (const auto& a : p->row.active) active += (active.empty() ? "" : ", ") + a;
            std::printf("%-8s %-34s %12.4g %9.1f %12.4g %12.4g  %s%s\n", f.controller.c_str(),
                        p->bound.empty() ? "none" : p->bound.c_str(), 1e6 * p->commandNoise,
                        p->phaseMarginDeg, p->row.nominal, p->row.heldOutP95,
                        active.empty() ? "-" : active.c_str(), p->dominated ? " (dominated)" : "");
        }
    }
}

/// `vrths tune --pareto N`: the front of the configured controller.
ExitStatus paretoCommand(const CommandLine& cl, const TuneOptions& o, const std::string& dir) {
    Progress progress;  // one step per tuning: the bounds and the margin row
    long done = 0;
    const ParetoResult r = traceFronts(
        cl.config, {cl.config.getString("controller")}, o, cl.pareto, cl.heldOut, cl.margin, dir,
        [&](const std::string& text) { progress.step("tune --pareto", ++done, cl.pareto + 1, text); });
    progress.finish();
    writeParetoFigure(r, dir);
    std::printf(
        "tune --pareto, %s case: %s against the command's noise, %d bounds, %ld held-out plants, %.1f s\n",
        commandName(r.runCase), r.objective.c_str(), cl.pareto, r.heldOut, r.wallSeconds);
    printFronts(r);
    std::printf("-> %s (pareto.json, pareto.csv, pareto.png)\n", dir.c_str());
    return interruptSignal() ? exitStatusFor(RunStatus::Interrupted) : kExitOk;
}

}  // namespace

ExitStatus runTuneCommand(const CommandLine& cl) {
    const Config& cfg = cl.config;  // on the reference engine unless given (the command table's defaults)
    const std::set<std::string>& given = cl.givenKeys;
    TuneOptions o;
    o.runCase = cl.caseKind;
    o.objective = cl.objective;
    o.params = cl.params;
    o.budget = cl.budget > 0 ? cl.budget : kTuneBudget;
    o.robust = cl.robust;
    o.starts = cl.starts;
    o.workers = cl.workers;
    o.optimizer = cl.optimizer;
    o.constraints = cl.constraints;
    o.penalties = cl.penalties;
    RunOutput out;
    out.dir = outputDir(cl);
    out.configHeader = pluginHeader(cl);
    if (cl.pareto > 0) return paretoCommand(cl, o, out.dir);
    Progress progress;
    const TuneResult r = runTune(cfg, given, o, out, [&progress](long done, long budget, double best) {
        char text[64];
        std::snprintf(text, sizeof text, "evaluations, best %.4g", best);
        progress.step("tune", done, budget, text);
    });
    progress.finish();
    writeTuneConvergence(r, out.dir);

    std::printf("tune %s, %s case, %s engine: objective %s%s, %zu evaluations (%s), %.1f s wall\n",
                r.controller.c_str(), commandName(r.runCase), r.engine.c_str(), r.objective.c_str(),
                r.robust > 0 ? (" (p95 over " + std::to_string(r.robust) + " perturbed plants)").c_str() : "",
                r.evaluations.size(), r.optimizer.c_str(), r.wallSeconds);
    const TuneEvaluation* best = r.best >= 0 ? &r.evaluations[size_t(r.best)] : nullptr;
    std::printf("%-32s %14s %14s\n", "", "start", "best");
    std::printf("%-32s %14.6g %14.6g\n", r.objective.c_str(),
                r.evaluations.empty() ? NAN : r.evaluations[0].value, best ? best->value : NAN);
    if (r.robust > 0) std::printf("%-32s %14s %14.6g\n", (r.metric + " nominal").c_str(), "", r.bestNominal);
    for (size_t i = 0; i < r.params.size(); ++i)
        std::printf("%-32s %14.6g %14.6g  [%s, %g..%g %s]\n", r.params[i].name.c_str(),
                    r.evaluations.empty() ? NAN : r.evaluations[0].values[i], best ? best->values[i] : NAN,
                    r.params[i].scale == TuneScale::Log ? "log" : "linear", r.lower[i], r.upper[i],
                    r.params[i].unit.c_str());
    for (size_t i = 0; best && i < r.constraints.size(); ++i)
        std::printf("%-32s %14s %14.6g  [%s]\n", r.constraints[i].text.c_str(), "", best->figures[i],
                    best->feasible || (r.constraints[i].atMost ? best->figures[i] <= r.constraints[i].bound
                                                               : best->figures[i] >= r.constraints[i].bound)
                        ? "met"
                        : "VIOLATED");
    for (size_t i = 0; best && i < r.penalties.size(); ++i)
        std::printf("%-32s %14s %14.6g\n", r.penalties[i].text.c_str(), "",
                    best->figures[r.constraints.size() + i]);
    std::string active;
    for (const auto& a : r.active) active += (active.empty() ? "" : ", ") + a;
    if (best)
        std::printf("active at the best: %s\n",
                    !active.empty() ? active.c_str()
                    : r.converged   ? "nothing (an interior optimum)"
                                    : "nothing at a bound, but the budget was spent before a local search "
                                      "converged (raise --budget to know whether it is an optimum)");
    std::printf("-> %s (tune.json, best.ini, convergence.png)\n", out.dir.c_str());
    if (r.status != RunStatus::Ok) {
        std::fprintf(stderr, "vrths: tune interrupted after %zu evaluations (results so far kept in %s)\n",
                     r.evaluations.size(), out.dir.c_str());
        return r.exitStatus();
    }
    if (!best) {
        std::fprintf(stderr, "vrths: no point of the search ran to the end (see %s/tune.json)\n",
                     out.dir.c_str());
        return kExitStopped;
    }
    return kExitOk;
}

}  // namespace vrths
