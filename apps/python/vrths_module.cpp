// The Python module vrths: the run API (apps/runs), the reports
// (apps/reports) and the identification (apps/identify) for scripts and
// notebooks. Configurations by dotted key, chirp/vbi/seismic runs with their
// time series as NumPy arrays and metrics as dicts, the design report, the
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

#include <pybind11/pybind11.h>

#include "Module.h"
#include "apps/runs/AllParameters.h"

namespace py = pybind11;
using namespace vrths;
using namespace vrths::python;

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

    // The classes first: the functions' signatures name them.
    bindConfig(m);
    bindMeasurement(m);
    bindResults(m);
    bindRuns(m);
    bindSweep(m);
    bindControllers(m);
    bindLabLoop(m);
    bindReports(m);
    bindPlugins(m);
    bindKeys(m);
}
