// The lab loop from Python: the identification test (vrths.excite), the
// fits of a recording (vrths.identify), the tuning (vrths.tune).

#include <cmath>

#include "Module.h"
#include "apps/identify/Identification.h"
#include "apps/reports/TuneFigure.h"
#include "apps/runs/Excitation.h"
#include "apps/runs/RunDefaults.h"
#include "apps/runs/Seismic.h"
#include "apps/runs/Tune.h"
#include "models/Files.h"

namespace vrths::python {

namespace {

Result excite(py::object config, py::object out, const std::string& signal, py::kwargs kw) {
    ConfigValues c = makeConfig(config, kw);
    const Config cfg = withOpenLoopBareTableByDefault(c.cfg, c.given);  // as the CLI
    const ExcitationKind kind = excitationKindOf(signal);
    RunOutput output;
    if (!out.is_none()) {
        output.dir = py::str(out);
        output.configHeader = excitationConfigHeader(kind);
    }
    return Result(runCasePolled(
        [&](const ProgressCallback& progress) { return runExcitation(cfg, kind, output, progress); }));
}

/// columns= / units= as the CLI's text: "q=NAME,..." or a dict {q: name}.
std::string assignmentText(py::handle value) {
    if (value.is_none()) return "";
    if (!py::isinstance<py::dict>(value)) return py::str(value);
    std::string text;
    for (auto item : value.cast<py::dict>())
        text += (text.empty() ? "" : ",") + std::string(py::str(item.first)) + "=" +
                (py::isinstance<py::float_>(item.second) ? formatExact(item.second.cast<double>())
                                                         : std::string(py::str(item.second)));
    return text;
}

/// data=: a CSV path (readRecording), a vrths.Result or Series (its
/// columns), or a mapping {column: array} (recordingOfColumns).
Recording recordingOf(py::object data, const ColumnMap& columns) {
    if (py::isinstance<py::str>(data) || py::hasattr(data, "__fspath__"))
        return readRecording(py::str(data), columns);
    if (py::isinstance<Result>(data))
        data = py::cast(data.cast<Result&>().series, py::return_value_policy::copy);
    if (!py::hasattr(data, "keys"))
        throw py::type_error("data must be a CSV path, a vrths.Result or a dict {column: array}");
    std::map<std::string, std::vector<double>> values;
    for (py::handle name : data.attr("keys")()) {
        const std::string column = py::str(name);
        py::array_t<double, py::array::c_style | py::array::forcecast> a(data[name]);
        if (a.ndim() != 1) throw ConfigError("data", column, "a column must be a 1-D array");
        values[column].assign(a.data(), a.data() + a.size());
    }
    return recordingOfColumns(py::isinstance<py::dict>(data) ? "(arrays)" : "(a vrths.Result)", values,
                              columns);
}

/// The fits' responses to the recorded command as NumPy arrays.
py::dict identifiedResponses(const Identification& id) {
    py::dict d;
    if (id.eq5) {
        py::dict e;
        e["x"] = numpyArray(id.eq5->x);
        if (!id.eq5->a.empty()) e["a"] = numpyArray(id.eq5->a);
        d["eq5"] = e;
    }
    if (id.eq13) {
        py::dict e;
        e["x"] = numpyArray(id.eq13->x);
        if (!id.eq13->F.empty()) e["F"] = numpyArray(id.eq13->F);
        if (!id.eq13->a.empty()) e["a"] = numpyArray(id.eq13->a);
        d["eq13"] = e;
    }
    return d;
}

py::dict identifyData(py::object data, py::object columnsArg, py::object unitsArg, const std::string& model,
                      py::object config, py::object out, py::kwargs kw) {
    if (data.is_none()) throw ConfigError("data", "", "vrths.identify needs data= (a recording)");
    const ConfigValues c = makeConfig(config, kw);
    const ColumnMap columns = ColumnMap::parse(assignmentText(columnsArg), assignmentText(unitsArg));
    const Recording rec = recordingOf(data, columns);
    std::optional<Identification> id;
    {
        py::gil_scoped_release release;
        id = identify(rec, columns, model, c.cfg);
    }
    std::vector<std::string> files;
    if (!out.is_none()) {  // as the CLI
        const std::string dir = py::str(out);
        prepareOutputDir(dir);
        files = writeIdentification(*id, dir);
    }
    py::dict d = parseJson(identificationJson(*id).str());  // identified.json's fields
    const bool usable = identificationProblems(*id).empty();
    py::object identified = py::none();
    if (usable) {
        ConfigValues cfg = c;
        applyIni(identifiedIni(*id), cfg.cfg, "identified.ini", &cfg.given);
        identified = py::cast(cfg);
    }
    d["config"] = identified;
    d["response"] = identifiedResponses(*id);
    d["files"] = files;
    d["exit_status"] = int(usable ? kExitOk : kExitStopped);
    return d;
}

/// A tuning's evaluations as columns: stage, status, message (lists of str),
/// objective and each coordinate (NumPy arrays, NaN for a bad point's objective).
py::dict tuneEvaluations(const TuneResult& r) {
    std::vector<std::string> stage, status, message;
    std::vector<double> objective;
    std::vector<std::vector<double>> values(r.params.size());
    for (const TuneEvaluation& e : r.evaluations) {
        stage.push_back(e.stage);
        status.push_back(statusName(e.status));
        message.push_back(e.message);
        objective.push_back(e.objective);
        for (size_t i = 0; i < values.size(); ++i) values[i].push_back(e.values[i]);
    }
    py::dict d;
    d["stage"] = stage;
    d["status"] = status;
    d["message"] = message;
    d["objective"] = numpyArray(objective);
    for (size_t i = 0; i < values.size(); ++i) d[py::str(r.params[i].name)] = numpyArray(values[i]);
    return d;
}

/// The configuration of a tuning's best point as a vrths.Config (None
/// without a good point).
py::object bestConfig(const TuneResult& r) {
    if (r.best < 0) return py::none();
    ConfigValues c{r.bestConfig, {}};
    for (const auto& [key, value] : r.bestConfig.values())
        if (value != findParameter(key)->defaultValue) c.given.insert(key);
    return py::cast(c);
}

}  // namespace

py::dict tuneResultDict(const TuneResult& r) {
    py::dict d;
    d["status"] = statusName(r.status);
    d["controller"] = r.controller;
    d["engine"] = r.engine;
    d["case"] = commandName(r.runCase);
    d["objective"] = r.objective;
    d["metric"] = r.metric;
    d["budget"] = r.budget;
    d["robust"] = r.robust;
    d["optimizer"] = r.optimizer;
    std::vector<std::string> names;
    for (const auto& t : r.params) names.push_back(t.name);
    d["params"] = names;
    d["lower"] = numpyArray(r.lower);
    d["upper"] = numpyArray(r.upper);
    d["evaluations"] = tuneEvaluations(r);
    d["best_index"] = r.best;
    py::dict bestValues;
    if (r.best >= 0)
        for (size_t i = 0; i < names.size(); ++i)
            bestValues[py::str(names[i])] = r.evaluations[size_t(r.best)].values[i];
    d["best_values"] = bestValues;
    d["best_objective"] = r.best >= 0 ? r.evaluations[size_t(r.best)].objective : NAN;
    d["active"] = r.active;
    d["converged"] = r.converged;
    d["best_nominal"] = r.bestNominal;
    d["best"] = bestConfig(r);
    d["best_ini"] = r.bestIni;
    d["stop_reasons"] = r.stopReasons;
    d["wall_time_s"] = r.wallSeconds;
    d["summary"] = parseJson(r.json.str());  // tune.json
    d["exit_status"] = int(r.status != RunStatus::Ok ? r.exitStatus() : r.best < 0 ? kExitStopped : kExitOk);
    return d;
}

namespace {

/// A keyword given as one text or a list of texts.
std::vector<std::string> textList(py::object value) {
    std::vector<std::string> out;
    if (value.is_none()) return out;
    if (py::isinstance<py::str>(value)) value = py::make_tuple(value);
    for (py::handle v : value) out.push_back(py::str(v));
    return out;
}

py::dict tune(py::object config, py::object out, const std::string& caseName, const std::string& objective,
              py::object params, long budget, long robust, int starts, const std::string& optimizer,
              py::object workers, py::object constraint, py::object penalty, int pareto, long heldOut,
              double margin, py::kwargs kw) {
    ConfigValues c = makeConfig(config, kw);
    TuneOptions o;
    o.runCase = caseCommandOf(caseName, "case");
    const Config cfg =
        withCaseDefaults(o.runCase, withReferenceEngineByDefault(c.cfg, c.given), c.given);  // as the CLI
    o.objective = objective;
    if (!params.is_none()) {
        if (py::isinstance<py::str>(params)) params = py::make_tuple(params);
        for (py::handle name : params) o.params.push_back(py::str(name));
    }
    o.budget = budget;
    o.robust = robust;
    o.starts = starts;
    o.optimizer = optimizer;
    o.workers = workers.is_none() ? 0 : workers.cast<int>();
    for (const std::string& text : textList(constraint)) o.constraints.push_back(TuneConstraint::parse(text));
    for (const std::string& text : textList(penalty)) o.penalties.push_back(TunePenalty::parse(text));
    RunOutput output;
    if (!out.is_none()) output.dir = py::str(out);
    if (pareto > 0) {  // `vrths tune --pareto N`: the front, pareto.json's fields
        std::optional<ParetoResult> f;
        runPolled([&] {
            f = traceFronts(cfg, {cfg.getString("controller")}, o, pareto, heldOut, margin, output.dir);
            if (!output.dir.empty()) writeParetoFigure(*f, output.dir);
        });
        py::dict d = parseJson(f->json.str());
        if (!output.dir.empty())
            d["files"] = std::vector<std::string>{output.dir + "/pareto.json", output.dir + "/pareto.csv",
                                                  output.dir + "/pareto.png", output.dir + "/pareto.svg"};
        return d;
    }
    std::optional<TuneResult> r;
    runPolled([&] {
        r = runTune(cfg, c.given, o, output);
        if (!output.dir.empty()) writeTuneConvergence(*r, output.dir);  // as the CLI
    });
    py::dict d = tuneResultDict(*r);
    if (!output.dir.empty())
        d["files"] =
            std::vector<std::string>{output.dir + "/tune.json", output.dir + "/best.ini",
                                     output.dir + "/convergence.png", output.dir + "/convergence.svg"};
    return d;
}

}  // namespace

void bindLabLoop(py::module_& m) {
    m.def("excite", &excite, py::arg("config") = py::none(), py::arg("out") = py::none(),
          py::arg("signal") = "chirp",
          (std::string(R"(The identification test (`vrths excite`): the excitation signal
('chirp' | 'multisine' | 'prbs', excite.* keys) as the reference, open loop on the bare
table unless controller/specimen are set; returns a Result (the recording: u_cmd,
x_table_meas, a_table_meas, F_actuator_meas, ...), which identify(data=...) takes.
out writes the CLI's run directory (timeseries.csv, metrics.json, config.ini).)") +
           kRunKwargsDoc)
              .c_str());
    m.def("identify", &identifyData, py::arg("data") = py::none(), py::arg("columns") = py::none(),
          py::arg("units") = py::none(), py::arg("model") = "both", py::arg("config") = py::none(),
          py::arg("out") = py::none(),
          R"(Fits Eq. 5 and/or Eq. 13 to a recording (`vrths identify`).

data     a CSV path (as --data), a vrths.Result of excite(), or a dict {column: 1-D array}
columns  'q=NAME,...' as --columns, or a dict {q: name} (q: t, u, x, a, F, p)
units    'q=UNIT,...' as --units, or a dict {q: unit or factor to SI}
model    'eq5' | 'eq13' | 'both'
config   start and fixed values (model.*, table.*, reference.substeps), keys on top
out      writes identified.json, identified.ini (identified.rejected.ini when not usable)
         and identification.png/.svg as the CLI
Returns identified.json's fields as a dict (usable, problems, eq5, eq13, ...) and
config (a vrths.Config with the identified keys set, None when not usable),
response {eq5: {x, a}, eq13: {x, F, a}} (the fits' responses, NumPy), files,
exit_status (the CLI's: 0, or 3 when not usable).)");
    m.def("tune", &tune, py::arg("config") = py::none(), py::arg("out") = py::none(),
          py::arg("case") = "chirp", py::arg("objective") = "", py::arg("params") = py::none(),
          py::arg("budget") = kTuneBudget, py::arg("robust") = 0, py::arg("starts") = kTuneStarts,
          py::arg("optimizer") = kTuneOptimizer, py::arg("workers") = py::none(),
          py::arg("constraint") = py::none(), py::arg("penalty") = py::none(), py::arg("pareto") = 0,
          py::arg("held_out") = kHeldOutPlants, py::arg("margin") = 60.0,
          R"(Tunes the configured controller (`vrths tune`; the same options as keywords), on
the reference engine unless `engine` is set. out writes tune.json, best.ini and
convergence.png/.svg as the CLI. Returns a dict: best (a vrths.Config of the best
point, None without one), best_values {tunable: value}, best_objective, best_nominal,
evaluations {stage, status, message: lists; objective and each tunable: NumPy arrays,
in tune.json's order}, params, lower, upper, status, controller, engine, case,
objective, metric, budget, robust, optimizer, stop_reasons, best_ini, summary
(tune.json: with constraint= / penalty= (a text or a list, as --constraint and
--penalty) also its constraints, penalties and active), wall_time_s, exit_status
(the CLI's), files. pareto=N (with held_out=, margin=) traces the front instead and
returns pareto.json's fields (fronts: points with bound, command_noise_rms,
phase_margin_deg, nominal, held_out_p95, active...).)");
}

}  // namespace vrths::python
