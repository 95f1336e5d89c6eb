#pragma once
// The run API of vrths: a case is built from a Config (the same dotted keys
// as the command line and INI files), validated once, and run as often as
// wanted; each run returns its result in memory. The CLI, the sweep, the
// study, the robustness study and the tests all run cases through it.
//
//   const Case c = Case::chirp(cfg);          // throws ConfigError on bad input
//   const RunResult r = c.run();              // in memory only
//   c.run(RunOutput{"runs/p21"});             // also writes the run directory
//
// A case owns a copy of its configuration and builds a fresh controller for
// every run, so one Case may run on several threads at once (a run touches
// no shared mutable state except the process-wide stop request of
// controllers/loop/Interrupt.h, which stops every running case).
//
// Outputs (RunOutput::dir set) are written in docs/OUTPUTS.md's order
// ("Output that survives"); a stop request during the metrics abandons
// them (status Interrupted, the rows kept). Nothing is printed: progress
// goes to the callback, warnings are returned.

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "ExitStatus.h"
#include "apps/engines/Engines.h"
#include "apps/link/LinkParams.h"
#include "bridge/VbiParams.h"
#include "controllers/Controller.h"
#include "controllers/loop/SampledLoop.h"
#include "models/Config.h"
#include "models/Json.h"
#include "models/Parameters.h"
#include "models/SafetyParams.h"
#include "models/TimeSeries.h"

namespace vrths {

class WallClockPacer;  // apps/link/Pacer.h
struct CaseExecution;  // one run of a case (Run.cpp)

/// The command a case runs.
enum class CaseCommand {
    Chirp,  ///< the chirp tracking test on the table (Fig. 6)
    Vbi,    ///< the vehicle-bridge run (Fig. 7)
    /// The RTHS benchmark's seismic case (apps/runs/Seismic.h): the frame's
    /// substructure as the reference of the table's loop, or its ideal actuator.
    Seismic,
};
/// "chirp", "vbi" or "seismic".
const char* commandName(CaseCommand command);
/// The command "chirp", "vbi" or "seismic" names: the one reader of that
/// choice (the CLI's --case, a study's [sweep] command, Python's case= and
/// command=).
/// ConfigError on `key` for any other text (`where` is appended to the
/// message: a file and line).
CaseCommand caseCommandOf(const std::string& name, const std::string& key, const std::string& where = "");

/// What drives the table in a vehicle-bridge case, from the `controller` key.
enum class VbiModel {
    Rths,             ///< a table controller; the bridge substructure gives its reference (RTHS)
    Standard,         ///< controller = standard: table transfer function 1, the wheel set on the track
    StandardSampled,  ///< controller = standard-sampled: ideal table, sampled RTHS coupling (reference
                      ///< engine)
};
/// The pseudo controller names of the standard models (vbi only).
extern const char* const kStandardController;         ///< "standard"
extern const char* const kStandardSampledController;  ///< "standard-sampled"
/// A pseudo controller's name and the description `vrths controllers` and
/// Python's vrths.controllers() give it.
struct StandardModelInfo {
    const char* name;
    const char* description;
};
/// The standard models, in the order they are listed (after the registry's controllers).
const std::vector<StandardModelInfo>& standardModels();
/// The model a controller name selects (Rths for every table controller).
VbiModel vbiModelOf(const std::string& controllerName);

/// Progress of a running case: (label, sample k, time t [s], end time [s]),
/// called after every sample from the thread that runs the case.
using ProgressCallback = std::function<void(const std::string& label, long k, double t, double endTime)>;

/// Where a run writes its files; an empty dir writes nothing.
struct RunOutput {
    std::string dir;
    std::string configHeader;  ///< comment lines put before config.ini's keys
    bool timeseries = true;    ///< false: no timeseries.csv (metrics.json, config.ini only)
};

/// What one run of the sampled loop produced (one model: the RTHS loop or
/// the standard model).
struct LoopResult {
    TimeSeries series;  ///< every row, or none with metrics.keep_series = off
    long samples = 0;   ///< rows recorded (also those no longer held)
    EngineStats stats;
    std::optional<LoopStop> stop;
    long saturated = 0, dropped = 0, overruns = 0;
    /// realtime = on: the pacer's figures (metrics.json "realtime", apps/link/Pacer.h)
    /// and what the system refused of realtime.priority, one line each.
    std::optional<JsonObject> realtime;
    std::vector<std::string> realtimeRefusals;
};

/// What a caller brings to one run instead of the configured parts (null:
/// the configured one). The objects are used by that run only, from the
/// thread that runs it; the caller owns them and resets their state between
/// runs. Bindings use it (a controller written in Python), as may any C++
/// program with a law or a reference of its own.
///   controller  replaces the `controller` key's table controller (RTHS runs
///               only; the standard models have none); results name it
///               controllerName ("python:PI"), metrics.json's "controller".
///   reference   replaces the chirp as the reference of a chirp case (a vbi
///               case's reference is the bridge substructure); metrics.json
///               names it "reference". The chirp's band still bounds FEI.
///   substructure  replaces the bridge substructure of a vbi RTHS case: a
///               numerical substructure elsewhere (apps/link's TableLink,
///               `vrths serve`); its signals are the columns the bridge's
///               would be, and the bridge's metrics are given for those there.
///   addMetrics  called with metrics.json's fields before it is written (a
///               link's "link" object).
struct RunHooks {
    Controller* controller = nullptr;
    std::string controllerName = "external";
    ReferenceSource* reference = nullptr;
    std::string referenceName = "external";
    ReferenceSource* substructure = nullptr;
    std::function<void(JsonObject&)> addMetrics;
};

/// The result of a case: the run's time series (the columns of
/// timeseries.csv), its metrics (the fields of metrics.json) and status.
struct RunResult {
    std::string command;               ///< chirp | vbi
    RunStatus status = RunStatus::Ok;  ///< Ok, Interlock, Interrupted (a failed comparison sets it too)
    std::string message;               ///< why it stopped, when not ok
    LoopResult run;                    ///< the RTHS (or standard) run itself
    /// The standard model's run of a comparing vbi case (null otherwise).
    std::shared_ptr<LoopResult> standard;
    JsonObject metrics;  ///< metrics.json
    std::vector<std::string> warnings;

