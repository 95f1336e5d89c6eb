#pragma once
// `vrths seismic`: the RTHS benchmark's seismic case (docs/MODEL.md section
// 18): the frame's numerical substructure driven by the scaled record and the
// specimen's force, the reference structure alongside, and the criteria
// J1-J9.
//
// Case(CaseCommand::Seismic, cfg) (apps/runs/Run.h) runs it, so that every
// caller of the run API (the CLI, the sweep, robustness, tune, Python) runs
// it by its command alone.
//
// seismic.actuator = plant (the default): runSeismicCase. The substructure
// (bridge/SeismicFrame.h's SeismicSubstructure) is the reference source of a
// chirp case of the run API (apps/runs/Run.h, RunHooks::reference, as `vrths
// excite` drives its signal): the configured table controller, actuator,
// specimen, engine, sensors, faults and limits all serve it. The A/D and
// D/A converters (seismic.converter_step, seismic.converter_limit) sit
// where the benchmark's diagram has them for pi-lead (around the lead and
// around the PI); any other controller gets its reference and the measured
// displacement through the A/D and sends its command through the D/A.
// The command's defaults (withSeismicDefaults) are the benchmark's:
// pi-lead on actuator.model = benchmark with specimen = spring at 4096 Hz,
// its sensor noise.
//
// seismic.actuator = ideal: runIdealSeismic. The specimen follows the target
// exactly (x_m = x_n), and its force f_e = k_e x_m + c_e x_m' + m_e x_m''
// reaches the substructure after `forceDelay` samples (1: the benchmark's
// Unit Delay); the substructure (SeismicSubstructure, as in the loop) is
// fed x_m and that force as the loop's readings.
//
// Timing (ideal): samples t_k = k T_s, k = 0 .. floor(duration / T_s); at
// t_k the target and the measured force are read, then both frames step to
// t_k+1 with a_g(t_k) and the substructure's force held over the sample.
// The loop's timing is SeismicSubstructure's, the same.

#include <array>
#include <functional>
#include <optional>
#include <set>
#include <vector>

#include "Run.h"
#include "bridge/SeismicData.h"
#include "models/BenchmarkCriteria.h"
#include "models/Config.h"
#include "models/Json.h"
#include "models/TimeSeries.h"

