#include "TrackIrregularity.h"

#include <cmath>
#include <random>
#include <sstream>

namespace vrths {

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string show(double v) {
    std::ostringstream os;
    os.precision(12);
    os << v;
    return os.str();
}

IrregularityKind kindFromName(const std::string& name) {
    if (name == "none") return IrregularityKind::None;
    if (name == "german-low") return IrregularityKind::GermanLow;
    if (name == "german-high") return IrregularityKind::GermanHigh;
    throw ConfigError("irregularity", name, "expected one of none|german-low|german-high");
}

}  // namespace

void TrackIrregularityParams::validate() const {
    if (!(minWavelength > 0) || !std::isfinite(minWavelength))
        throw ConfigError("irregularity.min_wavelength", show(minWavelength), "must be finite and > 0");
    if (!(maxWavelength > 0) || !std::isfinite(maxWavelength))
        throw ConfigError("irregularity.max_wavelength", show(maxWavelength), "must be finite and > 0");
    if (!(minWavelength < maxWavelength))
        throw ConfigError("irregularity.min_wavelength", show(minWavelength),
                          "must be below irregularity.max_wavelength = " + show(maxWavelength));
    if (components < 1)
        throw ConfigError("irregularity.components", std::to_string(components), "at least one component");
}

TrackIrregularityParams TrackIrregularityParams::fromConfig(const Config& cfg) {
    TrackIrregularityParams p;
    p.kind = kindFromName(cfg.getString("irregularity"));
    p.minWavelength = cfg.getReal("irregularity.min_wavelength");
    p.maxWavelength = cfg.getReal("irregularity.max_wavelength");
    p.components = cfg.getInt("irregularity.components");
    p.seed = (unsigned long)cfg.getInt("run.seed");
    if (!(p.minWavelength < p.maxWavelength))
        throw ConfigError(
            "irregularity.min_wavelength", cfg.getString("irregularity.min_wavelength"),
            "must be below irregularity.max_wavelength = " + cfg.getString("irregularity.max_wavelength"));
    if (p.components < 1 || p.components > 10000000)
        throw ConfigError("irregularity.components", cfg.getString("irregularity.components"),
                          "must be between 1 and 10000000");
    p.validate();
    return p;
}

double germanRoughness(IrregularityKind kind) {
    switch (kind) {
        case IrregularityKind::None:
            return 0.0;
        case IrregularityKind::GermanLow:
            return kGermanLowAv;
        case IrregularityKind::GermanHigh:
            return kGermanHighAv;
    }
    return 0.0;
}

double germanVerticalPsd(double Av, double Omega) {
    const double c2 = kGermanOmegaC * kGermanOmegaC, r2 = kGermanOmegaR * kGermanOmegaR;
    const double O2 = Omega * Omega;
    return Av * c2 / ((O2 + r2) * (O2 + c2));
}

double germanVerticalVariance(double Av, double Omega1, double Omega2) {
    // Omega_c^2 / ((O^2 + r^2)(O^2 + c^2)) = Omega_c^2/(c^2 - r^2) [1/(O^2 + r^2) - 1/(O^2 + c^2)]
    const double c = kGermanOmegaC, r = kGermanOmegaR;
    const double low = (std::atan(Omega2 / r) - std::atan(Omega1 / r)) / r;
    const double high = (std::atan(Omega2 / c) - std::atan(Omega1 / c)) / c;
    return Av * c * c / (c * c - r * r) * (low - high);
}

TrackIrregularity::TrackIrregularity(const TrackIrregularityParams& params) : m_params(params) {
    m_params.validate();
    if (!active()) return;
    const size_t Nc = size_t(m_params.components);
    const double O1 = minWavenumber(), O2 = maxWavenumber();
    const double dO = (O2 - O1) / double(Nc);
    const double Av = germanRoughness(m_params.kind);
    const std::uint64_t seed = m_params.seed;
    std::seed_seq seq{std::uint32_t(seed & 0xffffffffu), std::uint32_t(seed >> 32), kStreamTag};
    std::mt19937_64 rng(seq);
    m_wavenumber.resize(Nc);
    m_amplitude.resize(Nc);
    m_phase.resize(Nc);
    for (size_t k = 0; k < Nc; ++k) {
        m_wavenumber[k] = O1 + (double(k) + 0.5) * dO;
        m_amplitude[k] = std::sqrt(2.0 * germanVerticalPsd(Av, m_wavenumber[k]) * dO);
        // Uniform on [0, 2 pi) from the top 53 bits (the same on every
        // standard library, unlike std::uniform_real_distribution).
        m_phase[k] = 2.0 * kPi * double(rng() >> 11) * 0x1.0p-53;
    }
}

