#include "StepMetrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace vrths {

StepResponse stepResponse(const std::vector<double>& x, double Ts, size_t stepSample, double target,
                          double band) {
    if (!(Ts > 0)) throw std::invalid_argument("step response: the sample period must be positive");
    if (stepSample >= x.size()) throw std::invalid_argument("step response: no sample after the step");
    const size_t n = x.size();
    const double x0 = x[stepSample > 0 ? stepSample - 1 : 0];
    const size_t tail = std::max<size_t>(1, (n - stepSample) / 10);
    double sum = 0;
    for (size_t k = n - tail; k < n; ++k) sum += x[k];
    StepResponse s;
    s.finalValue = sum / double(tail);
    s.steadyStateError = target - s.finalValue;
    const double change = s.finalValue - x0;
    if (!(std::abs(change) > 0) || !std::isfinite(change)) {
        s.riseTime = s.overshootPercent = s.settlingTime = NAN;
        return s;
    }
    const auto r = [&](size_t k) { return (x[k] - x0) / change; };
    const auto time = [&](double k) { return (k - double(stepSample)) * Ts; };
    // The first time r reaches `level`, between the sample before and the one at.
    const auto firstReach = [&](double level) {
        for (size_t k = stepSample; k < n; ++k) {
            if (r(k) < level) continue;
            const double before = k > stepSample ? r(k - 1) : 0.0;  // r = 0 before the step
            return time(double(k) - 1.0 + (level - before) / (r(k) - before));
        }
        return double(NAN);
    };
    s.riseTime = firstReach(0.9) - firstReach(0.1);
    double peak = -HUGE_VAL;
    for (size_t k = stepSample; k < n; ++k) peak = std::max(peak, r(k));
    s.overshootPercent = 100.0 * std::max(0.0, peak - 1.0);
    size_t last = n;  // the last sample outside the band
    for (size_t k = n; k-- > stepSample;)
        if (std::abs(r(k) - 1.0) > band) {
            last = k;
            break;
        }
    if (last == n) {
        s.settlingTime = 0;
    } else if (last == n - 1) {
        s.settlingTime = NAN;
    } else {
        // Where r crosses the edge of the band it leaves from.
        const double edge = r(last) > 1.0 ? 1.0 + band : 1.0 - band;
        s.settlingTime = time(double(last) + (r(last) - edge) / (r(last) - r(last + 1)));
    }
    return s;
}

StepResponse stepResponseToReference(const std::vector<double>& xm, const std::vector<double>& xr, double Ts,
                                     double band) {
    if (xr.empty() || xm.size() != xr.size())
        throw std::invalid_argument("step response: the response and the reference differ in length");
    size_t k = 0;
    while (k < xr.size() && xr[k] == xr[0]) ++k;
    if (k == xr.size()) k = 0;
    return stepResponse(xm, Ts, k, xr[k], band);
}

JsonObject stepJson(const StepResponse& s) {
    JsonObject o;
    o.set("rise_time_s", s.riseTime).set("overshoot_percent", s.overshootPercent);
    o.set("settling_time_s", s.settlingTime).set("steady_state_error_m", s.steadyStateError);
    o.set("final_value_m", s.finalValue);
    return o;
}

}  // namespace vrths
