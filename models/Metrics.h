#pragma once
// Tracking metrics of docs/MODEL.md section 9 (RTHS benchmark, Silva, Dyke et al.
// 2020). x_d desired (reference), x_m measured, sigma the standard deviation
// with the mean removed.
//   J1 time delay [ms]: the lag maximizing the cross-correlation of x_m and
//      x_d, searched over 0..maxLag samples both ways; refined to a fraction
//      of a sample by a parabola through the peak and its neighbours.
//      Positive: x_m lags x_d.
//   J2 NRMS tracking error [%]: 100*sigma(x_m - x_d)/sigma(x_d).
//   J3 peak tracking error [%]: 100*max|x_m - x_d| / max|x_d|.

#include <vector>

namespace vrths {

double delayJ1(const std::vector<double>& xm, const std::vector<double>& xd, double Ts, double maxLagSeconds);
double nrmsJ2(const std::vector<double>& xm, const std::vector<double>& xd);
double peakJ3(const std::vector<double>& xm, const std::vector<double>& xd);
double standardDeviation(const std::vector<double>& x);
double maxAbs(const std::vector<double>& x);

}  // namespace vrths
