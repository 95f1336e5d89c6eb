#include "SafetyParams.h"

namespace vrths {

namespace {

ParamSpec spec(const std::string& key, ParamType type, const std::string& def, const std::string& unit,
               const std::string& help, ParamCheck check = ParamCheck::NonNegative) {
    ParamSpec s;
    s.key = key;
    s.type = type;
    s.defaultValue = def;
    s.unit = unit;
    s.help = help;
    s.check = check;
    return s;
}

ParamSpec real(const std::string& key, const std::string& def, const std::string& unit,
               const std::string& help, ParamCheck check = ParamCheck::NonNegative) {
    return spec(key, ParamType::Real, def, unit, help, check);
}

ParamSpec integer(const std::string& key, const std::string& def, const std::string& unit,
                  const std::string& help, ParamCheck check = ParamCheck::NonNegative) {
    return spec(key, ParamType::Int, def, unit, help, check);
}

/// A value in [0, 1] (probabilities), or [0, 1) when open.
double fraction(const Config& cfg, const std::string& key, bool open) {
    const double v = cfg.getReal(key);
    if (v < 0 || v > 1 || (open && v >= 1))
        throw ConfigError(key, cfg.getString(key), open ? "must be in [0, 1)" : "must be in [0, 1]");
    return v;
}

}  // namespace

std::vector<ParamSpec> safetyParameterSpecs() {
    ParamSpec stuck;
    stuck.key = "faults.stuck_sensor";
    stuck.type = ParamType::Choice;
    stuck.defaultValue = "none";
    stuck.unit = "-";
    stuck.help = "fault: this sensor channel freezes at its reading at faults.stuck_time";
    stuck.choices = {"none", "displacement", "acceleration", "force", "specimen_acceleration"};
    return {
        // Limit detectors on the true plant quantities; 0 disables a limit.
        real("limits.stroke", "0.1", "m",
             "interlock: |x_table| stroke limit, 0 = off (chosen: +-100 mm actuator stroke, 20x the chirp)"),
        real("limits.velocity", "0.5", "m/s",
             "interlock: |v_table| limit, 0 = off (chosen: a typical rated table velocity; chirp peak 0.19)"),
        real("limits.force", "70000", "N",
             "interlock: |F_actuator| limit, 0 = off (chosen: 80 % of the rating A_p*p_s = 87.1 kN)"),
        real("limits.pressure", "2.43e7", "Pa",
             "interlock: |p_load| limit, 0 = off (chosen: 90 % of the supply pressure 2.7e7 Pa)"),
        real("limits.tracking_error", "0.02", "m",
             "interlock: |x_table - x_ref| limit, 0 = off (chosen: 4x the chirp amplitude, 3x none's error)"),
        real("limits.specimen_acceleration", "50", "m/s^2",
             "interlock: |a| of each sprung mass limit, 0 = off (chosen: ~5 g; chirp peak 8.1 m/s^2)"),
        integer("limits.valve_saturation_samples", "20", "-",
                "interlock: trips after more than this many consecutive samples with the valve clamped, 0 = "
                "off (chosen: 20 ms at 1 kHz)"),
        // Fault injection (all off by default).
        real("faults.noise_scale", "1", "-", "fault: factor on every sensors.*_rms (when sensors.noise on)"),
        integer("faults.adc_bits", "0", "bits",
                "fault: ADC resolution of every sensor channel, 0 = ideal (steps 2R/2^bits, clipped at +-R)"),
        real("faults.adc_displacement_range", "0.1", "m", "fault: ADC range +-R of the displacement channel",
             ParamCheck::Positive),
        real("faults.adc_acceleration_range", "98.1", "m/s^2",
             "fault: ADC range +-R of the accelerometers (+-10 g)", ParamCheck::Positive),
        real("faults.adc_force_range", "1e5", "N", "fault: ADC range +-R of the load cell (100 kN)",
             ParamCheck::Positive),
        real("faults.drop_probability", "0", "-",
             "fault: probability a sample's readings are lost (last good readings held; seeded)"),
        stuck,
        real("faults.stuck_time", "0", "s", "fault: time from which faults.stuck_sensor is frozen"),
        integer("faults.delay_samples", "0", "samples", "fault: extra loop delay, u[k-d] applied at t_k"),
        real("faults.overrun_probability", "0", "-",
             "fault: probability an update overruns its period (command late, next updates missed; seeded)"),
        integer("faults.overrun_samples", "1", "samples",
                "fault: how many samples an overrunning update's command is late", ParamCheck::Positive),
        // Plant-parameter spreads of `vrths robustness`: relative half-widths
        // of uniform draws nominal*(1 + s*U(-1,1)), 0 <= s < 1.
        real("spread.bulk_modulus", "0.2", "-",
             "robustness: spread of table.bulk_modulus (chosen: entrained air and temperature)"),
        real("spread.platen_mass", "0.1", "-",
             "robustness: spread of table.platen_mass (chosen: fixtures; Tab. 2 does not list it)"),
        real("spread.leakage", "0.5", "-",
             "robustness: spread of table.leakage (chosen: seal wear, least known)"),
        real("spread.valve_gain", "0.2", "-",
             "robustness: spread of table.valve_gain (chosen: spool wear, oil temperature)"),
        real("spread.vehicle_masses", "0.1", "-",
             "robustness: spread of each vehicle.masses element and vehicle.wheel_mass (chosen: payload)"),
        real("spread.vehicle_stiffnesses", "0.2", "-",
             "robustness: spread of each vehicle.stiffnesses element (chosen: suspension tolerances)"),
        real("spread.vehicle_dampings", "0", "-", "robustness: spread of each vehicle.dampings element"),
    };
}

LimitParams LimitParams::disabled() {
    LimitParams l;
    l.stroke = l.velocity = l.force = l.pressure = l.trackingError = l.specimenAcceleration = 0;
    l.valveSaturationSamples = 0;
    return l;
}

LimitParams LimitParams::fromConfig(const Config& cfg) {
    LimitParams l;
    l.stroke = cfg.getReal("limits.stroke");
    l.velocity = cfg.getReal("limits.velocity");
    l.force = cfg.getReal("limits.force");
    l.pressure = cfg.getReal("limits.pressure");
    l.trackingError = cfg.getReal("limits.tracking_error");
    l.specimenAcceleration = cfg.getReal("limits.specimen_acceleration");
    l.valveSaturationSamples = cfg.getInt("limits.valve_saturation_samples");
    return l;
}

FaultParams FaultParams::fromConfig(const Config& cfg) {
    FaultParams f;
    f.noiseScale = cfg.getReal("faults.noise_scale");
    const long bits = cfg.getInt("faults.adc_bits");
    if (bits > 30) throw ConfigError("faults.adc_bits", cfg.getString("faults.adc_bits"), "must be <= 30");
    f.adcBits = int(bits);
    f.adcDisplacementRange = cfg.getReal("faults.adc_displacement_range");
    f.adcAccelerationRange = cfg.getReal("faults.adc_acceleration_range");
    f.adcForceRange = cfg.getReal("faults.adc_force_range");
    f.dropProbability = fraction(cfg, "faults.drop_probability", false);
    const std::string& stuck = cfg.getString("faults.stuck_sensor");
    f.stuckSensor = stuck == "displacement"            ? StuckSensor::Displacement
                    : stuck == "acceleration"          ? StuckSensor::Acceleration
                    : stuck == "force"                 ? StuckSensor::Force
                    : stuck == "specimen_acceleration" ? StuckSensor::SpecimenAcceleration
                                                       : StuckSensor::None;
    f.stuckTime = cfg.getReal("faults.stuck_time");
    f.delaySamples = cfg.getInt("faults.delay_samples");
    f.overrunProbability = fraction(cfg, "faults.overrun_probability", false);
    f.overrunSamples = cfg.getInt("faults.overrun_samples");
    const long maxDelay = 1000000;  // a delay line longer than this is a typo, not a fault
    if (f.delaySamples > maxDelay)
        throw ConfigError("faults.delay_samples", cfg.getString("faults.delay_samples"),
                          "must be <= 1000000");
    if (f.overrunSamples > maxDelay)
        throw ConfigError("faults.overrun_samples", cfg.getString("faults.overrun_samples"),
                          "must be <= 1000000");
    return f;
}

SpreadParams SpreadParams::fromConfig(const Config& cfg) {
    SpreadParams s;
    s.bulkModulus = fraction(cfg, "spread.bulk_modulus", true);
    s.platenMass = fraction(cfg, "spread.platen_mass", true);
    s.leakage = fraction(cfg, "spread.leakage", true);
    s.valveGain = fraction(cfg, "spread.valve_gain", true);
    s.vehicleMasses = fraction(cfg, "spread.vehicle_masses", true);
    s.vehicleStiffnesses = fraction(cfg, "spread.vehicle_stiffnesses", true);
    s.vehicleDampings = fraction(cfg, "spread.vehicle_dampings", true);
    return s;
}

}  // namespace vrths
