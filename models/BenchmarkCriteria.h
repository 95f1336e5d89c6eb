#pragma once
// The RTHS benchmark's evaluation criteria J1-J9 (Silva et al. 2020;
// docs/MODEL.md section 18), unrounded (the benchmark's tables round J1 to
// 0.1 ms and J2-J9 to 0.01 %).
//
// With x_m the measured specimen displacement, x_n the numerical
// substructure's floor 1 (the actuator's target), X_n its floors and X_r the
// reference structure's, all sampled at T_s over the whole record:
//   J1  the lag d T_s [ms], d = 0..49 samples, that maximizes the correlation
//       coefficient of x_m[d..N) with x_n[0..N-d)
//   J2  100 std(x_m - x_n) / std(x_n)          J3  100 max|x_m - x_n| / max|x_n|
//   J4  100 std(x_m - x_r1) / std(x_r1)        J5  100 max|x_m - x_r1| / max|x_r1|
//   J6, J7  100 std(x_n2 - x_r2) / std(x_r2), floors 2 and 3
//   J8, J9  100 max|x_n2 - x_r2| / max|x_r2|, floors 2 and 3
// std is the sample standard deviation (mean removed).

#include <array>
#include <vector>

namespace vrths {

/// The nine criteria, J[0] = J1 [ms], J[1..8] = J2..J9 [%].
using BenchmarkCriteria = std::array<double, 9>;

/// The largest lag J1 searches [samples].
constexpr int kBenchmarkMaxLag = 49;

/// J1-J9 from equally long series: x_m, and the substructure's and the
/// reference's floors 1, 2, 3 (numerical[i], reference[i]). A ratio with a
/// zero denominator is NaN. Throws std::invalid_argument if the lengths
/// differ or are shorter than kBenchmarkMaxLag + 2.
BenchmarkCriteria benchmarkCriteria(const std::vector<double>& measured,
                                    const std::array<std::vector<double>, 3>& numerical,
                                    const std::array<std::vector<double>, 3>& reference, double Ts);

/// J1 alone [ms]: the lag of x_m behind x_n.
double benchmarkDelayMs(const std::vector<double>& measured, const std::vector<double>& target, double Ts);

}  // namespace vrths
