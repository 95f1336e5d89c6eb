// The Python module vrths: the run API (apps/runs) for scripts and notebooks.
// Configurations by dotted key, chirp/vbi runs with their time series as
// NumPy arrays and metrics as dicts, the design report, the robustness study,
// sweeps on a thread pool, and controllers and reference sources written in
// Python that run inside the sampled loop. docs/PYTHON.md is the guide.
//
// Threads and signals. A run releases the GIL, so Python threads run cases
// in parallel; a Python controller or reference takes the GIL back for each
// of its calls. Python's SIGINT handler only sets a flag that the main
// thread's PyErr_CheckSignals turns into KeyboardInterrupt: every running
// case polls it about every 100 ms of wall time (ProgressPoll) and turns a
// KeyboardInterrupt into the process-wide stop request of
// controllers/loop/Interrupt.h, so every running case stops as
// "interrupted" and returns what it recorded. The request is forgotten when
// the last running case has ended, so no later run sees a stale one.

#include <dlfcn.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdlib>
#include <mutex>
#include <set>
#include <thread>

#include "apps/runs/AllParameters.h"
#include "apps/runs/Batch.h"
#include "apps/runs/Excitation.h"
#include "apps/runs/Robustness.h"
#include "apps/runs/Run.h"
#include "apps/runs/Sweep.h"
#include "bridge/BridgeParams.h"
#include "controllers/Controller.h"
#include "controllers/Plugin.h"
#include "controllers/loop/Interrupt.h"

namespace py = pybind11;
using namespace vrths;

