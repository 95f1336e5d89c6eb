// The car on its tables (specimen = car, docs/MODEL.md section 14) through
// the binary, on a short bridge so that each run is well under a second of
// simulated time: the standard model of the car in Simbody against the one
// written independently in Eigen; ideal tables under the sampled RTHS
// substructure against the continuously coupled standard model; the RTHS of
// the car on both engines; and the car of the paper's Tab. 1 times 8 on one
// table 8 times Tab. 2's, which is exactly 8 quarter vehicles: its table must
// move as the quarter vehicle's does, with 8 times the force.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "TestSupport.h"
#include "models/Files.h"
#include "models/Json.h"
#include "models/TimeSeries.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

/// One 30 m span with 4 modes, the car starting 2 m before it: the run
/// lasts (2 + 19.875 + 30) m / 97.2 m/s + 0.2 s = 0.73 s at 350 km/h.
const std::string kShortBridge =
    "--specimen car --table.scale 1 --bridge.spans 30 --bridge.modes 4 --run.approach 2 --run.lead_out 0.2 ";

struct RunFiles {
    TimeSeries ts;
    nlohmann::ordered_json metrics;
};

RunFiles run(const std::string& command, const std::string& args, const std::string& name) {
    const std::string dir = tempPath("car_vbi_" + name);
    std::string err;
    EXPECT_EQ(runVrths(command + " " + args + " --out " + dir, &err), 0) << args << "\n" << err;
    RunFiles r{TimeSeries::readCsv(dir + "/timeseries.csv"), readJsonFile(dir + "/metrics.json")};
    fs::remove_all(dir);
    return r;
}

std::vector<std::string> tableColumns(const char* quantity, int tables) {
    std::vector<std::string> c;
    for (int j = 1; j <= tables; ++j) c.push_back(std::string(quantity) + "_" + std::to_string(j));
    return c;
}

double nrmsPercent(const std::vector<double>& a, const std::vector<double>& ref) {
    double e = 0, r = 0;
    for (size_t i = 0; i < a.size(); ++i) e += (a[i] - ref[i]) * (a[i] - ref[i]), r += ref[i] * ref[i];
    return 100 * std::sqrt(e / r);
}

}  // namespace

// The standard model (ideal tables, rigid contact): Simbody (accuracy 1e-9)
// against Eigen (RK4, 10 substeps), on 4 tables and on 2 (each bogie's
// wheel sets on one platen, the mean of their track): every signal, the
// car's accelerations included, within 1e-5 of its peak (measured 4e-6 on
// the bogies' accelerations, 2e-7 on the car body's, 1e-7 and below on the
// coordinates, tables, loads and bridge). Both integrators stop where an axle
// passes a support, whose slope kink makes the primary dampers' forces jump;
// stepping across it, as they did before, left 2e-4 of the peak on the
// bogies' pitch and 4e-4 on the accelerations, and would fail here.
//
// And on the german-low track, 4 tables (measured 5e-7 on the bogies'
// pitch acceleration, 3e-8 and below elsewhere): each model takes the
// track under the axles its own way (Simbody per axle, Eigen by angle
// addition over the four axles at once).
TEST(CarVbi, StandardModelSimbodyMatchesEigen) {
    for (const auto& [tables, track] :
         std::vector<std::pair<int, std::string>>{{4, ""}, {2, ""}, {4, " --irregularity german-low"}}) {
        const std::string args =
            kShortBridge + "--controller standard --tables " + std::to_string(tables) + track;
        const RunFiles a = run("vbi", args + " --engine simbody --simbody.accuracy 1e-9", "std_sb");
        const RunFiles b = run("vbi", args + " --engine reference --reference.substeps 10", "std_ref");
        ASSERT_EQ(a.ts.rows(), b.ts.rows());
        std::vector<std::string> cols = {"midspan_1",     "x_carbody", "theta_carbody",
                                         "x_bogie_1",     "x_bogie_2", "a_carbody",
                                         "alpha_carbody", "a_bogie_1", "a_bogie_2"};
        if (tables == 4)
            for (const char* c : {"theta_bogie_1", "theta_bogie_2", "alpha_bogie_1", "alpha_bogie_2"})
                cols.push_back(c);
        // On two platens the bogies never pitch (docs/MODEL.md 14.3).
        if (tables == 2)
            for (const RunFiles* r : {&a, &b}) EXPECT_EQ(peakOf(r->ts.get("theta_bogie_2")), 0.0);
        for (const auto& c : tableColumns("x_table", tables)) cols.push_back(c);
        for (const auto& c : tableColumns("F_I", 4)) cols.push_back(c);
        for (const auto& col : cols) {
            const auto xa = a.ts.get(col), xb = b.ts.get(col);
            EXPECT_GT(peakOf(xb), 0) << col;
            EXPECT_LT(maxAbsDiff(xa, xb), 1e-5 * peakOf(xb)) << tables << " tables" << track << ", " << col;
        }
    }
}

