#pragma once
// The standard RTHS model with the sampled coupling (`--controller
// standard-sampled`, reference engine): the table's transfer function is 1
// but the numerical substructure is the RTHS one (VbiSubstructure: F_I from
// the ideal platen's load cell less its inertia, sampled, the modal bridge
// advanced per sample, the target y(t_k+1) sent at t_k). A rigid platen
// cannot follow a piecewise-constant reference, so the ideal table moves the
// wheel set linearly from y(t_k) to the target over [t_k, t_k+1] (a causal
// interpolation: the target is known at t_k). Its measured acceleration is
// the backward second difference (y_k - 2 y_k-1 + y_k-2)/T^2 (the impulses
// of a piecewise-linear motion, spread over a sample); its load cell reads
// (m_t + m_w) times that acceleration plus the primary suspension's true
// force. Compared with the continuously coupled standard model this
// isolates the error of the sampled coupling itself.

#include "Engines.h"

namespace vrths {

EngineStats runSampledStandardEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                     long lastSample);

}  // namespace vrths
