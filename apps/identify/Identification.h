#pragma once
// System identification of the shaking table from a recording
// (docs/MODEL.md section 12), `vrths identify`:
//
//   Eq. 5 (linear, 3rd order, the controllers' design model): a31, a32, a33,
//   b3 by an output-error fit: the model's exact zero-order-hold equivalent
//   at the record's T_s is driven by the recorded command u[k] from rest at
//   the first measured displacement, and the sum over the samples of
//   ((x_m - x)/s_x)^2 (+ ((a_m - a)/s_a)^2 when the acceleration is
//   recorded) is minimized, s_* the measured channel's standard deviation.
//
//   Eq. 13 (nonlinear, the bare table's plant): the valve gain
//   K_v = C_d w k_sv k_p, the leakage C_tl, the bulk modulus beta_e (V_t,
//   A_p, p_s, rho fixed at the configured table.* values) and the moving
//   mass M, by an output-error fit of the simulated response (RK4 over
//   ReferenceModel with `reference.substeps` steps per sample, the command
//   held) to x, F = A_p p_L (from F or p) and a when recorded, weighted as
//   above. The record is taken to be of the bare table: M carries all of
//   A_p p_L.
//
// Both fits run Levenberg-Marquardt (LeastSquares.h) on theta_i =
// ln(p_i / p_i,start) (signs stay those of the start, steps are relative),
// started from the configured model.* and table.* values (default: the
// paper's Eq. 5 and Tab. 2). A parameter's standard error is
// p_i * sqrt(C_ii), C = sigma^2 (J^T J)^-1 in theta. "Fit" of a channel is
// 100 (1 - sum e^2 / sum (y - mean y)^2), the % of its variance explained.

#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "Recording.h"
#include "controllers/LinearModel.h"
#include "models/Json.h"
#include "models/Parameters.h"
#include "render/FrequencyResponse.h"

namespace vrths {

struct IdentifiedValue {
    std::string name;  ///< as in identified.json
    std::string unit;
    double value = 0, stdError = 0, start = 0;
};

struct ChannelFit {
    std::string channel;  ///< x, a, F
    double percent = 0;   ///< % of the measured channel's variance explained
};

struct Eq5Identification {
    LinearModelParams model;                  ///< a31..b3 identified (platen mass as configured)
    std::vector<IdentifiedValue> parameters;  ///< a31, a32, a33, b3
    std::vector<ChannelFit> fits;
    std::vector<std::complex<double>> poles;  ///< [rad/s]
    double dcGain = 0;                        ///< -b3 / a31
    double bandwidthHz = 0;                   ///< first frequency where |H| falls to DC gain / sqrt(2)
    std::vector<double> x, a;                 ///< the model's response to the recorded command
    int iterations = 0;
    bool converged = false;
};

struct Eq13Identification {
    TableParams table;  ///< identified values in (valve gain = K_v / k_p), the rest as configured
    std::vector<IdentifiedValue> parameters;  ///< valve_gain_kp, leakage, bulk_modulus, moving_mass
    std::vector<ChannelFit> fits;
    LinearModelParams linearized;  ///< Eq. 13 linearized at p_L = 0 (docs/MODEL.md section 10a)
    std::vector<double> x, F, a;   ///< the simulated response
    int iterations = 0;
    bool converged = false;
};

/// The Eq. 5 model's response from rest at x0 to u held over each sample:
/// x[k] (and a[k] when a is not null) at t_k.
std::vector<double> simulateEq5(const LinearModelParams& m, const std::vector<double>& u, double Ts,
                                double x0, std::vector<double>* a = nullptr);

/// The Eq. 5 fit, from `start`.
Eq5Identification identifyEq5(const Recording& rec, const LinearModelParams& start);

/// The Eq. 13 fit of the bare table, from plant.table (the fixed values are
/// taken from it too). ConfigError (key "data") without F or p.
Eq13Identification identifyEq13(const Recording& rec, const PlantParams& start, long substeps);

/// Eq. 13 linearized at p_L = 0 for a bare table (docs/MODEL.md section 10a).
LinearModelParams linearizedEq13(const TableParams& table, double movingMass);

/// The period of a periodic command [samples] (u[k + P] = u[k] to 1e-10 of
/// its energy over the whole record, 64 <= P <= n/2), 0 when none.
long commandPeriod(const std::vector<double>& u);

/// The H1 estimate of x / u of a record: Welch segments of the largest
/// power of two <= n/4 (at most 4096, at least 256 samples), Hann window;
/// for a periodic command (a multisine) segments of whole periods, no
/// window, after the first period.
FrequencyResponse recordingH1(const Recording& rec);

/// The bins of an H1 estimate the record determines: coherence >= 0.95
/// and input power within 30 dB of its largest bin (elsewhere - beyond the
/// band, between a multisine's lines, under the last window's taper - H1 is
/// window leakage, not the table).
FrequencyResponse excitedBins(const FrequencyResponse& h1);

/// Largest |dB| and |deg| difference of the Eq. 5 model against the
/// excited bins of an H1 estimate in (0, fMax].
struct ResponseDeviation {
    double maxDb = 0, maxDeg = 0, fMaxHz = 0;
    int bins = 0;
};
ResponseDeviation eq5Deviation(const LinearModelParams& m, const FrequencyResponse& h1, double fMaxHz);

/// What `vrths identify` produced.
struct Identification {
    Recording recording;
    ColumnMap columns;
    std::optional<Eq5Identification> eq5;
    std::optional<Eq13Identification> eq13;
    FrequencyResponse h1;
    double wallSeconds = 0;
};

/// ConfigError when `model` is not eq5, eq13 or both (key "model"), or
/// when Eq. 13 is asked for and the record has neither F nor p (key "data").
void checkModelChoice(const Recording& rec, const std::string& model);

/// Runs the chosen fits ("eq5", "eq13" or "both"; ConfigError on key
/// "model" otherwise). cfg gives the start values, the fixed table values
/// and reference.substeps.
Identification identify(const Recording& rec, const ColumnMap& columns, const std::string& model,
                        const Config& cfg);

/// How far an identified parameter may lie from its start, either way, and
/// still be a plausible table: a factor of 10. The start is the configured
/// model.* and table.* values (the paper's by default; a laboratory starts
/// from its own table's nominal values), so a fit a decade off is a record
/// the model does not explain (wrong --units, a specimen on the platen, a
/// saturated valve), not a table.
constexpr double kPlausibleFactor = 10.0;

/// Why an identification is not a usable configuration (empty: it is): a
/// fit that did not converge, a parameter further than kPlausibleFactor from
/// its start, an Eq. 5 model with a pole in the closed right half plane (the
/// table is a stable system). Each reason is one line naming the model and
/// the parameter.
std::vector<std::string> identificationProblems(const Identification& id);

/// identified.json's content (with "usable" and "problems").
JsonObject identificationJson(const Identification& id);
/// identified.ini: the model.* keys (Eq. 5) and the table.* keys (Eq. 13)
/// that were identified, readable by --config.
std::string identifiedIni(const Identification& id);
/// Writes DIR/identified.json, DIR/identified.ini and the figure
/// DIR/identification.png + .svg; returns the files written. An unusable
/// identification (identificationProblems) writes DIR/identified.rejected.ini
/// instead of identified.ini: the reasons, then the values commented out, so
/// that neither --config nor a glance takes it for a table. Either ini file
/// an earlier identification left in DIR is removed first.
std::vector<std::string> writeIdentification(const Identification& id, const std::string& dir);

}  // namespace vrths
