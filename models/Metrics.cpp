#include "Metrics.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numeric>
#include <stdexcept>
#include <unsupported/Eigen/FFT>

namespace vrths {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Lags near the correlation's peak summed directly (delayJ1); more is a plateau.
constexpr size_t kMaxNearPeak = 32;

void checkSizes(const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size() || a.empty())
        throw std::invalid_argument("metrics: signals must be non-empty and of equal length");
}

/// A flat signal: every sample equal (no scale to measure an error against).
bool isFlat(const std::vector<double>& x) {
    const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
    return *lo == *hi;
}

double mean(const std::vector<double>& x) {
    return std::accumulate(x.begin(), x.end(), 0.0) / double(x.size());
}
}  // namespace

double standardDeviation(const std::vector<double>& x) {
    if (x.empty()) return 0;
    const double m = mean(x);
    double s = 0;
    for (double v : x) s += (v - m) * (v - m);
    return std::sqrt(s / double(x.size()));
}

double maxAbs(const std::vector<double>& x) {
    double m = 0;
    for (double v : x) m = std::max(m, std::abs(v));
    return m;
}

namespace {

/// r(L) = sum_i xm[i+L] xd[i] over the i where both exist, summed in the
/// order of i (the direct sum, O(n) for one lag).
double correlationAt(const std::vector<double>& xm, const std::vector<double>& xd, long L) {
    const long n = long(xm.size());
    double s = 0;
    for (long i = std::max(0L, -L); i < std::min(n, n - L); ++i) s += xm[size_t(i + L)] * xd[size_t(i)];
    return s;
}

}  // namespace

// r(L) by FFT in O(n log M) time and O(M) memory: x_d is cut into blocks of
// B samples; block b (from s = bB) meets x_m[s - M .. s + B + M), so with
// both zero-padded to N >= B + 2M samples their circular correlation has no
// wrap-around at the lags 0..2M (lag L at index L + M). The blocks'
// cross-spectra conj(D_b) X_b add up to the whole sum's, inverted once.
std::vector<double> crossCorrelation(const std::vector<double>& xm, const std::vector<double>& xd, long M) {
    checkSizes(xm, xd);
    const long n = long(xd.size());
    if (M < 0 || M >= n)
        throw std::invalid_argument("crossCorrelation: the largest lag must be from 0 to n - 1");
    size_t N = 16;  // a power of two (kissfft's fastest); one block when n fits
    while (N < size_t(std::min(n, 2 * M + 2) + 2 * M)) N *= 2;
    const long B = long(N) - 2 * M;
    Eigen::FFT<double> fft;
    fft.SetFlag(Eigen::FFT<double>::HalfSpectrum);
    std::vector<double> block(N), segment(N);
    std::vector<std::complex<double>> D, X, sum(N / 2 + 1);
    for (long s = 0; s < n; s += B) {
        const long len = std::min(B, n - s);
        std::fill(block.begin(), block.end(), 0.0);
        std::copy(xd.begin() + s, xd.begin() + s + len, block.begin());
        std::fill(segment.begin(), segment.end(), 0.0);
        for (long t = std::max(0L, M - s); t < len + 2 * M && s - M + t < n; ++t)
            segment[size_t(t)] = xm[size_t(s - M + t)];
        fft.fwd(D, block);
        fft.fwd(X, segment);
        for (size_t j = 0; j < sum.size(); ++j) sum[j] += std::conj(D[j]) * X[j];
    }
    std::vector<double> c;
    fft.inv(c, sum, long(N));
    c.resize(size_t(2 * M + 1));
    return c;
}

