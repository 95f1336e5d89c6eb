#pragma once
// The one sample loop of the Eigen engines: the reference engine (the
// ReferenceModel of any specimen on its tables), the Eigen
// standard model (StandardVbiModel, any specimen) and standard-sampled
// (the specimen on ideal tables), each a FixedStepPlant.
//
// Timing, at t_k = k T_s for k = 0..lastSample (the plant starts at rest):
//   1. the plant reports its quantities at t_k (sample), the commands held
//      over [t_k-1, t_k) given (zero before the first sample);
//   2. SampledLoop::onSample(k, ...) records the row and holds u[k];
//   3. the run ends at t_k when the loop asked to stop (interlock, stop
//      request), when the plant's state is not finite, or at lastSample;
//   4. else the plant advances to t_k+1 with `substeps` RK4 steps
//      (models/Rk4.h) holding u[k].
// A numerical failure ends the run as in every engine (docs/SAFETY.md,
// "Numerical failure"): status interlock (exit 3), the message
// "numerical.<reason>: <what> at t = <t> s". numerical.non_finite: a NaN or
// Inf in a plant quantity (the loop's own check names the column, that row
// recorded) or in a state variable no quantity shows ("state"); an
// exception from the model: numerical.integrator at the sample it advanced
// from. Every sample recorded up to then is kept.

#include <string>
#include <vector>

#include "EngineLoop.h"

namespace vrths {

/// A plant integrated with fixed steps between the loop's samples.
class FixedStepPlant {
public:
    virtual ~FixedStepPlant() = default;
    /// The plant's quantities at sample k, t = k T_s, into s (reused from
    /// sample to sample: every field the plant reports is written), with
    /// `held` the commands held since the last sample (one per table).
    virtual void sample(long k, double t, const std::vector<double>& held, PlantSample& s) = 0;
    /// Advances the state from t to t + h with `substeps` RK4 steps, the
    /// commands u (one per table) held; returns the derivative evaluations
    /// with a valve clamped (0 for an ideal table).
    virtual long advance(double t, double h, long substeps, const std::vector<double>& u) = 0;
    /// Whether every state variable is finite.
    virtual bool finite() const = 0;
};

/// Runs samples 0..lastSample of `loop` on `plant` (timing above), T_s =
/// engine.samplePeriod(), `substeps` RK4 steps per sample; stats.engine =
/// `engine`, its wall time from `start` (the plant's construction counts).
EngineStats runFixedStepLoop(FixedStepPlant& plant, const std::string& engine, double Ts, long substeps,
                             SampledLoop& loop, long lastSample, EngineClock::time_point start);

/// Whether the n values at x are finite.
bool allFinite(const double* x, size_t n);

}  // namespace vrths
