#pragma once
// Tracking metrics of docs/MODEL.md section 9 (RTHS benchmark, Silva, Dyke et al.
// 2020). x_d desired (reference), x_m measured, sigma the standard deviation
// with the mean removed.
//   J1 time delay [ms]: the lag maximizing the cross-correlation of x_m and
//      x_d, searched over 0..maxLag samples both ways; refined to a fraction
//      of a sample by a parabola through the peak and its neighbours.
//      Positive: x_m lags x_d. The correlation at every lag comes from
//      Eigen's FFT (blocks of x_d against zero-padded stretches of x_m:
//      O(n log maxLag) time, O(maxLag) memory); the lags within its
//      rounding of the maximum and the parabola's points are summed
//      directly, so the result is that of the direct sums.
//   J2 NRMS tracking error [%]: 100*sigma(x_m - x_d)/sigma(x_d).
//   J3 peak tracking error [%]: 100*max|x_m - x_d| / max|x_d|.
// A flat reference has no scale to measure an error against: J1 and J2 are
// NaN when every x_d sample is equal (sigma(x_d) = 0), J3 when max|x_d| = 0
// (metrics.json writes null), never 0 %, which would read as perfect tracking.

#include <cmath>
#include <vector>

namespace vrths {

double delayJ1(const std::vector<double>& xm, const std::vector<double>& xd, double Ts, double maxLagSeconds);
/// The cross-correlation r(L) = sum_i x_m[i+L] x_d[i] (over the i where
/// both exist) at L = -maxLag..maxLag, element L + maxLag, by FFT (to
/// rounding: ~1e-15 log2(4 maxLag) of |x_m| |x_d|); x_m, x_d of equal length,
/// 0 <= maxLag < their length.
std::vector<double> crossCorrelation(const std::vector<double>& xm, const std::vector<double>& xd,
                                     long maxLag);
double nrmsJ2(const std::vector<double>& xm, const std::vector<double>& xd);
double peakJ3(const std::vector<double>& xm, const std::vector<double>& xd);
double standardDeviation(const std::vector<double>& x);
double maxAbs(const std::vector<double>& x);

/// J2 and J3 of a series given window by window (metrics.window with
/// metrics.keep_series = off: the rows of a window are gone once evaluated).
/// Each window's count n_b, mean mu_b and sum of squared deviations M_b of
/// e = x_m - x_d and of x_d are merged into the totals (n_a, mu_a, M_a) so far
/// by Chan, Golub and LeVeque's pairwise update,
///   n = n_a + n_b,  delta = mu_b - mu_a,  mu = mu_a + delta n_b / n,
///   M = M_a + M_b + delta^2 n_a n_b / n,
/// and max|e|, max|x_d| as maxima; J2 = 100 sqrt(M_e / M_d) and J3 are then
/// nrmsJ2 and peakJ3 of the whole series up to rounding (NaN likewise for a
/// flat reference).
class WindowedTracking {
public:
    /// The next window: x_m and x_d of equal length (an empty window adds nothing).
    void add(const std::vector<double>& xm, const std::vector<double>& xd);

    double J2() const;
    double J3() const;

private:
    struct Moments {
        double n = 0, mean = 0, m2 = 0;  // count, mean, sum of squared deviations
        void merge(const std::vector<double>& x);
    };
    Moments m_error, m_ref;
    double m_maxError = 0, m_maxRef = 0;
    double m_lowRef = HUGE_VAL, m_highRef = -HUGE_VAL;  // flat when they meet
};

}  // namespace vrths
