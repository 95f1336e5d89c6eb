#pragma once
// The identification test on the simulated table (`vrths excite`): an
// excitation signal x_e[k] is the reference of a chirp case of the run API
// (apps/runs/Run.h, RunHooks::reference), by default with the controller
// `none` (u = x_e, open loop) on the bare table, sensor noise as configured
// (on by default). The run directory is an ordinary one (timeseries.csv,
// metrics.json, config.ini), the recording `vrths identify` reads.
//
// Several tables (specimen = car): the one excitation drives every table
// (excite.table = 0, the default) or table excite.table alone, the others'
// references 0 (their response is the coupling through the car); the
// columns are the car's (x_ref_j, x_table_j ...: docs/OUTPUTS.md).
//
// The signals (chirp, multisine, prbs) are docs/MODEL.md section 12's,
// sampled at t_k = k T_s; the multisine's phases and the PRBS register's
// start come from run.seed.

#include <string>
#include <vector>

#include "Run.h"
#include "models/Config.h"
#include "models/ParamList.h"

namespace vrths {

enum class ExcitationKind { Chirp, Multisine, Prbs };
/// "chirp" | "multisine" | "prbs"; ConfigError on key "signal" otherwise.
ExcitationKind excitationKindOf(const std::string& name);
const char* excitationName(ExcitationKind kind);

/// The excite.* keys (validated once).
struct ExcitationParams {
    double amplitude = 0.002;  ///< A [m] (chosen: 40 % of the chirp's 5 mm, the valve far from saturation)
    double f0 = 0.1;           ///< lowest frequency [Hz]
    double f1 = 20.0;          ///< highest frequency [Hz] (chosen: beyond the 7.2 Hz poles of Eq. 5)
    double duration = 20.0;    ///< record length [s]
    double period = 2.0;       ///< multisine period [s]
    long table = 0;            ///< the table driven (1-based; 0: every table)
    static ExcitationParams fromConfig(const Config& cfg);
    /// The excite.* keys: declarations (declareAllParameters) and reader.
    static const ParamList<ExcitationParams>& params();
};

/// The samples x_e[0..n) of an excitation at sample period Ts [s].
std::vector<double> excitationSamples(ExcitationKind kind, const ExcitationParams& p, long n, double Ts,
                                      unsigned long seed);

/// The chirp case's configuration for an excitation test: cfg with
/// chirp.duration, chirp.f0, chirp.f1, chirp.table set from the excite.*
/// keys (the FEI band is the excitation's band). ConfigError on bad input
/// (excite.table beyond the plant's tables).
Config excitationCaseConfig(const Config& cfg);

/// The comment line at the head of an excitation test's config.ini: how to
/// run it again ("# vrths excite --signal chirp"), the signal not being a key.
std::string excitationConfigHeader(ExcitationKind kind);

/// Runs the excitation test on the configured plant (controller, specimen
/// and engine as cfg says; the caller chooses their defaults) and writes
/// the run directory when out.dir is set. metrics.json names the reference
/// "excite:<signal>".
RunResult runExcitation(const Config& cfg, ExcitationKind kind, const RunOutput& out = {},
                        const ProgressCallback& progress = {});

}  // namespace vrths
