// `vrths robustness`: the plant is perturbed, the controller keeps
// its nominal design; the outputs hold one row per draw and the
// distribution of J1-J3 (the seismic case: J1-J9).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>

#include "SafetySupport.h"
#include "SeismicSupport.h"
#include "apps/runs/Robustness.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

std::vector<std::vector<std::string>> readRows(const std::string& path) {
    std::ifstream in(path);
    std::vector<std::vector<std::string>> rows;
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, ',')) cells.push_back(c);
        if (!line.empty() && line.back() == ',') cells.push_back("");
        rows.push_back(cells);
    }
    return rows;
}

size_t indexOf(const std::vector<std::string>& header, const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return size_t(it - header.begin());
}

}  // namespace

TEST(Robustness, DrawsStayWithinTheSpreadsAndTheTableIsWritten) {
    const std::string dir = tempPath("robust");
    std::string out, err;
    ASSERT_EQ(runVrths("robustness --controller outer --samples 6 --out " + dir, &err, &out), 0) << err;
    for (const char* f : {"robustness.csv", "robustness.json", "config.ini"})
        EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
    for (const char* line :
         {"J1 delay [ms]", "J2 NRMS error [%]", "J3 peak error [%]", "interlock trips: 0 of 6"})
        EXPECT_NE(out.find(line), std::string::npos) << line << "\n" << out;
    const auto rows = readRows(dir + "/robustness.csv");
    ASSERT_EQ(rows.size(), 7u);
    const auto& h = rows[0];
    const std::vector<std::pair<std::string, std::pair<double, double>>> params{
        {"bulk_modulus", {7.8e8, 0.2}},     {"platen_mass", {578.57, 0.1}}, {"leakage", {2.87e-10, 0.5}},
        {"valve_gain", {0.0024, 0.2}},      {"wheel_mass", {633.5, 0.1}},   {"mass_carbody", {4223.25, 0.1}},
        {"stiffness_bogie", {886000, 0.2}}, {"damping_bogie", {10000, 0.0}}};
    std::set<std::string> distinct;
    for (size_t r = 1; r < rows.size(); ++r) {
        EXPECT_EQ(rows[r][indexOf(h, "status")], "ok");
        for (const auto& p : params) {
            const double v = std::stod(rows[r][indexOf(h, p.first)]), nominal = p.second.first;
            EXPECT_LE(std::abs(v / nominal - 1), p.second.second + 1e-9) << p.first << " row " << r;
        }
        distinct.insert(rows[r][indexOf(h, "J2_nrms_percent")]);
    }
    EXPECT_EQ(distinct.size(), 6u);  // every draw is a different plant
    const std::string json = slurp(dir + "/robustness.json");
    EXPECT_EQ(jsonRaw(json, "status"), "ok");
    EXPECT_EQ(jsonRaw(json, "engine"), "reference");  // the default for robustness
    EXPECT_EQ(long(jsonNumber(json, "samples")), 6);
    EXPECT_EQ(long(jsonNumber(json, "interlock_trips")), 0);
    for (const char* k : {"\"median\"", "\"p95\"", "\"worst\"", "\"nominal\"", "\"spreads\""})
        EXPECT_NE(json.find(k), std::string::npos) << k;
    // The same seed draws the same plants.
    const std::string again = tempPath("robust_again");
    ASSERT_EQ(runVrths("robustness --controller outer --samples 6 --out " + again), 0);
    EXPECT_EQ(slurp(again + "/robustness.csv"), slurp(dir + "/robustness.csv"));
    fs::remove_all(dir);
    fs::remove_all(again);
}