namespace {

// --- JSON text -> Python objects ------------------------------------------------

py::object parseJson(const std::string& text) { return py::module_::import("json").attr("loads")(text); }

// --- configurations ---------------------------------------------------------------

/// A Config and the keys set on it explicitly (robustness runs on the
/// reference engine unless `engine` was set, as the CLI's does).
struct ConfigValues {
    Config cfg;
    std::set<std::string> given;
};

/// The dotted key a Python name means: the key itself, or (as a keyword
/// argument cannot hold a dot) the one key that replacing one '_' with '.'
/// gives. ValueError otherwise.
std::string resolveKey(const std::string& name) {
    if (findParameter(name)) return name;
    std::vector<std::string> found;
    for (size_t i = 0; i < name.size(); ++i)
        if (name[i] == '_') {
            std::string k = name;
            k[i] = '.';
            if (findParameter(k)) found.push_back(k);
        }
    if (found.size() == 1) return found[0];
    if (found.size() > 1)
        throw ConfigError("ambiguous key '" + name + "' (" + found[0] + " or " + found[1] + ")");
    throw ConfigError("unknown key '" + name + "' (vrths.Config().keys() lists them)");
}

std::string formatValue(const std::string& key, py::handle value) {
    if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "on" : "off";
    if (py::isinstance<py::str>(value)) return value.cast<std::string>();
    if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
    // The exact format (models/Numbers.h): the text config.ini would hold, reading back as this double.
    if (py::isinstance<py::float_>(value)) return formatExact(value.cast<double>());
    if (py::hasattr(value, "__fspath__")) return py::str(value).cast<std::string>();
    if (py::isinstance<py::sequence>(value) || py::hasattr(value, "tolist")) {
        py::object seq =
            py::hasattr(value, "tolist") ? value.attr("tolist")() : py::reinterpret_borrow<py::object>(value);
        if (!py::isinstance<py::sequence>(seq)) return formatValue(key, seq);  // a NumPy scalar
        std::string s;
        for (py::handle v : seq) s += (s.empty() ? "" : ",") + formatValue(key, v);
        return s;
    }
    return py::str(value).cast<std::string>();
}

void setKey(ConfigValues& c, const std::string& name, py::handle value) {
    const std::string key = resolveKey(name);
    c.cfg.set(key, formatValue(key, value));
    c.given.insert(key);
}

py::object typedValue(const Config& cfg, const std::string& key) {
    const ParamSpec* spec = findParameter(key);
    if (!spec || !cfg.has(key)) throw py::key_error(key);
    switch (spec->type) {
        case ParamType::Real:
            return py::float_(cfg.getReal(key));
        case ParamType::Int:
            return py::int_(cfg.getInt(key));
        case ParamType::RealList:
            return py::cast(cfg.getRealList(key));
        default:
            return py::str(cfg.getString(key));
    }
}

constexpr NamedValue<ParamType> kTypeNames[] = {{ParamType::Real, "real"},
                                                {ParamType::Int, "int"},
                                                {ParamType::RealList, "real list"},
                                                {ParamType::Choice, "choice"},
                                                {ParamType::Text, "text"}};

/// The configuration of a call: config (a Config, a dict, an INI path or
/// None) with the keyword overrides on top.
ConfigValues makeConfig(py::object config, const py::dict& overrides) {
    ConfigValues c;
    if (!config.is_none()) {
        if (py::isinstance<ConfigValues>(config))
            c = config.cast<ConfigValues>();
        else if (py::isinstance<py::dict>(config))
            for (auto item : config.cast<py::dict>()) setKey(c, py::str(item.first), item.second);
        else if (py::isinstance<py::str>(config) || py::hasattr(config, "__fspath__")) {
            const std::string path = py::str(config);
            applyIniFile(path, c.cfg);
            for (const auto& [key, value] : c.cfg.values())  // the file's keys count as given
                if (value != findParameter(key)->defaultValue) c.given.insert(key);
        } else
            throw py::type_error("config must be a vrths.Config, a dict, an INI file path or None");
    }
    for (auto item : overrides) setKey(c, py::str(item.first), item.second);
    return c;
}

// --- stop requests ----------------------------------------------------------------

// Guarded by the GIL: changed only by threads that hold it.
int g_runningCases = 0;
bool g_stopRequestedHere = false;
PyObject* g_pendingError = nullptr;  // an exception other than KeyboardInterrupt a signal handler raised

/// Requests the stop of every running case; called with the GIL.
void requestStop() {
    g_stopRequestedHere = true;
    requestInterrupt(SIGINT);
}

/// Runs Python's signal handlers (main thread, GIL held); true when one
/// raised, the stop then requested.
bool checkSignals() {
    if (PyErr_CheckSignals() == 0) return false;
    if (!PyErr_ExceptionMatches(PyExc_KeyboardInterrupt)) {
        PyObject *type, *value, *trace;
        PyErr_Fetch(&type, &value, &trace);
        PyErr_NormalizeException(&type, &value, &trace);
        if (!g_pendingError && value) {
            g_pendingError = value;
            value = nullptr;
        }
        Py_XDECREF(type);
        Py_XDECREF(value);
        Py_XDECREF(trace);
    }
    PyErr_Clear();
    requestStop();
    return true;
}

/// Counts a running case; forgets a stop request when the last one ends.
struct RunningCase {
    RunningCase() {
        if (g_runningCases++ == 0 && interruptSignal() != 0) clearInterrupt();  // stale: nothing was running
    }
    ~RunningCase() {
        if (--g_runningCases == 0 && g_stopRequestedHere) {
            clearInterrupt();
            g_stopRequestedHere = false;
        }
    }
};

/// Polls Python's signal handlers about every 100 ms of wall time from a
/// thread that runs a case without the GIL.
class SignalPoll {
public:
    /// weight: how many samples' worth of work this call stands for.
    void operator()(long weight = 1) {
        if ((m_calls += weight) < 16) return;
        m_calls = 0;
        const auto now = std::chrono::steady_clock::now();
        if (now - m_last < std::chrono::milliseconds(100)) return;
        m_last = now;
        if (interruptSignal() != 0) return;
        py::gil_scoped_acquire gil;
        checkSignals();
    }

private:
    long m_calls = 0;
    std::chrono::steady_clock::time_point m_last = std::chrono::steady_clock::now();
};

/// Re-raises an exception a signal handler raised during a run.
void raisePendingError() {
    if (!g_pendingError) return;
    PyObject* e = g_pendingError;
    g_pendingError = nullptr;
    PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(e)), e);
    Py_DECREF(e);
    throw py::error_already_set();
}

