#pragma once
// `vrths seismic`: the RTHS benchmark's seismic case (docs/MODEL.md section
// 18): the frame's numerical substructure driven by the scaled record and the
// specimen's force, the reference structure alongside, and the criteria
// J1-J9.
//
// seismic.actuator = plant (the default): runSeismicLoop. The substructure
// (bridge/SeismicFrame.h's SeismicSubstructure) is the reference source of a
// chirp case of the run API (apps/runs/Run.h, RunHooks::reference, as `vrths
// excite` drives its signal): the configured table controller, actuator,
// specimen, engine, sensors, faults and limits all serve it. The
// controller sees its reference, the measured displacement and sends its
// command through the A/D and D/A converter (seismic.converter_step,
// seismic.converter_limit). The command's defaults (withSeismicDefaults) are
// the benchmark's: pi-lead on actuator.model = benchmark with specimen =
// spring at 4096 Hz, its sensor noise.
//
// seismic.actuator = ideal: runIdealSeismic. The specimen follows the target
// exactly (x_m = x_n), and its force f_e = k_e x_m + c_e x_m' + m_e x_m''
// reaches the substructure after `forceDelay` samples (1: the benchmark's
// Unit Delay).
//
// Timing (ideal): samples t_k = k T_s, k = 0 .. floor(duration / T_s); at
// t_k the target and the measured force are read, then both frames step to
// t_k+1 with a_g(t_k) and the substructure's force held over the sample.
// The loop's timing is SeismicSubstructure's, the same.

#include <array>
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

/// `vrths seismic`'s defaults beside the rate, unless given: controller
/// pi-lead, actuator.model benchmark, specimen spring and the benchmark's
/// sensor noise, sensors.displacement_rms 1.6e-5 m and sensors.force_rms
/// 2.18 N (its band-limited white noise held over a 1/4096 s sample).
inline Config withSeismicDefaults(Config cfg, const std::set<std::string>& given) {
    cfg = withBenchmarkRateByDefault(std::move(cfg), given);
    const std::pair<const char*, const char*> defaults[] = {{"controller", "pi-lead"},
                                                            {"actuator.model", "benchmark"},
                                                            {"specimen", "spring"},
                                                            {"sensors.displacement_rms", "1.6e-5"},
                                                            {"sensors.force_rms", "2.18"}};
    for (const auto& [key, value] : defaults)
        if (!given.count(key)) cfg.set(key, value);
    return cfg;
}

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
};

/// The whole record with an ideal actuator; ConfigError on a bad option.
SeismicRun runIdealSeismic(const SeismicParams& params, const SeismicRunOptions& options);

/// metrics.json: {"status": "ok", "benchmark": {"J1" .. "J9"}, "seismic": {record, partition,
/// intensity, rate_hz, force_delay_samples, actuator: "ideal"}, the peaks of
/// the floors of both frames: "peak_x_n_1".., "peak_x_ref_1"..}.
JsonObject seismicMetricsJson(const SeismicRun& run, const SeismicParams& params,
                              const SeismicRunOptions& options);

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

/// Runs the loop and writes out.dir as a run's directory (out.dir empty:
/// nothing). metrics.json: the run's fields, "command": "seismic",
/// "benchmark" {J1..J9}, "seismic" {record, partition, intensity, rate_hz,
/// force_delay_samples, actuator: "plant", converter_step, converter_limit}
/// and peak_x_n_i, peak_x_ref_i. Every input is validated before anything
/// is written (ConfigError).
SeismicLoopRun runSeismicLoop(const Config& cfg, const RunOutput& out, const ProgressCallback& progress = {});

/// The loop's case of cfg (seismicCaseConfig's chirp case; ConfigError on
/// bad input and for seismic.actuator = ideal, which has no loop).
Case seismicCase(const Config& cfg);
/// runSeismicLoop of the case c = seismicCase(cfg) on the plant `simulated`
/// (robustness: the controller keeps c's nominal design; nothing written),
/// or on c's own plant when null. The substructure's physical part is the
/// simulated spring, as the benchmark builds KN = K - KE from the drawn k_e.
SeismicLoopRun runSeismicCase(const Case& c, const PlantParams* simulated, const RunOutput& out = {},
                              const ProgressCallback& progress = {});

}  // namespace vrths
