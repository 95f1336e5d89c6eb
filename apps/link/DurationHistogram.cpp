#include "DurationHistogram.h"

#include <algorithm>
#include <boost/histogram.hpp>
#include <cmath>

namespace vrths {

namespace bh = boost::histogram;

namespace {

// 100 ns .. 100 s in bins of a factor 1.01: ln(1e9) / ln(1.01) = 2083.
constexpr unsigned kBins = 2083;
using Axis = bh::axis::regular<double, bh::axis::transform::log>;
using Histogram = decltype(bh::make_histogram(std::declval<Axis>()));

}  // namespace

struct DurationHistogram::Bins {
    Histogram positive = bh::make_histogram(Axis(kBins, kLowest, kHighest));
    Histogram negative = bh::make_histogram(Axis(kBins, kLowest, kHighest));  // |v| of the v < 0

    /// The representative value of bin i (-1: underflow, kBins: overflow).
    double value(int i) const {
        const Axis& axis = positive.axis();
        if (i < 0) return 0.0;  // below 100 ns
        if (i >= int(kBins)) return kHighest;
        return std::sqrt(axis.value(i) * axis.value(i + 1));
    }
};

DurationHistogram::DurationHistogram() : m_bins(std::make_unique<Bins>()) {}
DurationHistogram::~DurationHistogram() = default;
DurationHistogram::DurationHistogram(DurationHistogram&&) noexcept = default;
DurationHistogram& DurationHistogram::operator=(DurationHistogram&&) noexcept = default;

void DurationHistogram::add(double v) {
    if (!std::isfinite(v)) return;
    // log(0) is -inf, which Boost.Histogram puts into the underflow bin.
    if (v >= 0)
        m_bins->positive(v);
    else
        m_bins->negative(-v);
    m_min = m_count == 0 ? v : std::min(m_min, v);
    m_max = m_count == 0 ? v : std::max(m_max, v);
    ++m_count;
}

double DurationHistogram::quantile(double q) const {
    if (m_count == 0) return std::numeric_limits<double>::quiet_NaN();
    const long rank = std::max(1L, long(std::ceil(q * double(m_count))));
    if (rank == 1) return m_min;  // the extremes are kept exactly
    if (rank >= m_count) return m_max;
    long seen = 0;
    // Ascending order: the negative values from the largest magnitude down,
    // then the others from the underflow bin up (indices -1 .. kBins).
    for (int i = int(kBins); i >= -1; --i) {
        seen += long(m_bins->negative.at(i));
        if (seen >= rank) return std::clamp(-m_bins->value(i), m_min, m_max);
    }
    for (int i = -1; i <= int(kBins); ++i) {
        seen += long(m_bins->positive.at(i));
        if (seen >= rank) return std::clamp(m_bins->value(i), m_min, m_max);
    }
    return m_max;
}

std::vector<DurationHistogram::Bin> DurationHistogram::positiveBins() const {
    std::vector<Bin> bins;
    const Axis& axis = m_bins->positive.axis();
    for (int i = -1; i <= int(kBins); ++i) {
        const long n = long(m_bins->positive.at(i));
        if (n == 0) continue;
        const double lower = i < 0 ? 0.0 : axis.value(i);
        const double upper = i >= int(kBins) ? std::max(m_max, kHighest) : axis.value(i + 1);
        bins.push_back({lower, upper, n});
    }
    return bins;
}

JsonObject DurationHistogram::summary() const {
    JsonObject s;
    s.set("p50", quantile(0.5)).set("p99", quantile(0.99)).set("p99_9", quantile(0.999));
    s.set("max", m_max).set("min", m_min);
    return s;
}

}  // namespace vrths