TEST(Robustness, TheControllerKeepsItsNominalDesign) {
    // drc's only design input from the table parameters is the platen mass
    // (model.platen_mass = 0 means table.platen_mass). Perturb the platen
    // mass alone: draw 1 must equal a chirp run on that plant with the
    // design pinned to the nominal 578.57 kg, not one designed for the draw.
    const std::string spreads =
        " --spread.bulk_modulus 0 --spread.leakage 0 --spread.valve_gain 0 --spread.vehicle_masses 0"
        " --spread.vehicle_stiffnesses 0 --spread.vehicle_dampings 0 --spread.platen_mass 0.3";
    const std::string dir = tempPath("robust_nominal");
    ASSERT_EQ(runVrths("robustness --controller drc --samples 1" + spreads + " --out " + dir), 0);
    const auto rows = readRows(dir + "/robustness.csv");
    ASSERT_EQ(rows.size(), 2u);
    const std::string mass = rows[1][indexOf(rows[0], "platen_mass")];
    const double J2 = std::stod(rows[1][indexOf(rows[0], "J2_nrms_percent")]);
    EXPECT_GT(std::abs(std::stod(mass) / 578.57 - 1), 0.01);  // really perturbed
    const std::string pinned = tempPath("pinned"), redesigned = tempPath("redesigned");
    const std::string chirp = "chirp --engine reference --controller drc --table.platen_mass " + mass;
    ASSERT_EQ(runVrths(chirp + " --model.platen_mass 578.57 --out " + pinned), 0);
    ASSERT_EQ(runVrths(chirp + " --out " + redesigned), 0);
    EXPECT_NEAR(jsonNumber(slurp(pinned + "/metrics.json"), "J2_nrms_percent"), J2, 1e-7 * J2);
    EXPECT_GT(std::abs(jsonNumber(slurp(redesigned + "/metrics.json"), "J2_nrms_percent") - J2), 1e-6 * J2);
    for (const auto& d : {dir, pinned, redesigned}) fs::remove_all(d);
}

TEST(Robustness, ZeroSpreadsReproduceTheNominalRunAndTheVbiCaseReportsWheelSetErrors) {
    const std::string zero =
        " --spread.bulk_modulus 0 --spread.platen_mass 0 --spread.leakage 0 --spread.valve_gain 0"
        " --spread.vehicle_masses 0 --spread.vehicle_stiffnesses 0 --spread.vehicle_dampings 0";
    const std::string dir = tempPath("robust_vbi");
    std::string out, err;
    ASSERT_EQ(
        runVrths("robustness --controller drc --case vbi --samples 2" + zero + " --out " + dir, &err, &out),
        0)
        << err;
    EXPECT_NE(out.find("wheel set NRMS [%]"), std::string::npos) << out;
    const std::string json = slurp(dir + "/robustness.json");
    const auto rows = readRows(dir + "/robustness.csv");
    ASSERT_EQ(rows.size(), 3u);
    const size_t wn = indexOf(rows[0], "wheelset_nrms_error_percent");
    EXPECT_EQ(rows[1][wn], rows[2][wn]);
    // The vbi run with --compare-standard on the nominal plant gives the same number.
    const std::string single = tempPath("vbi_single");
    ASSERT_EQ(runVrths("vbi --engine reference --controller drc --compare-standard --out " + single), 0);
    const double expected = jsonNumber(slurp(single + "/metrics.json"), "wheelset_nrms_error_percent");
    EXPECT_NEAR(std::stod(rows[1][wn]), expected, 1e-8 * expected);
    EXPECT_NEAR(jsonNumber(json.substr(json.find("\"nominal\"")), "wheelset_nrms_error_percent"), expected,
                1e-8 * expected);
    fs::remove_all(dir);
    fs::remove_all(single);
}

namespace {

nlohmann::json readJson(const std::string& path) { return nlohmann::json::parse(slurp(path)); }

}  // namespace

