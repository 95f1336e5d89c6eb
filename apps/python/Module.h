#pragma once
// The parts of the Python module vrths (internal to apps/python). Each
// binding file registers its area on the module, called in this order from
// the small PYBIND11_MODULE of vrths_module.cpp (the classes before the
// functions whose signatures name them); what the files share is declared
// here: configurations by dotted key, the stop requests and the polling of
// Python's signals while a case runs, the Result and Series of a run, one
// run with controllers and references written in Python.

// Every binding file sees the same type casters (std::vector, std::map, std::function).
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "apps/runs/Run.h"
#include "models/Config.h"
#include "models/TimeSeries.h"

namespace vrths {
struct TuneResult;
}

namespace vrths::python {

namespace py = pybind11;

// --- registration (each in its area's file) -------------------------------------
void bindConfig(py::module_& m);       ///< Config (ConfigBindings.cpp)
void bindMeasurement(py::module_& m);  ///< Measurement (ControllerBindings.cpp)
void bindResults(py::module_& m);      ///< Series, Result (ResultBindings.cpp)
void bindRuns(py::module_& m);         ///< chirp, vbi, seismic, design, robustness (RunBindings.cpp)
void bindSweep(py::module_& m);        ///< sweep (SweepBindings.cpp)
void bindControllers(py::module_& m);  ///< controllers (ControllerBindings.cpp)
void bindLabLoop(py::module_& m);      ///< excite, identify, tune (LabBindings.cpp)
void bindReports(py::module_& m);      ///< track, study, bench (ReportBindings.cpp)
void bindPlugins(py::module_& m);      ///< load_plugin (ControllerBindings.cpp)
void bindKeys(py::module_& m);         ///< keys (ConfigBindings.cpp)

// --- JSON text -> Python objects -------------------------------------------------
py::object parseJson(const std::string& text);

// --- configurations (ConfigBindings.cpp) ----------------------------------------

/// A Config and the keys set on it explicitly (robustness runs on the
/// reference engine unless `engine` was set, as the CLI's does).
struct ConfigValues {
    Config cfg;
    std::set<std::string> given;
};

/// The dotted key a Python name means: the key itself, or (as a keyword
/// argument cannot hold a dot) the one key that replacing one '_' with '.'
/// gives. ValueError otherwise.
std::string resolveKey(const std::string& name);
/// A Python value as the text config.ini would hold for key.
std::string formatValue(const std::string& key, py::handle value);
void setKey(ConfigValues& c, const std::string& name, py::handle value);
/// A key's value read back typed (float, int, list of float, str).
py::object typedValue(const Config& cfg, const std::string& key);
/// The configuration of a call: config (a Config, a dict, an INI path or
/// None) with the keyword overrides on top.
ConfigValues makeConfig(py::object config, const py::dict& overrides);
/// The docstrings' paragraph on keyword overrides.
extern const char* const kRunKwargsDoc;

// --- stop requests (StopRequests.cpp) -------------------------------------------

/// Runs Python's signal handlers (main thread, GIL held); true when one
/// raised, the stop then requested.
bool checkSignals();

/// Counts a running case; forgets a stop request when the last one ends.
struct RunningCase {
    RunningCase();
    ~RunningCase();
    RunningCase(const RunningCase&) = delete;
    RunningCase& operator=(const RunningCase&) = delete;

private:
    bool m_main;
};

/// Polls Python's signal handlers about every 100 ms of wall time from a
/// thread that runs a case without the GIL.
class SignalPoll {
public:
    /// weight: how many samples' worth of work this call stands for.
    void operator()(long weight = 1);

private:
    long m_calls = 0;
    std::chrono::steady_clock::time_point m_last = std::chrono::steady_clock::now();
};

/// Re-raises an exception a signal handler raised during a run.
void raisePendingError();

/// Runs work() on a thread of its own, the GIL released, while this thread
/// polls Python's signals every 100 ms (work that does not report progress
/// to this thread: the pool of a sweep, a tuning, the study, the bench);
/// work counts as a running case, and what a signal handler raised is
/// raised after it.
void runPolled(const std::function<void()>& work);

/// Runs run(progress) -> RunResult, the GIL released, Python's signals
/// polled from its progress; re-raises what a signal handler raised.
RunResult runCasePolled(const std::function<RunResult(const ProgressCallback&)>& run);

// --- results (ResultBindings.cpp) -----------------------------------------------

/// The columns of a time series as NumPy arrays (made on first access).
class Series {
public:
    explicit Series(std::shared_ptr<const TimeSeries> ts) : m_ts(std::move(ts)) {}
    std::vector<std::string> columns() const { return m_ts->columns(); }
    size_t rows() const { return m_ts->rows(); }
    bool contains(const std::string& name) const { return m_ts->column(name) >= 0; }
    py::array_t<double> get(const std::string& name);
    py::dict toDict();

private:
    std::shared_ptr<const TimeSeries> m_ts;
    py::dict m_cache;
};

/// A finished run: status, time series, metrics, stop record.
class Result {
public:
    explicit Result(RunResult&& r);
    std::string command, status;
    RunStatus runStatus;
    std::string message;
    std::vector<std::string> warnings;
    Series series;
    py::object stop, metrics, standard = py::none();
    /// A seismic run's metrics.json "benchmark" (J1..J9) and "seismic" objects (None otherwise).
    py::object benchmark = py::none(), seismic = py::none();
};

py::array_t<double> numpyArray(const std::vector<double>& v);

// --- a run with Python hooks (PythonHooks.cpp) ----------------------------------

/// One run of a case from Python: a Python controller and/or reference
/// (objects or callables; None: the case's own), the GIL released, signals
/// polled; an exception the Python code raised is raised by this call.
Result runWithHooks(const Case& c, py::object out, py::object controller, py::object reference,
                    const char* command);
/// Takes controller=<name> into the configuration; returns a Python
/// controller object (or None).
py::object takeController(ConfigValues& c, py::object controller);

// --- tuning (LabBindings.cpp), also the study's ---------------------------------
py::dict tuneResultDict(const TuneResult& r);

}  // namespace vrths::python
