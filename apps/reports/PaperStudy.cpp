#include "PaperStudy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <sstream>

#include "TuneFigure.h"
#include "controllers/LinearModel.h"
#include "controllers/loop/Interrupt.h"
#include "models/Json.h"
#include "models/Parameters.h"
#include "models/SafetyParams.h"
#include "models/TimeSeries.h"
#include "render/Figures.h"
#include "render/RunRecording.h"

namespace fs = std::filesystem;

namespace vrths {

namespace {

/// The recordings of the runs of one command that ended ok or stopped
/// (the standard model's left out: the figures draw it apart).
std::vector<RunRecording> loadRuns(const std::string& dir, const std::vector<PaperStudyRun>& runs,
                                   CaseCommand command, std::vector<std::string>& problems) {
    std::vector<RunRecording> out;
    for (const auto& r : runs) {
        if (r.command != command || r.controller == kStandardController) continue;
        if (r.status != kExitOk && r.status != kExitStopped) continue;
        try {
            out.push_back(RunRecording::load(dir + "/" + r.name));
        } catch (const std::exception& e) {
            problems.push_back(r.name + ": " + e.what());
        }
    }
    return out;
}

/// A metric of metrics.json formatted for the report; a list (one value per
/// span) shows its largest magnitude; "-" when absent.
std::string jsonValue(const nlohmann::ordered_json& m, const std::string& key, double scale, int decimals) {
    if (!m.is_object() || !m.contains(key)) return "-";
    const nlohmann::ordered_json& j = m.at(key);
    if (j.is_string()) return j.get<std::string>().empty() ? "-" : j.get<std::string>();
    if (j.is_array() && j.empty()) return "-";
    double v = 0;
    if (j.is_number()) {
        v = j.get<double>();
    } else if (j.is_array() && std::all_of(j.begin(), j.end(), [](const auto& x) { return x.is_number(); })) {
        v = j.front().get<double>();
        if (j.size() > 1) {
            v = 0;
            for (const auto& x : j) v = std::max(v, std::abs(x.get<double>()));
        }
    } else {
        return j.dump();  // null, a boolean, a mixed list: as written
    }
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v * scale);
    return buf;
}

std::string number(double v, const char* format = "%.3g") {
    if (!std::isfinite(v)) return "–";
    char buf[32];
    std::snprintf(buf, sizeof buf, format, v);
    return buf;
}

/// What decided a tuned row's best: its active constraints and bounds.
std::string activeText(const TunedRow& r) {
    if (r.settings == "paper") return "-";
    std::string text;
    for (const auto& a : r.active) text += (text.empty() ? "" : "; ") + a;
    return text.empty() ? "interior" : text;
}

/// report.md's table of one best-against-best comparison.
std::string tunedSection(const TunedComparison& c) {
    std::ostringstream md;
    const bool vbi = c.runCase == CaseCommand::Vbi;
    const std::string what = vbi ? "wheel-set NRMS error against the standard model [%]" : "J2 NRMS [%]";
    md << "\n### " << (vbi ? "Vehicle-bridge RTHS" : "Chirp tracking") << ": " << what << "\n\n"
       << "Tuned with `vrths tune` (" << c.engine << " engine, budget " << c.budget
       << " runs each; robust: the 95th percentile over perturbed plants 1-" << c.robust
       << "), then every setting run on the nominal plant and on " << c.heldOut << " other perturbed plants ("
       << c.heldOutFirst << "-" << c.heldOutFirst + c.heldOut - 1 << ", used by no tuning; a trip counts as "
       << "+inf). Active: what decided the best (a coordinate on a bound of its box, a constraint on its "
          "bound; interior: neither).\n\n| controller | settings | nominal | held-out median | held-out p95 "
          "| "
          "trips | tuned values | active |\n"
       << "|---|---|---|---|---|---|---|---|\n";
    for (const TunedRow& r : c.rows) {
        std::string values;
        for (const auto& [name, value] : r.tuned)
            values += (values.empty() ? "" : ", ") + name + " " + number(value);
        md << "| " << r.controller << " | " << r.settings << " | " << number(r.nominal, "%.2f") << " | "
           << number(r.heldOutMedian, "%.2f") << " | " << number(r.heldOutP95, "%.2f") << " | "
           << r.heldOutTrips << " | " << (values.empty() ? "the paper's (defaults)" : values) << " | "
           << activeText(r) << " |\n";
    }
    return md.str();
}

/// report.md's comparison at equal command noise and at equal margin.
std::string frontsSection(const ParetoResult& f) {
    std::ostringstream md;
    const bool vbi = f.runCase == CaseCommand::Vbi;
    md << "\n### " << (vbi ? "Vehicle-bridge RTHS" : "Chirp tracking")
       << " at equal command noise and at equal margin (" << f.objective
       << ")\n\nEach controller tuned under the same bound on the command's noise "
       << "(command_noise_rms, docs/MODEL.md section 15; none = unconstrained), and under phase_margin_deg "
          ">= "
       << number(f.phaseMarginBound, "%.0f") << "; each best run on the nominal plant and on " << f.heldOut
       << " held-out plants (nominal / p95). Figure: pareto_" << commandName(f.runCase) << "/pareto.png.\n\n"
       << "| bound |";
    for (const ParetoFront& c : f.fronts) md << " " << c.controller << " |";
    md << "\n|---|";
    for (size_t i = 0; i < f.fronts.size(); ++i) md << "---|";
    md << "\n";
    const auto cell = [](const FrontPoint& p) {
        return number(p.row.nominal, "%.2f") + " / " + number(p.row.heldOutP95, "%.2f") + " (noise " +
               number(1e6 * p.commandNoise, "%.3g") + " um, PM " + number(p.phaseMarginDeg, "%.0f") +
               " deg; " + activeText(p.row) + ")";
    };
    for (size_t i = 0; i < f.noiseBounds.size(); ++i) {
        md << "| "
           << (std::isfinite(f.noiseBounds[i]) ? "noise <= " + number(1e6 * f.noiseBounds[i], "%.3g") + " um"
                                               : std::string("none"))
           << " |";
        for (const ParetoFront& c : f.fronts)
            md << " " << (i < c.points.size() ? cell(c.points[i]) : "-") << " |";
        md << "\n";
    }
    md << "| PM >= " << number(f.phaseMarginBound, "%.0f") << " deg |";
    for (const ParetoFront& c : f.fronts) md << " " << cell(c.equalMargin) << " |";
    md << "\n";
    return md.str();
}

/// The study's runs, in the order they run.
std::vector<PaperStudyRun> studyRuns() {
    std::vector<PaperStudyRun> runs;
    for (const char* c : {"outer", "drc", "dob"})
        runs.push_back({std::string("chirp_") + c, CaseCommand::Chirp, c, std::nullopt});
    runs.push_back({"vbi_standard", CaseCommand::Vbi, kStandardController, std::nullopt});
    for (const char* c : {"outer", "drc", "dob"})
        runs.push_back({std::string("vbi_") + c, CaseCommand::Vbi, c, std::nullopt});
    return runs;
}

/// Each run is a case of the run API, in this process, with cfg's
/// parameters and its own controller.
void runAll(const Config& cfg, const PaperStudyOptions& options, PaperStudyResult& result,
            const PaperStudyProgress& progress) {
    std::vector<PaperStudyRun>& runs = result.runs;
    for (size_t i = 0; i < runs.size(); ++i) {
        PaperStudyRun& r = runs[i];
        if (progress.run) progress.run(i, runs.size(), r);
        std::string message;
        try {
            Config c = cfg;
            c.set("controller", r.controller);
            const Case run(r.command, c,
                           r.command == CaseCommand::Vbi && r.controller != kStandardController);
            if (progress.warning)
                for (const auto& w : run.warnings()) progress.warning(w);
            RunOutput out;
            out.dir = result.dir + "/" + r.name;
            out.configHeader = options.configHeader;
            r.status = run.run(out).exitStatus();
        } catch (const std::exception& e) {
            const Failure f = failureOf(e);
            message = f.message;
            r.status = f.status;
        }
        if (r.status != kExitOk) {
            if (progress.failed) progress.failed(r, message);
            if (r.status == kExitBadInput) break;  // the same configuration would fail every run
            if (interruptSignal()) break;          // a stop request stops the study, not just one run
        }
    }
}

/// The figures from whatever was recorded.
void drawFigures(const Config& cfg, const PaperStudyOptions& options, PaperStudyResult& result,
                 const PaperStudyProgress& progress) {
    const std::string& dir = result.dir;
    std::vector<std::string>& problems = result.problems;
    const std::vector<RunRecording> chirp = loadRuns(dir, result.runs, CaseCommand::Chirp, problems);
    const std::vector<RunRecording> vbi = loadRuns(dir, result.runs, CaseCommand::Vbi, problems);
    const auto write = [&](const std::string& name, const std::function<Figure()>& make) {
        try {
            Figure f = make();
            resizeFigure(f, options.figureWidth, options.figureHeight);
            writeFigureFiles(f, dir + "/" + name);
            result.figures.push_back(name);
            if (progress.figure) progress.figure(name);
        } catch (const std::exception& e) {
            problems.push_back(name + ": " + e.what());
        }
    };
    if (!chirp.empty()) {
        write("fig6_chirp_tracking", [&] { return chirpTrackingFigure(chirp); });
        write("fig6_tracking_error", [&] { return chirpErrorFigure(chirp); });
        write("bode_table", [&] {
            const LinearTableModel model(
                LinearModelParams::fromConfig(cfg, PlantParams::fromConfig(cfg).table));
            const ChirpParams chirpParams = ChirpParams::fromConfig(cfg);
            BodeOptions o;
            o.fMin = chirpParams.f0;
            o.fMax = chirpParams.f1;
            return bodeFigure(chirp, model.A(), model.B(), LinearTableModel::Cx(), o);
        });
    }
    // The standard model: its own run, else the comparison one of the vbi runs wrote.
    std::unique_ptr<RunRecording> standard;
    for (const std::string candidate :
         {"vbi_standard", "vbi_outer/standard", "vbi_drc/standard", "vbi_dob/standard"}) {
        if (standard) break;
        try {
            if (fs::exists(dir + "/" + candidate + "/timeseries.csv"))
                standard = std::make_unique<RunRecording>(RunRecording::load(dir + "/" + candidate));
        } catch (const std::exception& e) {
            problems.push_back(candidate + ": " + e.what());
        }
    }
    if (standard && !vbi.empty()) {
        write("fig7_wheelset", [&] { return wheelsetFigure(*standard, vbi); });
        write("fig7_wheelset_error", [&] { return wheelsetErrorFigure(*standard, vbi); });
    }
}

/// Best against best: every controller tuned, on the reference engine
/// unless the user chose one.
void compareTunedControllers(const Config& cfg, const PaperStudyOptions& options, PaperStudyResult& result,
                             const PaperStudyProgress& progress) {
    const Config tunedCfg = withReferenceEngineByDefault(cfg, options.givenKeys);
    TuneOptions o;
    o.budget = options.budget;
    o.robust = options.robust;
    o.workers = options.workers;
    const std::vector<std::string> controllers{"outer", "drc", "dob"};
    const std::vector<CaseCommand> cases{CaseCommand::Chirp, CaseCommand::Vbi};
    // compareTuned and traceFronts count their own evaluations: two tunings
    // per controller, then the fronts'.
    const long compared = long(controllers.size()) * 2 * o.budget;
    const long perCase =
        compared + (options.pareto > 0 ? frontEvaluations(o, controllers.size(), options.pareto) : 0);
    long before = 0;  // the evaluations of the tunings before
    const TuneProgress evaluations = [&](long done, long, double) {
        if (progress.tuning) progress.tuning(before + done, perCase * long(cases.size()));
    };

    for (const CaseCommand c : cases) {
        const long caseBefore = before;
        try {
            result.tuned.push_back(compareTuned(tunedCfg, c, controllers, o, options.heldOut,
                                                result.dir + "/tuned", progress.tuned, evaluations));
            if (options.pareto > 0 && !interruptSignal()) {
                before = caseBefore + compared;
                TuneOptions po = o;
                po.runCase = c;
                const std::string dir = result.dir + "/pareto_" + commandName(c);
                result.fronts.push_back(traceFronts(tunedCfg, controllers, po, options.pareto,
                                                    options.heldOut, options.margin, dir, progress.tuned,
                                                    evaluations));
                writeParetoFigure(result.fronts.back(), dir);
            }
        } catch (const std::exception& e) {
            result.problems.push_back(std::string("tuned ") + commandName(c) + ": " + e.what());
        }
        before = caseBefore + perCase;
    }
}

/// report.md's text (problems met reading metrics.json are added to result's).
std::string reportText(const PaperStudyOptions& options, PaperStudyResult& result) {
    const std::string& dir = result.dir;
    std::ostringstream md;
    md << "# vrths study\n\nThe paper's comparison: the 0.1-5 Hz chirp tracking test (Fig. 6) and the "
          "vehicle-bridge RTHS (Fig. 7) with the controllers `outer`, `drc` and `dob`, and the standard "
          "model (table transfer function 1). Written by `vrths study`";
    if (!options.invocation.empty()) {
        md << " with";
        for (const auto& a : options.invocation) md << " `" << a << "`";
    }
    md << ".\n\n## Runs\n\n| run | command | controller | uses specimen knowledge | exit status |\n"
          "|---|---|---|---|---|\n";
    for (const auto& r : result.runs) {
        const ControllerInfo* info = ControllerRegistry::instance().find(r.controller);
        md << "| `" << r.name << "` | " << commandName(r.command) << " | " << r.controller << " | "
           << (info ? (info->usesSpecimen ? "yes" : "no") : "– (the standard model)") << " | "
           << (r.status ? std::to_string(int(*r.status)) : std::string("not run")) << " |\n";
    }
    // A section of the report: a table of the metrics.json of the runs of
    // one command, a row per run that wrote one: the controller, then each
    // column's value.
    struct Column {
        const char* title;
        const char* key;
        double scale;
        int decimals;
    };
    const auto metricsTable = [&](const std::string& title, CaseCommand command,
                                  const std::vector<Column>& columns) {
        md << "\n## " << title << "\n\n| controller |";
        for (const Column& c : columns) md << " " << c.title << " |";
        md << "\n|---|";
        for (size_t i = 0; i < columns.size(); ++i) md << "---|";
        md << "\n";
        for (const auto& r : result.runs) {
            const std::string path = dir + "/" + r.name + "/metrics.json";
            if (r.command != command || !fs::exists(path)) continue;
            try {
                const auto m = readJsonFile(path);
                std::string row = "| " + r.controller;
                for (const Column& c : columns) row += " | " + jsonValue(m, c.key, c.scale, c.decimals);
                md << row << " |\n";
            } catch (const std::exception& e) {
                result.problems.push_back(r.name + "/metrics.json: " + e.what());
            }
        }
    };
    const std::vector<Column> chirp{
        {"J1 delay [ms]", "J1_delay_ms", 1, 2},     {"J2 NRMS [%]", "J2_nrms_percent", 1, 2},
        {"J3 peak [%]", "J3_peak_percent", 1, 2},   {"FEI amplitude [-]", "FEI_amplitude", 1, 4},
        {"FEI phase [deg]", "FEI_phase_deg", 1, 2}, {"FEI delay [ms]", "FEI_delay_ms", 1, 2}};
    const std::vector<Column> vbi{
        {"wheel-set NRMS error [%]", "wheelset_nrms_error_percent", 1, 2},
        {"wheel-set peak error [%]", "wheelset_peak_error_percent", 1, 2},
        {"max midspan deflection [mm]", "max_midspan_deflection_m", 1e3, 3},
        {"max car-body acceleration [m/s²]", "max_carbody_acceleration_m_s2", 1, 4}};
    metricsTable("Chirp tracking (docs/MODEL.md section 9)", CaseCommand::Chirp, chirp);
    metricsTable("Vehicle-bridge RTHS (wheel set against the standard model)", CaseCommand::Vbi, vbi);
    if (!result.tuned.empty()) {
        md << "\n## Best against best\n\nEach controller at the paper's settings, at its best on the nominal "
              "plant, and at its best over perturbed plants (docs/MODEL.md section 13). The tunable "
              "parameters and their bounds are the controllers' declarations (`vrths controllers "
              "--tunables`); the "
              "figures depend on them, on the budget and on the spreads (spread.*).\n";
        for (const auto& c : result.tuned) md << tunedSection(c);
        for (const auto& f : result.fronts) md << frontsSection(f);
    }
    const std::vector<std::pair<std::string, std::string>> captions{
        {"fig6_chirp_tracking",
         "Fig. 6: tracking displacement of the table, chirp 0.1-5 Hz (reference and x_table per controller; "
         "zoom on the last 2 s)"},
        {"fig6_tracking_error", "Tracking error x_table - x_ref of the chirp runs"},
        {"bode_table",
         "Achieved table transfer function x_table/x_ref (H1 estimate, Welch: Hann, 4096 samples, 50 % "
         "overlap) and the Eq. 5 model"},
        {"fig7_wheelset",
         "Fig. 7: wheel-set displacement of the standard model and the RTHS runs (zoom on the largest peak)"},
        {"fig7_wheelset_error", "Wheel-set displacement error against the standard model"}};
    md << "\n## Figures\n\nPNG shown; an SVG of each sits beside it.\n";
    for (const auto& c : captions)
        if (std::find(result.figures.begin(), result.figures.end(), c.first) != result.figures.end())
            md << "\n### " << c.second << "\n\n![" << c.first << "](" << c.first << ".png)\n";
    if (!result.problems.empty()) {
        md << "\n## Problems\n\n";
        for (const auto& p : result.problems) md << "- " << p << "\n";
    }
    return md.str();
}

}  // namespace

