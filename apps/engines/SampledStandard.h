#pragma once
// The standard RTHS model with the sampled coupling (`--controller
// standard-sampled`, reference engine) for any specimen on its tables: each
// table's transfer function is 1 but the numerical substructure is the RTHS
// one. Each ideal platen moves linearly to its target over the sample, the
// specimen integrated on them by RK4 (engine.substeps steps per sample); its
// acceleration is the backward second difference, its load cell the platen's
// and wheel sets' inertia plus the forces of the elements above them, so that
// F_s,j - m_t a_j is the interface force (docs/MODEL.md section 7,
// `standard-sampled`). This isolates the error of the sampled coupling.

#include "Engines.h"

namespace vrths {

EngineStats runSampledStandardEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                     long lastSample);

}  // namespace vrths
