#pragma once
// The standard RTHS model with the sampled coupling (`--controller
// standard-sampled`, reference engine), for any specimen on its tables:
// each table's transfer function is 1 but the numerical substructure is the
// RTHS one (the modal bridge advanced per sample, the targets y(t_k+1) sent
// at t_k). A rigid platen cannot follow a piecewise-constant reference, so
// each ideal table moves its platen linearly from y_j(t_k) to its target
// over [t_k, t_k+1] (a causal interpolation: the target is known at t_k),
// the wheel sets riding on it, and the specimen (models/SpecimenDynamics)
// is integrated on them by RK4 (engine.substeps steps per sample). Each
// table's measured acceleration is the backward second difference
// a_j = (y_k - 2 y_k-1 + y_k-2)/T^2 (the impulses of a piecewise-linear
// motion, spread over a sample; 0 for k < 2), its load cell reads
//   F_s,j = m_t a_j + sum over its wheel sets of (m_w a_j + F_i)
// (F_i the forces of the elements above wheel set i at t_k, upward on the
// body), so that F_s,j - m_t a_j is the table's interface force; the
// specimen's accelerations are its true ones. Compared with the
// continuously coupled standard model this isolates the error of the
// sampled coupling itself.

#include "Engines.h"

namespace vrths {

EngineStats runSampledStandardEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                     long lastSample);

}  // namespace vrths
