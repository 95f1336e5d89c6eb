#include "BenchmarkCriteria.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace vrths {

namespace {

using Series = Eigen::Map<const Eigen::ArrayXd>;

Series series(const std::vector<double>& v) { return Series(v.data(), Eigen::Index(v.size())); }

double stddev(const Eigen::ArrayXd& v) {
    return std::sqrt((v - v.mean()).square().sum() / double(v.size() - 1));
}

double ratio(double num, double den) {
    return den == 0 ? std::numeric_limits<double>::quiet_NaN() : 100 * num / den;
}

double nrms(const std::vector<double>& x, const std::vector<double>& ref) {
    return ratio(stddev(series(x) - series(ref)), stddev(series(ref)));
}

double peak(const std::vector<double>& x, const std::vector<double>& ref) {
    return ratio((series(x) - series(ref)).abs().maxCoeff(), series(ref).abs().maxCoeff());
}

// Pearson's correlation coefficient of two equally long arrays.
double correlation(const Eigen::ArrayXd& a, const Eigen::ArrayXd& b) {
    const Eigen::ArrayXd da = a - a.mean(), db = b - b.mean();
    return (da * db).sum() / std::sqrt(da.square().sum() * db.square().sum());
}

}  // namespace

double benchmarkDelayMs(const std::vector<double>& measured, const std::vector<double>& target, double Ts) {
    const Eigen::Index n = Eigen::Index(target.size());
    if (Eigen::Index(measured.size()) != n || n < kBenchmarkMaxLag + 2)
        throw std::invalid_argument(
            "benchmark criteria: the series must be equally long, at least 51 samples");
    int best = 0;
    double bestR = -std::numeric_limits<double>::infinity();
    for (int d = 0; d <= kBenchmarkMaxLag; ++d) {
        const double r = correlation(series(measured).tail(n - d), series(target).head(n - d));
        if (r > bestR) {  // the first of equal maxima, as MATLAB's max
            bestR = r;
            best = d;
        }
    }
    return 1e3 * best * Ts;
}

BenchmarkCriteria benchmarkCriteria(const std::vector<double>& measured,
                                    const std::array<std::vector<double>, 3>& numerical,
                                    const std::array<std::vector<double>, 3>& reference, double Ts) {
    for (const auto* v :
         {&numerical[0], &numerical[1], &numerical[2], &reference[0], &reference[1], &reference[2]})
        if (v->size() != measured.size())
            throw std::invalid_argument("benchmark criteria: the series must be equally long");
    return {benchmarkDelayMs(measured, numerical[0], Ts),
            nrms(measured, numerical[0]),
            peak(measured, numerical[0]),
            nrms(measured, reference[0]),
            peak(measured, reference[0]),
            nrms(numerical[1], reference[1]),
            nrms(numerical[2], reference[2]),
            peak(numerical[1], reference[1]),
            peak(numerical[2], reference[2])};
}

}  // namespace vrths