TEST(Robustness, SeismicDrawsAreTheBenchmarksNormalPerturbations) {
    // The benchmark (Silva et al. 2020) draws k_e + 50e3 N(0,1), beta1 +
    // 3.3 N(0,1), beta2 + 3.3e3 N(0,1), a3 + 1.3 N(0,1). Over n draws the
    // sample mean is within 5 sigma / sqrt(n) of the nominal value and the
    // sample standard deviation within 5 / sqrt(2 n) of sigma (relative;
    // each bound five standard errors of its estimate).
    PlantParams benchmark;
    benchmark.specimen = SpecimenKind::Spring;
    benchmark.actuator = ActuatorModel::Benchmark;
    PlantParams eq13 = benchmark;
    eq13.actuator = ActuatorModel::Eq13;
    const SpreadParams spreads;
    const long n = 20000;
    struct Drawn {
        const char* name;
        double nominal, sigma;
        double (*get)(const PlantParams&);
    };
    const Drawn drawn[] = {{"k_e", 1.19e6, 50e3, [](const PlantParams& p) { return p.spring.stiffness; }},
                           {"beta1", 425, 3.3, [](const PlantParams& p) { return p.benchmark.beta1; }},
                           {"beta2", 9.9976e4, 3.3e3, [](const PlantParams& p) { return p.benchmark.beta2; }},
                           {"a3", 3.3, 1.3, [](const PlantParams& p) { return p.benchmark.a3; }}};
    std::vector<std::vector<double>> values(4);
    std::vector<double> eq13Stiffness;
    for (long i = 1; i <= n; ++i) {
        const PlantParams p = perturbedPlant(benchmark, spreads, 1, i);
        for (size_t k = 0; k < 4; ++k) values[k].push_back(drawn[k].get(p));
        // c_e follows k_e through zeta_e; Eq. 13's table is not drawn on the benchmark's actuator.
        ASSERT_NEAR(p.spring.damping(), 2 * 0.0097 * std::sqrt(p.spring.stiffness * 29.13), 1e-9);
        ASSERT_EQ(p.table.bulkModulus, benchmark.table.bulkModulus);
        // On Eq. 13's table: its own draws within the spreads, and k_e as the benchmark draws it.
        const PlantParams q = perturbedPlant(eq13, spreads, 1, i);
        ASSERT_LE(std::abs(q.table.leakage / eq13.table.leakage - 1), spreads.leakage);
        ASSERT_EQ(q.benchmark.beta1, 425.0);
        eq13Stiffness.push_back(q.spring.stiffness);
    }
    values.push_back(eq13Stiffness);
    for (size_t k = 0; k < values.size(); ++k) {
        const Drawn& d = drawn[k < 4 ? k : 0];
        double mean = 0, s2 = 0;
        for (double v : values[k]) mean += v / double(n);
        for (double v : values[k]) s2 += (v - mean) * (v - mean) / double(n - 1);
        EXPECT_NEAR(mean, d.nominal, 5 * d.sigma / std::sqrt(double(n))) << d.name << " " << k;
        EXPECT_NEAR(std::sqrt(s2) / d.sigma, 1.0, 5 / std::sqrt(2.0 * double(n))) << d.name << " " << k;
    }
    // A draw depends on the seed and its number only.
    EXPECT_EQ(perturbedPlant(benchmark, spreads, 1, 7).benchmark.a3, values[3][6]);
    EXPECT_NE(perturbedPlant(benchmark, spreads, 2, 7).benchmark.a3, values[3][6]);
}

