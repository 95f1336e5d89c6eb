#pragma once
// Typed, validated parameter sets built from a Config. Defaults are the
// paper's values (Tab. 1, Tab. 2; platen mass 578.57 kg implied by Eq. 5,
// docs/MODEL.md section 1), written once: here, in the structs'
// initializers. Each struct's params() lists its keys (models/ParamList.h):
// the declarations take their defaults from these fields, and fromConfig
// reads every field from its key. Cross-parameter checks (list lengths,
// f1 > f0, ...) happen in fromConfig and throw ConfigError naming the key
// and its value.

#include <string>
#include <vector>

#include "Config.h"
#include "ParamList.h"

namespace vrths {

/// Built-in parameter declarations (the registry's starting content).
std::vector<ParamSpec> builtinParameterSpecs();

/// run.seed's default: the seed of a run's random generators.
constexpr unsigned long kDefaultSeed = 1;

/// Hydraulic shaking table of Eq. 13 (Tab. 2).
struct TableParams {
    double valveGain = 0.0024;      // C_d*w*k_sv, lumped valve gain [SI]
    double kp = 0.25;               // inner proportional loop gain k_p [-]
    double supplyPressure = 2.7e7;  // p_s [Pa]
    double oilDensity = 860.0;      // rho [kg/m^3]
    double pistonArea = 3.225e-3;   // A_p [m^2]
    double leakage = 2.87e-10;      // C_tl [m^3/(s*Pa)]
    double volume = 1.116e-3;       // V_t [m^3]
    double bulkModulus = 7.8e8;     // beta_e [Pa]
    double platenMass = 578.57;     // m_t [kg]
    /// table.scale s: a table s times Tab. 2's (docs/MODEL.md section 14.6).
    /// PlantParams::fromConfig folds it into the fields above (scaled()),
    /// so a plant's table holds its effective parameters and scale 1.
    double scale = 1.0;
    /// The table with A_p, V_t, C_tl, the valve gain and m_t times scale
    /// (scale 1): Eq. 13's p_L' and the bare table's Eq. 5 are unchanged,
    /// the force capacity A_p p_s is scale times Tab. 2's.
    TableParams scaled() const;
    /// The table.* keys: declarations and reader (Parameters.cpp).
    static const ParamList<TableParams>& params();
};

/// Recumbent quarter vehicle: a wheel set fixed on the platen and a chain of
/// N >= 1 sprung masses above it (Tab. 1: N = 2, bogie then car body).
/// Element i of the lists is mass i and the suspension below it (between
/// mass i-1, or the wheel set for i = 0, and mass i).
struct VehicleParams {
    double wheelMass = 633.5;                             // m_w [kg], may be 0
    std::vector<double> masses{514.0, 4223.25};           // m_b, m_c [kg]
    std::vector<double> stiffnesses{886000.0, 112500.0};  // k_b, k_c [N/m]
    std::vector<double> dampings{10000.0, 5000.0};        // c_b, c_c [N*s/m]
    /// Column-name stems of the masses: "bogie","carbody" for N = 2,
    /// "mass1".."massN" otherwise.
    std::vector<std::string> massNames() const;
    /// The vehicle.* keys: declarations and reader (Parameters.cpp).
    static const ParamList<VehicleParams>& params();
};

/// The whole railway car in the pitch plane (docs/MODEL.md section 14):
/// a car body and two bogies, each bouncing and pitching, on four wheel
/// sets. Primary suspension per wheel set and secondary per bogie, both
/// sides of the car lumped. Defaults: the trailer car of Zeng et al. 2014,
/// Shock and Vibration 2014:304219, Table 1 (a Chinese high-speed car,
/// 58.4 t, 143 kN per axle; docs/MODEL.md section 14.2).
struct CarParams {
    double bodyMass = 44000.0;          // m_c [kg]
    double bodyPitchInertia = 2.7e6;    // J_c [kg*m^2]
    double bogieMass = 2400.0;          // m_t, each bogie [kg]
    double bogiePitchInertia = 2200.0;  // J_t [kg*m^2]
    double wheelsetMass = 2400.0;       // m_w, each wheel set [kg]
    double primaryStiffness = 1.4e6;    // k1 per wheel set [N/m]
    double primaryDamping = 8.0e4;      // c1 per wheel set [N*s/m]
    double secondaryStiffness = 6.0e5;  // k2 per bogie [N/m]
    double secondaryDamping = 8.0e4;    // c2 per bogie [N*s/m]
    double halfBogieSpacing = 8.6875;   // l_c, body centre to bogie centre [m]
    double halfWheelbase = 1.25;        // l_t, bogie centre to axle [m]
    /// Each axle's static load (m_c / 4 + m_t / 2 + m_w) g [N] (symmetric car).
    double axleWeight(double g) const { return (bodyMass / 4 + bogieMass / 2 + wheelsetMass) * g; }
    /// The car.* keys: declarations and reader (Parameters.cpp).
    static const ParamList<CarParams>& params();
};

/// The RTHS benchmark's specimen (Silva et al. 2020; docs/MODEL.md section
/// 16): a mass m_e moving with the actuator's rod, held to the ground by a
/// spring k_e and a damper c_e = 2 zeta_e sqrt(k_e m_e).
struct SpringParams {
    double mass = 29.13;           // m_e [kg]
    double stiffness = 1.19e6;     // k_e [N/m]
    double dampingRatio = 0.0097;  // zeta_e [-]
    double damping() const;        // c_e [N*s/m]
    /// The spring.* keys: declarations and reader (Parameters.cpp).
    static const ParamList<SpringParams>& params();
};

/// The RTHS benchmark's servo valve and actuator (docs/MODEL.md section 17),
/// one per table: G_s = a1beta0 / (s^2 + beta1 s + beta2) on the valve's
/// error gain u - x, G_a = 1 / (s + a3) on the valve's output less the
/// velocity feedback a2 x', its output the force on the rod.
struct BenchmarkActuatorParams {
    double a1beta0 = 2.1283e13;  // servo valve gain a1*beta0 [N/(m*s^3)]
    double beta1 = 425.0;        // servo valve [1/s]
    double beta2 = 9.9976e4;     // servo valve [1/s^2]
    double a3 = 3.3;             // actuator pole [1/s]
    double a2 = 4.2297e6;        // control-structure interaction, velocity feedback [N/m]
    double gain = 1.0261;        // command gain of the valve's loop [-]
    double forceLimit = 0.0;     // |force on the rod| at most this [N]; 0: no limit
    double rodMass = 0.0;        // mass moving with the rod besides the specimen's [kg]
    /// The benchmark.* keys: declarations and reader (Parameters.cpp).
    static const ParamList<BenchmarkActuatorParams>& params();
};

/// Which actuator drives each table: Eq. 13's (TableParams) or the
/// benchmark's linear one (BenchmarkActuatorParams).
enum class ActuatorModel { Eq13, Benchmark };
constexpr NamedValue<ActuatorModel> kActuatorModelNames[] = {{ActuatorModel::Eq13, "eq13"},
                                                             {ActuatorModel::Benchmark, "benchmark"}};

/// What stands on the table(s): the paper's quarter vehicle, the car, the
/// benchmark's spring, nothing.
enum class SpecimenKind { Quarter, Car, Spring, Off };
/// The names of `specimen` (on: the quarter vehicle, the key's former on|off).
constexpr NamedValue<SpecimenKind> kSpecimenNames[] = {{SpecimenKind::Quarter, "quarter"},
                                                       {SpecimenKind::Car, "car"},
                                                       {SpecimenKind::Spring, "spring"},
                                                       {SpecimenKind::Off, "off"},
                                                       {SpecimenKind::Quarter, "on"}};

struct PlantParams {
    TableParams table;  ///< each table's effective parameters (table.scale folded in)
    /// Table j's own parameters where the tables differ (the robustness
    /// study's draws, one set per table; not a key); empty: every table is `table`.
    std::vector<TableParams> perTable;
    VehicleParams vehicle;
    CarParams car;
    SpringParams spring;
    SpecimenKind specimen = SpecimenKind::Quarter;
    ActuatorModel actuator = ActuatorModel::Eq13;
    BenchmarkActuatorParams benchmark;  ///< every table's, with actuator = Benchmark
    /// Table j's own benchmark actuator where the tables differ (the
    /// robustness study's draws of the car on the benchmark's actuator, one
    /// set per table; not a key); empty: every table's is `benchmark`.
    std::vector<BenchmarkActuatorParams> perTableBenchmark;
    /// Tables under the car (tables key): 4 (one per wheel set), 2 (one per
    /// bogie), 1 (one platen under all four); 1 for the quarter vehicle and
    /// the bare table.
    int tables = 4;

