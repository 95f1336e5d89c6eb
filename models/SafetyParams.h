#pragma once
// Parameters of the reliability and safety features: the limit
// detectors and interlocks (limits.*), fault injection (faults.*) and the
// plant-parameter spreads of `vrths robustness` (spread.*). Plain C++: the
// behaviour lives in controllers/loop/Interlock.h, controllers/loop/Faults.h and
// apps/runs/Robustness.cpp; this file only declares, parses and validates. The
// keys, their defaults and the reasons for them: docs/PARAMETERS.md (limits,
// faults, robustness spreads); what a trip and a fault do: docs/SAFETY.md.
//
// The limits (0 disables one) are checked at every sample on the TRUE plant
// quantities the engine hands to the sampled loop (PlantSample), so that a
// faulty sensor (faults.*) cannot blind them; numerical failure needs no key
// (docs/SAFETY.md). With the default pressure limit the pressure trips
// before the valve saturates (saturation needs |p_L| >= p_s).

#include <string>
#include <vector>

#include "Config.h"
#include "ParamList.h"

namespace vrths {

/// Limit detectors; a threshold of 0 disables that limit.
struct LimitParams {
    double stroke = 0.1;                 // |x_table| [m]
    double velocity = 0.5;               // |v_table| [m/s]
    double force = 70000.0;              // |F_actuator| [N]
    double pressure = 2.43e7;            // |p_load| [Pa]
    double trackingError = 0.02;         // |x_table - x_ref| [m]
    double specimenAcceleration = 50.0;  // |a| of each sprung mass [m/s^2]
    long valveSaturationSamples = 20;    // consecutive clamped samples [-]

    /// Every limit off (the numerical checks stay on).
    static LimitParams disabled();
    static LimitParams fromConfig(const Config& cfg);
    /// The limits.* keys: declarations and reader (SafetyParams.cpp).
    static const ParamList<LimitParams>& params();
};

/// Which sensor channel faults.stuck_sensor freezes.
enum class StuckSensor { None, Displacement, Acceleration, Force, SpecimenAcceleration };

struct FaultParams {
    double noiseScale = 1.0;             // factor on sensors.*_rms [-]
    int adcBits = 0;                     // 0 = ideal [bits]
    double adcDisplacementRange = 0.1;   // +-R [m]
    double adcAccelerationRange = 98.1;  // +-R [m/s^2]
    double adcForceRange = 1e5;          // +-R [N]
    double dropProbability = 0.0;        // [-]
    StuckSensor stuckSensor = StuckSensor::None;
    double stuckTime = 0.0;           // [s]
    long delaySamples = 0;            // [samples]
    double overrunProbability = 0.0;  // [-]
    long overrunSamples = 1;          // [samples]

    /// True when some fault changes the command path (delay or overrun).
    bool commandFaults() const { return delaySamples > 0 || overrunProbability > 0; }
    static FaultParams fromConfig(const Config& cfg);
    /// The faults.* keys: declarations and reader (SafetyParams.cpp).
    static const ParamList<FaultParams>& params();
};

/// Relative half-widths of the uniform plant-parameter draws of `vrths
/// robustness` (and `vrths tune --robust`). The table's four (bulk modulus,
/// platen mass, leakage, valve gain) spread Eq. 13's table only: fromConfig
/// refuses one away from its default with actuator.model = benchmark, whose
/// own draws are normal (apps/runs/Robustness.cpp); the vehicle's apply to
/// either actuator.
struct SpreadParams {
    double bulkModulus = 0.2;
    double platenMass = 0.1;
    double leakage = 0.5;
    double valveGain = 0.2;
    double vehicleMasses = 0.1;
    double vehicleStiffnesses = 0.2;
    double vehicleDampings = 0.0;
    static SpreadParams fromConfig(const Config& cfg);
    /// The spread.* keys: declarations and reader (SafetyParams.cpp).
    static const ParamList<SpreadParams>& params();
};

}  // namespace vrths
