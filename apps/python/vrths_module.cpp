// The Python module vrths: the run API (apps/runs), the reports
// (apps/reports) and the identification (apps/identify) for scripts and
// notebooks. Configurations by dotted key, chirp/vbi runs with their time
// series as NumPy arrays and metrics as dicts, the design report, the
// robustness study, sweeps on a thread pool, every other command of the CLI
// as a call of the same library functions (excite, identify, tune, track,
// study, bench, controllers: the CLI's options as keywords, its defaults,
// its files), and controllers and reference sources written in Python that
// run inside the sampled loop. docs/PYTHON.md is the guide.
//
// Threads and signals. A run releases the GIL, so Python threads run cases
// in parallel; a Python controller or reference takes the GIL back for each
// of its calls. Python's SIGINT handler only sets a flag that the main
// thread's PyErr_CheckSignals turns into KeyboardInterrupt: every running
// case polls it about every 100 ms of wall time (ProgressPoll) and turns a
// KeyboardInterrupt into the process-wide stop request of
// controllers/loop/Interrupt.h, so every running case stops as
// "interrupted" and returns what it recorded. The request is forgotten when
// the last running case has ended, so no later run sees a stale one. While
// a case runs on the main thread, the default SIGINT handler is replaced by
// one that requests the stop without raising (RunningCase), so a
// KeyboardInterrupt inside a Python controller is always the controller's.

#include <dlfcn.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "apps/identify/Identification.h"
#include "apps/reports/BenchFigure.h"
#include "apps/reports/PaperStudy.h"
#include "apps/reports/TrackReport.h"
#include "apps/reports/TuneFigure.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/Batch.h"
#include "apps/runs/Bench.h"
#include "apps/runs/Excitation.h"
#include "apps/runs/Robustness.h"
#include "apps/runs/Run.h"
#include "apps/runs/Sweep.h"
#include "bridge/BridgeParams.h"
#include "controllers/Controller.h"
#include "controllers/Plugin.h"
#include "controllers/loop/Interrupt.h"
#include "models/Files.h"
#include "render/Plot.h"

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
    throw unknownKeyError(name, " (vrths.Config().keys() lists them)");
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
        case ParamType::Real:  // `auto` where the key takes it (table.scale) stays a string
            if (cfg.getString(key) == "auto") return py::str("auto");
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

// While cases run on the main thread, Python's default SIGINT handler is
// replaced by one that requests the stop without raising: a Ctrl-C then
// never surfaces as a KeyboardInterrupt inside a Python controller's call
// (where it could not be told from one the controller raised itself, which
// is the controller's exception and is raised as such). Guarded by the GIL.
int g_mainThreadCases = 0;
std::optional<py::object> g_replacedSigint;  // the handler to put back; empty: none replaced

bool onMainThread() {
    py::module_ threading = py::module_::import("threading");
    return threading.attr("current_thread")().is(threading.attr("main_thread")());
}

void quietSigint() {
    py::module_ signal = py::module_::import("signal");
    py::object current = signal.attr("getsignal")(SIGINT);
    if (!current.is(signal.attr("default_int_handler")))
        return;  // the user's own (or SIG_DFL, SIG_IGN) stays
    signal.attr("signal")(SIGINT, py::cpp_function([](py::args) { requestStop(); }));
    g_replacedSigint = current;
}

void restoreSigint() {
    if (!g_replacedSigint) return;
    py::module_::import("signal").attr("signal")(SIGINT, *g_replacedSigint);
    g_replacedSigint.reset();
}

/// Counts a running case; forgets a stop request when the last one ends.
struct RunningCase {
    RunningCase() : m_main(onMainThread()) {
        if (g_runningCases++ == 0 && interruptSignal() != 0) clearInterrupt();  // stale: nothing was running
        if (m_main && g_mainThreadCases++ == 0) quietSigint();
    }
    ~RunningCase() {
        if (m_main && --g_mainThreadCases == 0) restoreSigint();
        if (--g_runningCases == 0 && g_stopRequestedHere) {
            clearInterrupt();
            g_stopRequestedHere = false;
        }
    }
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

/// runPolled's thread and polling (the GIL held on entry and on return).
template <class Work>
void runPolledUnlocked(Work&& work) {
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

/// Runs work() on a thread of its own, the GIL released, while this thread
/// polls Python's signals every 100 ms (work that does not report progress
/// to this thread: the pool of a sweep, a tuning, the study, the bench);
/// work counts as a running case, and what a signal handler raised is
/// raised after it.
template <class Work>
void runPolled(Work&& work) {
    RunningCase running;
    runPolledUnlocked(std::forward<Work>(work));
    raisePendingError();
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
/// one place that takes the GIL and turns an exception (or a value that is
/// not a number, as a TypeError) into a std::runtime_error with the
/// traceback's last line, which stops the loop; the exception itself is
/// kept, so that the call that ran the case raises it (raiseKeptError) with
/// the user's traceback. A KeyboardInterrupt the object raises is its own
/// exception too: a Ctrl-C during a run requests the stop without raising
/// (RunningCase), so none reaches the object's code. `method` is the attribute to call
/// when the object has it (else the object itself must be callable); `what` names it in messages.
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
            return m_fn(std::forward<Args>(args)...).template cast<double>();
        } catch (py::error_already_set& e) {
            if (!m_error) m_error = e;
            throw std::runtime_error(m_name + ": " + lastLine(e));
        } catch (const py::cast_error&) {
            const std::string message = m_name + ": " + m_what + " must return a number";
            if (!m_error) {
                PyErr_SetString(PyExc_TypeError, message.c_str());
                m_error = py::error_already_set();
            }
            throw std::runtime_error(message);
        }
    }
    /// Raises the exception a call raised (with the GIL), if any, with a
    /// note saying where the run stopped.
    void raiseKeptError(const std::string& note) {
        if (!m_error) return;
        py::error_already_set e = *m_error;
        m_error.reset();
        if (py::hasattr(e.value(), "add_note")) e.value().attr("add_note")(note);
        throw e;
    }
    const std::string& name() const { return m_name; }
    const PySignals& signals() const { return m_signals; }

private:
    py::object m_obj, m_fn;
    PySignals m_signals;
    std::string m_name;
    std::string m_what;
    std::optional<py::error_already_set> m_error;  // the first exception a call raised
};

