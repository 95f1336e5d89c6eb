#include "Parameters.h"

#include <cmath>
#include <sstream>

#include "SafetyParams.h"

namespace vrths {

namespace {

ParamSpec real(const std::string& key, const std::string& def, const std::string& unit,
               const std::string& help, ParamCheck check = ParamCheck::Positive) {
    ParamSpec s;
    s.key = key;
    s.type = ParamType::Real;
    s.defaultValue = def;
    s.unit = unit;
    s.help = help;
    s.check = check;
    return s;
}

ParamSpec list(const std::string& key, const std::string& def, const std::string& unit,
               const std::string& help, ParamCheck check) {
    ParamSpec s = real(key, def, unit, help, check);
    s.type = ParamType::RealList;
    return s;
}

ParamSpec choice(const std::string& key, const std::string& def, std::vector<std::string> choices,
                 const std::string& help) {
    ParamSpec s;
    s.key = key;
    s.type = ParamType::Choice;
    s.defaultValue = def;
    s.unit = "-";
    s.help = help;
    s.choices = std::move(choices);
    return s;
}

ParamSpec integer(const std::string& key, const std::string& def, const std::string& unit,
                  const std::string& help, ParamCheck check) {
    ParamSpec s = real(key, def, unit, help, check);
    s.type = ParamType::Int;
    return s;
}

std::string joinList(const std::vector<double>& v) {
    std::ostringstream os;
    os.precision(12);
    for (size_t i = 0; i < v.size(); ++i) os << (i ? "," : "") << v[i];
    return os.str();
}

}  // namespace

std::vector<ParamSpec> builtinParameterSpecs() {
    ParamSpec controller;
    controller.key = "controller";
    controller.type = ParamType::Text;
    controller.defaultValue = "none";
    controller.unit = "-";
    controller.help = "table controller, by registry name (vrths controllers lists them)";
    controller.check = ParamCheck::NonEmpty;
    std::vector<ParamSpec> specs{
        controller,
        choice("engine", "simbody", {"simbody", "reference"},
               "plant engine: Simbody multibody system or the Eigen reference model"),
        choice("specimen", "on", {"on", "off"}, "vehicle specimen on the platen (off: bare table)"),
        real("table.valve_gain", "0.0024", "m^2/s/sqrt(Pa*m^3/kg)/m",
             "lumped servo-valve gain C_d*w*k_sv (Tab. 2)"),
        real("table.kp", "0.25", "-", "inner proportional loop gain k_p (Tab. 2)"),
        real("table.supply_pressure", "2.7e7", "Pa", "supply pressure p_s (270 bar, Tab. 2)"),
        real("table.oil_density", "860", "kg/m^3", "hydraulic oil density rho (Tab. 2)"),
        real("table.piston_area", "3.225e-3", "m^2", "piston area A_p (3225 mm^2, Tab. 2)"),
        real("table.leakage", "2.87e-10", "m^3/(s*Pa)", "total leakage coefficient C_tl (Tab. 2)",
             ParamCheck::NonNegative),
        real("table.volume", "1.116e-3", "m^3", "actuator volume V_t (1.116 L, Tab. 2)"),
        real("table.bulk_modulus", "7.8e8", "Pa", "effective bulk modulus beta_e (Tab. 2)"),
        real("table.platen_mass", "578.57", "kg", "platen mass m_t (implied by Eq. 5)"),
        real("vehicle.wheel_mass", "633.5", "kg", "wheel-set mass m_w, fixed on the platen (Tab. 1)",
             ParamCheck::NonNegative),
        list("vehicle.masses", "514,4223.25", "kg",
             "sprung masses from the wheel set upward (Tab. 1: bogie, car body)", ParamCheck::Positive),
        list("vehicle.stiffnesses", "886000,112500", "N/m",
             "suspension stiffness below each mass (Tab. 1: primary, secondary)", ParamCheck::NonNegative),
        list("vehicle.dampings", "10000,5000", "N*s/m",
             "suspension damping below each mass (Tab. 1: primary, secondary)", ParamCheck::NonNegative),
        real("control.rate_hz", "1000", "Hz", "control sample rate (zero-order-held commands)"),
        choice("sensors.noise", "on", {"on", "off"}, "add seeded Gaussian sensor noise"),
        real("sensors.displacement_rms", "1e-5", "m", "platen displacement sensor noise RMS",
             ParamCheck::NonNegative),
        real("sensors.acceleration_rms", "0.01", "m/s^2", "accelerometer noise RMS", ParamCheck::NonNegative),
        real("sensors.force_rms", "20", "N", "actuator load-cell noise RMS", ParamCheck::NonNegative),
        integer("run.seed", "1", "-", "seed of every random generator of a run", ParamCheck::NonNegative),
        real("chirp.f0", "0.1", "Hz", "chirp start frequency", ParamCheck::NonNegative),
        real("chirp.f1", "5", "Hz", "chirp end frequency (must exceed chirp.f0)"),
        real("chirp.duration", "20", "s", "chirp duration T"),
        real("chirp.amplitude", "0.005", "m", "chirp amplitude A (chosen: 5 mm)"),
        integer("chirp.repeat", "1", "-",
                "sweeps of the chirp back to back: a run lasts chirp.repeat x chirp.duration (soaks)",
                ParamCheck::Positive),
        choice("simbody.integrator", "rk-merson", {"rk-merson", "rk3", "rk2", "cpodes"},
               "Simbody integrator"),
        real("simbody.accuracy", "3e-6", "-",
             "Simbody integrator accuracy (relative); chosen: RK-Merson takes one step per 1 ms sample on "
             "the drc "
             "chirp, which stays within 6e-6 of its peak of a 1e-10 run"),
        integer("reference.substeps", "4", "-",
                "fixed RK4 steps per control sample (reference engine); chosen: 1e-8 of the peak of a "
                "100-step run",
                ParamCheck::Positive),
        real("metrics.max_lag", "0.25", "s", "largest lag searched for the J1 time delay"),
        real("metrics.window", "0", "s",
             "chirp runs: also evaluate J1-J3 and the mean positions over windows of this length "
             "(metrics.json windows; 0: none)",
             ParamCheck::NonNegative),
        choice("metrics.keep_series", "on", {"on", "off"},
               "off: a chirp run holds only the current metrics.window of rows in memory (long runs; "
               "timeseries.csv still gets every row; the whole-run J1, FEI and tracking indicator are "
               "then not evaluated)"),
    };
    // limits.*, faults.*, spread.* (SafetyParams.h).
    for (ParamSpec& s : safetyParameterSpecs()) specs.push_back(std::move(s));
    return specs;
}

std::vector<std::string> VehicleParams::massNames() const {
    if (masses.size() == 2) return {"bogie", "carbody"};
    std::vector<std::string> names;
    for (size_t i = 0; i < masses.size(); ++i) names.push_back("mass" + std::to_string(i + 1));
    return names;
}

PlantParams PlantParams::fromConfig(const Config& cfg) {
    PlantParams p;
    TableParams& t = p.table;
    t.valveGain = cfg.getReal("table.valve_gain");
    t.kp = cfg.getReal("table.kp");
    t.supplyPressure = cfg.getReal("table.supply_pressure");
    t.oilDensity = cfg.getReal("table.oil_density");
    t.pistonArea = cfg.getReal("table.piston_area");
    t.leakage = cfg.getReal("table.leakage");
    t.volume = cfg.getReal("table.volume");
    t.bulkModulus = cfg.getReal("table.bulk_modulus");
    t.platenMass = cfg.getReal("table.platen_mass");
    p.specimen = cfg.getFlag("specimen");
    VehicleParams& v = p.vehicle;
    v.wheelMass = cfg.getReal("vehicle.wheel_mass");
    v.masses = cfg.getRealList("vehicle.masses");
    v.stiffnesses = cfg.getRealList("vehicle.stiffnesses");
    v.dampings = cfg.getRealList("vehicle.dampings");
    if (v.masses.empty())
        throw ConfigError("vehicle.masses", cfg.getString("vehicle.masses"),
                          "the vehicle chain needs at least one mass");
    const auto sameLength = [&](const char* key, const std::vector<double>& l) {
        if (l.size() != v.masses.size())
            throw ConfigError(key, cfg.getString(key),
                              "has " + std::to_string(l.size()) + " element(s) but vehicle.masses has " +
                                  std::to_string(v.masses.size()));
    };
    sameLength("vehicle.stiffnesses", v.stiffnesses);
    sameLength("vehicle.dampings", v.dampings);
    for (size_t i = 0; i < v.masses.size(); ++i)
        if (!(v.stiffnesses[i] > 0 || v.dampings[i] > 0))
            throw ConfigError("vehicle.stiffnesses", joinList(v.stiffnesses),
                              "suspension " + std::to_string(i + 1) +
                                  " has neither stiffness nor damping (the mass would float free)");
    return p;
}

double ChirpParams::at(double t) const {
    constexpr double pi = 3.14159265358979323846;
    if (t < 0 || t > duration * repeat) return 0.0;
    // Sweep j covers (jT, (j+1)T]: its last sample is the sweep's end, the
    // next one the start of the next sweep (chirp.repeat).
    if (t > duration) t -= duration * (std::ceil(t / duration) - 1.0);
    return amplitude * std::sin(2 * pi * (f0 * t + (f1 - f0) * t * t / (2 * duration)));
}

ChirpParams ChirpParams::fromConfig(const Config& cfg) {
    ChirpParams c;
    c.f0 = cfg.getReal("chirp.f0");
    c.f1 = cfg.getReal("chirp.f1");
    c.duration = cfg.getReal("chirp.duration");
    c.amplitude = cfg.getReal("chirp.amplitude");
    c.repeat = cfg.getInt("chirp.repeat");
    if (!(c.f1 > c.f0))
        throw ConfigError("chirp.f1", cfg.getString("chirp.f1"),
                          "must exceed chirp.f0 = " + cfg.getString("chirp.f0"));
    return c;
}

SensorParams SensorParams::fromConfig(const Config& cfg) {
    SensorParams s;
    s.noise = cfg.getFlag("sensors.noise");
    s.displacementRms = cfg.getReal("sensors.displacement_rms");
    s.accelerationRms = cfg.getReal("sensors.acceleration_rms");
    s.forceRms = cfg.getReal("sensors.force_rms");
    return s;
}

EngineParams EngineParams::fromConfig(const Config& cfg) {
    EngineParams e;
    e.engine = cfg.getString("engine");
    e.rateHz = cfg.getReal("control.rate_hz");
    e.integrator = cfg.getString("simbody.integrator");
    e.accuracy = cfg.getReal("simbody.accuracy");
    e.substeps = cfg.getInt("reference.substeps");
    return e;
}

}  // namespace vrths