    bool hasSpecimen() const { return specimen != SpecimenKind::Off; }
    bool isCar() const { return specimen == SpecimenKind::Car; }
    /// Shaking tables of the plant.
    int numTables() const { return isCar() ? tables : 1; }
    /// Table j's parameters (0-based): perTable[j] when set, else `table`.
    const TableParams& tableParams(int j) const { return perTable.empty() ? table : perTable[size_t(j)]; }
    bool benchmarkActuator() const { return actuator == ActuatorModel::Benchmark; }
    /// Table j's benchmark actuator (0-based): perTableBenchmark[j] when set, else `benchmark`.
    const BenchmarkActuatorParams& benchmarkParams(int j) const {
        return perTableBenchmark.empty() ? benchmark : perTableBenchmark[size_t(j)];
    }
    /// The mass the actuator itself moves on each table: Eq. 13's platen
    /// m_t, or the benchmark's rod (benchmark.rod_mass; its G_e has m_e only).
    double carrierMass(int j) const {
        return benchmarkActuator() ? benchmark.rodMass : tableParams(j).platenMass;
    }
    /// Mass moving with the piston of the one table: the carrier (platen or
    /// rod) plus the quarter vehicle's wheel set or the spring's m_e.
    double movingMass() const {
        return carrierMass(0) + (specimen == SpecimenKind::Quarter  ? vehicle.wheelMass
                                 : specimen == SpecimenKind::Spring ? spring.mass
                                                                    : 0.0);
    }