/// A Python object's update(x_ref, y) -> u (or a callable f(x_ref, y)) as a
/// table controller (errors and Ctrl-C: PyNumberCall; an exception stops the
/// run as controller.error and is raised by the call that ran it).
class PyController : public Controller {
public:
    explicit PyController(py::object obj)
        : m_call(obj, "update", "update()",
                 "controller must be a registered name, an object with update(x_ref, y) or a callable") {}
    const std::string& name() const { return m_call.name(); }
    double update(double x_ref, const Measurement& y) override { return m_call(x_ref, y); }
    std::vector<std::string> signalNames() const override { return m_call.signals().signalNames(); }
    void signalValues(double* out, size_t n) const override { m_call.signals().values(out, n); }
    void raiseKeptError(const std::string& note) { m_call.raiseKeptError(note); }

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
    void raiseKeptError(const std::string& note) { m_call.raiseKeptError(note); }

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

/// Runs run(progress) -> RunResult, the GIL released, Python's signals
/// polled from its progress; re-raises what a signal handler raised.
template <class Run>
RunResult runCasePolled(Run&& run) {
    RunningCase running;
    SignalPoll poll;
    std::optional<RunResult> r;
    {
        py::gil_scoped_release release;
        r = run([&poll](const std::string&, long, double, double) { poll(); });
    }
    raisePendingError();
    return std::move(*r);
}

/// Where a run stopped, for the note of the exception a Python controller
/// or reference raised.
std::string stopNote(const RunResult& r, const RunOutput& output) {
    char text[200];
    std::snprintf(text, sizeof text, "vrths.%s stopped at t = %.4f s (%s %s)", r.command.c_str(),
                  r.run.stats.simulatedTime, statusName(r.run.stats.status),
                  r.run.stop ? r.run.stop->reason.c_str() : "");
    return std::string(text) + (output.dir.empty() ? "" : "; the recorded samples are in " + output.dir);
}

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

    RunResult r =
        runCasePolled([&](const ProgressCallback& progress) { return c.run(output, progress, hooks); });
    // The user's own exception, not a stopped run: their bug is theirs to see.
    if (law) law->raiseKeptError(stopNote(r, output));
    if (source) source->raiseKeptError(stopNote(r, output));
    return Result(std::move(r));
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
    Sweep runs(std::move(study), b.cfg, output);  // every case checked before anything is written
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

// --- the lab loop: excite, identify, tune ------------------------------------------

py::array_t<double> numpyArray(const std::vector<double>& v) {
    return py::array_t<double>(py::ssize_t(v.size()), v.data());
}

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
    const Config cfg = withReferenceEngineByDefault(c.cfg, c.given);  // as the CLI
    TuneOptions o;
    o.runCase = caseCommandOf(caseName, "case");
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

// --- track, study, bench -----------------------------------------------------------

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

/// {name: {description, uses_specimen_knowledge, tunables, kind}}: what
/// `vrths controllers` and `vrths controllers --tunables` print, the
/// tunables' upper bounds at the configuration's control.rate_hz.
py::dict controllers(py::object config, py::kwargs kw) {
    const double rateHz = makeConfig(config, kw).cfg.getReal("control.rate_hz");
    py::dict d;
    for (const auto& c : ControllerRegistry::instance().all()) {
        py::list tunables;
        for (const auto& t : c.tunables) {
            py::dict x;
            x["name"] = t.name;
            x["scale"] = t.scale == TuneScale::Log ? "log" : "linear";
            x["lower"] = t.lower;
            x["upper"] = t.upperAt(rateHz);
            x["unit"] = t.unit;
            x["help"] = t.help;
            tunables.append(x);
        }
        py::dict x;
        x["description"] = c.description;
        x["uses_specimen_knowledge"] = c.usesSpecimen;
        x["tunables"] = tunables;
        x["kind"] = "controller";
        d[py::str(c.name)] = x;
    }
    for (const StandardModelInfo& s : standardModels()) {
        py::dict x;
        x["description"] = s.description;
        x["uses_specimen_knowledge"] = false;
        x["tunables"] = py::list();
        x["kind"] = "standard model";
        d[s.name] = x;
    }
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
    m.def("controllers", &controllers, py::arg("config") = py::none(),
          R"(The registered table controllers and the standard models (`vrths controllers`,
`vrths controllers --tunables`), in the CLI's order: {name: {"description": str,
"uses_specimen_knowledge": bool, "tunables": [{"name", "scale" ('log'|'linear'),
"lower", "upper" (at the configuration's control.rate_hz), "unit", "help"}],
"kind": 'controller' | 'standard model'}}. config/keys as for chirp().)");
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