TEST(Robustness, SeismicCaseReportsJ1ToJ9AndItsNominalTrialIsThePlainSeismicRun) {
    const std::string record = shortElCentroFile(3.0);
    const std::string keys = " --seismic.record file --seismic.file " + record;
    const std::string dir = tempPath("robust_seismic"), plain = tempPath("robust_seismic_plain");
    std::string out, err;
    ASSERT_EQ(runVrths("robustness --case seismic --samples 3" + keys + " --out " + dir, &err, &out), 0)
        << err;
    ASSERT_EQ(runVrths("seismic --engine reference" + keys + " --out " + plain, &err), 0) << err;
    for (const char* line :
         {"J1 delay [ms]", "J2 NRMS x_m-x_n [%]", "J9 peak floor 3 [%]", "mean", "interlock trips: 0 of 3"})
        EXPECT_NE(out.find(line), std::string::npos) << line << "\n" << out;
    const nlohmann::json j = readJson(dir + "/robustness.json"), m = readJson(plain + "/metrics.json");
    EXPECT_EQ(j["case"], "seismic");
    EXPECT_EQ(j["controller"], "pi-lead");  // vrths seismic's defaults
    EXPECT_EQ(j["engine"], "reference");
    EXPECT_EQ(j["seismic"]["record"], "file");
    EXPECT_EQ(j["samples"], 3);
    EXPECT_EQ(j["normal_sigmas"]["spring.stiffness"], 50e3);
    EXPECT_EQ(j["normal_sigmas"]["benchmark.a3"], 1.3);
    const auto rows = readRows(dir + "/robustness.csv");
    ASSERT_EQ(rows.size(), 4u);
    for (const char* c :
         {"spring_stiffness", "spring_damping", "benchmark_beta1", "benchmark_beta2", "benchmark_a3"})
        indexOf(rows[0], c);
    for (int k = 1; k <= 9; ++k) {
        const std::string J = "J" + std::to_string(k);
        // The nominal trial is `vrths seismic` on the same keys, bit for bit.
        EXPECT_EQ(j["nominal"][J].get<double>(), m["benchmark"][J].get<double>()) << J;
        // mean, p95 and worst of the table's column.
        std::vector<double> v;
        for (size_t r = 1; r < rows.size(); ++r) v.push_back(std::stod(rows[r][indexOf(rows[0], J)]));
        std::sort(v.begin(), v.end());
        const double mean = (v[0] + v[1] + v[2]) / 3, p95 = v[1] + 0.9 * (v[2] - v[1]);
        EXPECT_NEAR(j[J]["mean"].get<double>(), mean, 1e-9 * std::abs(mean)) << J;
        EXPECT_NEAR(j[J]["p95"].get<double>(), p95, 1e-9 * std::abs(p95)) << J;
        EXPECT_NEAR(j[J]["worst"].get<double>(), v[2], 1e-9 * std::abs(v[2])) << J;
        EXPECT_NEAR(j[J]["median"].get<double>(), v[1], 1e-9 * std::abs(v[1])) << J;
    }
    // Every draw is another plant and its criteria differ.
    EXPECT_NE(rows[1][indexOf(rows[0], "J2")], rows[2][indexOf(rows[0], "J2")]);
    EXPECT_NE(rows[1][indexOf(rows[0], "spring_stiffness")], rows[2][indexOf(rows[0], "spring_stiffness")]);
    for (const auto& d : {dir, plain}) fs::remove_all(d);
    fs::remove(record);
}

TEST(Robustness, SeismicCaseRefusesBadInputAndWritesNothing) {
    const std::string record = shortElCentroFile(1.0);
    const std::string keys = " --seismic.record file --seismic.file " + record;
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        {"--case seismic --samples 0" + keys, {"samples", "'0'"}},
        {"--case seismic --samples 3 --seismic.record nowhere", {"seismic.record", "nowhere"}},
        {"--case seismic --samples 3 --seismic.actuator ideal" + keys, {"seismic.actuator", "ideal"}},
        {"--case seismic --samples 3 --specimen quarter" + keys, {"specimen", "quarter"}},
        {"--case quake --samples 3", {"case", "quake"}},
        {"--case chirp --samples 3 --record kobe", {"seismic.record", "kobe", "--case seismic"}},
        {"--samples 3 --seismic.partition 2", {"seismic.partition", "'2'", "--case seismic"}},
    };
    for (const auto& [args, words] : cases) {
        const std::string dir = tempPath("robust_seismic_bad");
        fs::remove_all(dir);
        std::string err;
        EXPECT_EQ(runVrths("robustness " + args + " --out " + dir, &err), 2) << args;
        for (const std::string& w : words) EXPECT_NE(err.find(w), std::string::npos) << args << ": " << err;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
        EXPECT_FALSE(fs::exists(dir)) << args;
    }
    fs::remove(record);
}

