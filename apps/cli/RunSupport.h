#pragma once
// What the run commands (Runs.cpp: chirp, vbi; Robustness.cpp: robustness)
// share: the validated set-up of a run, the progress line, one run of the
// sampled loop on a given (possibly perturbed) plant, the tracking metrics,
// the stop record in metrics.json and the exit status of a status.

#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <string>

#include "Runs.h"
#include "bridge/VbiParams.h"
#include "controllers/Controller.h"
#include "controllers/loop/SampledLoop.h"
#include "models/Json.h"
#include "models/SafetyParams.h"
#include "models/TimeSeries.h"
#include "apps/engines/Engines.h"

namespace vrths {

/// Name of the standard-model pseudo controller (vbi only).
extern const char* const kStandardController;
/// The ideal table with the sampled RTHS coupling (vbi, reference engine only).
extern const char* const kStandardSampledController;

/// Everything a run needs from the configuration, validated up front.
struct RunSetup {
    PlantParams plant;  ///< nominal plant: the controller's design and (unless perturbed) the simulated plant
    SensorParams sensors;
    EngineParams engine;
    LimitParams limits;
    FaultParams faults;
    std::string controllerName;
    ControllerContext ctx;                   ///< nominal: Ts, config, plant
    std::unique_ptr<Controller> controller;  ///< null for the standard model

    RunSetup(const Config& cfg, bool allowStandard);
    /// A fresh controller of the same name and nominal design (robustness).
    std::unique_ptr<Controller> makeController() const;
};

/// Number of the last sample of a run of `duration` at `rateHz`; a run
/// shorter than one sample or longer than 1e8 samples is bad input on key.
long lastSampleOf(double duration, double rateHz, const std::string& key, const std::string& value);

/// Progress on stderr for runs longer than about a second: one line that
/// rewrites itself on a terminal, a line per 10 % otherwise.
class Progress {
public:
    Progress(std::string label, double endTime, bool enabled = true);
    void update(long k, double t);
    void finish();

private:
    using Clock = std::chrono::steady_clock;
    std::string m_label;
    double m_end;
    bool m_enabled;
    Clock::time_point m_start;
    bool m_tty;
    double m_lastPrint = -1;
    int m_lastDecile = -1;
    bool m_printed = false;
};

/// What one run of the sampled loop produced.
struct LoopResult {
    TimeSeries series;
    EngineStats stats;
    std::optional<LoopStop> stop;
    long saturated = 0, dropped = 0, overruns = 0;
};

/// The chirp test: setup's controller (or `controller` when given) on the
/// simulated plant, with setup's limits and faults; rows streamed to
/// `stream` when given.
LoopResult runChirpLoop(const RunSetup& setup, const ChirpParams& chirp, const PlantParams& simulated,
                        unsigned long seed, long lastSample, CsvStream* stream, Progress* progress,
                        Controller* controller = nullptr);

/// A vehicle-bridge run: the RTHS loop (setup.controller, or `controller`)
/// with the bridge substructure, or, for the standard setup (no
/// controller), the standard model with ideal sensors and no limits.
/// The substructure's Eq. 12 uses the simulated vehicle's masses.
LoopResult runVbiLoop(const RunSetup& setup, const StandardVbiSetup& vbi, const PlantParams& simulated,
                      unsigned long seed, long lastSample, CsvStream* stream, Progress* progress,
                      Controller* controller = nullptr);

/// J1-J3 of x_table against x_ref (MODEL.md section 9), NaN with < 2 rows.
struct TrackingErrors {
    double J1 = NAN, J2 = NAN, J3 = NAN;
};
TrackingErrors trackingErrors(const TimeSeries& ts, double Ts, double maxLag);

/// Adds "interlock": {...} or "interrupted": {...} for a run that stopped early.
void addStopRecord(JsonObject& m, const std::optional<LoopStop>& stop);

/// Creates the output directory; a bad path is bad input (exit 2).
void prepareOutputDir(const std::string& dir);
/// The output directory of a command ("runs/<command>" unless --out).
std::string outputDir(const CommandLine& cl);
/// Prints a one-line warning on stderr (nothing for "").
void warn(const std::string& text);

}  // namespace vrths