    const TimeSeries& series() const { return run.series; }
    const std::optional<LoopStop>& stop() const { return run.stop; }
    ExitStatus exitStatus() const { return exitStatusFor(status); }
};

/// J1-J3 of x_table against x_ref (docs/MODEL.md section 9), NaN with < 2 rows.
struct TrackingErrors {
    double J1 = NAN, J2 = NAN, J3 = NAN;
};
TrackingErrors trackingErrors(const TimeSeries& ts, double Ts, double maxLag);

/// A validated case. Copyable; cheap to run many times.
class Case {
public:
    /// Validates every key the command reads (ConfigError naming the key and
    /// the value). vbi: compareStandard also runs the standard model and
    /// compares the wheel set against it (ignored for the standard model itself).
    /// seismic: the seismic.* keys; with seismic.actuator = plant the case is
    /// the chirp case its loop runs in (Seismic.h, seismicCaseConfig: config()
    /// is that case's, plant() its spring, controllerName() the table's law).
    Case(CaseCommand command, const Config& cfg, bool compareStandard = false);
    static Case chirp(const Config& cfg) { return Case(CaseCommand::Chirp, cfg); }
    static Case vbi(const Config& cfg, bool compareStandard = false) {
        return Case(CaseCommand::Vbi, cfg, compareStandard);
    }

    /// Runs the case on its configured plant. hooks: a controller or
    /// reference of the caller's (ConfigError on key "controller" or
    /// "reference" where the case has no place for it).
    RunResult run(const RunOutput& out = {}, const ProgressCallback& progress = {},
                  const RunHooks& hooks = {}) const;
    /// Runs the case on another simulated plant, the controller keeping its
    /// nominal design (robustness); nothing is written. hooks as run()'s.
    /// seismic: the substructure's physical part is the simulated spring (the
    /// benchmark's KN = K - KE of the drawn k_e); ConfigError for the ideal actuator.
    RunResult runOn(const PlantParams& simulated, const RunHooks& hooks = {}) const;

    CaseCommand command() const { return m_command; }
    const Config& config() const { return *m_cfg; }
    const std::string& controllerName() const { return m_controllerName; }
    VbiModel vbiModel() const { return m_model; }
    bool comparesStandard() const { return m_compare; }
    const PlantParams& plant() const { return m_plant; }
    /// A vbi case's bridge, train and track (what its substructure is built from).
    const StandardVbiSetup& vbiSetup() const { return m_vbi; }
    const EngineParams& engine() const { return m_engine; }
    /// The wall-clock pacing of its runs (realtime*).
    const RealtimeParams& realtime() const { return m_realtime; }
    /// Simulated time of a run [s] and its last sample index.
    double duration() const { return m_duration; }
    long lastSample() const { return m_lastSample; }
    /// Design warnings (e.g. drc's filter against the chirp's band).
    const std::vector<std::string>& warnings() const { return m_warnings; }
    /// Whether the table controller is built with the specimen's parameters
    /// (registered with usesSpecimen; false for the standard models).
    bool usesSpecimen() const { return m_ctx.specimen.has_value(); }
    /// A fresh controller of the nominal design (null for the standard models).
    std::unique_ptr<Controller> makeController() const;
    /// The same for every table of the car (ControllerRegistry::createForTables).
    std::unique_ptr<MultiChannelController> makeTablesController() const;

