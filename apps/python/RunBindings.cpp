// The runs from Python: vrths.chirp and vrths.vbi (with Python controllers
// and references), vrths.seismic (the RTHS benchmark), the design report,
// the robustness study.

#include "Module.h"
#include "apps/runs/Robustness.h"
#include "apps/runs/RunDefaults.h"
#include "apps/runs/Seismic.h"

namespace vrths::python {

namespace {

Result chirp(py::object config, py::object out, py::object controller, py::object reference, py::kwargs kw) {
    ConfigValues c = makeConfig(config, kw);
    py::object law = takeController(c, controller);
    const Case k = Case::chirp(c.cfg);
    return runWithHooks(k, out, law, reference, "chirp");
}

Result vbi(py::object config, py::object out, bool compareStandard, py::object controller,
           py::object reference, py::kwargs kw) {
    ConfigValues c = makeConfig(config, kw);
    py::object law = takeController(c, controller);
    const Case k = Case::vbi(c.cfg, compareStandard);
    return runWithHooks(k, out, law, reference,
                        "vbi");  // a reference is refused: the bridge substructure is it
}

/// vrths.seismic's own keywords: the last part of a seismic.* key
/// (record= is seismic.record), as the CLI's --record and --partition.
constexpr const char* kSeismicNames[] = {"record",    "partition", "file",           "frame_file",
                                         "intensity", "actuator",  "converter_step", "converter_limit"};

Result seismic(py::object config, py::object out, py::object record, py::object partition, py::object file,
               py::object frameFile, py::object intensity, py::object actuator, py::object converterStep,
               py::object converterLimit, py::object controller, py::kwargs kw) {
    ConfigValues c = makeConfig(config, kw);
    for (auto item : kw) {  // the CLI refuses them: the case sets them from the record
        const std::string key = resolveKey(py::str(item.first));
        if (key.rfind("chirp.", 0) == 0)
            throw ConfigError(key, c.cfg.getString(key),
                              "not read by vrths.seismic (the record sets the run's length)");
    }
    const py::object named[] = {record,    partition, file,          frameFile,
                                intensity, actuator,  converterStep, converterLimit};
    for (size_t i = 0; i < std::size(named); ++i) {
        if (named[i].is_none()) continue;
        const std::string key = std::string("seismic.") + kSeismicNames[i];
        for (auto item : kw)  // as the CLI's --record with --seismic.record
            if (resolveKey(py::str(item.first)) == key)
                throw ConfigError(kSeismicNames[i], formatValue(key, named[i]),
                                  std::string(py::str(item.first)) + "= is given too: give one of them");
        setKey(c, key, named[i]);
    }
    if (!controller.is_none() && !py::isinstance<py::str>(controller))
        throw py::type_error("vrths.seismic: controller must be a registered name (vrths.controllers())");
    takeController(c, controller);
    const Config cfg = withCaseDefaults(CaseCommand::Seismic, c.cfg, c.given);  // as the CLI
    const Case k(CaseCommand::Seismic, cfg);
    RunOutput output;
    if (!out.is_none()) output.dir = py::str(out);
    if (!k.hasLoop()) {  // no progress to poll at: polled beside it
        std::optional<RunResult> r;
        runPolled([&] { r = k.run(output); });
        return Result(std::move(*r));
    }
    output.configHeader = "# vrths seismic\n";  // the CLI's config.ini
    return Result(runCasePolled([&](const ProgressCallback& progress) { return k.run(output, progress); }));
}

py::object design(py::object config, py::object controller, py::kwargs kw) {
    ConfigValues c = makeConfig(config, kw);
    takeController(c, controller);
    return parseJson(designOf(c.cfg).str());
}

/// The robustness table (robustness.csv's columns) from the draws: sample
/// and the numbers as NumPy arrays, status and limit as lists of str.
py::dict robustnessTable(const RobustnessResult& r) {
    std::vector<double> sample;
    std::vector<std::string> status, limit;
    const std::vector<std::string> names = robustnessColumns(r);
    std::vector<std::vector<double>> columns(names.size());
    for (const RobustnessDraw& d : r.table) {
        sample.push_back(double(d.sample));
        status.push_back(statusName(d.status));
        limit.push_back(d.limit);
        const std::vector<double> v = robustnessValues(r, d);
        for (size_t i = 0; i < names.size(); ++i) columns[i].push_back(v[i]);
    }
    const auto array = [](const std::vector<double>& v) {
        return py::array_t<double>(py::ssize_t(v.size()), v.data());
    };
    py::dict t;
    t["sample"] = array(sample);
    t["status"] = status;
    t["limit"] = limit;
    for (size_t i = 0; i < names.size(); ++i) t[py::str(names[i])] = array(columns[i]);
    return t;
}

py::dict robustness(py::object config, py::object out, long samples, const std::string& caseName,
                    py::kwargs kw) {
    ConfigValues c = makeConfig(config, kw);
    c.cfg = withReferenceEngineByDefault(c.cfg, c.given);  // as the CLI
    const CaseCommand runCase = caseCommandOf(caseName, "case");
    c.cfg = withCaseDefaults(runCase, c.cfg, c.given);
    RunOutput output;
    if (!out.is_none()) {
        output.dir = py::str(out);
        output.configHeader =
            "# vrths.robustness(samples=" + std::to_string(samples) + ", case='" + caseName + "')\n";
    }
    RunningCase running;
    SignalPoll poll;
    std::optional<RobustnessResult> r;
    {
        py::gil_scoped_release release;
        r = runRobustness(c.cfg, runCase, samples, output,
                          [&poll](long, long) { poll(16); });  // a draw is a whole run
    }
    raisePendingError();
    py::dict d;
    d["status"] = statusName(r->status);
    d["controller"] = r->controller;
    d["engine"] = r->engine;
    d["draws"] = r->draws;
    d["trips"] = r->trips;
    d["trip_reasons"] = r->tripReasons;
    py::dict rows;
    for (const auto& row : r->rows) {
        py::dict x;
        x["label"] = row.label;
        x["nominal"] = row.nominal;
        x["median"] = row.s.median;
        x["p95"] = row.s.p95;
        x["worst"] = row.s.worst;
        rows[row.key] = x;
    }
    d["rows"] = rows;
    d["summary"] = parseJson(r->summary.str());
    d["table"] = robustnessTable(*r);
    d["warnings"] = r->warnings;
    d["wall_time_s"] = r->wallSeconds;
    return d;
}

}  // namespace

void bindRuns(py::module_& m) {
    m.def("chirp", &chirp, py::arg("config") = py::none(), py::arg("out") = py::none(),
          py::arg("controller") = py::none(), py::arg("reference") = py::none(),
          (std::string(R"(Runs the chirp tracking test (`vrths chirp`); returns a Result.

config      a vrths.Config, a dict of keys, an INI file path or None (defaults)
out         a directory: writes config.ini, timeseries.csv and metrics.json as the CLI
controller  a registered name ('drc'), or a Python controller: an object with
            update(x_ref, y) -> u (y: vrths.Measurement), or a callable f(x_ref, y);
            optional start(info) before the run and signals() -> {name: value};
            an exception it raises stops the run and is raised by this call
reference   a Python reference instead of the chirp: an object with reference(k, t, y)
            or a callable f(k, t, y) -> x_ref)") +
           kRunKwargsDoc)
              .c_str());
    m.def("vbi", &vbi, py::arg("config") = py::none(), py::arg("out") = py::none(),
          py::arg("compare_standard") = false, py::arg("controller") = py::none(),
          py::arg("reference") = py::none(),
          (std::string(R"(Runs the vehicle-bridge coupling (`vrths vbi`); returns a Result.

compare_standard  also runs the standard model (Result.standard) and compares the wheel set
config, out, controller as for chirp().)") +
           kRunKwargsDoc)
              .c_str());
    m.def("seismic", &seismic, py::arg("config") = py::none(), py::arg("out") = py::none(),
          py::arg("record") = py::none(), py::arg("partition") = py::none(), py::arg("file") = py::none(),
          py::arg("frame_file") = py::none(), py::arg("intensity") = py::none(),
          py::arg("actuator") = py::none(), py::arg("converter_step") = py::none(),
          py::arg("converter_limit") = py::none(), py::arg("controller") = py::none(),
          (std::string(R"(Runs the RTHS benchmark's seismic case (`vrths seismic`); returns a Result.

The frame's numerical substructure under the scaled record drives the table,
the reference structure beside it; the CLI's defaults: controller pi-lead,
actuator.model benchmark, specimen spring, control.rate_hz 4096, the
benchmark's sensor noise (each unless given).

record, partition, file, frame_file, intensity, actuator, converter_step,
converter_limit   the seismic.* keys (record='kobe' is seismic.record = kobe):
            record el-centro | kobe | morgan-hill | file (file: a CSV t, a_g),
            partition 1 | 2 | 3 | 4 | file (frame_file: a JSON {M, K, C}),
            intensity (default 0.4), actuator plant | ideal
controller  a registered name (default pi-lead)
config, out as for chirp(); out writes config.ini, timeseries.csv,
            metrics.json (and results.mat with output_mat=True) as the CLI.

Result.benchmark is metrics.json's {"J1": ..., "J9": ...} (J1 in ms, the
others in %; None where undefined), Result.seismic its "seismic" object;
r["x_n_1"], r["x_ref_1"], ... the floors of the substructure and of the
reference structure (NumPy).)") +
           kRunKwargsDoc)
              .c_str());
    m.def("design", &design, py::arg("config") = py::none(), py::arg("controller") = py::none(),
          "The design report of the configured controller as a dict (`vrths design`).");
    m.def("robustness", &robustness, py::arg("config") = py::none(), py::arg("out") = py::none(),
          py::arg("samples") = kRobustnessSamples, py::arg("case") = "chirp",
          R"(The robustness study (`vrths robustness`): the controller at its nominal design on
`samples` perturbed plants. Runs on the reference engine unless `engine` is set.
Returns a dict: status, draws, trips, trip_reasons, rows {metric: nominal, median,
p95, worst}, summary (robustness.json), table (robustness.csv as columns), warnings.)");
}

}  // namespace vrths::python