namespace {

/// Draw `sample` of run.seed `seed`'s stream as Robustness.cpp documents it
/// (mt19937_64 seeded by seed_seq{seed, sample, 0x0b057}, one
/// std::normal_distribution(0, 1), one std::uniform_real_distribution(-1, 1)).
struct DrawStream {
    std::seed_seq seq;
    std::mt19937_64 rng;
    std::normal_distribution<double> n{0.0, 1.0};
    std::uniform_real_distribution<double> u{-1.0, 1.0};
    DrawStream(unsigned long seed, long sample) : seq{seed, (unsigned long)sample, 0x0b057UL}, rng(seq) {}
    double normal() { return n(rng); }
    double uniform() { return u(rng); }
};

/// The cell of `row` in column `name` as a number.
double cell(const std::vector<std::vector<std::string>>& rows, size_t row, const std::string& name) {
    return std::stod(rows.at(row).at(indexOf(rows[0], name)));
}

}  // namespace

// The benchmark's actuator (Silva et al. 2020) draws beta1 + 3.3 N(0,1),
// beta2 + 3.3e3 N(0,1), a3 + 1.3 N(0,1) on every table; the car on 2
// tables draws each table's three on its own (table 1 first), then its
// masses and stiffnesses within spread.vehicle_*; the quarter vehicle its
// three, then its wheel and masses. The expected values come from the
// documented stream, drawn here by hand; robustness.csv prints 10 digits.
TEST(Robustness, BenchmarkActuatorChirpDrawsBeta1Beta2A3OnEveryTable) {
    const std::string dir = tempPath("robust_bm_car"), quarter = tempPath("robust_bm_quarter");
    std::string err;
    // The car on the benchmark's (29 kg specimen) actuator trips at once; the draws are still reported.
    ASSERT_EQ(runVrths("robustness --specimen car --tables 2 --actuator.model benchmark --samples 3 "
                       "--chirp.duration 0.2 --out " +
                           dir,
                       &err),
              0)
        << err;
    const auto near = [](double v, double expected) { EXPECT_NEAR(v, expected, 1e-9 * std::abs(expected)); };
    auto rows = readRows(dir + "/robustness.csv");
    ASSERT_EQ(rows.size(), 4u);
    for (const char* absent : {"bulk_modulus_1", "valve_gain_2", "benchmark_beta1", "benchmark_beta1_3"})
        EXPECT_EQ(std::find(rows[0].begin(), rows[0].end(), absent), rows[0].end()) << absent;
    for (long i = 1; i <= 3; ++i) {
        DrawStream s(1, i);
        for (int j = 1; j <= 2; ++j) {
            const std::string t = "_" + std::to_string(j);
            near(cell(rows, size_t(i), "benchmark_beta1" + t), 425.0 + 3.3 * s.normal());
            near(cell(rows, size_t(i), "benchmark_beta2" + t), 9.9976e4 + 3.3e3 * s.normal());
            near(cell(rows, size_t(i), "benchmark_a3" + t), 3.3 + 1.3 * s.normal());
        }
        near(cell(rows, size_t(i), "body_mass"), 44000.0 * (1 + 0.1 * s.uniform()));
        near(cell(rows, size_t(i), "body_pitch_inertia"), 2.7e6 * (1 + 0.1 * s.uniform()));
    }
    const nlohmann::json j = readJson(dir + "/robustness.json");
    EXPECT_EQ(j["normal_sigmas"]["benchmark.beta2"], 3.3e3);
    EXPECT_FALSE(j["normal_sigmas"].contains("spring.stiffness"));

    ASSERT_EQ(
        runVrths("robustness --actuator.model benchmark --samples 2 --chirp.duration 0.2 --out " + quarter,
                 &err),
        0)
        << err;
    rows = readRows(quarter + "/robustness.csv");
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(std::find(rows[0].begin(), rows[0].end(), "bulk_modulus"), rows[0].end());
    for (long i = 1; i <= 2; ++i) {
        DrawStream s(1, i);
        near(cell(rows, size_t(i), "benchmark_beta1"), 425.0 + 3.3 * s.normal());
        near(cell(rows, size_t(i), "benchmark_beta2"), 9.9976e4 + 3.3e3 * s.normal());
        near(cell(rows, size_t(i), "benchmark_a3"), 3.3 + 1.3 * s.normal());
        near(cell(rows, size_t(i), "wheel_mass"), 633.5 * (1 + 0.1 * s.uniform()));
        near(cell(rows, size_t(i), "mass_bogie"), 514.0 * (1 + 0.1 * s.uniform()));
    }
    for (const auto& d : {dir, quarter}) fs::remove_all(d);
}

