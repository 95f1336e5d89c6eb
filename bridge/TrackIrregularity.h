#pragma once
// TrackIrregularity: the vertical track profile z(x) under the wheel
// (docs/MODEL.md section 10: the German and US FRA spectra and their
// conversion to SI, the sum of cosines that samples them, measured profiles,
// the clean start's window). Plain C++. The profile is a sample of a
// spectrum (irregularity = german-low | german-high | fra-1 .. fra-6,
// TrackSpectrum) or a measured profile (irregularity = file,
// MeasuredProfile), times the window W(x), so that every model (RTHS
// substructure, standard models, either engine) sees the same track.
//
// The phases phi_k are drawn in order k = 0.. from a std::mt19937_64 seeded
// with std::seed_seq{run.seed, kStreamTag}: the same run.seed gives the same
// profile, and the profile's stream differs from the sensor-noise generator,
// which is seeded with run.seed alone.
//
// Sign: z [m] is an elevation, upward positive, so the track under the wheel
// is y = -w(x_v) + z(x_v) (w the bridge deflection, downward positive,
// ModalBridge.h); x is the global track position [m] (from the first span's
// left support; z is defined on the approach too). With kind none, z = 0
// everywhere.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "models/Config.h"
#include "models/ParamList.h"
#include "models/Parameters.h"

namespace vrths {

enum class IrregularityKind { None, GermanLow, GermanHigh, Fra1, Fra2, Fra3, Fra4, Fra5, Fra6, File };

/// Whether the kind is a spectrum's sample (German or FRA).
bool isSpectrum(IrregularityKind kind);

/// A measured profile on a uniform grid: z_i at x_0 + i h [m], with the
/// natural cubic spline's second derivatives m_i [1/m].
struct MeasuredProfile {
    std::string path;       // the file it came from
    double x0 = 0, h = 1;   // first position, spacing [m]
    std::vector<double> z;  // elevations [m]
    std::vector<double> m;  // spline second derivatives [1/m]
    double first() const { return x0; }
    double last() const { return x0 + h * double(z.size() - 1); }
    /// z, z', z'' at x (held at the end values outside [first, last]).
    void profile(double x, double& z, double& dz, double& ddz) const;
};

/// Reads a measured profile (CSV: a header line, then position [m],
/// elevation [m, or mm: divided by 1000] per row; ',' separated), resampled
/// by linear interpolation onto a uniform grid of the file's mean spacing
/// and evaluated between the grid points by a natural cubic spline (C2: the
/// standard model's wheel needs z''). Throws ConfigError on key
/// irregularity.file naming the row for a missing or unreadable file, a row
/// that is not two finite numbers, positions not strictly increasing, fewer
/// than 2 or more than 2,000,000 rows, a line over 1000 characters.
/// Messages quote the input through oneLine (one printable line).
MeasuredProfile readMeasuredProfile(const std::string& path, bool millimetres);

struct TrackIrregularityParams {
    IrregularityKind kind = IrregularityKind::None;
    double minWavelength = 1.5;         // shortest wavelength [m]
    double maxWavelength = 120.0;       // longest wavelength [m]
    long components = 1000;             // number of cosines Nc [-]
    unsigned long seed = kDefaultSeed;  // run.seed
    // The clean start's window W: 0 up to x_a, 1 from x_a + L on (L = 0:
    // none; docs/MODEL.md section 10). A struct built in code has no window;
    // the key irregularity.fade_in defaults to 10 m.
    double fadeIn = 0.0;     // L [m]
    double fadeStart = 0.0;  // x_a [m] (= -run.approach from the configuration)
    /// kind file: the profile read (shared by copies; read once per case).
    std::shared_ptr<const MeasuredProfile> measured;

    /// Throws ConfigError naming key and value: wavelengths not finite or
    /// <= 0, min_wavelength >= max_wavelength, components < 1, fade_in < 0,
    /// kind file without a profile.
    void validate() const;
    /// Reads irregularity, irregularity.*, run.seed and run.approach; kind
    /// file reads the profile (ConfigError as readMeasuredProfile).
    static TrackIrregularityParams fromConfig(const Config& cfg);
    /// The irregularity* keys: declarations and reader (TrackIrregularity.cpp).
    static const ParamList<TrackIrregularityParams>& params();
    /// The track positions [m] the profile must cover for wheels that move
    /// over [xRearStart, xEnd]: x_a when there is a window (every wheel
    /// behind it sees W = 0), else xRearStart, up to xEnd.
    double neededFirst(double xRearStart) const { return fadeIn > 0 ? fadeStart : xRearStart; }
    /// kind file: throws ConfigError on irregularity.file when the profile
    /// does not cover [neededFirst(xRearStart), xEnd]; nothing otherwise.
    void checkCoverage(double xRearStart, double xEnd) const;
};

/// A spectrum of the form
///   S(Omega) = k A_v Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2))  [m^2/(rad/m)]
/// (German: k = 1; FRA: Omega_r = 0, k = 0.25), one-sided in Omega [rad/m].
struct TrackSpectrum {
    double k = 1, Av = 0, OmegaC = 1, OmegaR = 0;  // [-], [m*rad], [rad/m], [rad/m]
    double psd(double Omega) const;
    /// Integral of S from Omega1 to Omega2 [m^2], in closed form (partial
    /// fractions: 1/Omega and atan terms).
    double variance(double Omega1, double Omega2) const;
};
/// The spectrum of a kind (A_v = 0 for none and file).
TrackSpectrum spectrumOf(IrregularityKind kind);

class TrackIrregularity {
public:
    /// Stream tag mixed into the seed (see the header comment).
    static constexpr std::uint32_t kStreamTag = 0x7a1c5e01u;