    static PlantParams fromConfig(const Config& cfg);
    /// The specimen keys: declarations and reader (Parameters.cpp).
    static const ParamList<PlantParams>& params();
};

/// What the chirp command's reference is (chirp.signal): the sweep, or a
/// step of the amplitude (the car's coupling, with chirp.table).
enum class ChirpSignal { Sweep, Step };
constexpr NamedValue<ChirpSignal> kChirpSignalNames[] = {{ChirpSignal::Sweep, "sweep"},
                                                         {ChirpSignal::Step, "step"}};

/// Reference chirp x_r(t) = A sin(2 pi (f0 t + (f1 - f0) t^2 / (2 T))), 0 <= t <= T;
/// chirp.signal = step: x_r(t) = A for 0 < t <= repeat * T.
struct ChirpParams {
    double f0 = 0.1;           // start frequency [Hz]
    double f1 = 5.0;           // end frequency [Hz]
    double duration = 20.0;    // T [s]
    double amplitude = 0.005;  // A [m] (chosen)
    long repeat = 1;           // sweeps back to back (chirp.repeat); the run lasts repeat * T
    /// chirp.table: 0 every table follows the chirp; j (1..tables) only
    /// table j, the others hold 0 (the car's coupling measurement).
    long table = 0;
    ChirpSignal signal = ChirpSignal::Sweep;
    /// x_r(t) [m]: the sweep, started again every T (or the step); 0 outside [0, repeat * T].
    double at(double t) const;
    double totalDuration() const { return duration * double(repeat); }
    static ChirpParams fromConfig(const Config& cfg);
    /// The chirp.* keys: declarations and reader (Parameters.cpp).
    static const ParamList<ChirpParams>& params();
};

/// How the load cell's noise relates to the LVDT's (sensors.noise_streams):
/// Independent, a draw of its own; Shared, forceRms times the displacement
/// noise's standard normal of the same sample (the benchmark's Simulink
/// diagram seeds both noise blocks alike, so its force noise is a scaled
/// copy of its displacement noise).
enum class NoiseStreams { Independent, Shared };
constexpr NamedValue<NoiseStreams> kNoiseStreamsNames[] = {{NoiseStreams::Independent, "independent"},
                                                           {NoiseStreams::Shared, "shared"}};

/// Sensor noise: zero-mean Gaussian, seeded (run.seed).
struct SensorParams {
    bool noise = true;
    double displacementRms = 1e-5;                     // LVDT [m]
    double accelerationRms = 0.01;                     // accelerometers [m/s^2]
    double forceRms = 20.0;                            // actuator load cell [N]
    NoiseStreams streams = NoiseStreams::Independent;  // sensors.noise_streams
    static SensorParams fromConfig(const Config& cfg);
    /// The sensors.* keys: declarations and reader (Parameters.cpp).
    static const ParamList<SensorParams>& params();
};

/// Integration settings of the two engines.
struct EngineParams {
    std::string engine = "simbody";        // simbody | reference
    double rateHz = 1000.0;                // control.rate_hz [Hz]
    std::string integrator = "rk-merson";  // simbody.integrator
    double accuracy = 3e-6;                // simbody.accuracy [-] (one RK-Merson step per 1 ms sample)
    long substeps = 4;                     // reference.substeps per sample
    double samplePeriod() const { return 1.0 / rateHz; }
    static EngineParams fromConfig(const Config& cfg);
    /// The engine, control.rate_hz, simbody.*, reference.substeps keys: declarations and reader
    /// (Parameters.cpp).
    static const ParamList<EngineParams>& params();
};

}  // namespace vrths
