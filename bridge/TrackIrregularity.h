#pragma once
// TrackIrregularity: a sample of the German high-speed vertical track
// spectrum (docs/MODEL.md section 10), added to the track deformation under the
// wheel. Plain C++.
//
//   S_v(Omega) = A_v Omega_c^2 / ((Omega^2 + Omega_r^2)(Omega^2 + Omega_c^2))
//                [m^2/(rad/m)], Omega the spatial angular frequency [rad/m],
//   Omega_c = 0.8246 rad/m, Omega_r = 0.0206 rad/m,
//   A_v = 4.032e-7 m*rad (low interference, "german-low")
//       = 1.08e-6 m*rad  (high interference, "german-high").
//
// S_v is one-sided: the variance of the profile over a band is the integral
// of S_v over that band. The sample is a sum of cosines (spectral
// representation):
//
//   z(x) = sum_k sqrt(2 S_v(Omega_k) dOmega) cos(Omega_k x + phi_k),
//   Omega_k = Omega_min + (k + 1/2) dOmega, k = 0..Nc-1,
//   dOmega = (Omega_max - Omega_min) / Nc,
//   Omega_min = 2 pi / max_wavelength, Omega_max = 2 pi / min_wavelength,
//
// phi_k uniform on [0, 2 pi) drawn in order k = 0.. from a std::mt19937_64.
// Its variance is sum_k S_v(Omega_k) dOmega, the midpoint rule for the band
// integral (bandVariance(), in closed form). The generator is seeded with
// std::seed_seq{run.seed, kStreamTag}: the same run.seed gives the same
// profile, and the profile's stream differs from the sensor-noise generator,
// which is seeded with run.seed alone.
//
// Sign: z is in the same convention as the bridge deflection (ModalBridge.h,
// downward positive), so the track deformation under the wheel is
// y = w(x_v) + z(x_v); x is the global track position [m] (from the first
// span's left support; z is defined on the approach too). With kind none,
// z = 0 everywhere.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "models/Config.h"

namespace vrths {

enum class IrregularityKind { None, GermanLow, GermanHigh };

struct TrackIrregularityParams {
    IrregularityKind kind = IrregularityKind::None;
    double minWavelength = 1.5;    // shortest wavelength [m]
    double maxWavelength = 120.0;  // longest wavelength [m]
    long components = 1000;        // number of cosines Nc [-]
    unsigned long seed = 1;        // run.seed

    /// Throws ConfigError naming key and value: wavelengths not finite or
    /// <= 0, min_wavelength >= max_wavelength, components < 1.
    void validate() const;
    /// Reads irregularity, irregularity.* and run.seed.
    static TrackIrregularityParams fromConfig(const Config& cfg);
};

/// Omega_c, Omega_r [rad/m] and A_v [m*rad] of the German spectra.
constexpr double kGermanOmegaC = 0.8246;
constexpr double kGermanOmegaR = 0.0206;
constexpr double kGermanLowAv = 4.032e-7;
constexpr double kGermanHighAv = 1.08e-6;

/// A_v of a kind (0 for none).
double germanRoughness(IrregularityKind kind);
/// S_v(Omega) [m^2/(rad/m)] for Omega [rad/m].
double germanVerticalPsd(double Av, double Omega);
/// Integral of S_v from Omega1 to Omega2 [m^2], in closed form (partial
/// fractions: atan terms).
double germanVerticalVariance(double Av, double Omega1, double Omega2);

class TrackIrregularity {
public:
    /// Stream tag mixed into the seed (see the header comment).
    static constexpr std::uint32_t kStreamTag = 0x7a1c5e01u;

    /// Validates params (ConfigError) and draws the phases.
    explicit TrackIrregularity(const TrackIrregularityParams& params);

    const TrackIrregularityParams& params() const { return m_params; }
    bool active() const { return m_params.kind != IrregularityKind::None; }

    /// z(x) [m] at global track position x [m]; 0 for kind none.
    double at(double x) const;
    /// z(x) [m], dz/dx [-] and d2z/dx2 [1/m] together (the standard model's
    /// wheel follows z, so its velocity and acceleration need v z', v^2 z'').
    void profile(double x, double& z, double& dz, double& ddz) const;

    /// Omega_min, Omega_max [rad/m] of the band.
    double minWavenumber() const;
    double maxWavenumber() const;
    /// Variance of the sample, sum_k a_k^2 / 2 [m^2].
    double sampleVariance() const;
    /// Integral of S_v over the band [m^2] (0 for kind none).
    double bandVariance() const;

    const std::vector<double>& wavenumbers() const { return m_wavenumber; }  // Omega_k [rad/m]
    const std::vector<double>& amplitudes() const { return m_amplitude; }    // a_k [m]
    const std::vector<double>& phases() const { return m_phase; }            // phi_k [rad]

private:
    TrackIrregularityParams m_params;
    std::vector<double> m_wavenumber, m_amplitude, m_phase;
};

/// The irregularity under a train's axles at x_i = x_front - d_i (d_i fixed
/// offsets): z, z', z'' of every axle from one cos/sin per cosine and
/// x_front, by the angle addition
///   cos(W_k x_front + phi_k - W_k d_i) = C_k cos(W_k d_i) + S_k sin(W_k d_i),
///   C_k, S_k = cos, sin(W_k x_front + phi_k),
/// i.e. six matrix-vector products with the precomputed cos/sin(W_k d_i)
/// (instead of a cos and a sin per cosine and axle). Equal to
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
    bool m_active;
    Eigen::VectorXd m_wavenumber, m_phase, m_amplitude;  // W_k, phi_k, a_k
    Eigen::MatrixXd m_cosOffset, m_sinOffset;            // (k, i): cos, sin(W_k d_i)
    mutable Eigen::VectorXd m_c, m_s;                    // a_k C_k, a_k S_k (scratch)
};

}  // namespace vrths
