#include "TrackIrregularity.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <optional>
#include <random>

#include "models/Text.h"

namespace vrths {

namespace {

constexpr double kPi = 3.14159265358979323846;
/// Most rows a profile file may have (bounded memory for any input).
constexpr long kMaxProfileRows = 2000000;

constexpr NamedValue<IrregularityKind> kKindNames[] = {
    {IrregularityKind::None, "none"},
    {IrregularityKind::GermanLow, "german-low"},
    {IrregularityKind::GermanHigh, "german-high"},
    {IrregularityKind::Fra1, "fra-1"},
    {IrregularityKind::Fra2, "fra-2"},
    {IrregularityKind::Fra3, "fra-3"},
    {IrregularityKind::Fra4, "fra-4"},
    {IrregularityKind::Fra5, "fra-5"},
    {IrregularityKind::Fra6, "fra-6"},
    {IrregularityKind::File, "file"},
};

}  // namespace

bool isSpectrum(IrregularityKind kind) {
    return kind != IrregularityKind::None && kind != IrregularityKind::File;
}

void MeasuredProfile::profile(double x, double& zx, double& dz, double& ddz) const {
    const size_t n = z.size();
    if (x < first() || x > last()) {
        zx = x < first() ? z.front() : z.back();
        dz = ddz = 0.0;
        return;
    }
    // The natural cubic spline through (x_i, z_i) with second derivatives m_i.
    size_t i = size_t((x - x0) / h);
    if (i > n - 2) i = n - 2;
    const double B = (x - (x0 + h * double(i))) / h, A = 1.0 - B;
    zx = A * z[i] + B * z[i + 1] + ((A * A * A - A) * m[i] + (B * B * B - B) * m[i + 1]) * h * h / 6.0;
    dz = (z[i + 1] - z[i]) / h - (3 * A * A - 1) / 6.0 * h * m[i] + (3 * B * B - 1) / 6.0 * h * m[i + 1];
    ddz = A * m[i] + B * m[i + 1];
}

MeasuredProfile readMeasuredProfile(const std::string& path, bool millimetres) {
    const std::string key = "irregularity.file", shown = oneLine(path, kQuoteChars);
    const auto fail = [&](long row, const std::string& why) -> ConfigError {
        return ConfigError(key, shown, (row > 0 ? "row " + std::to_string(row) + ": " : std::string()) + why);
    };
    std::ifstream in(path, std::ios::binary);
    if (!in) throw fail(0, "cannot open the file");
    std::vector<double> xs, zs;
    std::string line;
    long row = 0;
    bool header = false, eof = false;
    while (!eof) {
        // One line, bounded: a file without line breaks cannot grow it unboundedly.
        line.clear();
        int c;
        while ((c = in.get()) != EOF && c != '\n') {
            if (line.size() >= 1000) throw fail(row + 1, "line longer than 1000 characters");
            line.push_back(char(c));
        }
        eof = c == EOF;
        if (in.bad()) throw fail(row + 1, "read error");
        ++row;
        const std::string text = trim(line);
        if (text.empty()) continue;
        const std::vector<std::string> fields = split(text, ',');
        // Each field whole and finite.
        const std::optional<double> x = fields.size() == 2 ? readReal(fields[0]) : std::nullopt;
        const std::optional<double> z = fields.size() == 2 ? readReal(fields[1]) : std::nullopt;
        if (!header) {
            if ((x && z) || fields.size() != 2)
                throw fail(row, "expected a header line of two names (position, elevation), got '" +
                                    oneLine(text, kQuoteChars) + "'");
            header = true;
            continue;
        }
        if (fields.size() != 2)
            throw fail(row,
                       "expected two fields (position, elevation), got '" + oneLine(text, kQuoteChars) + "'");
        if (!x) throw fail(row, "position '" + oneLine(fields[0], kQuoteChars) + "' is not a finite number");
        if (!z) throw fail(row, "elevation '" + oneLine(fields[1], kQuoteChars) + "' is not a finite number");
        if (!xs.empty() && !(*x > xs.back()))
            throw fail(row, "position " + formatExact(*x) + " m is not above the previous row's " +
                                formatExact(xs.back()) + " m (positions must increase strictly)");
        if (long(xs.size()) >= kMaxProfileRows)
            throw fail(row, "more than " + std::to_string(kMaxProfileRows) + " rows");
        xs.push_back(*x);
        zs.push_back(millimetres ? *z / 1000.0 : *z);  // divided: mm and m files give the same doubles
    }
    if (!header) throw fail(0, "empty file (expected a header line and rows of position, elevation)");
    if (xs.size() < 2) throw fail(0, "fewer than 2 rows of position, elevation");
    MeasuredProfile p;
    p.path = path;
    const size_t n = xs.size();
    p.x0 = xs.front();
    p.h = (xs.back() - xs.front()) / double(n - 1);
    if (!std::isfinite(p.h) || !(p.h > 0)) throw fail(0, "the positions' range is not a finite length");
    // Uneven spacing: linear interpolation onto x_0 + i h, i = 0..n-1.
    p.z.resize(n);
    size_t j = 0;
    for (size_t i = 0; i < n; ++i) {
        const double x = i + 1 == n ? xs.back() : p.x0 + p.h * double(i);
        while (j + 2 < n && xs[j + 1] < x) ++j;
        const double f = (x - xs[j]) / (xs[j + 1] - xs[j]);
        p.z[i] = zs[j] + std::min(1.0, std::max(0.0, f)) * (zs[j + 1] - zs[j]);
    }
    // Natural spline: m_0 = m_n-1 = 0, m_i-1 + 4 m_i + m_i+1 = 6 (z_i+1 - 2 z_i + z_i-1) / h^2
    // (Thomas algorithm).
    p.m.assign(n, 0.0);
    if (n > 2) {
        std::vector<double> c(n, 0.0), d(n, 0.0);
        for (size_t i = 1; i + 1 < n; ++i) {
            const double rhs = 6.0 * (p.z[i + 1] - 2 * p.z[i] + p.z[i - 1]) / (p.h * p.h);
            const double den = 4.0 - c[i - 1];
            c[i] = 1.0 / den;
            d[i] = (rhs - d[i - 1]) / den;
        }
        for (size_t i = n - 2; i >= 1; --i) p.m[i] = d[i] - c[i] * p.m[i + 1];
    }
    return p;
}

void TrackIrregularityParams::validate() const {
    if (!(minWavelength > 0) || !std::isfinite(minWavelength))
        throw ConfigError("irregularity.min_wavelength", formatExact(minWavelength),
                          "must be finite and > 0");
    if (!(maxWavelength > 0) || !std::isfinite(maxWavelength))
        throw ConfigError("irregularity.max_wavelength", formatExact(maxWavelength),
                          "must be finite and > 0");
    if (!(minWavelength < maxWavelength))
        throw ConfigError("irregularity.min_wavelength", formatExact(minWavelength),
                          "must be below irregularity.max_wavelength = " + formatExact(maxWavelength));
    if (components < 1)
        throw ConfigError("irregularity.components", std::to_string(components), "at least one component");
    if (!(fadeIn >= 0) || !std::isfinite(fadeIn))
        throw ConfigError("irregularity.fade_in", formatExact(fadeIn), "must be finite and >= 0");
    if (kind == IrregularityKind::File && (!measured || measured->z.size() < 2))
        throw ConfigError("irregularity.file", measured ? measured->path : "",
                          "irregularity = file needs a profile");
}

const ParamList<TrackIrregularityParams>& TrackIrregularityParams::params() {
    // The defaults are the fields' initializers (TrackIrregularity.h), written
    // once; irregularity.fade_in's differs from the field's (a struct built
    // in code has no window) and is read by fromConfig, with the file keys.
    using T = TrackIrregularityParams;
    using P = ParamSpec;
    static const auto list =
        ParamList<T>()
            .choice(
                "irregularity", &T::kind, kKindNames,
                "vertical track irregularity: none, a sample of the German high-speed spectra (german-low, "
                "german-high) or of the US FRA classes 1-6, or a measured profile (file: irregularity.file)")
            .declare(
                P::real("irregularity.fade_in", 10.0, "m",
                        "clean start: the profile is faded in over this length from x = -run.approach (C2 "
                        "window; 0: none; chosen: the default approach)",
                        ParamCheck::NonNegative))
            .declare(
                P::text("irregularity.file", "", "-",
                        "irregularity = file: CSV of position [m] (track position from the first span's left "
                        "support), elevation, with a header"))
            .declare(P::choice("irregularity.units", "m", {"m", "mm"},
                               "unit of the elevations in irregularity.file"))
            .real("irregularity.min_wavelength", &T::minWavelength, "m",
                  "shortest wavelength of the irregularity sample", ParamCheck::Positive)
            .real("irregularity.max_wavelength", &T::maxWavelength, "m",
                  "longest wavelength of the irregularity sample", ParamCheck::Positive)
            .integer("irregularity.components", &T::components, "-",
                     "number of cosines in the irregularity sample", ParamCheck::Positive,
                     {10000000, false, "must be between 1 and 10000000"});
    return list;
}

TrackIrregularityParams TrackIrregularityParams::fromConfig(const Config& cfg) {
    TrackIrregularityParams p = params().read(cfg);
    p.seed = (unsigned long)cfg.getInt("run.seed");
    p.fadeIn = cfg.getReal("irregularity.fade_in");
    p.fadeStart = -cfg.getReal("run.approach");
    if (!(p.minWavelength < p.maxWavelength))
        throw ConfigError(
            "irregularity.min_wavelength", cfg.getString("irregularity.min_wavelength"),
            "must be below irregularity.max_wavelength = " + cfg.getString("irregularity.max_wavelength"));
    if (p.kind == IrregularityKind::File) {
        const std::string path = cfg.getString("irregularity.file");
        if (trim(path).empty())
            throw ConfigError("irregularity.file", "", "irregularity = file needs the path of a CSV profile");
        const bool mm = cfg.getString("irregularity.units") == "mm";
        p.measured = std::make_shared<const MeasuredProfile>(readMeasuredProfile(path, mm));
    }
    p.validate();
    return p;
}

void TrackIrregularityParams::checkCoverage(double xRearStart, double xEnd) const {
    if (kind != IrregularityKind::File || !measured) return;
    const double a = neededFirst(xRearStart);
    if (measured->first() <= a && measured->last() >= xEnd) return;
    throw ConfigError("irregularity.file", oneLine(measured->path, kQuoteChars),
                      "the profile covers x = " + formatExact(measured->first()) + " .. " +
                          formatExact(measured->last()) +
                          " m, shorter than the run, which needs x = " + formatExact(a) + " .. " +
                          formatExact(xEnd) + " m (track positions from the first span's left support)");
}

double TrackSpectrum::psd(double Omega) const {
    const double c2 = OmegaC * OmegaC, r2 = OmegaR * OmegaR, O2 = Omega * Omega;
    return k * Av * c2 / ((O2 + r2) * (O2 + c2));
}

double TrackSpectrum::variance(double Omega1, double Omega2) const {
    const double c = OmegaC, r = OmegaR;
    const double high = (std::atan(Omega2 / c) - std::atan(Omega1 / c)) / c;
    if (r == 0.0)  // c^2 / (O^2 (O^2 + c^2)) = 1/O^2 - 1/(O^2 + c^2)
        return k * Av * ((1.0 / Omega1 - 1.0 / Omega2) - high);
    // c^2 / ((O^2 + r^2)(O^2 + c^2)) = c^2/(c^2 - r^2) [1/(O^2 + r^2) - 1/(O^2 + c^2)]
    const double low = (std::atan(Omega2 / r) - std::atan(Omega1 / r)) / r;
    return k * Av * c * c / (c * c - r * r) * (low - high);
}

TrackSpectrum spectrumOf(IrregularityKind kind) {
    if (kind == IrregularityKind::GermanLow || kind == IrregularityKind::GermanHigh)
        return {1, kind == IrregularityKind::GermanLow ? 4.032e-7 : 1.08e-6, 0.8246, 0.0206};
    if (!isSpectrum(kind)) return {1, 0, 1, 0};
    // FRA, published in US units: A_v [in^2*rad/ft] of classes 1-6, Omega_c =
    // 0.8245 rad/ft, k = 0.25. docs/MODEL.md section 10: Omega [rad/m] =
    // Omega [rad/ft] / 0.3048; S dOmega is a variance, so A_v [m^2*rad/m] =
    // A_v [in^2*rad/ft] * 0.0254^2 / 0.3048.
    constexpr double kFraAvInches[6] = {1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339};
    constexpr double kMetresPerInch = 0.0254, kMetresPerFoot = 0.3048;
    const int cls = int(kind) - int(IrregularityKind::Fra1);
    return {0.25, kFraAvInches[cls] * kMetresPerInch * kMetresPerInch / kMetresPerFoot,
            0.8245 / kMetresPerFoot, 0.0};
}

TrackIrregularity::TrackIrregularity(const TrackIrregularityParams& params) : m_params(params) {
    m_params.validate();
    if (!isSpectrum(m_params.kind)) return;
    const size_t Nc = size_t(m_params.components);
    const double O1 = minWavenumber(), O2 = maxWavenumber();
    const double dO = (O2 - O1) / double(Nc);
    const TrackSpectrum spectrum = spectrumOf(m_params.kind);
    const std::uint64_t seed = m_params.seed;
    std::seed_seq seq{std::uint32_t(seed & 0xffffffffu), std::uint32_t(seed >> 32), kStreamTag};
    std::mt19937_64 rng(seq);
    m_wavenumber.resize(Nc);
    m_amplitude.resize(Nc);
    m_phase.resize(Nc);
    for (size_t k = 0; k < Nc; ++k) {
        m_wavenumber[k] = O1 + (double(k) + 0.5) * dO;
        m_amplitude[k] = std::sqrt(2.0 * spectrum.psd(m_wavenumber[k]) * dO);
        // Uniform on [0, 2 pi) from the top 53 bits (the same on every
        // standard library, unlike std::uniform_real_distribution).
        m_phase[k] = 2.0 * kPi * double(rng() >> 11) * 0x1.0p-53;
    }
}

double TrackIrregularity::minWavenumber() const { return 2.0 * kPi / m_params.maxWavelength; }

double TrackIrregularity::maxWavenumber() const { return 2.0 * kPi / m_params.minWavelength; }

double TrackIrregularity::at(double x) const {
    if (m_params.kind == IrregularityKind::File) {
        double z, dz, ddz;
        profile(x, z, dz, ddz);
        return z;
    }
    double w, dw, ddw;
    window(x, w, dw, ddw);
    if (w == 0.0) return 0.0;
    double z = 0.0;
    for (size_t k = 0; k < m_wavenumber.size(); ++k)
        z += m_amplitude[k] * std::cos(m_wavenumber[k] * x + m_phase[k]);
    return w * z;
}

void TrackIrregularity::profile(double x, double& z, double& dz, double& ddz) const {
    z = dz = ddz = 0.0;
    if (m_params.kind == IrregularityKind::File) m_params.measured->profile(x, z, dz, ddz);
    for (size_t k = 0; k < m_wavenumber.size(); ++k) {  // no cosines unless a spectrum
        const double w = m_wavenumber[k], arg = w * x + m_phase[k];
        const double c = m_amplitude[k] * std::cos(arg), s = m_amplitude[k] * std::sin(arg);
        z += c;
        dz -= w * s;
        ddz -= w * w * c;
    }
    applyWindow(x, z, dz, ddz);
}

void TrackIrregularity::window(double x, double& w, double& dw, double& ddw) const {
    const double L = m_params.fadeIn;
    w = 1.0;
    dw = ddw = 0.0;
    if (!(L > 0)) return;
    const double s = (x - m_params.fadeStart) / L;
    if (s >= 1.0) return;
    if (s <= 0.0) {
        w = 0.0;
        return;
    }
    // 10 s^3 - 15 s^4 + 6 s^5: W, W', W'' continuous, W' = W'' = 0 at both ends.
    w = s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
    dw = 30.0 * s * s * (1.0 - s) * (1.0 - s) / L;
    ddw = 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s) / (L * L);
}