long PaperStudyResult::runsOk() const {
    return long(
        std::count_if(runs.begin(), runs.end(), [](const PaperStudyRun& r) { return r.status == kExitOk; }));
}

ExitStatus PaperStudyResult::exitStatus() const {
    return runsOk() == long(runs.size()) && problems.empty() ? kExitOk : kExitError;
}

PaperStudyResult runPaperStudy(const Config& cfg, const PaperStudyOptions& options, const std::string& dir,
                               const PaperStudyProgress& progress) {
    // The paper's study is of the quarter vehicle on one table (its figures
    // read one table's columns): the car's is a sweep of studies/car.ini.
    if (PlantParams::fromConfig(cfg).isCar())
        throw ConfigError("specimen", cfg.getString("specimen"),
                          "the paper's study is the quarter vehicle's on one table (the car's: vrths sweep "
                          "--study studies/car.ini)");
    if (options.tuned) SpreadParams::fromConfig(cfg);  // the robust tunings' spreads (refused ones throw)
    PaperStudyResult result;
    result.dir = dir;
    result.runs = studyRuns();
    prepareOutputDir(dir);  // a bad directory is bad input on `out`, before anything is written
    runAll(cfg, options, result, progress);
    drawFigures(cfg, options, result, progress);
    if (options.tuned && !interruptSignal()) compareTunedControllers(cfg, options, result, progress);
    result.report = dir + "/report.md";
    writeFileAtomically(result.report, reportText(options, result));
    return result;
}

}  // namespace vrths