/// Runs work() on a thread of its own, the GIL released, while this thread
/// polls Python's signals every 100 ms (work that does not report progress
/// to this thread: the pool of a sweep).
template <class Work>
void runPolled(Work&& work) {
    std::mutex mutex;
    std::condition_variable cv;
    bool done = false;
    std::exception_ptr error;
    py::gil_scoped_release release;
    std::thread worker([&] {
        try {
            work();
        } catch (...) {
            error = std::current_exception();
        }
        std::lock_guard<std::mutex> lock(mutex);
        done = true;
        cv.notify_all();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!cv.wait_for(lock, std::chrono::milliseconds(100), [&] { return done; })) {
        lock.unlock();
        if (interruptSignal() == 0) {
            py::gil_scoped_acquire gil;
            checkSignals();
        }
        lock.lock();
    }
    lock.unlock();
    worker.join();
    if (error) std::rethrow_exception(error);
}

// --- controllers and references written in Python ---------------------------------

/// The last line of the current Python exception's traceback ("ValueError: boom").
std::string lastLine(py::error_already_set& e) {
    py::object lines = py::module_::import("traceback").attr("format_exception_only")(e.type(), e.value());
    std::string text;
    for (py::handle l : lines) text += l.cast<std::string>();
    while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
    const auto nl = text.rfind('\n');
    return nl == std::string::npos ? text : text.substr(nl + 1);
}

std::string pythonName(py::handle obj) {
    if (py::hasattr(obj, "name") && py::isinstance<py::str>(obj.attr("name")))
        return "python:" + obj.attr("name").cast<std::string>();
    py::object named =
        py::hasattr(obj, "__name__") ? py::reinterpret_borrow<py::object>(obj) : py::type::of(obj);
    return "python:" + named.attr("__name__").cast<std::string>();
}

/// Named signals a Python object reports through signals() -> {name: value}.
struct PySignals {
    py::object fn;  // None: the object reports none
    mutable std::vector<std::string> names;

    explicit PySignals(py::handle obj)
        : fn(py::hasattr(obj, "signals") ? obj.attr("signals") : py::object(py::none())) {}
    py::dict call() const {
        py::object d = fn();
        if (!py::isinstance<py::dict>(d))
            throw std::runtime_error("signals() must return a dict {name: value}");
        return d.cast<py::dict>();
    }
    std::vector<std::string> signalNames() const {
        if (fn.is_none()) return {};
        py::gil_scoped_acquire gil;
        names.clear();
        for (auto item : call()) names.push_back(py::str(item.first));
        return names;
    }
    void values(double* out, size_t n) const {
        if (fn.is_none() || n == 0) return;
        py::gil_scoped_acquire gil;
        const py::dict d = call();
        for (size_t i = 0; i < n && i < names.size(); ++i) out[i] = d[py::str(names[i])].cast<double>();
    }
};

/// A Python callable returning a number, called from the loop's thread: the
/// one place that takes the GIL, turns KeyboardInterrupt into the stop
/// request (the loop stops at the next sample as "interrupted", the last
/// value held) and any other exception into a std::runtime_error with the
/// traceback's last line. `method` is the attribute to call when the object
/// has it (else the object itself must be callable); `what` names it in
/// messages.
class PyNumberCall {
public:
    PyNumberCall(py::object obj, const char* method, const char* what, const char* usage)
        : m_obj(obj),
          m_fn(py::hasattr(obj, method) ? obj.attr(method) : obj),
          m_signals(obj),
          m_name(pythonName(obj)),
          m_what(what) {
        if (!PyCallable_Check(m_fn.ptr())) throw py::type_error(usage);
    }
    template <class... Args>
    double operator()(Args&&... args) {
        py::gil_scoped_acquire gil;
        try {
            m_last = m_fn(std::forward<Args>(args)...).template cast<double>();
            return m_last;
        } catch (py::error_already_set& e) {
            if (e.matches(PyExc_KeyboardInterrupt)) {
                requestStop();
                return m_last;
            }
            throw std::runtime_error(m_name + ": " + lastLine(e));
        } catch (const py::cast_error&) {
            throw std::runtime_error(m_name + ": " + m_what + " must return a number");
        }
    }
    const std::string& name() const { return m_name; }
    const PySignals& signals() const { return m_signals; }

private:
    py::object m_obj, m_fn;
    PySignals m_signals;
    std::string m_name;
    std::string m_what;
    double m_last = 0;
};

/// A Python object's update(x_ref, y) -> u (or a callable f(x_ref, y)) as a
/// table controller (errors and Ctrl-C: PyNumberCall; an exception stops the
/// run as controller.error).
class PyController : public Controller {
public:
    explicit PyController(py::object obj)
        : m_call(obj, "update", "update()",
                 "controller must be a registered name, an object with update(x_ref, y) or a callable") {}
    const std::string& name() const { return m_call.name(); }
    double update(double x_ref, const Measurement& y) override { return m_call(x_ref, y); }
    std::vector<std::string> signalNames() const override { return m_call.signals().signalNames(); }
    void signalValues(double* out, size_t n) const override { m_call.signals().values(out, n); }

private:
    PyNumberCall m_call;
};

/// A Python reference(k, t, y) -> x_ref (an object's method or a callable).
class PyReference : public ReferenceSource {
public:
    explicit PyReference(py::object obj)
        : m_call(obj, "reference", "reference()",
                 "reference must be an object with reference(k, t, y) or a callable") {}
    const std::string& name() const { return m_call.name(); }
    double reference(long k, double t, const Measurement& y) override { return m_call(k, t, y); }
    std::vector<std::string> signalNames() const override { return m_call.signals().signalNames(); }
    void signalValues(double* out, size_t n) const override { m_call.signals().values(out, n); }

private:
    PyNumberCall m_call;
};

// --- results ----------------------------------------------------------------------

/// The columns of a time series as NumPy arrays (made on first access).
class Series {
public:
    explicit Series(std::shared_ptr<const TimeSeries> ts) : m_ts(std::move(ts)) {}
    std::vector<std::string> columns() const { return m_ts->columns(); }
    size_t rows() const { return m_ts->rows(); }
    bool contains(const std::string& name) const { return m_ts->column(name) >= 0; }
    py::array_t<double> get(const std::string& name) {
        if (m_cache.contains(name)) return m_cache[py::str(name)].cast<py::array_t<double>>();
        const int col = m_ts->column(name);
        if (col < 0) throw py::key_error(name);
        py::array_t<double> a(py::ssize_t(m_ts->rows()));
        auto w = a.mutable_unchecked<1>();
        for (size_t r = 0; r < m_ts->rows(); ++r) w(py::ssize_t(r)) = m_ts->at(r, col);
        a.attr("setflags")(py::arg("write") = false);  // shared by every access
        m_cache[py::str(name)] = a;
        return a;
    }
    py::dict toDict() {
        py::dict d;
        for (const auto& c : m_ts->columns()) d[py::str(c)] = get(c);
        return d;
    }

private:
    std::shared_ptr<const TimeSeries> m_ts;
    py::dict m_cache;
};

py::object stopDict(const std::optional<LoopStop>& stop) {
    if (!stop) return py::none();
    py::dict d;
    d["status"] = statusName(stop->status);
    d["reason"] = stop->reason;
    d["quantity"] = stop->quantity;
    d["sample"] = stop->sample;
    d["time_s"] = stop->time;
    d["value"] = stop->value;
    d["threshold"] = stop->threshold;
    d["message"] = stop->message;
    return d;
}

std::shared_ptr<const TimeSeries> shareSeries(TimeSeries&& ts) {
    return std::make_shared<const TimeSeries>(std::move(ts));
}

/// A finished run: status, time series, metrics, stop record.
class Result {
public:
    explicit Result(RunResult&& r)
        : command(r.command),
          status(statusName(r.status)),
          runStatus(r.status),
          message(r.message),
          warnings(r.warnings),
          series(shareSeries(std::move(r.run.series))),
          stop(stopDict(r.run.stop)),
          metrics(parseJson(r.metrics.str())) {
        if (r.standard) standard = py::cast(Series(shareSeries(std::move(r.standard->series))));
    }
    std::string command, status;
    RunStatus runStatus;
    std::string message;
    std::vector<std::string> warnings;
    Series series;
    py::object stop, metrics, standard = py::none();
};

// --- running ----------------------------------------------------------------------

/// One run of a case from Python: the hooks, the GIL released, signals polled.
Result runWithHooks(const Case& c, py::object out, py::object controller, py::object reference,
                    const char* command) {
    RunHooks hooks;
    std::unique_ptr<PyController> law;
    std::unique_ptr<PyReference> source;
    RunOutput output;
    if (!controller.is_none()) {
        law = std::make_unique<PyController>(controller);
        hooks.controller = law.get();
        hooks.controllerName = law->name();
    }
    if (!reference.is_none()) {
        source = std::make_unique<PyReference>(reference);
        hooks.reference = source.get();
        hooks.referenceName = source->name();
    }
    if (!out.is_none()) {
        output.dir = py::str(out);
        if (law || source)
            output.configHeader = "# written from Python with" + (law ? " controller " + law->name() : "") +
                                  (source ? " reference " + source->name() : "") +
                                  " (the keys below alone do not reproduce it)\n";
    }
    // An object's start(info) resets it before each run.
    py::dict info;
    info["command"] = command;
    info["Ts"] = c.engine().samplePeriod();
    info["rate_hz"] = c.engine().rateHz;
    info["duration_s"] = c.duration();
    info["samples"] = c.lastSample() + 1;
    info["engine"] = c.engine().engine;
    info["config"] = ConfigValues{c.config(), {}};
    for (py::handle obj : {controller, reference})
        if (!obj.is_none() && py::hasattr(obj, "start")) obj.attr("start")(info);

    RunningCase running;
    SignalPoll poll;
    std::optional<RunResult> r;
    {
        py::gil_scoped_release release;
        r = c.run(
            output, [&poll](const std::string&, long, double, double) { poll(); }, hooks);
    }
    raisePendingError();
    return Result(std::move(*r));
}

/// Takes controller=<name> into the configuration; returns a Python
/// controller object (or None).
py::object takeController(ConfigValues& c, py::object controller) {
    if (controller.is_none()) return controller;
    if (py::isinstance<py::str>(controller)) {
        setKey(c, "controller", controller);
        return py::none();
    }
    return controller;
}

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

/// vrths.sweep: the run API's sweep (apps/runs/Sweep.h) of a study file, or
/// of the axes' values on the base configuration (a grid, the first axis
/// varying slowest, as a study file's [axes] in grid mode). The base plays
/// the part of `vrths sweep --config FILE`: every case is the defaults, the
/// base, the study's [base], its axis values.
py::list sweep(py::object base, py::dict axes, py::object workers, py::object out, py::object command,
               bool compareStandard, py::object studyFile) {
    const ConfigValues b = makeConfig(base, py::dict());
    Study study;
    std::string studyPath;
    if (!studyFile.is_none()) {
        studyPath = py::str(studyFile);
        if (py::len(axes) > 0)
            throw ConfigError("axes", "", "a study file has its own [axes] (" + studyPath + ")");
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
        expandStudy(study);
    }
    SweepOutput output;
    if (!out.is_none()) output.dir = py::str(out);
    output.save = saveModeOf(study, b.cfg);
    output.mat = writesMatOf(study, b.cfg);
    Sweep runs(std::move(study), b.cfg, output);  // every case checked before anything is written
    if (!output.dir.empty()) runs.createDirectory(studyPath);
    std::vector<size_t> all(runs.numCases());
    for (size_t c = 0; c < all.size(); ++c) all[c] = c;
    std::vector<std::optional<RunResult>> results(all.size());
    const int n = workers.is_none() ? 0 : workers.cast<int>();
    RunningCase running;
    bool interrupted = false;
    runPolled([&] {
        runSweepCases(runs, all, n, [&](size_t c, CaseOutcome& o, size_t) { results[c] = std::move(o.run); });
        interrupted = interruptSignal() != 0;
    });
    raisePendingError();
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

py::dict controllers() {
    py::dict d;
    for (const auto& c : ControllerRegistry::instance().all()) d[py::str(c.name)] = c.description;
    for (const StandardModelInfo& s : standardModels()) d[s.name] = s.description;
    return d;
}

/// Makes the module's symbols global, so a plug-in resolves the registry
/// from it as from the vrths binary (Python loads extensions RTLD_LOCAL).
void loadPluginFromPython(const std::string& path) {
    static std::once_flag global;
    std::call_once(global, [] {
        Dl_info self{};
        if (dladdr(reinterpret_cast<void*>(&loadPluginFromPython), &self) && self.dli_fname)
            dlopen(self.dli_fname, RTLD_NOW | RTLD_GLOBAL | RTLD_NOLOAD);
    });
    loadPlugin(path);
}

const char* kRunKwargsDoc = R"(
Keyword overrides set configuration keys by dotted name (**{"table.kp": 0.25});
a name without dots may stand for one with '_' in place of exactly one '.' when
that is unambiguous (chirp_duration=2 -> chirp.duration). Values: numbers,
strings, booleans (on/off keys) and sequences (list keys).)";

}  // namespace

