#pragma once
// Step-response figures of a sampled response x_k = x(k T_s) to a step of
// the reference applied at sample k_s: rise time t_r [s], overshoot M_p [%],
// settling time t_s [s] and steady-state error e_ss [m], by the textbook
// definitions on the response's own final value x_f, as docs/MODEL.md
// section 9 ("A step") states them. A response that does not move has no
// scale: t_r, M_p and t_s are NaN (metrics.json writes null), t_r also when
// the response never reaches 0.9 of its change.

#include <cstddef>
#include <vector>

#include "models/Json.h"

namespace vrths {

struct StepResponse {
    double riseTime = 0;          ///< t_r, 10-90 % [s]
    double overshootPercent = 0;  ///< M_p [%]
    double settlingTime = 0;      ///< t_s, the band around x_f [s]
    double steadyStateError = 0;  ///< e_ss = target - x_f [m]
    double finalValue = 0;        ///< x_f [m]
};

/// The figures of x (sampled at Ts [s]) for a step to `target` applied at
/// sample stepSample; band is the settling band's half-width relative to
/// x_f - x_0. Throws std::invalid_argument when no sample is at or after
/// stepSample or Ts is not positive.
StepResponse stepResponse(const std::vector<double>& x, double Ts, size_t stepSample, double target,
                          double band = 0.02);

/// stepResponse of x_m to the step of the reference x_r: the step at the
/// first sample where x_r differs from x_r[0] (0 when none does), to x_r
/// there.
StepResponse stepResponseToReference(const std::vector<double>& xm, const std::vector<double>& xr, double Ts,
                                     double band = 0.02);

/// metrics.json's `step` object: rise_time_s, overshoot_percent,
/// settling_time_s, steady_state_error_m, final_value_m (NaN written as null).
JsonObject stepJson(const StepResponse& s);

}  // namespace vrths
