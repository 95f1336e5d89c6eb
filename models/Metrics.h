#pragma once
// Tracking metrics of docs/MODEL.md section 9 (RTHS benchmark, Silva, Dyke et al.
// 2020; their definitions, and NaN for a flat reference, there): J1 time
// delay [ms] (positive: x_m lags x_d), J2 NRMS tracking error [%], J3 peak
// tracking error [%]; x_d desired (reference), x_m measured. J1 is the
// direct sums' (its correlation by FFT, the lags near the peak summed
// directly: MODEL.md section 9, crossCorrelation below).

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
/// metrics.keep_series = off: the rows of a window are gone once evaluated),
/// each window's moments of e = x_m - x_d and of x_d merged by Chan, Golub
/// and LeVeque's pairwise update (docs/MODEL.md section 9, "Windows"), the
/// peaks as maxima: nrmsJ2 and peakJ3 of the whole series up to rounding.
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