double delayJ1(const std::vector<double>& xm, const std::vector<double>& xd, double Ts,
               double maxLagSeconds) {
    checkSizes(xm, xd);
    if (isFlat(xd)) return kNaN;  // a flat reference has no delay
    const long n = long(xm.size());
    const long maxLag = std::max(0L, std::min<long>(std::lround(maxLagSeconds / Ts), n - 1));
    // r(L): positive L means xm is xd delayed by L samples. The FFT gives
    // every lag to rounding; the lags within that rounding of its maximum
    // and the parabola's three points are summed directly, so the peak and
    // J1 are those of the direct sums at every lag (the search as it reads:
    // the first largest from -maxLag, lag 0 unless another is larger).
    const std::vector<double> r = crossCorrelation(xm, xd, maxLag);
    const double normM = std::inner_product(xm.begin(), xm.end(), xm.begin(), 0.0),
                 normD = std::inner_product(xd.begin(), xd.end(), xd.begin(), 0.0);
    // Far above the FFT's rounding (~1e-15 log2(N) of the norms' product,
    // which bounds every |r(L)| by Cauchy-Schwarz).
    const double rounding = 1e-11 * std::sqrt(normM) * std::sqrt(normD);
    const double top = *std::max_element(r.begin(), r.end());
    std::vector<long> near;
    for (long L = -maxLag; L <= maxLag && near.size() <= kMaxNearPeak; ++L)
        if (r[size_t(L + maxLag)] >= top - rounding) near.push_back(L);
    const bool direct = near.size() <= kMaxNearPeak;  // else a plateau: the FFT's values decide
    long best = 0;
    double bestValue = direct ? correlationAt(xm, xd, 0) : r[size_t(maxLag)];
    const auto consider = [&](long L, double v) {
        if (v > bestValue) {
            bestValue = v;
            best = L;
        }
    };
    if (direct)
        for (long L : near) consider(L, L == 0 ? bestValue : correlationAt(xm, xd, L));
    else
        for (long L = -maxLag; L <= maxLag; ++L) consider(L, r[size_t(L + maxLag)]);
    double frac = 0;
    if (best > -maxLag && best < maxLag) {
        const double ym = correlationAt(xm, xd, best - 1), y0 = correlationAt(xm, xd, best),
                     yp = correlationAt(xm, xd, best + 1);
        const double den = ym - 2 * y0 + yp;
        if (den < 0) frac = 0.5 * (ym - yp) / den;
    }
    return (double(best) + frac) * Ts * 1e3;
}

double nrmsJ2(const std::vector<double>& xm, const std::vector<double>& xd) {
    checkSizes(xm, xd);
    std::vector<double> e(xm.size());
    for (size_t i = 0; i < e.size(); ++i) e[i] = xm[i] - xd[i];
    const double sd = standardDeviation(xd);
    return !isFlat(xd) && sd > 0 ? 100.0 * standardDeviation(e) / sd : kNaN;
}

double peakJ3(const std::vector<double>& xm, const std::vector<double>& xd) {
    checkSizes(xm, xd);
    double e = 0;
    for (size_t i = 0; i < xm.size(); ++i) e = std::max(e, std::abs(xm[i] - xd[i]));
    const double p = maxAbs(xd);
    return p > 0 ? 100.0 * e / p : kNaN;
}

void WindowedTracking::Moments::merge(const std::vector<double>& x) {
    if (x.empty()) return;
    const double nb = double(x.size()), meanB = vrths::mean(x);
    double m2b = 0;
    for (double v : x) m2b += (v - meanB) * (v - meanB);
    const double delta = meanB - mean, total = n + nb;
    mean += delta * nb / total;
    m2 += m2b + delta * delta * n * nb / total;
    n = total;
}

void WindowedTracking::add(const std::vector<double>& xm, const std::vector<double>& xd) {
    if (xm.empty() && xd.empty()) return;
    checkSizes(xm, xd);
    std::vector<double> e(xm.size());
    for (size_t i = 0; i < e.size(); ++i) e[i] = xm[i] - xd[i];
    m_error.merge(e);
    m_ref.merge(xd);
    m_maxError = std::max(m_maxError, maxAbs(e));
    m_maxRef = std::max(m_maxRef, maxAbs(xd));
    const auto [lo, hi] = std::minmax_element(xd.begin(), xd.end());
    m_lowRef = std::min(m_lowRef, *lo);
    m_highRef = std::max(m_highRef, *hi);
}

double WindowedTracking::J2() const {
    return m_lowRef < m_highRef && m_ref.m2 > 0 ? 100.0 * std::sqrt(m_error.m2 / m_ref.m2) : kNaN;
}

double WindowedTracking::J3() const { return m_maxRef > 0 ? 100.0 * m_maxError / m_maxRef : kNaN; }

}  // namespace vrths
