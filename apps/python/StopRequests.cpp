// The Python module's stop requests: Python's SIGINT handler only sets a
// flag that the main thread's PyErr_CheckSignals turns into
// KeyboardInterrupt; every running case polls it about every 100 ms of wall
// time and turns it into the process-wide stop request of
// controllers/loop/Interrupt.h, forgotten when the last running case ends.
#include <condition_variable>
#include <csignal>
#include <mutex>
#include <thread>

#include "Module.h"
#include "controllers/loop/Interrupt.h"

namespace vrths::python {

namespace {

// Guarded by the GIL: changed only by threads that hold it.
int g_runningCases = 0;
bool g_stopRequestedHere = false;
PyObject* g_pendingError = nullptr;  // an exception other than KeyboardInterrupt a signal handler raised

/// Requests the stop of every running case; called with the GIL.
void requestStop() {
    g_stopRequestedHere = true;
    requestInterrupt(SIGINT);
}

}  // namespace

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

namespace {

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

}  // namespace

RunningCase::RunningCase() : m_main(onMainThread()) {
    if (g_runningCases++ == 0 && interruptSignal() != 0) clearInterrupt();  // stale: nothing was running
    if (m_main && g_mainThreadCases++ == 0) quietSigint();
}

RunningCase::~RunningCase() {
    if (m_main && --g_mainThreadCases == 0) restoreSigint();
    if (--g_runningCases == 0 && g_stopRequestedHere) {
        clearInterrupt();
        g_stopRequestedHere = false;
    }
}

void SignalPoll::operator()(long weight) {
    if ((m_calls += weight) < 16) return;
    m_calls = 0;
    const auto now = std::chrono::steady_clock::now();
    if (now - m_last < std::chrono::milliseconds(100)) return;
    m_last = now;
    if (interruptSignal() != 0) return;
    py::gil_scoped_acquire gil;
    checkSignals();
}

void raisePendingError() {
    if (!g_pendingError) return;
    PyObject* e = g_pendingError;
    g_pendingError = nullptr;
    PyErr_SetObject(reinterpret_cast<PyObject*>(Py_TYPE(e)), e);
    Py_DECREF(e);
    throw py::error_already_set();
}

namespace {

/// runPolled's thread and polling (the GIL held on entry and on return).
void runPolledUnlocked(const std::function<void()>& work) {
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

}  // namespace

void runPolled(const std::function<void()>& work) {
    RunningCase running;
    runPolledUnlocked(work);
    raisePendingError();
}

RunResult runCasePolled(const std::function<RunResult(const ProgressCallback&)>& run) {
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

}  // namespace vrths::python