// Ideal tables under the RTHS substructure (standard-sampled: the bridge
// sampled at 1 kHz, each axle's load held over the sample, each platen
// moving linearly to its target) against the continuously coupled standard
// model, on both engines: the sampling alone adds a small error to the
// wheel sets' motion (at most 0.07 % on this short span, whose modes reach
// 157 Hz), far below the controllers' (several %).
TEST(CarVbi, SampledIdealTablesEqualTheStandardModel) {
    const std::string args = kShortBridge + "--tables 4";
    const RunFiles sampled =
        run("vbi", args + " --controller standard-sampled --engine reference --compare-standard", "sampled");
    const double e = sampled.metrics["standard"]["wheelset_nrms_error_percent"].get<double>();
    EXPECT_GT(e, 0.0);
    EXPECT_LT(e, 0.1);
    const RunFiles sb =
        run("vbi", args + " --controller standard --engine simbody --simbody.accuracy 1e-7", "std_sb");
    ASSERT_EQ(sb.ts.rows(), sampled.ts.rows());
    for (const auto& col : tableColumns("x_table", 4))
        EXPECT_LT(nrmsPercent(sampled.ts.get(col), sb.ts.get(col)), 0.1) << col;
}

// The RTHS of the car with drc on its 4 tables, noise off: the Simbody
// plant (one multibody system, one Eq. 13 actuator per table) against the
// Eigen reference model written independently. The car body and the bridge
// within 1e-5 of the peak (measured 1e-6); the tables 3e-5 (measured 1e-5)
// and their forces and pressures 3e-4 (measured 9e-5): the wheel sets'
// inertia carries the integrators' error at the supports' kinks into them.
TEST(CarVbi, EnginesAgreeOnTheDrcRun) {
    const std::string args = kShortBridge + "--tables 4 --controller drc --sensors.noise off";
    const RunFiles a = run("vbi", args + " --engine simbody --simbody.accuracy 1e-7", "drc_sb");
    const RunFiles b = run("vbi", args + " --engine reference --reference.substeps 10", "drc_ref");
    std::vector<std::pair<std::string, double>> cols = {
        {"x_carbody", 1e-5}, {"theta_carbody", 1e-5}, {"midspan_1", 1e-5}, {"theta_bogie_1", 3e-4}};
    for (const auto& c : tableColumns("x_table", 4)) cols.push_back({c, 3e-5});
    for (const char* q : {"F_actuator", "p_load"})
        for (const auto& c : tableColumns(q, 4)) cols.push_back({c, 3e-4});
    for (const auto& [col, tolerance] : cols) {
        const auto xa = a.ts.get(col), xb = b.ts.get(col);
        EXPECT_GT(peakOf(xb), 0) << col;
        EXPECT_LT(maxAbsDiff(xa, xb), tolerance * peakOf(xb)) << col;
    }
}