void TrackIrregularity::applyWindow(double x, double& z, double& dz, double& ddz) const {
    double w, dw, ddw;
    window(x, w, dw, ddw);
    if (w == 1.0 && dw == 0.0) return;
    ddz = w * ddz + 2.0 * dw * dz + ddw * z;  // (W z)'' = W z'' + 2 W' z' + W'' z
    dz = w * dz + dw * z;
    z = w * z;
}

void sampleProfile(const TrackIrregularity& irregularity, double x1, double x2, double dx,
                   std::vector<double>& x, std::vector<double>& z) {
    x.clear();
    z.clear();
    if (!(dx > 0) || !(x2 >= x1)) return;
    const long n = long(std::ceil((x2 - x1) / dx - 1e-9)) + 1;  // the last point at or past x2
    for (long i = 0; i < n; ++i) {
        x.push_back(x1 + dx * double(i));
        z.push_back(irregularity.active() ? irregularity.at(x.back()) : 0.0);
    }
}

double TrackIrregularity::bandVariance() const {
    if (!isSpectrum(m_params.kind)) return 0.0;
    return spectrum().variance(minWavenumber(), maxWavenumber());
}

AxleIrregularity::AxleIrregularity(const TrackIrregularity& irregularity, const std::vector<double>& offsets)
    : m_active(irregularity.active()), m_track(irregularity), m_offsets(offsets) {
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

void AxleIrregularity::rawHeights(double xFront, Eigen::VectorXd& z) const {
    for (long k = 0; k < m_wavenumber.size(); ++k) {
        const double arg = m_wavenumber[k] * xFront + m_phase[k];
        m_c[k] = m_amplitude[k] * std::cos(arg);
        m_s[k] = m_amplitude[k] * std::sin(arg);
    }
    // cos(arg - W d) = C cos(W d) + S sin(W d); sin(arg - W d) = S cos(W d) - C sin(W d)
    z.noalias() = m_cosOffset.transpose() * m_c;
    z.noalias() += m_sinOffset.transpose() * m_s;
}

void AxleIrregularity::heights(double xFront, Eigen::VectorXd& z) const {
    if (!m_active) {
        z.setZero();
        return;
    }
    if (m_wavenumber.size() == 0) {  // kind file
        for (size_t i = 0; i < m_offsets.size(); ++i) z[long(i)] = m_track.at(xFront - m_offsets[i]);
        return;
    }
    rawHeights(xFront, z);
    double w, dw, ddw;
    for (size_t i = 0; i < m_offsets.size() && m_track.params().fadeIn > 0; ++i) {
        m_track.window(xFront - m_offsets[i], w, dw, ddw);
        z[long(i)] *= w;
    }
}

void AxleIrregularity::profile(double xFront, Eigen::VectorXd& z, Eigen::VectorXd& dz,
                               Eigen::VectorXd& ddz) const {
    if (!m_active) {
        z.setZero();
        dz.setZero();
        ddz.setZero();
        return;
    }
    if (m_wavenumber.size() == 0) {  // kind file
        for (size_t i = 0; i < m_offsets.size(); ++i)
            m_track.profile(xFront - m_offsets[i], z[long(i)], dz[long(i)], ddz[long(i)]);
        return;
    }
    rawHeights(xFront, z);
    m_c.array() *= m_wavenumber.array();  // a W C, a W S
    m_s.array() *= m_wavenumber.array();
    dz.noalias() = m_sinOffset.transpose() * m_c;
    dz.noalias() -= m_cosOffset.transpose() * m_s;  // -sum a W sin(arg - W d)
    m_c.array() *= m_wavenumber.array();            // a W^2 C, a W^2 S
    m_s.array() *= m_wavenumber.array();
    ddz.noalias() = -(m_cosOffset.transpose() * m_c);
    ddz.noalias() -= m_sinOffset.transpose() * m_s;
    for (size_t i = 0; i < m_offsets.size() && m_track.params().fadeIn > 0; ++i)
        m_track.applyWindow(xFront - m_offsets[i], z[long(i)], dz[long(i)], ddz[long(i)]);
}

}  // namespace vrths
