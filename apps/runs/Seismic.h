#pragma once
// `vrths seismic`: the RTHS benchmark's seismic case (docs/MODEL.md section
// 18): the frame's numerical substructure driven by the scaled record and the
// specimen's force, the reference structure alongside, and the criteria
// J1-J9. This run's actuator is ideal: the specimen follows the target
// exactly (x_m = x_n), and its force f_e = k_e x_m + c_e x_m' + m_e x_m''
// reaches the substructure after `forceDelay` samples (1: the benchmark's
// Unit Delay). The benchmark's own actuator is wired in when it lands.
//
// Timing: samples t_k = k T_s, k = 0 .. floor(duration / T_s); at t_k the
// target and the measured force are read, then both frames step to t_k+1
// with a_g(t_k) and the substructure's force held over the sample.

#include <array>
#include <set>
#include <vector>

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

}  // namespace vrths
