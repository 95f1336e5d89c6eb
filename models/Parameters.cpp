#include "Parameters.h"

#include <cmath>

#include "SafetyParams.h"
#include "TableScale.h"

namespace vrths {

namespace {

// table.scale: a positive number or `auto` (Config.cpp's check accepts
// `auto` for a real key whose default is `auto`); fromConfig resolves it
// (models/TableScale.h).
ParamSpec autoScaleSpec() {
    ParamSpec s = ParamSpec::real(
        "table.scale", 1.0, "-",
        "each table s times Tab. 2's: A_p, V_t, C_tl, valve gain, m_t and limits.force times s (same Eq. 5, "
        "s times the force); auto: 2 per wheel set on the platen for the car (8, 4, 2 for 1, 2, 4 tables), "
        "1 for the quarter vehicle (docs/MODEL.md section 14.6)",
        ParamCheck::Positive);
    s.defaultValue = "auto";
    return s;
}

}  // namespace

bool tableScaleIsAuto(const Config& cfg) { return cfg.getString("table.scale") == "auto"; }

double tableScale(const Config& cfg) {
    if (!tableScaleIsAuto(cfg)) return cfg.getReal("table.scale");
    return cfg.getString("specimen") == "car" ? 2.0 * 4.0 / double(cfg.getInt("tables")) : 1.0;
}

const ParamList<TableParams>& TableParams::params() {
    using T = TableParams;
    constexpr auto positive = ParamCheck::Positive;
    static const auto list =
        ParamList<T>()
            .real("table.valve_gain", &T::valveGain, "m^2/s/sqrt(Pa*m^3/kg)/m",
                  "lumped servo-valve gain C_d*w*k_sv (Tab. 2)", positive)
            .real("table.kp", &T::kp, "-", "inner proportional loop gain k_p (Tab. 2)", positive)
            .real("table.supply_pressure", &T::supplyPressure, "Pa", "supply pressure p_s (270 bar, Tab. 2)",
                  positive)
            .real("table.oil_density", &T::oilDensity, "kg/m^3", "hydraulic oil density rho (Tab. 2)",
                  positive)
            .real("table.piston_area", &T::pistonArea, "m^2", "piston area A_p (3225 mm^2, Tab. 2)", positive)
            .real("table.leakage", &T::leakage, "m^3/(s*Pa)", "total leakage coefficient C_tl (Tab. 2)",
                  ParamCheck::NonNegative)
            .real("table.volume", &T::volume, "m^3", "actuator volume V_t (1.116 L, Tab. 2)", positive)
            .real("table.bulk_modulus", &T::bulkModulus, "Pa", "effective bulk modulus beta_e (Tab. 2)",
                  positive)
            .real("table.platen_mass", &T::platenMass, "kg", "platen mass m_t (implied by Eq. 5)", positive)
            .declare(autoScaleSpec());
    return list;
}

TableParams TableParams::scaled() const {
    TableParams t = *this;
    t.pistonArea *= scale;
    t.volume *= scale;
    t.leakage *= scale;
    t.valveGain *= scale;
    t.platenMass *= scale;
    t.scale = 1.0;
    return t;
}

const ParamList<CarParams>& CarParams::params() {
    using C = CarParams;
    constexpr auto positive = ParamCheck::Positive;
    constexpr auto nonNegative = ParamCheck::NonNegative;
    const char* source = " (Zeng et al. 2014, Table 1, trailer car)";
    const auto help = [source](const char* what) { return std::string(what) + source; };
    static const auto list =
        ParamList<C>()
            .real("car.body_mass", &C::bodyMass, "kg", help("car body mass m_c"), positive)
            .real("car.body_pitch_inertia", &C::bodyPitchInertia, "kg*m^2",
                  help("car body pitch moment of inertia J_c"), positive)
            .real("car.bogie_mass", &C::bogieMass, "kg", help("mass m_t of each bogie"), positive)
            .real("car.bogie_pitch_inertia", &C::bogiePitchInertia, "kg*m^2",
                  help("pitch moment of inertia J_t of each bogie"), positive)
            .real("car.wheelset_mass", &C::wheelsetMass, "kg",
                  help("mass m_w of each wheel set, fixed on its platen"), nonNegative)
            .real("car.primary_stiffness", &C::primaryStiffness, "N/m",
                  help("primary suspension stiffness k1 per wheel set, both sides lumped"), positive)
            .real("car.primary_damping", &C::primaryDamping, "N*s/m",
                  help("primary suspension damping c1 per wheel set, both sides lumped"), nonNegative)
            .real("car.secondary_stiffness", &C::secondaryStiffness, "N/m",
                  help("secondary suspension stiffness k2 per bogie, both sides lumped"), positive)
            .real("car.secondary_damping", &C::secondaryDamping, "N*s/m",
                  help("secondary suspension damping c2 per bogie, both sides lumped"), nonNegative)
            .real("car.half_bogie_spacing", &C::halfBogieSpacing, "m",
                  help("half the distance l_c between the bogie centres"), positive)
            .real("car.half_wheelbase", &C::halfWheelbase, "m", help("half the bogie wheelbase l_t"),
                  positive);
    return list;
}

const ParamList<VehicleParams>& VehicleParams::params() {
    using V = VehicleParams;
    constexpr auto nonNegative = ParamCheck::NonNegative;
    static const auto list =
        ParamList<V>()
            .real("vehicle.wheel_mass", &V::wheelMass, "kg",
                  "wheel-set mass m_w, fixed on the platen (Tab. 1)", nonNegative)
            .realList("vehicle.masses", &V::masses, "kg",
                      "sprung masses from the wheel set upward (Tab. 1: bogie, car body)",
                      ParamCheck::Positive)
            .realList("vehicle.stiffnesses", &V::stiffnesses, "N/m",
                      "suspension stiffness below each mass (Tab. 1: primary, secondary)", nonNegative)
            .realList("vehicle.dampings", &V::dampings, "N*s/m",
                      "suspension damping below each mass (Tab. 1: primary, secondary)", nonNegative);
    return list;
}

double SpringParams::damping() const { return 2 * dampingRatio * std::sqrt(stiffness * mass); }

const ParamList<SpringParams>& SpringParams::params() {
    using S = SpringParams;
    static const auto list =
        ParamList<S>()
            .real("spring.mass", &S::mass, "kg",
                  "mass m_e moving with the rod (the RTHS benchmark's specimen)", ParamCheck::Positive)
            .real("spring.stiffness", &S::stiffness, "N/m",
                  "stiffness k_e to the ground (the RTHS benchmark's)", ParamCheck::NonNegative)
            .real("spring.damping_ratio", &S::dampingRatio, "-",
                  "damping ratio zeta_e: c_e = 2 zeta_e sqrt(k_e m_e) to the ground (the RTHS benchmark's)",
                  ParamCheck::NonNegative);
    return list;
}

const ParamList<BenchmarkActuatorParams>& BenchmarkActuatorParams::params() {
    using B = BenchmarkActuatorParams;
    constexpr auto positive = ParamCheck::Positive;
    constexpr auto nonNegative = ParamCheck::NonNegative;
    static const auto list =
        ParamList<B>()
            .real("benchmark.a1_beta0", &B::a1beta0, "N/(m*s^3)",
                  "servo valve gain a1*beta0 of G_s = a1beta0 / (s^2 + beta1 s + beta2) (RTHS benchmark)",
                  positive)
            .real("benchmark.beta1", &B::beta1, "1/s", "servo valve beta1 of G_s (RTHS benchmark)",
                  nonNegative)
            .real("benchmark.beta2", &B::beta2, "1/s^2", "servo valve beta2 of G_s (RTHS benchmark)",
                  positive)
            .real("benchmark.a3", &B::a3, "1/s", "actuator pole a3 of G_a = 1 / (s + a3) (RTHS benchmark)",
                  nonNegative)
            .real("benchmark.a2", &B::a2, "N/m",
                  "control-structure interaction: a2 times the rod's velocity fed back into G_a (RTHS "
                  "benchmark)",
                  nonNegative)
            .real("benchmark.gain", &B::gain, "-", "command gain: the valve sees gain u - x (RTHS benchmark)",
                  positive)
            .real(
                "benchmark.force_limit", &B::forceLimit, "N",
                "the force on the rod clipped at +-this; 0: no limit (the benchmark has none; a copy of its "
                "code clips at 8900)",
                nonNegative)
            .real("benchmark.rod_mass", &B::rodMass, "kg",
                  "mass moving with the rod besides the specimen's (the benchmark's G_e has m_e only: 0)",
                  nonNegative);
    return list;
}

const ParamList<PlantParams>& PlantParams::params() {
    static const auto list =
        ParamList<PlantParams>()
            .choice("specimen", &PlantParams::specimen, kSpecimenNames,
                    "on the table(s): quarter (the paper's quarter vehicle, vehicle.*; on = quarter), car "
                    "(the whole car, car.*, on `tables` tables), spring (the RTHS benchmark's m_e, k_e, c_e, "
                    "spring.*) or off (bare table)")
            .choice("actuator.model", &PlantParams::actuator, kActuatorModelNames,
                    "each table's actuator: eq13 (the paper's Eq. 13, table.*) or benchmark (the RTHS "
                    "benchmark's linear servo valve and actuator, benchmark.*)")
            .declare(ParamSpec::choice("tables", "4", {"4", "2", "1"},
                                       "specimen = car: 4 tables (one per wheel set), 2 (one per bogie) "
                                       "or 1 (one platen under all four wheel sets)"));
    return list;
}

const ParamList<ChirpParams>& ChirpParams::params() {
    using C = ChirpParams;
    static const auto list =
        ParamList<C>()
            .real("chirp.f0", &C::f0, "Hz", "chirp start frequency", ParamCheck::NonNegative)
            .real("chirp.f1", &C::f1, "Hz", "chirp end frequency (must exceed chirp.f0)",
                  ParamCheck::Positive)
            .real("chirp.duration", &C::duration, "s", "chirp duration T", ParamCheck::Positive)
            .real("chirp.amplitude", &C::amplitude, "m", "chirp amplitude A (chosen: 5 mm)",
                  ParamCheck::Positive)
            .integer("chirp.repeat", &C::repeat, "-",
                     "sweeps of the chirp back to back: a run lasts chirp.repeat x chirp.duration (soaks)",
                     ParamCheck::Positive)
            .integer("chirp.table", &C::table, "-",
                     "0: every table follows the chirp; j: only table j, the others hold 0 (specimen = car: "
                     "the coupling between tables, docs/OUTPUTS.md)",
                     ParamCheck::NonNegative)
            .choice("chirp.signal", &C::signal, kChirpSignalNames,
                    "sweep: the chirp; step: x_r = chirp.amplitude from the first sample on, for "
                    "chirp.repeat x chirp.duration (with chirp.table: the car's step coupling)");
    return list;
}

const ParamList<SensorParams>& SensorParams::params() {
    using S = SensorParams;
    constexpr auto nonNegative = ParamCheck::NonNegative;
    static const auto list =
        ParamList<S>()
            .flag("sensors.noise", &S::noise, "add seeded Gaussian sensor noise")
            .real("sensors.displacement_rms", &S::displacementRms, "m",
                  "platen displacement sensor noise RMS", nonNegative)
            .real("sensors.acceleration_rms", &S::accelerationRms, "m/s^2", "accelerometer noise RMS",
                  nonNegative)
            .real("sensors.force_rms", &S::forceRms, "N", "actuator load-cell noise RMS", nonNegative)
            .choice("sensors.noise_streams", &S::streams, kNoiseStreamsNames,
                    "independent: the load cell's noise is a draw of its own; shared: force_rms times the "
                    "displacement noise's draw of the same sample (the benchmark's diagram, one seed for "
                    "both noise blocks); the acceleration noise keeps its own draw either way");
    return list;
}

const ParamList<EngineParams>& EngineParams::params() {
    using E = EngineParams;
    static const auto list =
        ParamList<E>()
            .choice("engine", &E::engine, {"simbody", "reference"},
                    "plant engine: Simbody multibody system or the Eigen reference model")
            .real("control.rate_hz", &E::rateHz, "Hz", "control sample rate (zero-order-held commands)",
                  ParamCheck::Positive)
            .choice("simbody.integrator", &E::integrator, {"rk-merson", "rk3", "rk2", "cpodes"},
                    "Simbody integrator")
            .real(
                "simbody.accuracy", &E::accuracy, "-",
                "Simbody integrator accuracy (relative); chosen: RK-Merson takes one step per 1 ms sample on "
                "the drc "
                "chirp, which stays within 6e-6 of its peak of a 1e-10 run",
                ParamCheck::Positive)
            .integer("reference.substeps", &E::substeps, "-",
                     "fixed RK4 steps per control sample (reference engine); chosen: 1e-8 of the peak of a "
                     "100-step run",
                     ParamCheck::Positive);
    return list;
}

std::vector<ParamSpec> builtinParameterSpecs() {
    using P = ParamSpec;
    const auto append = [](std::vector<ParamSpec>& to, const std::vector<ParamSpec>& specs) {
        to.insert(to.end(), specs.begin(), specs.end());
    };
    // config.ini lists the sections in the order they first appear here
    // (the keys without one first): the engine's keys, which stand in four
    // sections, are taken one by one into their places.
    const auto& engine = EngineParams::params();
    std::vector<ParamSpec> specs{
        P::text("controller", "none", "-",
                "table controller, by registry name (vrths controllers lists them)", ParamCheck::NonEmpty),
        engine.spec("engine")};
    append(specs, PlantParams::params().specs());
    append(specs, TableParams::params().specs());
    append(specs, VehicleParams::params().specs());
    append(specs, CarParams::params().specs());
    append(specs, SpringParams::params().specs());
    append(specs, BenchmarkActuatorParams::params().specs());
    specs.push_back(engine.spec("control.rate_hz"));
    append(specs, SensorParams::params().specs());
    specs.push_back(P::integer("run.seed", long(kDefaultSeed), "-", "seed of every random generator of a run",
                               ParamCheck::NonNegative));
    append(specs, ChirpParams::params().specs());
    for (const char* key : {"simbody.integrator", "simbody.accuracy", "reference.substeps"})
        specs.push_back(engine.spec(key));
    append(
        specs,
        {
            P::real("metrics.max_lag", 0.25, "s", "largest lag searched for the J1 time delay",
                    ParamCheck::Positive),
            P::real("metrics.window", 0.0, "s",
                    "chirp runs: also evaluate J1-J3 and the mean positions over windows of this length "
                    "(metrics.json windows; 0: none)",
                    ParamCheck::NonNegative),
            P::flag("metrics.keep_series", true,
                    "off: a chirp run holds only the current metrics.window of rows in memory (long runs; "
                    "timeseries.csv still gets every row; the whole-run J1, FEI and tracking indicator are "
                    "then not evaluated)"),
            // Every run reads it (apps/runs/MatFile.h writes the file).
            P::flag("output.mat", false,
                    "also write the results as a MAT-file (results.mat: the series, metrics, config and "
                    "units for "
                    "MATLAB/Octave; a sweep: its results table)"),
        });
    // limits.*, faults.*, spread.* (SafetyParams.h).
    append(specs, LimitParams::params().specs());
    append(specs, FaultParams::params().specs());
    append(specs, SpreadParams::params().specs());
    return specs;
}

std::vector<std::string> VehicleParams::massNames() const {
    if (masses.size() == 2) return {"bogie", "carbody"};
    std::vector<std::string> names;
    for (size_t i = 0; i < masses.size(); ++i) names.push_back("mass" + std::to_string(i + 1));
    return names;
}

PlantParams PlantParams::fromConfig(const Config& cfg) {
    PlantParams p = params().read(cfg);
    p.tables = int(cfg.getInt("tables"));
    p.table = TableParams::params().read(cfg);
    p.table.scale = tableScale(cfg);
    p.table = p.table.scaled();
    p.vehicle = VehicleParams::params().read(cfg);
    p.car = CarParams::params().read(cfg);
    p.spring = SpringParams::params().read(cfg);
    p.benchmark = BenchmarkActuatorParams::params().read(cfg);
    if (p.benchmarkActuator() && !(p.movingMass() > 0 || (p.isCar() && p.car.wheelsetMass > 0)))
        throw ConfigError("benchmark.rod_mass", cfg.getString("benchmark.rod_mass"),
                          "leaves the rod without mass with specimen = " + cfg.getString("specimen") +
                              " and actuator.model = benchmark (its force needs a mass to move)");
    const VehicleParams& v = p.vehicle;
    if (v.masses.empty())
        throw ConfigError("vehicle.masses", cfg.getString("vehicle.masses"),
                          "the vehicle chain needs at least one mass");
    const auto sameLength = [&](const char* key, const std::vector<double>& l) {
        if (l.size() != v.masses.size())
            throw ConfigError(key, cfg.getString(key),
                              "has " + std::to_string(l.size()) + " element(s) but vehicle.masses has " +
                                  std::to_string(v.masses.size()));
    };
    if (p.isCar() && !(p.car.halfWheelbase < p.car.halfBogieSpacing)) {
        // Axles at d = 0, 2 l_t, 2 l_c, 2 l_c + 2 l_t from the front: in that
        // order only with l_t < l_c (the bogies' inner axles would cross).
        // Blamed: the key moved from its default (l_c when both or neither).
        const CarParams defaults;
        const bool wheelbase = p.car.halfWheelbase != defaults.halfWheelbase &&
                               p.car.halfBogieSpacing == defaults.halfBogieSpacing;
        const char* key = wheelbase ? "car.half_wheelbase" : "car.half_bogie_spacing";
        const char* other = wheelbase ? "car.half_bogie_spacing" : "car.half_wheelbase";
        throw ConfigError(key, cfg.getString(key),
                          std::string("must be ") + (wheelbase ? "less than " : "more than ") + other + " " +
                              cfg.getString(other) +
                              " (the axles at 0, 2 l_t, 2 l_c, 2 l_c + 2 l_t would be out of order)");
    }
    sameLength("vehicle.stiffnesses", v.stiffnesses);
    sameLength("vehicle.dampings", v.dampings);
    for (size_t i = 0; i < v.masses.size(); ++i)
        if (!(v.stiffnesses[i] > 0 || v.dampings[i] > 0))
            throw ConfigError("vehicle.stiffnesses", cfg.getString("vehicle.stiffnesses"),
                              "suspension " + std::to_string(i + 1) +
                                  " has neither stiffness nor damping (the mass would float free)");
    return p;
}

double ChirpParams::at(double t) const {
    constexpr double pi = 3.14159265358979323846;
    if (t < 0 || t > duration * repeat) return 0.0;
    if (signal == ChirpSignal::Step) return t > 0 ? amplitude : 0.0;
    // Sweep j covers (jT, (j+1)T]: its last sample is the sweep's end, the
    // next one the start of the next sweep (chirp.repeat).
    if (t > duration) t -= duration * (std::ceil(t / duration) - 1.0);
    return amplitude * std::sin(2 * pi * (f0 * t + (f1 - f0) * t * t / (2 * duration)));
}

ChirpParams ChirpParams::fromConfig(const Config& cfg) {
    const ChirpParams c = params().read(cfg);
    if (!(c.f1 > c.f0))
        throw ConfigError("chirp.f1", cfg.getString("chirp.f1"),
                          "must exceed chirp.f0 = " + cfg.getString("chirp.f0"));
    return c;
}

SensorParams SensorParams::fromConfig(const Config& cfg) { return params().read(cfg); }

EngineParams EngineParams::fromConfig(const Config& cfg) { return params().read(cfg); }

}  // namespace vrths
