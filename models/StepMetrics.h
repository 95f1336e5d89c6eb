#pragma once
// Step-response figures of a sampled response x_k = x(k T_s) to a step of
// the reference applied at sample k_s (docs/MODEL.md section 9, "A step"),
// the textbook definitions (Ogata, Modern Control Engineering, 5.3) on the
// response's own final value:
//   x_0   the value before the step (x at k_s - 1; x_0 at k_s = 0),
//   x_f   the final value: the mean of the last tenth of the samples from k_s on,
//   r_k   = (x_k - x_0) / (x_f - x_0), the normalized response,
//   t_k   = (k - k_s) T_s, times from the step.
// Rise time t_r [s]: from the first time r reaches 0.1 to the first time it
// reaches 0.9 (each crossing interpolated linearly between its samples).
// Overshoot M_p [%]: 100 max(0, max_k r_k - 1).
// Settling time t_s [s]: the time after which |r - 1| stays within the
// band (0.02: 2 %), interpolated between the last sample outside and the
// next; 0 when no sample from k_s on is outside, NaN when the last one is.
// Steady-state error e_ss [m]: target - x_f (positive: x ends short of the step).
// A response that does not move (x_f = x_0) has no scale: t_r, M_p and t_s
// are NaN (metrics.json writes null), t_r also when r never reaches 0.9.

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