PYBIND11_MODULE(vrths, m) {
    declareAllParameters();  // every key of `vrths config`, so config.ini is the CLI's
    m.doc() =
        "vrths: virtual real-time hybrid simulation of vehicle-bridge coupling on a hydraulic shaking "
        "table.\n\n"
        "  r = vrths.chirp(controller='drc', engine='reference')\n"
        "  r.status, r.metrics['J2_nrms_percent'], r['x_table'] (NumPy), r.columns\n\n"
        "Runs release the GIL (threads run cases in parallel); Ctrl-C stops a run as 'interrupted'.\n"
        "Bad input raises ValueError naming the key and value. See docs/PYTHON.md.";

    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const ConfigError& e) {
            PyErr_SetString(PyExc_ValueError, e.what());
        }
    });

    py::class_<ConfigValues>(m, "Config",
                             R"(The configuration of a run: every key of `vrths config` by its dotted name.

  cfg = vrths.Config(**{"table.kp": 0.25}, engine="reference")
  cfg["chirp.duration"] = 2; cfg["chirp.duration"] -> 2.0
  vrths.Config.from_ini("run.ini"); cfg.to_ini(); cfg.save("run.ini")

Values read back typed (float, int, list of float, str); they are stored as the
CLI stores them, so a Config runs exactly as the same keys on the command line.)")
        .def(py::init([](py::kwargs kw) { return makeConfig(py::none(), kw); }),
             "All keys at their defaults, the keyword arguments set on top.")
        .def_static(
            "from_ini", [](py::object path, py::kwargs kw) { return makeConfig(py::str(path), kw); },
            py::arg("path"),
            "A configuration read from an INI file (as `vrths --config FILE`), keywords on top.")
        .def_static(
            "from_ini_text",
            [](const std::string& text) {
                ConfigValues c;
                applyIni(text, c.cfg);
                return c;
            },
            py::arg("text"), "A configuration from INI text.")
        .def(
            "to_ini", [](const ConfigValues& c) { return c.cfg.toIni(); },
            "The configuration as INI text (config.ini).")
        .def(
            "save",
            [](const ConfigValues& c, py::object path) {
                py::module_::import("pathlib").attr("Path")(path).attr("write_text")(c.cfg.toIni());
            },
            py::arg("path"), "Writes to_ini() to path.")
        .def("__getitem__",
             [](const ConfigValues& c, const std::string& key) { return typedValue(c.cfg, resolveKey(key)); })
        .def("__setitem__", [](ConfigValues& c, const std::string& key, py::object v) { setKey(c, key, v); })
        .def("__contains__",
             [](const ConfigValues& c, const std::string& key) { return findParameter(key) != nullptr; })
        .def("__iter__",
             [](const ConfigValues& c) { return py::iter(py::cast(c.cfg.values()).attr("keys")()); })
        .def("__len__", [](const ConfigValues& c) { return c.cfg.values().size(); })
        .def("__eq__",
             [](const ConfigValues& a, const ConfigValues& b) { return a.cfg.values() == b.cfg.values(); })
        .def(
            "get",
            [](const ConfigValues& c, const std::string& key, py::object dflt) {
                return findParameter(key) ? typedValue(c.cfg, key) : dflt;
            },
            py::arg("key"), py::arg("default") = py::none())
        .def(
            "get_string",
            [](const ConfigValues& c, const std::string& key) { return c.cfg.getString(resolveKey(key)); },
            "The value as stored (the text the CLI would take).")
        .def(
            "update",
            [](ConfigValues& c, py::kwargs kw) {
                for (auto item : kw) setKey(c, py::str(item.first), item.second);
            },
            "Sets keys from keyword arguments (dotted names via **{...}).")
        .def("keys", [](const ConfigValues& c) { return py::cast(c.cfg.values()).attr("keys")(); })
        .def("items",
             [](const ConfigValues& c) {
                 py::list l;
                 for (const auto& [k, v] : c.cfg.values()) l.append(py::make_tuple(k, typedValue(c.cfg, k)));
                 return l;
             })
        .def(
            "to_dict", [](const ConfigValues& c) { return c.cfg.values(); }, "{key: value as stored (str)}.")
        .def("copy", [](const ConfigValues& c) { return c; })
        .def_static(
            "spec",
            [](const std::string& key) {
                const ParamSpec* s = findParameter(resolveKey(key));
                py::dict d;
                d["key"] = s->key;
                d["type"] = nameOf(kTypeNames, s->type);
                d["default"] = s->defaultValue;
                d["unit"] = s->unit;
                d["help"] = s->help;
                d["choices"] = s->choices;
                return d;
            },
            py::arg("key"), "The declaration of a key: type, default, unit, help, choices.")
        .def("__repr__", [](const ConfigValues& c) {
            std::string s = "vrths.Config(";
            bool first = true;
            for (const auto& [k, v] : c.cfg.values())
                if (v != findParameter(k)->defaultValue) {
                    s += (first ? "" : ", ") + k + "=" + v;
                    first = false;
                }
            return s + ")";
        });

    py::class_<Measurement>(m, "Measurement", "The sensor readings a controller gets at a sample (SI units).")
        .def_readonly("t", &Measurement::t, "sample time [s]")
        .def_readonly("x_table", &Measurement::x_table, "platen displacement [m]")
        .def_readonly("a_table", &Measurement::a_table, "platen acceleration [m/s^2]")
        .def_readonly("F_actuator", &Measurement::F_actuator, "actuator force [N]")
        .def_readonly("a_masses", &Measurement::a_masses,
                      "sprung-mass accelerations, wheel set upward [m/s^2]")
        .def("__repr__", [](const Measurement& y) {
            return "Measurement(t=" + std::to_string(y.t) + ", x_table=" + std::to_string(y.x_table) + ")";
        });

    py::class_<Series>(m, "Series",
                       "A run's time series: {column: read-only NumPy array} (timeseries.csv's columns).")
        .def("__getitem__", &Series::get)
        .def("__contains__", &Series::contains)
        .def("__len__", [](const Series& s) { return s.columns().size(); })
        .def("__iter__", [](const Series& s) { return py::iter(py::cast(s.columns())); })
        .def("keys", &Series::columns)
        .def_property_readonly("columns", &Series::columns)
        .def_property_readonly("rows", &Series::rows, "number of samples")
        .def("to_dict", &Series::toDict)
        .def("__repr__", [](const Series& s) {
            return "<vrths.Series " + std::to_string(s.rows()) + " rows x " +
                   std::to_string(s.columns().size()) + " columns>";
        });

    py::class_<Result>(m, "Result", py::dynamic_attr(), R"(A finished run.

  status    'ok' | 'interlock' | 'interrupted' (a sweep's case also 'bad-input', 'error');
            message says why when not ok
  series    {column: NumPy array}, the columns of timeseries.csv; r['x_table'] too
  columns   the column names
  metrics   dict, the fields of metrics.json
  stop      the stop record (dict: status, reason, quantity, sample, time_s, value,
            threshold, message) or None
  standard  the standard model's Series of a vbi run with compare_standard, else None)")
        .def_readonly("command", &Result::command)
        .def_readonly("status", &Result::status)
        .def_readonly("message", &Result::message)
        .def_readonly("warnings", &Result::warnings)
        .def_property_readonly(
            "series", [](Result& r) -> Series& { return r.series; },
            py::return_value_policy::reference_internal)
        .def_property_readonly("columns", [](const Result& r) { return r.series.columns(); })
        .def_readonly("metrics", &Result::metrics)
        .def_readonly("stop", &Result::stop)
        .def_readonly("standard", &Result::standard)
        .def_property_readonly(
            "exit_status", [](const Result& r) { return int(exitStatusFor(r.runStatus)); },
            "the CLI's exit status for this result")
        .def("__getitem__", [](Result& r, const std::string& name) { return r.series.get(name); })
        .def("__contains__", [](const Result& r, const std::string& name) { return r.series.contains(name); })
        .def("__repr__", [](const Result& r) {
            return "<vrths.Result " + r.command + " " + r.status + ", " + std::to_string(r.series.rows()) +
                   " samples>";
        });
    // Results of a sweep carry their axis values; other attributes stay read-only.
    py::setattr(m.attr("Result"), "parameters", py::none());

    m.def("chirp", &chirp, py::arg("config") = py::none(), py::arg("out") = py::none(),
          py::arg("controller") = py::none(), py::arg("reference") = py::none(),
          (std::string(R"(Runs the chirp tracking test (`vrths chirp`); returns a Result.

config      a vrths.Config, a dict of keys, an INI file path or None (defaults)
out         a directory: writes config.ini, timeseries.csv and metrics.json as the CLI
controller  a registered name ('drc'), or a Python controller: an object with
            update(x_ref, y) -> u (y: vrths.Measurement), or a callable f(x_ref, y);
            optional start(info) before the run and signals() -> {name: value}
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
    m.def("design", &design, py::arg("config") = py::none(), py::arg("controller") = py::none(),
          "The design report of the configured controller as a dict (`vrths design`).");
    m.def("robustness", &robustness, py::arg("config") = py::none(), py::arg("out") = py::none(),
          py::arg("samples") = kRobustnessSamples, py::arg("case") = "chirp",
          R"(The robustness study (`vrths robustness`): the controller at its nominal design on
`samples` perturbed plants. Runs on the reference engine unless `engine` is set.
Returns a dict: status, draws, trips, trip_reasons, rows {metric: nominal, median,
p95, worst}, summary (robustness.json), table (robustness.csv as columns), warnings.)");
    m.def("sweep", &sweep, py::arg("base") = py::none(), py::arg("axes") = py::dict(),
          py::arg("workers") = py::none(), py::arg("out") = py::none(), py::arg("command") = py::none(),
          py::arg("compare_standard") = false, py::arg("study") = py::none(),
          R"(A sweep (`vrths sweep`): every combination of the axes' values on the base
configuration, or the cases of a study file, on a pool of `workers` threads (default:
the CPUs this process may use); returns the Results in case order (the first axis
varies slowest); each has .parameters = {key: value}.

  rs = vrths.sweep({"engine": "reference"}, {"run.seed": [1, 2], "controller": ["outer", "drc"]},
                   command="chirp")
  rs = vrths.sweep(study="studies/speed_sweep.ini", out="runs/speed_sweep")

base      a vrths.Config, a dict, an INI path or None: as `vrths sweep --config FILE`
command   'vbi' (default, as a study file's) or 'chirp'; compare_standard: vbi also
          runs the standard model. With study=, the file's [sweep] section says these.
out       writes what `vrths sweep --out` writes: OUT/results.csv, OUT/summary.md and
          each case's files in OUT/cases/NNNN (sweep.save says which), the same
          results.csv as the CLI for the same study.
Every case's configuration is checked before anything runs (ValueError). A case that
trips, fails or is rejected by its own run keeps its status (interlock, bad-input,
...); the others go on.)");
    m.def("controllers", &controllers,
          "The registered table controllers {name: description} (`vrths controllers`).");
    m.def("load_plugin", &loadPluginFromPython, py::arg("path"),
          "Loads a controller plug-in (PATH.so, as `--plugin`): its controllers and keys become usable.");
    m.def(
        "keys",
        [] {
            std::vector<std::string> k;
            for (const auto& s : parameterSpecs()) k.push_back(s.key);
            return k;
        },
        "Every configuration key, in declaration order.");
}