double TrackIrregularity::minWavenumber() const { return 2.0 * kPi / m_params.maxWavelength; }

double TrackIrregularity::maxWavenumber() const { return 2.0 * kPi / m_params.minWavelength; }

double TrackIrregularity::at(double x) const {
    double z = 0.0;
    for (size_t k = 0; k < m_wavenumber.size(); ++k)
        z += m_amplitude[k] * std::cos(m_wavenumber[k] * x + m_phase[k]);
    return z;
}

void TrackIrregularity::profile(double x, double& z, double& dz, double& ddz) const {
    z = dz = ddz = 0.0;
    for (size_t k = 0; k < m_wavenumber.size(); ++k) {
        const double w = m_wavenumber[k], arg = w * x + m_phase[k];
        const double c = m_amplitude[k] * std::cos(arg), s = m_amplitude[k] * std::sin(arg);
        z += c;
        dz -= w * s;
        ddz -= w * w * c;
    }
}

double TrackIrregularity::sampleVariance() const {
    double v = 0.0;
    for (double a : m_amplitude) v += 0.5 * a * a;
    return v;
}

double TrackIrregularity::bandVariance() const {
    return germanVerticalVariance(germanRoughness(m_params.kind), minWavenumber(), maxWavenumber());
}

AxleIrregularity::AxleIrregularity(const TrackIrregularity& irregularity, const std::vector<double>& offsets)
    : m_active(irregularity.active()) {
    const long K = long(irregularity.wavenumbers().size()), A = long(offsets.size());
    m_wavenumber = Eigen::Map<const Eigen::VectorXd>(irregularity.wavenumbers().data(), K);
    m_phase = Eigen::Map<const Eigen::VectorXd>(irregularity.phases().data(), K);
    m_amplitude = Eigen::Map<const Eigen::VectorXd>(irregularity.amplitudes().data(), K);
    m_cosOffset.resize(K, A);
    m_sinOffset.resize(K, A);
    for (long i = 0; i < A; ++i)
        for (long k = 0; k < K; ++k) {
            m_cosOffset(k, i) = std::cos(m_wavenumber[k] * offsets[size_t(i)]);
            m_sinOffset(k, i) = std::sin(m_wavenumber[k] * offsets[size_t(i)]);
        }
    m_c.resize(K);
    m_s.resize(K);
}

void AxleIrregularity::heights(double xFront, Eigen::VectorXd& z) const {
    if (!m_active || m_wavenumber.size() == 0) {
        z.setZero();
        return;
    }
    for (long k = 0; k < m_wavenumber.size(); ++k) {
        const double arg = m_wavenumber[k] * xFront + m_phase[k];
        m_c[k] = m_amplitude[k] * std::cos(arg);
        m_s[k] = m_amplitude[k] * std::sin(arg);
    }
    // cos(arg - W d) = C cos(W d) + S sin(W d); sin(arg - W d) = S cos(W d) - C sin(W d)
    z.noalias() = m_cosOffset.transpose() * m_c;
    z.noalias() += m_sinOffset.transpose() * m_s;
}

void AxleIrregularity::profile(double xFront, Eigen::VectorXd& z, Eigen::VectorXd& dz,
                               Eigen::VectorXd& ddz) const {
    if (!m_active || m_wavenumber.size() == 0) {
        z.setZero();
        dz.setZero();
        ddz.setZero();
        return;
    }
    heights(xFront, z);
    m_c.array() *= m_wavenumber.array();  // a W C, a W S
    m_s.array() *= m_wavenumber.array();
    dz.noalias() = m_sinOffset.transpose() * m_c;
    dz.noalias() -= m_cosOffset.transpose() * m_s;  // -sum a W sin(arg - W d)
    m_c.array() *= m_wavenumber.array();            // a W^2 C, a W^2 S
    m_s.array() *= m_wavenumber.array();
    ddz.noalias() = -(m_cosOffset.transpose() * m_c);
    ddz.noalias() -= m_sinOffset.transpose() * m_s;
}

}  // namespace vrths
