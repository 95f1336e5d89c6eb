// vrths.sweep: the run API's sweep on a pool of threads, from Python.

#include "Module.h"
#include "apps/runs/Study.h"
#include "apps/runs/Sweep.h"
#include "controllers/loop/Interrupt.h"

namespace vrths::python {

namespace {

/// vrths.sweep: the run API's sweep (apps/runs/Sweep.h) of a study file, or
/// of the axes' values on the base configuration (a grid, the first axis
/// varying slowest, as a study file's [axes] in grid mode). The base plays
/// the part of `vrths sweep --config FILE`: every case is the defaults, the
/// base, the study's [base], its axis values.
py::list sweep(py::object base, py::dict axes, py::object workers, py::object out, py::object command,
               bool compareStandard, py::object studyFile, py::dict linked) {
    const ConfigValues b = makeConfig(base, py::dict());
    Study study;
    std::string studyPath;
    if (!studyFile.is_none()) {
        studyPath = py::str(studyFile);
        if (py::len(axes) > 0 || py::len(linked) > 0)
            throw ConfigError(py::len(axes) > 0 ? "axes" : "linked", "",
                              "a study file has its own [axes] and [linked] (" + studyPath + ")");
        if (!command.is_none() || compareStandard)
            throw ConfigError("command", command.is_none() ? "" : std::string(py::str(command)),
                              "a study file's [sweep] section says it (" + studyPath + ")");
        study = readStudy(studyPath);
    } else {
        study.source = "vrths.sweep";
        study.command = command.is_none() ? CaseCommand::Vbi : caseCommandOf(py::str(command), "command");
        study.compareStandard = compareStandard;
        for (auto item : axes) {
            StudyAxis axis;
            axis.key = resolveKey(py::str(item.first));
            py::object seq = py::reinterpret_borrow<py::object>(item.second);
            if (py::isinstance<py::str>(seq) || !py::isinstance<py::sequence>(seq)) seq = py::make_tuple(seq);
            for (py::handle x : seq) axis.values.push_back(formatValue(axis.key, x));
            if (axis.values.empty()) throw ConfigError("axis '" + axis.key + "' has no values");
            study.axes.push_back(std::move(axis));
        }
        for (auto item : linked) {  // key: "AXIS: v1,v2,..." (a study file's) or (AXIS, [v1, v2, ...])
            const std::string key = resolveKey(py::str(item.first));
            std::string text;
            if (py::isinstance<py::str>(item.second)) {
                text = py::str(item.second);
            } else {
                const auto pair = item.second.cast<py::sequence>();
                if (py::len(pair) != 2 || !py::isinstance<py::sequence>(pair[1]) ||
                    py::isinstance<py::str>(pair[1]))
                    throw ConfigError(key, std::string(py::str(item.second)),
                                      "expected (AXIS, [v1, v2, ...]) or 'AXIS: v1,v2,...'");
                text = std::string(py::str(pair[0])) + ":";
                const char* sep = " ";
                for (py::handle x : pair[1].cast<py::sequence>()) {
                    text += sep + formatValue(key, x);
                    sep = ",";
                }
            }
            linkStudyKey(study, key, text, " (vrths.sweep linked=)");
        }
        expandStudy(study);
    }
    SweepOutput output;
    if (!out.is_none()) output.dir = py::str(out);
    output.save = saveModeOf(study, b.cfg);
    output.mat = writesMatOf(study, b.cfg);
    Sweep runs(std::move(study), b.cfg, output, b.given);  // every case checked before anything is written
    if (!output.dir.empty()) runs.createDirectory(studyPath);
    std::vector<size_t> all(runs.numCases());
    for (size_t c = 0; c < all.size(); ++c) all[c] = c;
    std::vector<std::optional<RunResult>> results(all.size());
    const int n = workers.is_none() ? 0 : workers.cast<int>();
    bool interrupted = false;
    runPolled([&] {
        runSweepCases(runs, all, n, [&](size_t c, CaseOutcome& o, size_t) { results[c] = std::move(o.run); });
        interrupted = interruptSignal() != 0;
    });
    if (!interrupted) runs.writeTables(studyPath.empty() ? runs.study().source : studyPath);
    py::list list;
    const Study& s = runs.study();
    for (size_t c = 0; c < results.size(); ++c) {
        if (!results[c]) {  // a stop request kept it from starting
            results[c].emplace();
            results[c]->command = commandName(s.command);
            results[c]->status = RunStatus::Interrupted;
            results[c]->message = "not run: interrupted";
        }
        py::object r = py::cast(Result(std::move(*results[c])));
        py::dict parameters;
        for (const auto& [k, v] : s.caseValues(c)) parameters[py::str(k)] = v;
        r.attr("parameters") = parameters;
        list.append(r);
    }
    return list;
}

}  // namespace

void bindSweep(py::module_& m) {
    m.def("sweep", &sweep, py::arg("base") = py::none(), py::arg("axes") = py::dict(),
          py::arg("workers") = py::none(), py::arg("out") = py::none(), py::arg("command") = py::none(),
          py::arg("compare_standard") = false, py::arg("study") = py::none(), py::arg("linked") = py::dict(),
          R"(A sweep (`vrths sweep`): every combination of the axes' values on the base
configuration, or the cases of a study file, on a pool of `workers` threads (default:
the CPUs this process may use); returns the Results in case order (the first axis
varies slowest); each has .parameters = {key: value}.

  rs = vrths.sweep({"engine": "reference"}, {"run.seed": [1, 2], "controller": ["outer", "drc"]},
                   command="chirp")
  rs = vrths.sweep(study="studies/speed_sweep.ini", out="runs/speed_sweep")

base      a vrths.Config, a dict, an INI path or None: as `vrths sweep --config FILE`
linked    keys that follow an axis, as a study file's [linked]: {key: (axis, [values])}
          or {key: "axis: v1,v2,..."}, one value per value of that axis
          (linked={"table.scale": ("tables", [8, 4, 2])})
command   'vbi' (default, as a study file's) or 'chirp'; compare_standard: vbi also
          runs the standard model. With study=, the file's [sweep] section says these.
out       writes what `vrths sweep --out` writes: OUT/results.csv, OUT/summary.md and
          each case's files in OUT/cases/NNNN (sweep.save says which), the same
          results.csv as the CLI for the same study.
Every case's configuration is checked before anything runs (ValueError). A case that
trips, fails or is rejected by its own run keeps its status (interlock, bad-input,
...); the others go on.)");
}

}  // namespace vrths::python