    /// seismic: whether it runs the table's loop (seismic.actuator = plant),
    /// not the ideal actuator; true for every other command.
    bool hasLoop() const { return m_command != CaseCommand::Seismic || m_loop != nullptr; }
    /// seismic with a loop: the chirp case the loop runs in; *this otherwise.
    const Case& loopCase() const;

private:
    friend struct CaseExecution;
    /// The seismic case's construction and run (Seismic.cpp).
    void initSeismic(const Config& cfg);
    RunResult runSeismic(const PlantParams* simulated, const RunOutput& out, const ProgressCallback& progress,
                         const RunHooks& hooks) const;
    /// The law of every table: `none` on each for the standard models; the
    /// caller's (one table only); the registry's for numbered tables; else
    /// the one table's law, made into `single`.
    std::unique_ptr<MultiChannelController> tablesLaw(VbiModel model, bool numbered, const RunHooks& hooks,
                                                      std::unique_ptr<Controller>& single) const;
    void readWindows(const Config& c);

    CaseCommand m_command;
    std::shared_ptr<const Config> m_cfg;  // shared: copies of a case are cheap
    bool m_compare = false;
    std::string m_controllerName;
    VbiModel m_model = VbiModel::Rths;
    PlantParams m_plant;
    SensorParams m_sensors;
    EngineParams m_engine;
    RealtimeParams m_realtime;
    LimitParams m_limits;
    FaultParams m_faults;
    ControllerContext m_ctx;
    ChirpParams m_chirp;
    StandardVbiSetup m_vbi;
    double m_maxLag = 0.25;
    size_t m_windowRows = 0;   // metrics.window in samples (0: none)
    bool m_keepSeries = true;  // metrics.keep_series
    bool m_writeMat = false;   // output.mat: DIR/results.mat (MatFile.h)
    unsigned long m_seed = 1;
    double m_duration = 0;
    long m_lastSample = 0;
    std::vector<std::string> m_warnings;
    /// seismic.actuator = plant: the chirp case the loop runs in (null otherwise).
    std::shared_ptr<const Case> m_loop;
};

struct LoopMargins;          // controllers/LoopAnalysis.h
struct SpecimenDescription;  // models/Specimen.h

/// The loop's column names of a specimen: each coordinate's
/// (SpecimenDescription::coordinateNames, x_ / theta_) and its
/// acceleration's (a_ / alpha_); the tables numbered (x_table_1 ...) when
/// it stands on more than one wheel set (the car, on any number of tables),
/// else the paper's one-table columns (x_table; the quarter vehicle and the
/// bare table), its accelerometers recorded as readings (a_<body>_meas).
LoopColumns specimenColumns(const SpecimenDescription& specimen);

/// The design of the configured controller (`vrths design`): its numbers as
/// JSON (controllers/DesignReport.h). ConfigError for bad input and for the
/// standard models, which have no table controller.
JsonObject designOf(const Config& cfg);

/// The stability margins of a case's table controller at its design, on the
/// Eq. 5 model it knows (controllers/LoopAnalysis.h); ConfigError for the
/// standard models and a controller without a single-table law.
LoopMargins designMarginsOf(const Case& c);

/// The command noise [m] of a case's table controller at its design (the
/// `command_noise_rms` of its run's metrics.json, computed without the run);
/// ConfigError as designMarginsOf.
double designNoiseOf(const Case& c);

/// Adds "interlock": {...} or "interrupted": {...} for a run that stopped
/// early, "ended": {...} for one a peer ended as agreed (status ok).
void addStopRecord(JsonObject& m, const std::optional<LoopStop>& stop);

/// The fields of a vbi case's metrics.json that say which run it was:
/// speed_kmh, bridge_length_m, load, irregularity, bridge_frequencies_hz.
void addVbiCaseFields(JsonObject& m, const Case& c);

/// A vbi configuration's track profile z(x) (the window applied) over the
/// positions its run's wheels pass, at uniform spacing: the grid of a
/// measured profile, else irregularity.min_wavelength / 30. What `vrths
/// track` writes and a vbi run with irregularity writes beside itself
/// (track_profile.csv).
struct TrackProfileSample {
    std::string kind;          ///< the irregularity key's value
    double spacing = 0;        ///< [m]
    std::vector<double> x, z;  ///< positions, elevations [m]
};
/// ConfigError as Case::vbi for bad keys (and a file shorter than the run).
TrackProfileSample trackProfileOf(const Config& cfg);
/// The sample as CSV: header "position,elevation", positions [m], elevations
/// [m] (formatExact: irregularity = file reads it back exactly).
std::string trackProfileCsv(const TrackProfileSample& sample);

/// The outputs a chirp or vbi run owns in its directory, relative to it: the
/// files it writes (config.ini, metrics.json, timeseries.csv,
/// track_profile.csv, standard/timeseries.csv) and what is made from them
/// there (frames/frame_NNNNN.png of --render, plots/timeseries.png|svg of
/// vrths plot); a name ending in '/' is a directory, a file name may be an
/// fnmatch(3) pattern.
const std::vector<std::string>& runOutputNames();

/// Creates the output directory (a bad path is bad input on key `out`) and
/// removes what an earlier run left there under the names in `owned`
/// (runOutputNames(): each file and its .part; a directory only when it is
/// empty then), so that a run never mixes its files with an earlier one's.
/// Files of other names are never touched. std::runtime_error when an
/// owned file cannot be removed.
void prepareOutputDir(const std::string& dir, const std::vector<std::string>& owned = {});

}  // namespace vrths
