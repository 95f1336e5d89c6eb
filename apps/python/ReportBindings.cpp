// The reports from Python: the track profile (vrths.track), the paper's
// study (vrths.study), the benchmark (vrths.bench, its whole runs as child
// processes through Python's subprocess).

#include <filesystem>

#include "Module.h"
#include "apps/reports/BenchFigure.h"
#include "apps/reports/PaperStudy.h"
#include "apps/reports/TrackReport.h"
#include "apps/runs/Bench.h"
#include "apps/runs/RunDefaults.h"
#include "models/Files.h"
#include "render/Plot.h"

namespace vrths::python {

namespace {

/// size= as the CLI's --size: "WxH", or a (width, height) pair; None: the figures' own.
std::pair<int, int> figureSize(py::object size) {
    int w = 0, h = 0;
    if (size.is_none()) return {w, h};
    const std::string text = py::isinstance<py::str>(size) ? std::string(py::str(size))
                                                           : std::string(py::str(size[py::int_(0)])) + "x" +
                                                                 std::string(py::str(size[py::int_(1)]));
    parseFigureSize(text, w, h);
    return {w, h};
}

py::dict track(py::object config, py::object out, py::object size, py::kwargs kw) {
    const ConfigValues c = makeConfig(config, kw);
    const auto [w, h] = figureSize(size);
    const TrackReport r = out.is_none() ? trackReportOf(c.cfg) : writeTrackReport(c.cfg, py::str(out), w, h);
    py::dict d;
    d["kind"] = r.sample.kind;
    d["spacing"] = r.sample.spacing;
    d["x"] = numpyArray(r.sample.x);
    d["z"] = numpyArray(r.sample.z);
    d["rms"] = r.rms;
    d["band_rms"] = r.bandRms;
    py::dict psd, spectrum;
    psd["omega"] = numpyArray(r.omega);
    psd["psd"] = numpyArray(r.psd);
    spectrum["omega"] = numpyArray(r.spectrumOmega);
    spectrum["psd"] = numpyArray(r.spectrum);
    d["psd"] = psd;
    d["spectrum"] = spectrum;
    d["files"] = r.files;
    return d;
}

py::dict tunedRowDict(const TunedRow& row) {
    py::dict d;
    d["controller"] = row.controller;
    d["settings"] = row.settings;
    d["nominal"] = row.nominal;
    d["held_out_median"] = row.heldOutMedian;
    d["held_out_p95"] = row.heldOutP95;
    d["held_out_trips"] = row.heldOutTrips;
    py::dict tuned;
    for (const auto& [name, value] : row.tuned) tuned[py::str(name)] = value;
    d["tuned"] = tuned;
    d["config"] = ConfigValues{row.config, {}};
    return d;
}

py::dict study(py::object config, py::object out, py::object size, bool tuned, py::object budget,
               py::object robust, long heldOut, py::object workers, py::kwargs kw) {
    const ConfigValues c = makeConfig(config, kw);
    PaperStudyOptions o;
    std::tie(o.figureWidth, o.figureHeight) = figureSize(size);
    // report.md quotes the keys set, as the CLI quotes its options.
    for (const std::string& key : c.given) {
        o.invocation.push_back("--" + key);
        o.invocation.push_back(c.cfg.getString(key));
    }
    o.tuned = tuned;
    if (!budget.is_none()) o.budget = budget.cast<long>();
    if (!robust.is_none()) o.robust = robust.cast<long>();
    o.heldOut = heldOut;
    o.workers = workers.is_none() ? 0 : workers.cast<int>();
    o.givenKeys = c.given;
    const std::string dir =
        out.is_none() ? std::string("runs/study") : std::string(py::str(out));  // the CLI's
    std::vector<std::string> warnings;
    PaperStudyProgress progress;
    progress.warning = [&warnings](const std::string& text) { warnings.push_back(text); };
    std::optional<PaperStudyResult> r;
    runPolled([&] { r = runPaperStudy(c.cfg, o, dir, progress); });
    py::dict d;
    d["dir"] = r->dir;
    d["report"] = r->report;
    py::list runs;
    for (const PaperStudyRun& run : r->runs) {
        py::dict x;
        x["name"] = run.name;
        x["command"] = commandName(run.command);
        x["controller"] = run.controller;
        x["exit_status"] = run.status ? py::object(py::int_(int(*run.status))) : py::object(py::none());
        const std::string metrics = r->dir + "/" + run.name + "/metrics.json";
        x["metrics"] = std::filesystem::exists(metrics) ? parseJson(readFile(metrics, "metrics"))
                                                        : py::object(py::none());
        runs.append(x);
    }
    d["runs"] = runs;
    d["runs_ok"] = r->runsOk();
    d["figures"] = r->figures;
    d["problems"] = r->problems;
    d["warnings"] = warnings;
    py::list comparisons;
    for (const TunedComparison& t : r->tuned) {
        py::dict x;
        x["case"] = commandName(t.runCase);
        x["objective"] = t.objective;
        x["metric"] = t.metric;
        x["engine"] = t.engine;
        py::list rows;
        for (const TunedRow& row : t.rows) rows.append(tunedRowDict(row));
        x["rows"] = rows;
        py::list tunings;
        for (const TuneResult& tr : t.tunings) tunings.append(tuneResultDict(tr));
        x["tunings"] = tunings;
        comparisons.append(x);
    }
    d["tuned"] = comparisons;
    d["exit_status"] = int(r->exitStatus());
    return d;
}

/// The vrths binary bench() runs: binary=, else the build's (BUILD/apps/vrths
/// beside BUILD/python, this module's directory), else vrths on PATH.
std::string benchBinary(py::object binary) {
    if (!binary.is_none()) return py::str(binary);
    py::object path = py::module_::import("pathlib").attr("Path");
    py::object built = path(py::module_::import("vrths").attr("__file__"))
                           .attr("resolve")()
                           .attr("parent")
                           .attr("parent")
                           .attr("joinpath")("apps", "vrths");
    if (built.attr("is_file")().cast<bool>()) return py::str(built);
    py::object found = py::module_::import("shutil").attr("which")("vrths");
    if (found.is_none()) throw ConfigError("binary", "", "no vrths binary: give binary=PATH");
    return py::str(found);
}

/// One whole run of bench() as a child process through Python's subprocess
/// and os.wait4 (its own peak memory), its output thrown away.
ProcessMeasurement runBinaryFromPython(const std::string& binary, const std::vector<std::string>& args) {
    py::gil_scoped_acquire gil;
    py::module_ subprocess = py::module_::import("subprocess"), os = py::module_::import("os"),
                time = py::module_::import("time");
    py::list argv;
    argv.append(binary);
    for (const auto& a : args) argv.append(a);
    const double start = time.attr("monotonic")().cast<double>();
    py::object child;
    try {
        child = subprocess.attr("Popen")(argv, py::arg("stdout") = subprocess.attr("DEVNULL"),
                                         py::arg("stderr") = subprocess.attr("DEVNULL"));
    } catch (py::error_already_set&) {
        return {};  // could not start: exit code -1
    }
    py::tuple waited = os.attr("wait4")(child.attr("pid"), 0);
    child.attr("returncode") = 0;  // reaped here: Popen must not wait for it again
    ProcessMeasurement m;
    m.wallSeconds = time.attr("monotonic")().cast<double>() - start;
    const int code = os.attr("waitstatus_to_exitcode")(waited[1]).cast<int>();
    m.exitCode = code < 0 ? -1 : code;
    m.peakMB = waited[2].attr("ru_maxrss").cast<double>() / 1024.0;  // KiB on Linux
    return m;
}

py::dict bench(py::object binary, int repeat, long samples, py::object out, py::object json) {
    const std::string program = benchBinary(binary);
    BenchOptions o;
    o.repeat = repeat;
    o.samples = samples;
    const std::string dir =
        out.is_none() ? std::string("runs/bench") : std::string(py::str(out));  // the CLI's
    std::optional<BenchResult> b;
    runPolled([&] {
        b = runBench(o, [&program](const std::vector<std::string>& args) {
            return runBinaryFromPython(program, args);
        });
    });
    std::filesystem::create_directories(dir);  // as the CLI
    std::vector<std::string> files = writeRealtimeLatencyFigure(*b, dir + "/latency");
    if (!json.is_none()) {
        b->json().write(py::str(json));
        files.push_back(py::str(json));
    }
    py::dict d = parseJson(b->json().str());  // the --json document
    d["files"] = files;
    return d;
}

}  // namespace

void bindReports(py::module_& m) {
    m.def("track", &track, py::arg("config") = py::none(), py::arg("out") = py::none(),
          py::arg("size") = py::none(),
          R"(The configuration's track profile and its spectrum (`vrths track`). out writes
track_profile.csv and track_psd.png/.svg as the CLI (size 'WxH' or (w, h)); without out
nothing is written. Returns a dict: kind, spacing, x, z (NumPy) [m], rms, band_rms [m],
psd {omega [rad/m], psd} of the sample, spectrum {omega, psd}, files.)");
    m.def("study", &study, py::arg("config") = py::none(), py::arg("out") = py::none(),
          py::arg("size") = py::none(), py::arg("tuned") = false, py::arg("budget") = py::none(),
          py::arg("robust") = py::none(), py::arg("held_out") = kHeldOutPlants,
          py::arg("workers") = py::none(),
          R"(The paper's study (`vrths study`): chirp and vbi for outer, drc, dob and the
standard model into out (default runs/study, as the CLI), figures and report.md;
tuned=True adds best against best (budget, robust, held_out, workers as the CLI's).
Returns a dict: dir, report, runs [{name, command, controller, exit_status, metrics}],
runs_ok, figures, problems, warnings, tuned [{case, objective, metric, engine, rows,
tunings}], exit_status (the CLI's).)");
    m.def("bench", &bench, py::arg("binary") = py::none(), py::arg("repeat") = kBenchRepeat,
          py::arg("samples") = BenchOptions{}.samples, py::arg("out") = py::none(),
          py::arg("json") = py::none(),
          R"(The performance cases (`vrths bench`, docs/PERFORMANCE.md): whole runs of the
binary (binary=, else the build's apps/vrths, else vrths on PATH) as child processes,
`repeat` times each, and `samples` timed calls of each per-sample piece in this process.
Writes out/latency.png/.svg (default runs/bench, as the CLI) and, with json=, the
--json document. Returns that document as a dict, with files.)");
}

}  // namespace vrths::python