// The chirp on table 1 of 2, table 2 holding (chirp.table = 1, the coupling
// measurement), noise off, on both engines: they agree (the body and the
// driven table within 2e-5 of the peak, measured 1e-5; the holding table's
// small response within 1e-5 of the driven table's peak), and on two platens
// the bogies never pitch (docs/MODEL.md 14.3: their pitch is driven only by
// the difference of a bogie's two wheel sets, which share a platen).
TEST(CarChirp, EnginesAgreeAndTwoTablesNeverPitchTheBogies) {
    const std::string args =
        "--specimen car --table.scale 1 --tables 2 --controller drc --sensors.noise off --chirp.duration 1 "
        "--chirp.table 1";
    const RunFiles a = run("chirp", args + " --engine simbody --simbody.accuracy 1e-7", "chirp_sb");
    const RunFiles b = run("chirp", args + " --engine reference --reference.substeps 10", "chirp_ref");
    const double driven = peakOf(b.ts.get("x_table_1"));
    for (const char* col :
         {"x_table_1", "F_actuator_1", "x_carbody", "theta_carbody", "a_carbody", "alpha_carbody"})
        EXPECT_LT(maxAbsDiff(a.ts.get(col), b.ts.get(col)), 2e-5 * peakOf(b.ts.get(col))) << col;
    EXPECT_GT(peakOf(b.ts.get("x_table_2")), 1e-4 * driven);  // it is coupled
    EXPECT_LT(maxAbsDiff(a.ts.get("x_table_2"), b.ts.get("x_table_2")), 1e-5 * driven);
    for (const RunFiles* r : {&a, &b})
        for (const char* col : {"theta_bogie_1", "theta_bogie_2"})
            EXPECT_EQ(peakOf(r->ts.get(col)), 0.0) << col;
    // metrics.json's coupling is table 2's response against table 1's.
    const auto& coupling = b.metrics["coupling"];
    EXPECT_EQ(coupling["driven_table"], 1);
    EXPECT_NEAR(coupling["tables"][0]["peak_ratio"].get<double>(), peakOf(b.ts.get("x_table_2")) / driven,
                1e-6 * peakOf(b.ts.get("x_table_2")) / driven);
}

// Tab. 1 is a per-wheel share of a car (docs/MODEL.md section 14.3): the car
// with m_c = 8 m_c,Tab1, m_t = 4 m_b, m_w = 2 m_w,Tab1, k1 = 2 k_b, c1 = 2 c_b,
// k2 = 4 k_c, c2 = 4 c_c on one platen under all four wheel sets, on a table
// 8 times Tab. 2's (table.scale 8), is 8 quarter vehicles side by side: the
// same chirp with drc (noise off) moves its table as the quarter vehicle's
// moves Tab. 2, its car body and bogies as the quarter vehicle's masses, with
// 8 times the actuator force.
TEST(CarVbi, TabOneCarTimesEightOnOneTableIsEightQuarterVehicles) {
    const std::string car =
        "--specimen car --tables 1 --table.scale 8 --car.body_mass 33786 --car.bogie_mass 2056 "
        "--car.wheelset_mass 1267 --car.primary_stiffness 1772000 --car.primary_damping 20000 "
        "--car.secondary_stiffness 450000 --car.secondary_damping 20000";
    const std::string chirp = " --controller drc --sensors.noise off --chirp.duration 4 --engine reference";
    const RunFiles q = run("chirp", chirp, "quarter");
    const RunFiles c = run("chirp", car + chirp, "car8");
    ASSERT_EQ(q.ts.rows(), c.ts.rows());
    const auto pairs = {
        std::pair{"x_table", "x_table_1"}, {"x_carbody", "x_carbody"}, {"x_bogie", "x_bogie_1"}};
    for (const auto& [qc, cc] : pairs)
        EXPECT_LT(maxAbsDiff(c.ts.get(cc), q.ts.get(qc)), 1e-9 * peakOf(q.ts.get(qc))) << cc;
    const auto Fq = q.ts.get("F_actuator"), Fc = c.ts.get("F_actuator_1");
    std::vector<double> Fq8(Fq.size());
    for (size_t i = 0; i < Fq.size(); ++i) Fq8[i] = 8 * Fq[i];
    EXPECT_LT(maxAbsDiff(Fc, Fq8), 1e-9 * peakOf(Fq8));
    EXPECT_NEAR(c.metrics["J2_nrms_percent"].get<double>(), q.metrics["J2_nrms_percent"].get<double>(), 1e-9);
    // The pitch is never excited on one platen.
    EXPECT_LT(peakOf(c.ts.get("theta_carbody")), 1e-12);
}

