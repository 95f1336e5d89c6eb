// Controllers and reference sources written in Python, run inside the
// sampled loop: a Python controller or reference takes the GIL back for
// each of its calls; the exception it raises stops the run and is raised,
// with the user's traceback, by the call that ran the case.
#include <cstdio>

#include "Module.h"
#include "controllers/Controller.h"

namespace vrths::python {

namespace {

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

/// A loop hook (Base: Controller or ReferenceSource) that is a Python
/// call: its name, its recorded signals and the exception it kept.
template <class Base>
class PyHook : public Base {
public:
    PyHook(py::object obj, const char* method, const char* what, const char* usage)
        : m_call(obj, method, what, usage) {}
    const std::string& name() const { return m_call.name(); }
    std::vector<std::string> signalNames() const override { return m_call.signals().signalNames(); }
    void signalValues(double* out, size_t n) const override { m_call.signals().values(out, n); }
    void raiseKeptError(const std::string& note) { m_call.raiseKeptError(note); }

protected:
    PyNumberCall m_call;
};

/// A Python object's update(x_ref, y) -> u (or a callable f(x_ref, y)) as a
/// table controller (errors and Ctrl-C: PyNumberCall; an exception stops the
/// run as controller.error and is raised by the call that ran it).
class PyController : public PyHook<Controller> {
public:
    explicit PyController(py::object obj)
        : PyHook(obj, "update", "update()",
                 "controller must be a registered name, an object with update(x_ref, y) or a callable") {}
    double update(double x_ref, const Measurement& y) override { return m_call(x_ref, y); }
};

/// A Python reference(k, t, y) -> x_ref (an object's method or a callable).
class PyReference : public PyHook<ReferenceSource> {
public:
    explicit PyReference(py::object obj)
        : PyHook(obj, "reference", "reference()",
                 "reference must be an object with reference(k, t, y) or a callable") {}
    double reference(long k, double t, const Measurement& y) override { return m_call(k, t, y); }
};

/// Where a run stopped, for the note of the exception a Python controller
/// or reference raised.
std::string stopNote(const RunResult& r, const RunOutput& output) {
    char text[200];
    std::snprintf(text, sizeof text, "vrths.%s stopped at t = %.4f s (%s %s)", r.command.c_str(),
                  r.run.stats.simulatedTime, statusName(r.run.stats.status),
                  r.run.stop ? r.run.stop->reason.c_str() : "");
    return std::string(text) + (output.dir.empty() ? "" : "; the recorded samples are in " + output.dir);
}

}  // namespace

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

py::object takeController(ConfigValues& c, py::object controller) {
    if (controller.is_none()) return controller;
    if (py::isinstance<py::str>(controller)) {
        setKey(c, "controller", controller);
        return py::none();
    }
    return controller;
}

}  // namespace vrths::python
