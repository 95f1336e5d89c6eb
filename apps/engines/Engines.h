#pragma once
// The two plant engines behind every run command (--engine simbody|reference).
// Both run samples k = 0..lastSample of the SampledLoop at t_k = k*T_s on a
// plant starting at rest, holding u[k] over [t_k, t_{k+1}).
//   simbody:   SimbodyPlant + SimbodySampledLoopHandler, TimeStepper with
//              the chosen error-controlled integrator (simbody.integrator,
//              simbody.accuracy).
//   reference: ReferenceModel, fixed-step RK4 with reference.substeps steps
//              per sample.
// A run ends early when the sampled loop asks to stop (an interlock tripped,
// a non-finite plant quantity or command, SIGINT/SIGTERM: SampledLoop.h) or
// the integrator cannot proceed (reported to the loop as
// numerical.integrator). Every sample recorded up to then is kept; the
// status is the loop's: "interlock" or "interrupted", with the reason.

#include <string>

#include "bridge/BridgeParams.h"
#include "bridge/TrackIrregularity.h"
#include "bridge/VbiParams.h"
#include "controllers/loop/SampledLoop.h"
#include "models/Parameters.h"

namespace vrths {

struct EngineStats {
    std::string engine;
    RunStatus status = RunStatus::Ok;  ///< Ok, Interlock, Interrupted (SampledLoop::stop()), Failed
    std::string message;               ///< why it stopped, when not ok
    long steps = 0;                    ///< integrator steps taken
    long realizations = 0;             ///< Simbody realizations / RK4 derivative evaluations
    long clampedEvaluations = 0;       ///< derivative evaluations with the valve clamped
    double simulatedTime = 0;          ///< time reached [s]
    double wallSeconds = 0;
};

/// The plant runs on `engine`: the specimen (models/Specimen.h's
/// description: the quarter vehicle, the car, the bare table) on its
/// plant.numTables() tables (a loop with as many channels and the
/// specimen's columns, apps/runs specimenColumns).
EngineStats runEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                      long lastSample);

/// What the standard vehicle-bridge model needs beside the vehicle.
struct StandardVbiSetup {
    BridgeParams bridge;
    VbiParams vbi;
    TrackIrregularityParams irregularity;
};

/// The standard RTHS model (table transfer function 1): the vehicle on the
/// bridge as one continuous system, sampled at k*T_s for recording (the
/// loop's commands are ignored). simbody: SimbodyStandardPlant;
/// reference: StandardVbiModel with RK4.
EngineStats runStandardEngine(const EngineParams& engine, const PlantParams& plant,
                              const StandardVbiSetup& setup, SampledLoop& loop, long lastSample);

EngineStats runSimbodyEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                             long lastSample);
EngineStats runReferenceEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                               long lastSample);

}  // namespace vrths