namespace vrths {

/// `vrths seismic`'s defaults: control.rate_hz 4096 (the benchmark's) unless given.
inline Config withBenchmarkRateByDefault(Config cfg, const std::set<std::string>& given) {
    if (!given.count("control.rate_hz")) cfg.set("control.rate_hz", "4096");
    return cfg;
}

/// The benchmark's sensor noise: band-limited white noise of these
/// "covariances" (Simulink's block: a draw per sample of sigma =
/// sqrt(cov / T_s), held over it) on the displacement [m^2 s] and the force [N^2 s].
constexpr double kBenchmarkDisplacementNoiseCov = 6.25e-14, kBenchmarkForceNoiseCov = 1.16e-3;

/// `vrths seismic`'s defaults beside the rate, unless given: controller
/// pi-lead, actuator.model benchmark, specimen spring and the benchmark's
/// sensor noise at the configured rate, sensors.displacement_rms
/// sqrt(cov_x rate) and sensors.force_rms sqrt(cov_f rate) (1.6e-5 m and
/// 2.1798 N at 4096 Hz; a rate that is no positive number leaves the noise
/// at those for the rate's own check to refuse).
Config withSeismicDefaults(Config cfg, const std::set<std::string>& given);

/// The seismic keys with the physical part taken from the spring.* keys.
SeismicParams seismicParamsOf(const Config& cfg);

/// The ideal-actuator seismic case's options.
struct SeismicRunOptions {
    double rateHz = 4096;  ///< the sample rate (the benchmark's) [Hz]
    int forceDelay = 1;    ///< samples between the force's measurement and its use (0 or 1)
};

struct SeismicRun {
    double Ts = 0;
    /// Columns: t, a_g, x_target, x_m, f_e, x_n_1..3 (the substructure's
    /// floors), x_ref_1..3 (the reference's) [s, m/s^2, m, m, N, m].
    TimeSeries series;
    BenchmarkCriteria J{};
    /// peak_x_n_i, peak_x_ref_i: max |.| of each floor of both frames [m].
    std::vector<std::pair<std::string, double>> floorPeaks;
    /// A stop request (controllers/loop/Interrupt.h) ended it: the samples
    /// before it are kept, the criteria are theirs.
    std::optional<LoopStop> stop;
};

/// The whole record with an ideal actuator; ConfigError on a bad option. A
/// stop request is read at every sample, as the loop does.
SeismicRun runIdealSeismic(const SeismicParams& params, const SeismicRunOptions& options);

/// metrics.json: {"status": "ok" (or "interrupted" with "message" and
/// "interrupted" {signal, during, sample, time_s}), "benchmark": {"J1" .. "J9"}, "seismic": {record,
/// partition, intensity, rate_hz, force_delay_samples, actuator: "ideal"}, the peaks of the floors of both
/// frames: "peak_x_n_1".., "peak_x_ref_1"..}.
JsonObject seismicMetricsJson(const SeismicRun& run, const SeismicParams& params,
                              const SeismicRunOptions& options);

/// The ideal run as a run's result (command "seismic", status ok or interrupted, its series
/// and seismicMetricsJson), written as a run's directory when out.dir is not
/// empty: config.ini (out.configHeader, then cfg), timeseries.csv,
/// metrics.json and, with output.mat = on, results.mat.
RunResult idealSeismicResult(SeismicRun run, const SeismicParams& params, const SeismicRunOptions& options,
                             const Config& cfg, const RunOutput& out);

/// The loop's run (seismic.actuator = plant).
struct SeismicLoopRun {
    RunResult result;       ///< the chirp case's result; metrics.json's fields with "benchmark", "seismic"
    BenchmarkCriteria J{};  ///< J1-J9 of x_m (converted), x_n and the reference's floors
    double Ts = 0;
};

/// The chirp case the loop runs in: cfg with chirp.duration the record's
/// duration and chirp.repeat 1. ConfigError on bad input (specimen not
/// spring: the partition's physical part is the spring).
Config seismicCaseConfig(const Config& cfg, const SeismicParams& params);

/// Runs the loop of Case(CaseCommand::Seismic, cfg) and writes out.dir as
/// a run's directory (out.dir empty: nothing); Case::run returns its result.
/// metrics.json: the run's fields, "command": "seismic", "benchmark"
/// {J1..J9}, "seismic" {record, partition, intensity, rate_hz,
/// force_delay_samples, actuator: "plant", converter_step, converter_limit}
/// and peak_x_n_i, peak_x_ref_i. Every input is validated before anything
/// is written (ConfigError; also for seismic.actuator = ideal, which has no loop).
SeismicLoopRun runSeismicLoop(const Config& cfg, const RunOutput& out, const ProgressCallback& progress = {});

/// What Case::run and Case::runOn of a seismic case run: the loop of c (the
/// chirp case it runs in, Case::loopCase) on the plant `simulated`
/// (robustness: the controller keeps c's nominal design; nothing written), or
/// on c's own plant when null. The substructure's physical part is the
/// simulated spring, as the benchmark builds KN = K - KE from the drawn k_e.
/// more: further metrics.json fields (RunHooks::addMetrics), added last.
SeismicLoopRun runSeismicCase(const Case& c, const PlantParams* simulated, const RunOutput& out = {},
                              const ProgressCallback& progress = {},
                              const std::function<void(JsonObject&)>& more = {});

/// ConfigError on seismic.actuator for a seismic case without a loop (the
/// ideal actuator: no plant to perturb, no controller to tune).
void requireSeismicLoop(const Case& c);

/// A command's own defaults for the keys not in `given`: the seismic case's
/// withSeismicDefaults (`vrths seismic`'s), none for chirp and vbi. What
/// the CLI's --case, a sweep's cases and Python's case= apply.
Config withCaseDefaults(CaseCommand command, Config cfg, const std::set<std::string>& given);

/// J1..J9 of a seismic run's metrics.json "benchmark" (NaN where absent or null).
BenchmarkCriteria benchmarkOf(const JsonObject& metrics);

}  // namespace vrths
