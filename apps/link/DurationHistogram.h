#pragma once
// DurationHistogram: the distribution of a signed duration (a wake-up
// lateness, a compute time, a slack, a round trip) over a run of any length,
// in constant memory: Boost.Histogram log-spaced bins of 1 % from 100 ns to
// 100 s for the magnitudes, one histogram for the values >= 0 and one for
// the negative ones, with the exact count, minimum and maximum beside them.
// A quantile is the geometric centre of the bin that holds its rank
// (within 1 % of the exact order statistic for |v| in [1e-7, 100] s),
// clamped to [min, max]; values below 100 ns in magnitude count as 0.
// (Boost stays out of this header: the installed run API needs no Boost.)

#include <cstddef>
#include <limits>
#include <memory>
#include <vector>

#include "models/Json.h"

namespace vrths {

class DurationHistogram {
public:
    DurationHistogram();
    ~DurationHistogram();
    DurationHistogram(DurationHistogram&&) noexcept;
    DurationHistogram& operator=(DurationHistogram&&) noexcept;

    /// Adds one value [s] (finite; a non-finite one is ignored).
    void add(double seconds);

    long count() const { return m_count; }
    double min() const { return m_min; }
    double max() const { return m_max; }
    /// The q-quantile (0 <= q <= 1) by rank ceil(q * count) (q = 0: the
    /// minimum); NaN when empty.
    double quantile(double q) const;

    /// One bin of the values >= 0 (the figure of `vrths bench`).
    struct Bin {
        double lower, upper;  ///< [s]
        long count;
    };
    /// The non-empty bins of the values >= 0, ascending (values below the
    /// first edge in a bin [0, 1e-7)).
    std::vector<Bin> positiveBins() const;

    /// {"p50", "p99", "p99_9", "max", "min"} [s] (null when empty).
    JsonObject summary() const;

    static constexpr double kLowest = 1e-7, kHighest = 100.0;

private:
    struct Bins;  // the two Boost.Histogram histograms (DurationHistogram.cpp)
    std::unique_ptr<Bins> m_bins;
    long m_count = 0;
    double m_min = std::numeric_limits<double>::quiet_NaN();
    double m_max = std::numeric_limits<double>::quiet_NaN();
};

}  // namespace vrths
