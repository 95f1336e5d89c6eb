#pragma once
// The study's figures as Figure data (Plot.h), built from recorded runs:
//   Fig. 6  chirp tracking displacement: x_ref and each run's x_table, with a
//           second panel zooming on the last seconds;
//   Fig. 7  wheel-set displacement x_table of the standard model and of each
//           RTHS run, with a zoom on the largest peak;
//   tracking errors: x_table - x_ref (chirp), x_table - x_table,standard (vbi);
//   Bode plot of the achieved table transfer function x_table / x_ref per
//   chirp run (H1 estimate, Welch averaging) beside a linear model's response
//   (Eq. 5);
//   one run's time series (`vrths plot`).
// Displacements are drawn in mm, pressures in MPa, forces in kN.

#include <vector>

#include "FrequencyResponse.h"
#include "Plot.h"
#include "RunRecording.h"

namespace vrths {

/// Fig. 6 (chirp runs, one curve each, named by controller).
Figure chirpTrackingFigure(const std::vector<RunRecording>& runs, double zoomSeconds = 2.0);
/// x_table - x_ref of each chirp run [mm], with the same zoom panel.
Figure chirpErrorFigure(const std::vector<RunRecording>& runs, double zoomSeconds = 2.0);
/// Fig. 7: the standard model's and each run's wheel-set displacement.
Figure wheelsetFigure(const RunRecording& standard, const std::vector<RunRecording>& runs);
/// x_table - x_table of the standard model at the same instants [mm].
Figure wheelsetErrorFigure(const RunRecording& standard, const std::vector<RunRecording>& runs);

struct BodeOptions {
    double fMin = 0.1;   ///< band shown [Hz] (the chirp's f0)
    double fMax = 5.0;   ///< [Hz] (the chirp's f1)
    WelchOptions welch;  ///< H1 segments
    std::string modelLabel = "Eq. 5 model (bare table)";
};
/// |x_table/x_ref| [dB] and phase [deg] per chirp run and of the model
/// (A, B, C); estimate bins outside [fMin, fMax] are left out.
Figure bodeFigure(const std::vector<RunRecording>& runs, const Eigen::MatrixXd& A, const Eigen::VectorXd& B,
                  const Eigen::RowVectorXd& C, const BodeOptions& options = {});

/// One run: x_ref and x_table, u_cmd, p_load and, for vbi runs, the midspans and F_I.
Figure runTimeSeriesFigure(const RunRecording& run);
/// `vrths track`: a track profile's Welch PSD against its spectrum, both
/// [m^2/(rad/m)] over Omega [rad/m], log-log (the y axis as log10); the
/// spectrum may be empty (a measured profile).
Figure trackPsdFigure(const std::string& title, const std::vector<double>& omega,
                      const std::vector<double>& psd, const std::vector<double>& spectrumOmega,
                      const std::vector<double>& spectrum);

/// Convergence of a tuning (`vrths tune`): the objective of every evaluation
/// (bad points, NaN, left out) and the best so far, against the evaluation
/// number; the y axis stops at 3x the first finite objective so the search's
/// late, small gains stay visible. `who` names the controller (its colour).
Figure tuneConvergenceFigure(const std::vector<double>& objective, const std::string& objectiveLabel,
                             const std::string& who);

/// One distribution of durations for durationHistogramFigure: bins
/// [lower, upper) [s] with their counts (any widths, ascending, lower >= 0).
struct DurationBins {
    std::string label;
    std::vector<double> lower, upper;
    std::vector<long> count;
};
/// `vrths bench`'s real-time case: each distribution as the share of its
/// samples [%] per bin of a tenth of a decade, against the duration [us] on
/// a log axis (bins below 0.1 us drawn at 0.1 us).
Figure durationHistogramFigure(const std::string& title, const std::vector<DurationBins>& series);

/// One identified model in the identification figure: its simulated
/// displacement (and force) for the recorded command, and the Eq. 5 form
/// (A, B; for Eq. 13 its linearization) drawn against the H1 estimate.
struct IdentifiedModelCurves {
    std::string label;
    std::vector<double> x, F;  ///< [m], [N] at the record's instants (F may be empty)
    Eigen::MatrixXd A;
    Eigen::VectorXd B;
};
struct IdentificationFigureData {
    std::vector<double> t, measuredX, measuredF;  ///< [s], [m], [N] (measuredF may be empty)
    FrequencyResponse h1;                         ///< x/u of the record
    std::vector<IdentifiedModelCurves> models;
    double fMin = 0.2, fMax = 30;  ///< Bode band [Hz]
};
/// `vrths identify`'s figure: measured against identified displacement (and
/// force) in time, the H1 estimate against each model's Bode plot.
Figure identificationFigure(const IdentificationFigureData& data);

/// The H1 estimate of one run's x_table / x_ref (sample period from t).
FrequencyResponse tableTransferEstimate(const RunRecording& run, const WelchOptions& options = {});

}  // namespace vrths