// Eq. 13's table spreads (spread.bulk_modulus, platen_mass, leakage,
// valve_gain) mean nothing on the benchmark's actuator: away from their
// defaults they are refused, from the command line or a --config file, by
// robustness (chirp, the car, seismic) and tune --robust, nothing written.
// The vehicle's spreads apply to the benchmark's actuator too, and a table
// spread at its default (as a run's config.ini carries it) is accepted.
TEST(Robustness, TableSpreadsWithTheBenchmarkActuatorAreRefused) {
    const std::string record = shortElCentroFile(1.0);
    const std::string seismic = " --case seismic --seismic.record file --seismic.file " + record;
    const std::string ini = tempPath("robust_bm_spread.ini");
    {
        std::ofstream f(ini);
        f << "actuator.model = benchmark\n[spread]\nvalve_gain = 0.05\n";
    }
    const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
        {"robustness --actuator.model benchmark --samples 2 --spread.bulk_modulus 0.3",
         {"spread.bulk_modulus", "'0.3'", "actuator.model = benchmark"}},
        {"robustness --actuator.model benchmark --specimen car --tables 2 --samples 2 --spread.leakage 0",
         {"spread.leakage", "'0'", "actuator.model = benchmark"}},
        {"robustness --samples 2 --spread.platen_mass 0.05" + seismic,
         {"spread.platen_mass", "'0.05'", "actuator.model = benchmark"}},
        {"robustness --samples 2 --config " + ini,
         {"spread.valve_gain", "'0.05'", "actuator.model = benchmark"}},
        {"tune --controller outer --actuator.model benchmark --robust 2 --budget 5 --chirp.duration 0.2 "
         "--spread.valve_gain 0.4",
         {"spread.valve_gain", "'0.4'", "actuator.model = benchmark"}},
        {"tune --robust 2 --budget 5 --params pi_lead.kp --spread.bulk_modulus 0.1" + seismic,
         {"spread.bulk_modulus", "'0.1'", "actuator.model = benchmark"}},
    };
    for (const auto& [args, words] : cases) {
        const std::string dir = tempPath("robust_bm_spread");
        fs::remove_all(dir);
        std::string err;
        EXPECT_EQ(runVrths(args + " --out " + dir, &err), 2) << args;
        for (const std::string& w : words) EXPECT_NE(err.find(w), std::string::npos) << args << ": " << err;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
        EXPECT_FALSE(fs::exists(dir)) << args;
    }
    const std::string ok = tempPath("robust_bm_spread_ok");
    std::string err;
    EXPECT_EQ(runVrths("robustness --actuator.model benchmark --samples 1 --chirp.duration 0.2 "
                       "--spread.vehicle_masses 0.3 --spread.bulk_modulus 0.2 --out " +
                           ok,
                       &err),
              0)
        << err;
    fs::remove_all(ok);
    fs::remove(ini);
    fs::remove(record);
}
