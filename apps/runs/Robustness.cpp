// Robustness of a table controller to plant uncertainty, as the RTHS
// benchmark problem (Silva, Dyke et al. 2020) evaluates controllers: the law
// of the draws, the car's per-table draws and what is reported are in
// docs/SWEEPS.md, "Robustness to plant uncertainty". The controller keeps its
// NOMINAL design (its ControllerContext is the configuration's) while the
// simulated plant is drawn; the draw of sample i depends only on run.seed and
// i, so a sample can be rerun alone, and the sensor noise uses run.seed for
// every draw, so the draws differ only in the plant. The seismic case's
// substructure is built from the drawn k_e (the benchmark's KN = K - KE),
// its reference structure is the nominal frame. The substructure's Eq. 12
// uses the perturbed vehicle's masses (as if F_I came from load cells under
// the specimen), so the wheel-set errors measure the table control alone.

#include "Robustness.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>
#include <random>

#include "Seismic.h"
#include "TableMetrics.h"
#include "controllers/loop/Interrupt.h"
#include "models/Metrics.h"
#include "models/Numbers.h"

namespace vrths {

namespace {

/// The car's drawn parameters in the order of their draws, with their spread,
/// named as robustnessColumns names them (the car.* keys' names).
struct CarDrawn {
    const char* name;
    double CarParams::*field;
    double SpreadParams::*spread;
};
constexpr CarDrawn kCarDrawn[] = {
    {"body_mass", &CarParams::bodyMass, &SpreadParams::vehicleMasses},
    {"body_pitch_inertia", &CarParams::bodyPitchInertia, &SpreadParams::vehicleMasses},
    {"bogie_mass", &CarParams::bogieMass, &SpreadParams::vehicleMasses},
    {"bogie_pitch_inertia", &CarParams::bogiePitchInertia, &SpreadParams::vehicleMasses},
    {"wheelset_mass", &CarParams::wheelsetMass, &SpreadParams::vehicleMasses},
    {"primary_stiffness", &CarParams::primaryStiffness, &SpreadParams::vehicleStiffnesses},
    {"secondary_stiffness", &CarParams::secondaryStiffness, &SpreadParams::vehicleStiffnesses},
    {"primary_damping", &CarParams::primaryDamping, &SpreadParams::vehicleDampings},
    {"secondary_damping", &CarParams::secondaryDamping, &SpreadParams::vehicleDampings}};

/// The benchmark's plant uncertainty (Silva et al. 2020): p + sigma N(0, 1), in the order drawn.
constexpr double kSpringStiffnessSigma = 50e3, kBeta1Sigma = 3.3, kBeta2Sigma = 3.3e3, kA3Sigma = 1.3;

/// robustness.csv's names of a table's drawn parameters, in their order
/// (the car: each with "_<table>"): Eq. 13's or the benchmark actuator's.
std::vector<std::string> drawnTableColumns(bool benchmarkActuator) {
    if (benchmarkActuator) return {"benchmark_beta1", "benchmark_beta2", "benchmark_a3"};
    return {"bulk_modulus", "platen_mass", "leakage", "valve_gain"};
}

/// Of the finite values: worst is the largest (byMagnitude: of the largest magnitude, sign kept).
RobustnessSummary summarize(std::vector<double> v, bool byMagnitude) {
    RobustnessSummary s;
    v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
    if (v.empty()) return s;
    s.mean = std::accumulate(v.begin(), v.end(), 0.0) / double(v.size());
    s.worst = *std::max_element(v.begin(), v.end(), [byMagnitude](double a, double b) {
        return byMagnitude ? std::abs(a) < std::abs(b) : a < b;
    });
    std::sort(v.begin(), v.end());
    s.median = quantileOfSorted(v, 0.5);
    s.p95 = quantileOfSorted(v, 0.95);
    return s;
}

std::string num(double v) { return std::isfinite(v) ? formatTable(v) : "nan"; }

}  // namespace

// One stream per draw: mt19937_64 seeded by seed_seq{seed, sample, 0x0b057},
// read by one std::uniform_real_distribution(-1, 1) (p = p_nominal (1 +
// s_p U), each element of a list drawn on its own) and one
// std::normal_distribution(0, 1) (the benchmark's p_nominal + sigma_p N), in
// the order below; always the same number of draws in the same order for a
// given plant layout, whatever the spreads.
PlantParams perturbedPlant(const PlantParams& nominal, const SpreadParams& s, unsigned long seed,
                           long sample) {
    std::seed_seq seq{seed, (unsigned long)sample, 0x0b057UL};
    std::mt19937_64 rng(seq);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::normal_distribution<double> n(0.0, 1.0);
    const auto draw = [&](double value, double spread) { return value * (1.0 + spread * u(rng)); };
    const auto normal = [&](double& value, double sigma) { value += sigma * n(rng); };
    const auto drawTable = [&](TableParams& t) {
        t.bulkModulus = draw(t.bulkModulus, s.bulkModulus);
        t.platenMass = draw(t.platenMass, s.platenMass);
        t.leakage = draw(t.leakage, s.leakage);
        t.valveGain = draw(t.valveGain, s.valveGain);
    };
    // The benchmark's actuator: beta1, beta2, a3 (its a1beta0, a2, gain,
    // force limit and rod mass are not drawn).
    const auto drawBenchmark = [&](BenchmarkActuatorParams& b) {
        normal(b.beta1, kBeta1Sigma);
        normal(b.beta2, kBeta2Sigma);
        normal(b.a3, kA3Sigma);
    };
    PlantParams p = nominal;
    if (p.isCar()) {
        // Each table is a machine of its own: its own draw (Eq. 13's four
        // parameters or the benchmark actuator's three), table 1 first;
        // then the car's masses, stiffnesses and dampings (one value each:
        // the model is of a symmetric car; its geometry is not drawn).
        if (p.benchmarkActuator()) {
            p.perTableBenchmark.assign(size_t(p.numTables()), p.benchmark);
            for (BenchmarkActuatorParams& b : p.perTableBenchmark) drawBenchmark(b);
        } else {
            p.perTable.assign(size_t(p.numTables()), p.table);
            for (TableParams& t : p.perTable) drawTable(t);
        }
        for (const CarDrawn& k : kCarDrawn) p.car.*k.field = draw(p.car.*k.field, s.*k.spread);
        return p;
    }
    // The benchmark's order: k_e (c_e follows through zeta_e), beta1, beta2, a3.
    if (p.specimen == SpecimenKind::Spring) normal(p.spring.stiffness, kSpringStiffnessSigma);
    if (p.benchmarkActuator())
        drawBenchmark(p.benchmark);
    else
        drawTable(p.table);
    if (p.specimen == SpecimenKind::Spring) return p;
    p.vehicle.wheelMass = draw(p.vehicle.wheelMass, s.vehicleMasses);
    for (double& m : p.vehicle.masses) m = draw(m, s.vehicleMasses);
    for (double& k : p.vehicle.stiffnesses) k = draw(k, s.vehicleStiffnesses);
    for (double& c : p.vehicle.dampings) c = draw(c, s.vehicleDampings);
    return p;
}

double quantileOfSorted(const std::vector<double>& sorted, double q) {
    if (sorted.empty()) return NAN;
    const double h = q * double(sorted.size() - 1);
    const size_t lo = size_t(std::floor(h));
    const size_t hi = std::min(lo + 1, sorted.size() - 1);
    if (hi == lo || sorted[hi] == sorted[lo]) return sorted[lo];
    return sorted[lo] + (h - double(lo)) * (sorted[hi] - sorted[lo]);
}

std::vector<std::string> robustnessColumns(const RobustnessResult& r) {
    std::vector<std::string> c;
    if (r.carTables > 0) {
        // The car: each table's draw (bulk_modulus_1 ..., or benchmark_beta1_1
        // ...), the car's; its worst table's J1-J3.
        for (int j = 1; j <= r.carTables; ++j)
            for (const std::string& n : drawnTableColumns(r.benchmarkActuator))
                c.push_back(n + "_" + std::to_string(j));
        for (const CarDrawn& k : kCarDrawn) c.push_back(k.name);
    } else {
        c = drawnTableColumns(r.benchmarkActuator);
        if (r.spring) {
            c.insert(c.begin(), {"spring_stiffness", "spring_damping"});
        } else {
            c.push_back("wheel_mass");
        }
    }
    for (const char* what : {"mass_", "stiffness_", "damping_"})
        for (const auto& n : r.massNames) c.push_back(what + n);
    if (r.runCase == CaseCommand::Seismic) {
        for (int j = 1; j <= 9; ++j) c.push_back("J" + std::to_string(j));
        return c;
    }
    for (const char* m : {"J1_delay_ms", "J2_nrms_percent", "J3_peak_percent"}) c.push_back(m);
    if (r.runCase == CaseCommand::Vbi)
        for (const char* m : {"wheelset_nrms_error_percent", "wheelset_peak_error_percent"}) c.push_back(m);
    return c;
}

std::vector<double> robustnessValues(const RobustnessResult& r, const RobustnessDraw& d) {
    std::vector<double> v;
    if (r.carTables > 0) {
        for (int j = 0; j < r.carTables; ++j) {
            const TableParams& t = d.plant.tableParams(j);
            const BenchmarkActuatorParams& b = d.plant.benchmarkParams(j);
            if (r.benchmarkActuator)
                v.insert(v.end(), {b.beta1, b.beta2, b.a3});
            else
                v.insert(v.end(), {t.bulkModulus, t.platenMass, t.leakage, t.valveGain});
        }
        for (const CarDrawn& k : kCarDrawn) v.push_back(d.plant.car.*k.field);
    } else {
        const TableParams& t = d.plant.table;
        const BenchmarkActuatorParams& b = d.plant.benchmark;
        if (r.spring) v = {d.plant.spring.stiffness, d.plant.spring.damping()};
        if (r.benchmarkActuator)
            v.insert(v.end(), {b.beta1, b.beta2, b.a3});
        else
            v.insert(v.end(), {t.bulkModulus, t.platenMass, t.leakage, t.valveGain});
        if (!r.spring) {
            v.push_back(d.plant.vehicle.wheelMass);
            for (const auto* list :
                 {&d.plant.vehicle.masses, &d.plant.vehicle.stiffnesses, &d.plant.vehicle.dampings})
                v.insert(v.end(), list->begin(), list->end());
        }
    }
    if (r.runCase == CaseCommand::Seismic) {
        v.insert(v.end(), d.benchmark.begin(), d.benchmark.end());
        return v;
    }
    v.insert(v.end(), {d.errors.J1, d.errors.J2, d.errors.J3});
    if (r.runCase == CaseCommand::Vbi) v.insert(v.end(), {d.wheelNrms, d.wheelPeak});
    return v;
}

namespace {

/// robustness.csv: the header "sample,status,limit," + robustnessColumns, a row per draw (%.10g).
std::string robustnessCsv(const RobustnessResult& r) {
    std::string csv = "sample,status,limit";
    for (const auto& c : robustnessColumns(r)) csv += "," + c;
    csv += "\n";
    for (const RobustnessDraw& d : r.table) {
        csv += std::to_string(d.sample) + "," + statusName(d.status) + "," + d.limit;
        for (double v : robustnessValues(r, d)) csv += "," + num(v);
        csv += "\n";
    }
    return csv;
}

/// One draw: the nominal case on `plant`; the seismic case's J1-J9, else
/// its tracking errors (the car: its worst table's) and, for vbi, its
/// wheel-set errors against the standard model of the same plant.
RobustnessDraw runDraw(const Case& nominalCase, long sample, const PlantParams& plant, double Ts,
                       double maxLag) {
    const bool vbiCase = nominalCase.command() == CaseCommand::Vbi;
    const PlantParams& nominalPlant = nominalCase.plant();
    RobustnessDraw o;
    o.sample = sample;
    o.plant = plant;
    const RunResult r = nominalCase.runOn(plant);
    // A stop request during the run's metrics interrupts the draw too.
    o.status = r.status == RunStatus::Interrupted ? r.status : r.run.stats.status;
    o.limit = r.run.stop ? r.run.stop->reason : "";
    if (nominalCase.command() == CaseCommand::Seismic) {
        if (o.status == RunStatus::Ok) o.benchmark = benchmarkOf(r.metrics);
        return o;
    }
    if (nominalPlant.isCar()) {
        // The worst table's J1-J3 (each the largest over the tables, as
        // a car chirp's metrics.json; its wheel-set errors: TableMetrics.h).
        o.errors = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
        for (int j = 0; j < nominalPlant.numTables(); ++j) {
            const auto xm = r.series().get(tableColumn("x_table", j)),
                       xr = r.series().get(tableColumn("x_ref", j));
            o.errors.J1 = std::max(o.errors.J1, delayJ1(xm, xr, Ts, maxLag));
            o.errors.J2 = std::max(o.errors.J2, nrmsJ2(xm, xr));
            o.errors.J3 = std::max(o.errors.J3, peakJ3(xm, xr));
        }
    } else {
        o.errors = trackingErrors(r.series(), Ts, maxLag);
    }
    if (vbiCase && o.status == RunStatus::Ok && r.standard) {
        const LoopResult& s = *r.standard;
        if (s.stats.status != RunStatus::Ok) {
            o.status = s.stats.status;
            o.limit = s.stop ? "standard:" + s.stop->reason : "standard";
        } else if (nominalPlant.isCar()) {  // the worst table's, from metrics.json
            const auto& m = r.metrics.json();
            const auto value = [&m](const char* key) {
                return m.contains(key) && m[key].is_number() ? m[key].get<double>() : NAN;
            };
            o.wheelNrms = value("wheelset_nrms_error_percent");
            o.wheelPeak = value("wheelset_peak_error_percent");
        } else if (s.series.rows() == r.series().rows()) {
            const auto xm = r.series().get("x_table"), xs = s.series.get("x_table");
            o.wheelNrms = nrmsJ2(xm, xs);
            o.wheelPeak = peakJ3(xm, xs);
        }
    }
    return o;
}

/// The seismic case's rows: J1-J9, keyed and labelled as metrics.json's benchmark object.
constexpr const char* kCriteriaKeys[] = {"J1", "J2", "J3", "J4", "J5", "J6", "J7", "J8", "J9"};
constexpr const char* kCriteriaLabels[] = {
    "J1 delay [ms]",       "J2 NRMS x_m-x_n [%]", "J3 peak x_m-x_n [%]",
    "J4 NRMS floor 1 [%]", "J5 peak floor 1 [%]", "J6 NRMS floor 2 [%]",
    "J7 NRMS floor 3 [%]", "J8 peak floor 2 [%]", "J9 peak floor 3 [%]"};

/// The reported rows: each error's nominal value and its distribution over
/// the draws that ran to the end.
std::vector<RobustnessRow> robustnessRows(const RobustnessDraw& nominal,
                                          const std::vector<RobustnessDraw>& draws, CaseCommand runCase) {
    using Draw = const RobustnessDraw&;
    const auto summary = [&](const std::function<double(Draw)>& get, bool byMagnitude) {
        std::vector<double> v;
        for (const RobustnessDraw& d : draws)
            if (d.status == RunStatus::Ok) v.push_back(get(d));
        return summarize(v, byMagnitude);
    };
    const auto row = [&](const char* key, const char* label, bool byMagnitude, double (*get)(Draw)) {
        return RobustnessRow{key, label, get(nominal), summary(get, byMagnitude)};
    };
    if (runCase == CaseCommand::Seismic) {
        std::vector<RobustnessRow> rows;
        for (size_t j = 0; j < 9; ++j) {
            const auto get = [j](Draw d) { return d.benchmark[j]; };
            rows.push_back({kCriteriaKeys[j], kCriteriaLabels[j], get(nominal), summary(get, false)});
        }
        return rows;
    }
    std::vector<RobustnessRow> rows{
        row("J1_delay_ms", "J1 delay [ms]", true, [](Draw d) { return d.errors.J1; }),
        row("J2_nrms_percent", "J2 NRMS error [%]", false, [](Draw d) { return d.errors.J2; }),
        row("J3_peak_percent", "J3 peak error [%]", false, [](Draw d) { return d.errors.J3; })};
    if (runCase == CaseCommand::Vbi) {
        rows.push_back(row("wheelset_nrms_error_percent", "wheel set NRMS [%]", false,
                           [](Draw d) { return d.wheelNrms; }));
        rows.push_back(row("wheelset_peak_error_percent", "wheel set peak [%]", false,
                           [](Draw d) { return d.wheelPeak; }));
    }
    return rows;
}

/// robustness.json (docs/OUTPUTS.md).
JsonObject robustnessJson(const Config& cfg, const Case& nominalCase, const RobustnessResult& result,
                          const RobustnessDraw& nominal, long samples) {
    JsonObject m;
    m.set("command", "robustness").set("status", statusName(result.status));
    if (result.status == RunStatus::Interrupted) {
        JsonObject s;
        s.set("signal", signalName(interruptSignal())).set("completed_samples", result.draws);
        m.set("interrupted", s);
    }
    m.set("controller", nominalCase.controllerName())
        .set("case", commandName(result.runCase))
        .set("engine", nominalCase.engine().engine);
    if (result.runCase == CaseCommand::Seismic) {
        const SeismicParams p = SeismicParams::fromConfig(cfg);
        JsonObject c;
        c.set("record", p.record).set("partition", p.partition).set("intensity", p.intensity);
        m.set("seismic", c);
    }
    m.set("specimen", nominalCase.plant().hasSpecimen())
        .set("sensors_noise", SensorParams::fromConfig(cfg).noise);
    m.set("seed", long(result.seed)).set("samples_requested", samples).set("samples", result.draws);
    m.set("samples_completed", result.draws - result.trips);
    JsonObject sp;  // each spread.* key's value under its name
    for (const ParamSpec& k : SpreadParams::params().specs()) sp.set(k.key.substr(7), cfg.getReal(k.key));
    m.set("spreads", sp);
    if (result.spring || result.benchmarkActuator) {
        JsonObject sigma;  // the benchmark's normal draws: each key's standard deviation
        if (result.spring) sigma.set("spring.stiffness", kSpringStiffnessSigma);
        if (result.benchmarkActuator)
            sigma.set("benchmark.beta1", kBeta1Sigma)
                .set("benchmark.beta2", kBeta2Sigma)
                .set("benchmark.a3", kA3Sigma);
        m.set("normal_sigmas", sigma);
    }
    JsonObject nom;
    nom.set("status", statusName(nominal.status));
    if (!nominal.limit.empty()) nom.set("limit", nominal.limit);
    for (const RobustnessRow& r : result.rows) nom.set(r.key, r.nominal);
    m.set("nominal", nom);
    m.set("interlock_trips", result.trips);
    JsonObject why;
    for (const auto& r : result.tripReasons) why.set(r.first, r.second);
    m.set("trip_reasons", why);
    for (const RobustnessRow& r : result.rows) {
        JsonObject d;
        d.set("median", r.s.median).set("p95", r.s.p95).set("worst", r.s.worst).set("mean", r.s.mean);
        m.set(r.key, d);
    }
    m.set("wall_time_s", result.wallSeconds);
    return m;
}

using DrawRunner = std::function<RobustnessDraw(long sample, const PlantParams& plant)>;

/// The study of a validated nominal case: its plant, then the draws, each
/// run by runOne; the outputs written when out.dir is set.
RobustnessResult robustnessOf(const Config& cfg, const Case& nominalCase, long samples, const RunOutput& out,
                              const std::function<void(long, long)>& progress, const DrawRunner& runOne) {
    const SpreadParams spreads = SpreadParams::fromConfig(cfg);
    const unsigned long seed = (unsigned long)cfg.getInt("run.seed");
    const PlantParams& nominalPlant = nominalCase.plant();
    const bool writing = !out.dir.empty();
    if (writing) {
        prepareOutputDir(out.dir);
        writeFileAtomically(out.dir + "/config.ini", out.configHeader + cfg.toIni());
    }
    RobustnessResult result;
    result.warnings = nominalCase.warnings();

    // 1. The nominal plant, then the draws.
    const auto start = std::chrono::steady_clock::now();
    const RobustnessDraw nominal = runOne(0, nominalPlant);
    std::vector<RobustnessDraw>& draws = result.table;
    RunStatus status = nominal.status == RunStatus::Interrupted ? RunStatus::Interrupted : RunStatus::Ok;
    for (long i = 1; i <= samples && status == RunStatus::Ok; ++i) {
        RobustnessDraw o = runOne(i, perturbedPlant(nominalPlant, spreads, seed, i));
        if (o.status == RunStatus::Interrupted) {
            status = RunStatus::Interrupted;  // that draw is incomplete: not reported
            break;
        }
        draws.push_back(std::move(o));
        if (progress) progress(i, samples);
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // 2. robustness.csv: one row per draw.
    result.runCase = nominalCase.command();
    result.carTables = nominalPlant.isCar() ? nominalPlant.numTables() : 0;
    result.spring = nominalPlant.specimen == SpecimenKind::Spring;
    result.benchmarkActuator = nominalPlant.benchmarkActuator();
    if (!nominalPlant.isCar() && !result.spring) result.massNames = nominalPlant.vehicle.massNames();
    if (writing) writeFileAtomically(out.dir + "/robustness.csv", robustnessCsv(result));

    // 3. The distribution over the draws that ran to the end.
    for (const RobustnessDraw& d : draws) {
        if (d.status == RunStatus::Ok) continue;
        ++result.trips;
        ++result.tripReasons[d.limit];
    }
    result.status = status;
    result.controller = nominalCase.controllerName();
    result.engine = nominalCase.engine().engine;
    result.specimen = nominalPlant.hasSpecimen();
    result.seed = seed;
    result.spreads = spreads;
    result.draws = long(draws.size());
    result.rows = robustnessRows(nominal, draws, result.runCase);
    result.wallSeconds = wall;
    result.summary = robustnessJson(cfg, nominalCase, result, nominal, samples);
    if (writing) result.summary.write(out.dir + "/robustness.json");
    return result;
}

}  // namespace

RobustnessResult runRobustness(const Config& cfg, CaseCommand runCase, long samples, const RunOutput& out,
                               const std::function<void(long, long)>& progress) {
    // Validate everything before writing anything.
    const bool vbiCase = runCase == CaseCommand::Vbi;
    parseInteger("samples", std::to_string(samples), 1, kMaxRobustnessSamples);
    const Case nominalCase(runCase, cfg, vbiCase);  // the nominal design; a table controller
    requireSeismicLoop(nominalCase);
    if (nominalCase.vbiModel() != VbiModel::Rths)
        throw ConfigError(
            "controller", nominalCase.controllerName(),
            "the standard model is a vehicle-bridge coupling (vrths vbi), not a table controller");
    const double Ts = nominalCase.engine().samplePeriod(), maxLag = cfg.getReal("metrics.max_lag");
    return robustnessOf(cfg, nominalCase, samples, out, progress, [&](long i, const PlantParams& plant) {
        return runDraw(nominalCase, i, plant, Ts, maxLag);
    });
}

}  // namespace vrths