// table.scale = auto (the default): the car's table is 2 per wheel set on
// its platen, 8, 4, 2 on 1, 2, 4 tables (the studies' scales), the same run
// as the explicit value, bit for bit; metrics.json, config.ini (`auto`, as
// given) and the summary line say so, with the force margin. The quarter
// vehicle's auto is 1: Tab. 2, the run as before.
TEST(CarChirp, DefaultTableScaleIsTwoPerWheelSetOnThePlaten) {
    const std::string chirp = " --controller drc --sensors.noise off --chirp.duration 0.3 --engine reference";
    for (const auto& [tables, scale] : {std::pair{1, 8}, {2, 4}, {4, 2}}) {
        const std::string car = "--specimen car --tables " + std::to_string(tables) + chirp;
        const std::string dir = tempPath("car_auto_" + std::to_string(tables));
        std::string err, out;
        ASSERT_EQ(runVrths("chirp " + car + " --out " + dir, &err, &out), 0) << err;
        const auto m = readJsonFile(dir + "/metrics.json");
        EXPECT_EQ(m.value("table_scale", 0.0), double(scale)) << tables;
        EXPECT_EQ(m.value("table_scale_auto", false), true) << tables;
        // Tab. 2's A_p p_s = 3225 mm^2 x 270 bar = 87.075 kN, times the scale.
        EXPECT_NEAR(m.value("table_force_capacity_N", 0.0), scale * 3225e-6 * 2.7e7, 1e-6 * scale * 87075);
        double F = 0;
        for (const auto& f : m.at("max_abs_F_actuator_per_table")) F = std::max(F, f.get<double>());
        EXPECT_EQ(m.value("max_abs_F_actuator_N", -1.0), F);
        EXPECT_EQ(m.value("force_capacity_fraction", -1.0), F / m.value("table_force_capacity_N", 0.0));
        EXPECT_NE(out.find("table.scale " + std::to_string(scale) + " (auto: 2 per wheel set on the platen)"),
                  std::string::npos)
            << out;
        EXPECT_NE(out.find("% of it"), std::string::npos) << out;
        const std::string ini = readFile(dir + "/config.ini", "config");
        EXPECT_NE(ini.find("\nscale = auto\n", ini.find("[table]")), std::string::npos);
        const TimeSeries autoTs = TimeSeries::readCsv(dir + "/timeseries.csv");
        fs::remove_all(dir);
        const RunFiles given = run("chirp", car + " --table.scale " + std::to_string(scale), "car_given");
        EXPECT_EQ(given.metrics.value("table_scale_auto", true), false);
        ASSERT_EQ(autoTs.columns(), given.ts.columns());
        for (const auto& c : autoTs.columns())
            EXPECT_EQ(autoTs.get(c), given.ts.get(c)) << tables << " " << c;
    }
    const RunFiles q = run("chirp", chirp, "quarter_auto"),
                   q1 = run("chirp", chirp + " --table.scale 1", "quarter_1");
    EXPECT_FALSE(q.metrics.contains("table_scale"));  // the quarter vehicle's table is Tab. 2
    for (const auto& c : q.ts.columns()) EXPECT_EQ(q.ts.get(c), q1.ts.get(c)) << c;
}