    /// Validates params (ConfigError) and draws the phases.
    explicit TrackIrregularity(const TrackIrregularityParams& params);

    const TrackIrregularityParams& params() const { return m_params; }
    bool active() const { return m_params.kind != IrregularityKind::None; }

    /// z(x) [m] at global track position x [m], the window applied; 0 for
    /// kind none.
    double at(double x) const;
    /// z(x) [m], dz/dx [-] and d2z/dx2 [1/m] together (the standard model's
    /// wheel follows z, so its velocity and acceleration need v z', v^2 z'').
    void profile(double x, double& z, double& dz, double& ddz) const;
    /// The clean start's window W(x) and its derivatives [-, 1/m, 1/m^2].
    void window(double x, double& w, double& dw, double& ddw) const;
    /// Applies the window at x to a raw profile z, z', z'' (in place).
    void applyWindow(double x, double& z, double& dz, double& ddz) const;

    /// Omega_min, Omega_max [rad/m] of the band.
    double minWavenumber() const;
    double maxWavenumber() const;
    /// Integral of the spectrum over the band [m^2] (0 unless a spectrum).
    double bandVariance() const;
    /// The kind's spectrum (A_v = 0 unless a spectrum).
    TrackSpectrum spectrum() const { return spectrumOf(m_params.kind); }

    const std::vector<double>& wavenumbers() const { return m_wavenumber; }  // Omega_k [rad/m]
    const std::vector<double>& amplitudes() const { return m_amplitude; }    // a_k [m]
    const std::vector<double>& phases() const { return m_phase; }            // phi_k [rad]

private:
    TrackIrregularityParams m_params;
    std::vector<double> m_wavenumber, m_amplitude, m_phase;
};

/// The profile at uniform spacing dx [m] from x1 to the first point at or
/// past x2:
/// the positions into x and z(x) into z (the window applied).
void sampleProfile(const TrackIrregularity& irregularity, double x1, double x2, double dx,
                   std::vector<double>& x, std::vector<double>& z);

/// The irregularity under a train's axles at x_i = x_front - d_i (d_i fixed
/// offsets): z, z', z'' of every axle from one cos/sin per cosine and
/// x_front, by the angle addition
///   cos(W_k x_front + phi_k - W_k d_i) = C_k cos(W_k d_i) + S_k sin(W_k d_i),
///   C_k, S_k = cos, sin(W_k x_front + phi_k),
/// i.e. six matrix-vector products with the precomputed cos/sin(W_k d_i)
/// (instead of a cos and a sin per cosine and axle), then the window of
/// each axle's x_i (kind file: the profile at each x_i). Equal to
/// TrackIrregularity::profile at each x_i up to rounding.
class AxleIrregularity {
public:
    AxleIrregularity(const TrackIrregularity& irregularity, const std::vector<double>& offsets);
    bool active() const { return m_active; }
    /// z, z', z'' [m, -, 1/m] of axle i at x_front [m] into element i (each
    /// sized offsets.size()); zeros for kind none.
    void profile(double xFront, Eigen::VectorXd& z, Eigen::VectorXd& dz, Eigen::VectorXd& ddz) const;
    /// z alone [m].
    void heights(double xFront, Eigen::VectorXd& z) const;

private:
    /// The cosines' sum at every axle, without the window.
    void rawHeights(double xFront, Eigen::VectorXd& z) const;
    bool m_active;
    TrackIrregularity m_track;                           // the window and kind file
    std::vector<double> m_offsets;                       // d_i [m]
    Eigen::VectorXd m_wavenumber, m_phase, m_amplitude;  // W_k, phi_k, a_k
    Eigen::MatrixXd m_cosOffset, m_sinOffset;            // (k, i): cos, sin(W_k d_i)
    mutable Eigen::VectorXd m_c, m_s;                    // a_k C_k, a_k S_k (scratch)
};

}  // namespace vrths
