#include "SafetyParams.h"

#include <utility>

#include "TableScale.h"

namespace vrths {

namespace {

constexpr NamedValue<StuckSensor> kStuckSensors[] = {
    {StuckSensor::None, "none"},
    {StuckSensor::Displacement, "displacement"},
    {StuckSensor::Acceleration, "acceleration"},
    {StuckSensor::Force, "force"},
    {StuckSensor::SpecimenAcceleration, "specimen_acceleration"}};

const UpperBound kProbability{1, false, "must be in [0, 1]"};
const UpperBound kSpread{1, true, "must be in [0, 1)"};
// A delay line longer than this is a typo, not a fault.
const UpperBound kMaxDelay{1000000, false, "must be <= 1000000"};

}  // namespace

const ParamList<LimitParams>& LimitParams::params() {
    using L = LimitParams;
    constexpr auto nonNegative = ParamCheck::NonNegative;
    static const auto list =
        ParamList<L>()
            .real("limits.stroke", &L::stroke, "m",
                  "interlock: |x_table| stroke limit, 0 = off (chosen: +-100 mm actuator stroke, 20x the "
                  "chirp)",
                  nonNegative)
            .real("limits.velocity", &L::velocity, "m/s",
                  "interlock: |v_table| limit, 0 = off (chosen: a typical rated table velocity; chirp peak "
                  "0.19)",
                  nonNegative)
            .real("limits.force", &L::force, "N",
                  "interlock: |F_actuator| limit of each table, times table.scale, 0 = off (chosen: 80 % of "
                  "the rating A_p*p_s = 87.1 kN)",
                  nonNegative)
            .real("limits.pressure", &L::pressure, "Pa",
                  "interlock: |p_load| limit, 0 = off (chosen: 90 % of the supply pressure 2.7e7 Pa)",
                  nonNegative)
            .real("limits.tracking_error", &L::trackingError, "m",
                  "interlock: |x_table - x_ref| limit, 0 = off (chosen: 4x the chirp amplitude, 3x none's "
                  "error)",
                  nonNegative)
            .real("limits.specimen_acceleration", &L::specimenAcceleration, "m/s^2",
                  "interlock: |a| of each sprung mass limit, 0 = off (chosen: ~5 g; chirp peak 8.1 m/s^2)",
                  nonNegative)
            .integer(
                "limits.valve_saturation_samples", &L::valveSaturationSamples, "-",
                "interlock: trips after more than this many consecutive samples with the valve clamped, 0 = "
                "off (chosen: 20 ms at 1 kHz)",
                nonNegative);
    return list;
}

const ParamList<FaultParams>& FaultParams::params() {
    using F = FaultParams;
    constexpr auto nonNegative = ParamCheck::NonNegative, positive = ParamCheck::Positive;
    // Fault injection (all off by default).
    static const auto list =
        ParamList<F>()
            .real("faults.noise_scale", &F::noiseScale, "-",
                  "fault: factor on every sensors.*_rms (when sensors.noise on)", nonNegative)
            .integer(
                "faults.adc_bits", &F::adcBits, "bits",
                "fault: ADC resolution of every sensor channel, 0 = ideal (steps 2R/2^bits, clipped at +-R)",
                nonNegative, {30, false, "must be <= 30"})
            .real("faults.adc_displacement_range", &F::adcDisplacementRange, "m",
                  "fault: ADC range +-R of the displacement channel", positive)
            .real("faults.adc_acceleration_range", &F::adcAccelerationRange, "m/s^2",
                  "fault: ADC range +-R of the accelerometers (+-10 g)", positive)
            .real("faults.adc_force_range", &F::adcForceRange, "N",
                  "fault: ADC range +-R of the load cell (100 kN)", positive)
            .real("faults.drop_probability", &F::dropProbability, "-",
                  "fault: probability a sample's readings are lost (last good readings held; seeded)",
                  nonNegative, kProbability)
            .choice("faults.stuck_sensor", &F::stuckSensor, kStuckSensors,
                    "fault: this sensor channel freezes at its reading at faults.stuck_time")
            .real("faults.stuck_time", &F::stuckTime, "s",
                  "fault: time from which faults.stuck_sensor is frozen", nonNegative)
            .integer("faults.delay_samples", &F::delaySamples, "samples",
                     "fault: extra loop delay, u[k-d] applied at t_k", nonNegative, kMaxDelay)
            .real("faults.overrun_probability", &F::overrunProbability, "-",
                  "fault: probability an update overruns its period (command late, next updates missed; "
                  "seeded)",
                  nonNegative, kProbability)
            .integer("faults.overrun_samples", &F::overrunSamples, "samples",
                     "fault: how many samples an overrunning update's command is late", positive, kMaxDelay);
    return list;
}

const ParamList<SpreadParams>& SpreadParams::params() {
    using S = SpreadParams;
    constexpr auto nonNegative = ParamCheck::NonNegative;
    // Plant-parameter spreads of `vrths robustness`: relative half-widths of
    // uniform draws nominal*(1 + s*U(-1,1)), 0 <= s < 1. The table's four are
    // Eq. 13's: the benchmark's actuator draws its own (fromConfig).
    static const auto list =
        ParamList<S>()
            .real("spread.bulk_modulus", &S::bulkModulus, "-",
                  "robustness: spread of table.bulk_modulus (chosen: entrained air and temperature)",
                  nonNegative, kSpread)
            .real("spread.platen_mass", &S::platenMass, "-",
                  "robustness: spread of table.platen_mass (chosen: fixtures; Tab. 2 does not list it)",
                  nonNegative, kSpread)
            .real("spread.leakage", &S::leakage, "-",
                  "robustness: spread of table.leakage (chosen: seal wear, least known)", nonNegative,
                  kSpread)
            .real("spread.valve_gain", &S::valveGain, "-",
                  "robustness: spread of table.valve_gain (chosen: spool wear, oil temperature)", nonNegative,
                  kSpread)
            .real(
                "spread.vehicle_masses", &S::vehicleMasses, "-",
                "robustness: spread of each vehicle.masses element and vehicle.wheel_mass (chosen: payload)",
                nonNegative, kSpread)
            .real("spread.vehicle_stiffnesses", &S::vehicleStiffnesses, "-",
                  "robustness: spread of each vehicle.stiffnesses element (chosen: suspension tolerances)",
                  nonNegative, kSpread)
            .real("spread.vehicle_dampings", &S::vehicleDampings, "-",
                  "robustness: spread of each vehicle.dampings element", nonNegative, kSpread);
    return list;
}

LimitParams LimitParams::disabled() { return {0, 0, 0, 0, 0, 0, 0}; }

LimitParams LimitParams::fromConfig(const Config& cfg) {
    LimitParams l = params().read(cfg);
    // A table table.scale times Tab. 2's has that much more force (Parameters.h).
    l.force *= tableScale(cfg);
    return l;
}

FaultParams FaultParams::fromConfig(const Config& cfg) { return params().read(cfg); }

SpreadParams SpreadParams::fromConfig(const Config& cfg) {
    const SpreadParams s = params().read(cfg);
    // The benchmark's actuator has no Eq. 13 table to spread: its draws are
    // its own (beta1, beta2, a3 normal); the vehicle's spreads still apply.
    if (cfg.getString("actuator.model") == "benchmark") {
        const SpreadParams defaults;
        for (const auto& [key, field] : {std::pair{"spread.bulk_modulus", &SpreadParams::bulkModulus},
                                         {"spread.platen_mass", &SpreadParams::platenMass},
                                         {"spread.leakage", &SpreadParams::leakage},
                                         {"spread.valve_gain", &SpreadParams::valveGain}})
            if (s.*field != defaults.*field)
                throw ConfigError(key, cfg.getString(key),
                                  "spreads Eq. 13's table, which actuator.model = benchmark does not have "
                                  "(its draws are benchmark.beta1, beta2, a3 + sigma N(0, 1))");
    }
    return s;
}

}  // namespace vrths
