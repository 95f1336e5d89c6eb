#pragma once
// The engines of the car on its tables (docs/MODEL.md section 14), behind
// runEngine, runStandardEngine and runSampledStandardEngine when the
// plant's specimen is the car: the loop is a MultiChannelController's of
// plant.tables channels, with carColumns().
//   simbody:   SimbodyPlant (every specimen: runSimbodyEngine) / SimbodyStandardPlant
//   reference: CarReferenceModel / CarStandardModel, fixed-step RK4
//   standard-sampled: ideal tables under the RTHS substructure (below)

#include "Engines.h"

namespace vrths {

EngineStats runCarReferenceEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                  long lastSample);
EngineStats runCarStandardEngine(const EngineParams& engine, const PlantParams& plant,
                                 const StandardVbiSetup& setup, SampledLoop& loop, long lastSample);
/// Ideal tables under the RTHS substructure (CarSubstructure): each platen
/// moves linearly from its position at t_k to the target x_r,j[k] over
/// [t_k, t_k+1], the car integrated on them (RK4, engine.substeps); each
/// table's measured acceleration is the backward second difference of its
/// positions, and its load cell reads F_s,j = m_t a_j + F_L,j with
/// F_L,j = sum over its wheel sets of (m_w a_j + F1_i) (the car's true F1
/// at t_k), so that the substructure's F_s - m_t a is that table's
/// interface force.
EngineStats runCarSampledStandardEngine(const EngineParams& engine, const PlantParams& plant,
                                        SampledLoop& loop, long lastSample);

}  // namespace vrths
