// The command table of the vrths binary: every command's name, one-line
// help, the options and parameters it reads (its --help lists only those)
// and the function that runs it. main() dispatches through it.

#include <string>

#include "Bench.h"
#include "Cli.h"
#include "Identify.h"
#include "LinkCommands.h"
#include "Manual.h"
#include "Modes.h"
#include "RenderCommands.h"
#include "Runs.h"
#include "Seismic.h"
#include "Sweep.h"
#include "apps/runs/RunDefaults.h"
#include "apps/runs/Seismic.h"
#include "models/Config.h"

namespace vrths {

namespace {

bool startsWith(const std::string& key, const char* prefix) { return key.rfind(prefix, 0) == 0; }

/// Keys only the vehicle-bridge run reads.
bool vbiOnly(const std::string& key) {
    for (const char* p : {"bridge.", "irregularity", "load", "train", "gravity", "run.speed_kmh",
                          "run.approach", "run.lead_out"})
        if (startsWith(key, p)) return true;
    return false;
}
bool chirpOnly(const std::string& key) { return startsWith(key, "chirp."); }
bool seismicOnly(const std::string& key) { return startsWith(key, "seismic."); }
bool robustnessOnly(const std::string& key) { return startsWith(key, "spread."); }
bool sweepOnly(const std::string& key) { return startsWith(key, "sweep."); }
bool exciteOnly(const std::string& key) { return startsWith(key, "excite."); }
bool any(const std::string&) { return true; }
/// The link's keys: read by the two ends of a split run (serve, vbi --link)
/// only; openfresco.* by serve only.
bool linkKey(const std::string& key) { return startsWith(key, "link."); }
bool openFrescoKey(const std::string& key) { return startsWith(key, "openfresco."); }
/// What a run in this process reads besides its kind's own keys: neither
/// end of a link.
bool linkless(const std::string& key) { return !linkKey(key) && !openFrescoKey(key); }

/// What a controller's design reads: the plant, the sample rate, the
/// sensors' noise levels and the controllers' own keys.
bool designReads(const std::string& key) {
    if (vbiOnly(key) || chirpOnly(key) || robustnessOnly(key) || sweepOnly(key) || seismicOnly(key) ||
        exciteOnly(key))
        return false;
    for (const char* p : {"limits.", "faults.", "simbody.", "reference.", "metrics.", "output.", "run.",
                          "engine", "realtime", "link.", "openfresco."})
        if (startsWith(key, p)) return false;
    return true;
}

}  // namespace

const std::vector<CommandSpec>& commands() {
    using V = std::vector<std::string>;
    static const std::vector<CommandSpec> table{
        {"chirp",
         "run the 0.1-5 Hz chirp tracking test on the table (timeseries.csv, metrics.json, config.ini)",
         V{"config", "out", "plugin", "render", "fps", "size", "exaggeration"},
         [](const std::string& k) {
             return !vbiOnly(k) && !robustnessOnly(k) && !sweepOnly(k) && !seismicOnly(k) && !exciteOnly(k) &&
                    linkless(k);
         },
         [](const CommandLine& cl, int, char**) { return runChirpCommand(cl); }},
        {"vbi",
         "vehicle-bridge RTHS run (Fig. 7): the bridge substructure drives the table (timeseries.csv, "
         "metrics.json)",
         V{"config", "out", "plugin", "compare-standard", "link", "render", "fps", "size", "exaggeration"},
         [](const std::string& k) {
             return !chirpOnly(k) && !robustnessOnly(k) && !sweepOnly(k) && !seismicOnly(k) &&
                    !exciteOnly(k) && !openFrescoKey(k);
         },
         [](const CommandLine& cl, int, char**) { return runVbiCommand(cl); }},
        {"serve",
         "the transfer system of a split vbi run (table, controller, interlocks) waiting at --listen URL for "
         "its substructure (vrths vbi --link) or an OpenFresco client (--protocol openfresco)",
         V{"config", "out", "plugin", "listen", "protocol"},
         [](const std::string& k) {
             return !robustnessOnly(k) && !sweepOnly(k) && !seismicOnly(k) && !exciteOnly(k);
         },
         [](const CommandLine& cl, int, char**) { return serveCommand(cl); }},
        {"sweep",
         "run a study (--study FILE): many chirp/vbi cases in parallel or under mpirun (results.csv, "
         "summary.md)",
         V{"config", "out", "plugin", "study", "workers", "isolate"}, any,
         [](const CommandLine& cl, int argc, char** argv) { return sweepCommand(cl, argc, argv); }},
        {"robustness",
         "the chirp (or --case vbi, --case seismic) on N perturbed plants, the controller at its nominal "
         "design: J1-J3 (seismic: J1-J9) distribution (robustness.csv, robustness.json)",
         V{"config", "out", "plugin", "samples", "case", "record", "partition"},
         [](const std::string& k) { return !sweepOnly(k) && !exciteOnly(k) && linkless(k); },
         [](const CommandLine& cl, int, char**) { return runRobustnessCommand(cl); },
         withReferenceEngineByDefault},
        {"tune",
         "search a controller's tunable parameters (NLopt) for the lowest J2 (chirp, seismic) or wheel-set "
         "error (vbi), optionally over perturbed plants (tune.json, best.ini, convergence.png)",
         V{"config", "out", "plugin", "case", "objective", "params", "constraint", "penalty", "budget",
           "robust", "starts", "optimizer", "workers", "pareto", "held-out", "margin", "record", "partition"},
         [](const std::string& k) { return !sweepOnly(k) && !exciteOnly(k) && linkless(k); },
         [](const CommandLine& cl, int, char**) { return runTuneCommand(cl); }, withReferenceEngineByDefault},
        {"excite",
         "record an identification test on the simulated table: --signal chirp|multisine|prbs open loop, "
         "bare table by default; --specimen car: every table, or table excite.table alone (timeseries.csv, "
         "metrics.json, config.ini)",
         V{"config", "out", "plugin", "signal"},
         [](const std::string& k) {
             return !vbiOnly(k) && !chirpOnly(k) && !robustnessOnly(k) && !sweepOnly(k) && !seismicOnly(k) &&
                    linkless(k);
         },
         [](const CommandLine& cl, int, char**) { return exciteCommand(cl); },
         withOpenLoopBareTableByDefault},
        {"identify",
         "fit Eq. 5 (design model) and Eq. 13 (plant) to a recording --data FILE.csv (identified.json, "
         "identified.ini, identification.png/.svg)",
         V{"config", "out", "plugin", "data", "columns", "units", "model"},
         [](const std::string& k) {
             return startsWith(k, "model.") || startsWith(k, "table.") || k == "reference.substeps";
         },
         [](const CommandLine& cl, int, char**) { return identifyCommand(cl); }},
        {"design", "print the designed controller (Phi, Gamma, Kf, K0, Kalman gain, poles, filters) as JSON",
         V{"config", "plugin"}, designReads,
         [](const CommandLine& cl, int, char**) { return designCommand(cl); }},
        {"modes",
         "the specimen's natural frequencies, damping ratios, labels and mode shapes with its wheel sets "
         "held "
         "fixed (--specimen quarter|car; --json FILE)",
         V{"config", "json"},
         [](const std::string& k) {
             return k == "specimen" || startsWith(k, "vehicle.") || startsWith(k, "car.");
         },
         [](const CommandLine& cl, int, char**) { return modesCommand(cl); }},
        {"seismic",
         "the RTHS benchmark's frame (Silva et al. 2020) under a scaled record: its substructure drives the "
         "table (default pi-lead, actuator.model benchmark, specimen spring, 4096 Hz; seismic.actuator = "
         "ideal: an ideal actuator), the reference structure beside it: J1-J9 (timeseries.csv, metrics.json, "
         "config.ini)",
         V{"config", "out", "plugin", "record", "partition"},
         [](const std::string& k) {
             return !vbiOnly(k) && !chirpOnly(k) && !robustnessOnly(k) && !sweepOnly(k) && !exciteOnly(k) &&
                    linkless(k);
         },
         [](const CommandLine& cl, int, char**) { return seismicCommand(cl); }, withSeismicDefaults},
        {"bench",
         "performance: whole runs, real-time factors, per-sample controller and bridge cost, a run paced at "
         "the wall clock and its latency histogram (--out DIR: latency.png/.svg; --json FILE)",
         V{"json", "repeat", "out"}, nullptr,
         [](const CommandLine& cl, int, char**) { return benchCommand(cl, cl.json); }},
        {"render",
         "draw animation frames of a recorded run off screen (--run DIR; frame_00000.png ..., --video "
         "FILE.mp4)",
         V{"run", "out", "fps", "size", "exaggeration", "video"}, nullptr,
         [](const CommandLine& cl, int, char**) { return renderCommand(cl); }},
        {"plot",
         "plot one run's time series as PNG and SVG (--run DIR); a sweep of the car (studies/car.ini): its "
         "errors per table",
         V{"run", "out", "size"}, nullptr,
         [](const CommandLine& cl, int, char**) { return plotCommand(cl); }},
        {"track",
         "write a track profile (track_profile.csv) and its PSD against the spectrum (track_psd.png, .svg)",
         V{"config", "out", "size"},
         [](const std::string& k) {
             return startsWith(k, "irregularity") || startsWith(k, "bridge.") || startsWith(k, "train") ||
                    startsWith(k, "run.") || k == "control.rate_hz";
         },
         [](const CommandLine& cl, int, char**) { return trackCommand(cl); }},
        {"study",
         "run the paper's study (chirp and vbi for outer, drc, dob; standard model), figures and report.md; "
         "--tuned: also each controller at its tuned best",
         V{"config", "out", "plugin", "size", "tuned", "budget", "robust", "held-out", "workers", "pareto",
           "margin"},
         [](const std::string& k) {
             return !robustnessOnly(k) && !sweepOnly(k) && !seismicOnly(k) && !exciteOnly(k) && linkless(k);
         },
         [](const CommandLine& cl, int argc, char** argv) {
             return studyCommand(cl, std::vector<std::string>(argv, argv + argc));
         }},
        {"config", "print the effective configuration as INI (every key, value and unit)",
         V{"config", "plugin"}, any,
         [](const CommandLine& cl, int, char**) {
             std::fputs(cl.config.toIni().c_str(), stdout);
             return kExitOk;
         }},
        {"controllers",
         "list the registered table controllers (with --plugin: also the plug-ins'; --tunables: what vrths "
         "tune may search)",
         V{"plugin", "tunables", "config"}, [](const std::string& k) { return k == "control.rate_hz"; },
         [](const CommandLine& cl, int, char**) { return listControllersCommand(cl); }},
        // What the build also installs for bash and man (Manual.h).
        {"completion", "print the bash completion script (`source <(vrths completion)`; set-up installs it)",
         V{}, nullptr,
         [](const CommandLine&, int, char**) {
             std::fputs(bashCompletion().c_str(), stdout);
             return kExitOk;
         }},
        {"man", "show the manual page (formatted on a terminal; piped: the roff of vrths.1)", V{}, nullptr,
         [](const CommandLine&, int, char**) { return showManPage() == 0 ? kExitOk : kExitError; }},
        {"help", "show this help", V{}, nullptr,
         [](const CommandLine& cl, int, char**) {
             std::fputs(helpText("").c_str(), stdout);
             return kExitOk;
         }},
    };
    return table;
}

const CommandSpec* findCommand(const std::string& name) {
    for (const auto& c : commands())
        if (c.name == name) return &c;
    return nullptr;
}

}  // namespace vrths
