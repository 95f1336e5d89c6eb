// The vehicle-bridge runs (`vrths vbi`): the standard model on both engines
// against each other, the moving constant force against Fryba's solution,
// the static start, the paper's Fig. 7 ordering, integrators, irregularity,
// the substructure's interface force by hand.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "MovingLoad.h"
#include "TestSupport.h"
#include "apps/runs/AllParameters.h"
#include "bridge/VbiSubstructure.h"
#include "models/Parameters.h"
#include "models/TimeSeries.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

TimeSeries vbi(const std::string& args, const std::string& name) {
    const std::string dir = tempPath("vbi_" + name);
    std::string err;
    EXPECT_EQ(runVrths("vbi " + args + " --out " + dir, &err), 0) << err;
    TimeSeries ts = TimeSeries::readCsv(dir + "/timeseries.csv");
    fs::remove_all(dir);
    return ts;
}

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
double jsonNumberAt(const std::string& json, const std::string& key) {
    const auto p = json.find("\"" + key + "\": ");
    EXPECT_NE(p, std::string::npos) << key;
    return p == std::string::npos ? 0 : std::stod(json.substr(p + key.size() + 4));
}

}  // namespace

// The standard model (wheel set rigidly on the track, bridge modes as Z
// states of the BridgeCoupling force) against the independent monolithic
// Eigen model of the same equations, with Simbody at accuracy 1e-7 and RK4
// with 10 substeps per 1 ms. Stated tolerance 1e-4 of each signal's peak
// (measured ~2e-6).
TEST(Vbi, StandardModelSimbodyMatchesMonolithicReference) {
    const TimeSeries a = vbi("--controller standard --engine simbody --simbody.accuracy 1e-7", "std_sb");
    const TimeSeries b = vbi("--controller standard --engine reference --reference.substeps 10", "std_ref");
    ASSERT_EQ(a.rows(), b.rows());
    for (const char* col :
         {"x_table", "x_bogie", "x_carbody", "a_carbody", "F_I", "midspan_1", "midspan_2", "midspan_3"}) {
        const auto xa = a.get(col), xb = b.get(col);
        EXPECT_GT(peakOf(xb), 0) << col;
        EXPECT_LT(maxAbsDiff(xa, xb), 1e-4 * peakOf(xb)) << col;
    }
    // The wheel set follows the track exactly: x_table is y_ref.
    EXPECT_EQ(a.get("x_table"), a.get("y_ref"));
}

// The RTHS loop with drc on both engines (noise off): Simbody at accuracy
// 1e-7, RK4 with 10 substeps; asserted 1e-5 of the peak.
TEST(Vbi, EnginesAgreeOnTheDrcRun) {
    const TimeSeries a =
        vbi("--controller drc --sensors.noise off --engine simbody --simbody.accuracy 1e-7", "drc_sb");
    const TimeSeries b =
        vbi("--controller drc --sensors.noise off --engine reference --reference.substeps 10", "drc_ref");
    for (const char* col : {"x_table", "x_carbody", "midspan_2", "y_ref"}) {
        const auto xa = a.get(col), xb = b.get(col);
        EXPECT_LT(maxAbsDiff(xa, xb), 1e-5 * peakOf(xb)) << col;
    }
}

TEST(Vbi, MovingConstantForceMatchesFryba) {
    // One 66 m span, no damping, P = 52687 N at 350 km/h (alpha = 0.364):
    // max midspan deflection while the force is on the span.
    const double L = 66, EI = 1.1e12, m = 35000, P = 52687, v = 350 / 3.6;
    const FrybaMovingForce fryba(L, EI, m, P, v);
    const double expected = fryba.maxMidspanRatio() * fryba.staticMidspan();
    const std::string args =
        "--load moving-force --bridge.spans 66 --bridge.damping_ratio 0 --bridge.modes 10 --sensors.noise "
        "off";
    for (const char* controller : {"standard", "none"}) {
        const TimeSeries ts = vbi(std::string("--controller ") + controller + " " + args, controller);
        const auto x = ts.get("x_vehicle"), w = ts.get("midspan_1");
        double wmax = 0;
        for (size_t k = 0; k < x.size(); ++k)
            if (x[k] >= 0 && x[k] <= L) wmax = std::max(wmax, w[k]);
        EXPECT_NEAR(wmax, expected, 0.01 * expected) << controller;  // 1 %
        // the load is downward and so is the deflection; the track under
        // the wheel sent to the table is upward positive
        const auto y = ts.get("y_ref");
        EXPECT_LT(*std::min_element(y.begin(), y.end()), -0.5 * expected) << controller;
    }
}

TEST(Vbi, RunStartsInStaticEquilibriumAndLastsUntilTheLeadOut) {
    const TimeSeries ts = vbi("--controller drc --sensors.noise off --engine reference", "static");
    // (10 m approach + 198.2 m) / (350/3.6 m/s) + 1 s lead-out, at 1 kHz
    EXPECT_EQ(ts.rows(), size_t(std::lround(((10 + 198.2) / (350 / 3.6) + 1) * 1000)) + 1);
    for (const char* col : {"t", "x_vehicle", "y_ref", "x_table", "u_cmd", "F_I", "x_bogie", "x_carbody",
                            "a_carbody", "midspan_1", "midspan_2", "midspan_3"})
        EXPECT_GE(ts.column(col), 0) << col;
    const auto x = ts.get("x_vehicle");
    EXPECT_DOUBLE_EQ(x.front(), -10.0);
    for (const char* col : {"x_table", "x_bogie", "x_carbody", "a_carbody", "midspan_1"}) {
        const auto c = ts.get(col);
        for (size_t k = 0; k < c.size() && x[k] < 0; ++k) ASSERT_EQ(c[k], 0.0) << col << " at x = " << x[k];
    }
    // F_I on the approach is the vehicle's weight (5370.75 kg x 9.81).
    EXPECT_NEAR(ts.get("F_I").front(), 5370.75 * 9.81, 1e-6);
}

TEST(Vbi, DrcIsCloserToTheStandardModelThanOuter) {  // the paper's Fig. 7 claim
    std::map<std::string, double> nrms, peak;
    for (const char* c : {"none", "outer", "drc"}) {
        const std::string dir = tempPath(std::string("fig7_") + c);
        ASSERT_EQ(runVrths(std::string("vbi --engine reference --compare-standard --controller ") + c +
                           " --out " + dir),
                  0);
        const std::string m = slurp(dir + "/metrics.json");
        nrms[c] = jsonNumberAt(m, "wheelset_nrms_error_percent");
        peak[c] = jsonNumberAt(m, "wheelset_peak_error_percent");
        EXPECT_TRUE(fs::exists(dir + "/standard/timeseries.csv"));
        fs::remove_all(dir);
    }
    EXPECT_LE(nrms["drc"], 0.75 * nrms["outer"]);  // at most three quarters
    EXPECT_LT(nrms["outer"], 0.5 * nrms["none"]);
    EXPECT_LT(peak["drc"], peak["outer"]);
}

TEST(Vbi, SampledCouplingItselfAddsLittleError) {
    // Ideal table + the RTHS (sampled) bridge substructure against the
    // continuously coupled standard model: the RTHS error of the table
    // controllers (several %) is not the sampling's (measured 0.001 %).
    const std::string dir = tempPath("sampled");
    ASSERT_EQ(
        runVrths("vbi --engine reference --compare-standard --controller standard-sampled --out " + dir), 0);
    const std::string m = slurp(dir + "/metrics.json");
    EXPECT_LT(jsonNumberAt(m, "wheelset_nrms_error_percent"), 0.1);
    EXPECT_GT(jsonNumberAt(m, "wheelset_nrms_error_percent"), 0.0);
    fs::remove_all(dir);
    std::string err;
    EXPECT_EQ(runVrths("vbi --engine simbody --controller standard-sampled --out " + dir, &err), 2);
    EXPECT_FALSE(fs::exists(dir));
}

TEST(Vbi, BridgeIntegratorsAgree) {
    const auto base = vbi("--controller none --engine reference --sensors.noise off", "zoh").get("midspan_2");
    for (const char* integ : {"chen-ricles", "newmark"}) {
        const auto w =
            vbi(std::string("--controller none --engine reference --sensors.noise off --bridge.integrator ") +
                    integ,
                integ)
                .get("midspan_2");
        EXPECT_LT(maxAbsDiff(w, base), 5e-3 * peakOf(base)) << integ;
    }
}

TEST(Vbi, TrackIrregularityEntersTheTrackUnderTheWheel) {
    const std::string irr =
        "--irregularity german-low --irregularity.components 200 --controller standard "
        "--simbody.accuracy 1e-7 --reference.substeps 10";
    const TimeSeries a = vbi(irr + " --engine simbody", "irr_sb");
    const TimeSeries b = vbi(irr + " --engine reference", "irr_ref");
    const auto z = a.get("irregularity");
    EXPECT_GT(peakOf(z), 1e-4);  // German low interference: mm-scale
    for (const char* col : {"x_table", "x_carbody", "midspan_2"})
        EXPECT_LT(maxAbsDiff(a.get(col), b.get(col)), 1e-4 * peakOf(b.get(col))) << col;
    const TimeSeries c = vbi(irr + " --engine reference --run.seed 2", "irr_seed");
    EXPECT_NE(c.get("irregularity"), b.get("irregularity"));
    EXPECT_EQ(vbi(irr + " --engine reference", "irr_again").get("irregularity"), b.get("irregularity"));
}

TEST(Vbi, BadInputExitsTwoWritesNothing) {
    for (const std::string args : {"--bridge.spans 0", "--bridge.spans 66,-1", "--run.speed_kmh 0",
                                   "--bridge.damping_ratio 1.5", "--irregularity rough", "--bridge.modes 0",
                                   "--load heavy", "--bridge.EI 0", "--controller standardx"}) {
        const std::string dir = tempPath("vbi_bad");
        std::string err;
        EXPECT_EQ(runVrths("vbi " + args + " --out " + dir, &err), 2) << args;
        EXPECT_FALSE(fs::exists(dir)) << args;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
    }
    std::string err;
    EXPECT_EQ(runVrths("chirp --controller standard --out " + tempPath("chirp_std"), &err), 2);
    EXPECT_NE(err.find("standard"), std::string::npos);
}

// --- the interface force (docs/MODEL.md section 6) -----------------------------

namespace {

/// A configuration of every declared key's default.
Config defaults() {
    declareAllParameters();
    return Config();
}

/// The substructure of cfg's specimen at 1 kHz (no irregularity).
VbiSubstructure substructureOf(const Config& cfg) {
    return VbiSubstructure(BridgeParams::fromConfig(cfg), VbiParams::fromConfig(cfg),
                           PlantParams::fromConfig(cfg), TrackIrregularityParams{}, 1e-3);
}

double signalOf(const VbiSubstructure& sub, const std::string& name) {
    for (const auto& [n, v] : sub.signals())
        if (n == name) return v;
    ADD_FAILURE() << "no signal " << name;
    return NAN;
}

}  // namespace

TEST(VbiInterfaceForce, TheQuarterVehiclesIsItsWeightPlusTheLoadCellLessThePlatensInertia) {
    // Tab. 1 and Tab. 2 by hand: W = (m_w + m_b + m_c) g = (633.5 + 514 +
    // 4223.25) 9.81, m_t = 578.57 kg; F_I = W + F_s - m_t a_t. The sprung
    // masses' accelerations do not enter (Eq. 12 from them would give
    // another force here: they are not the chain's).
    Config cfg = defaults();
    const Measurement y{0.0, 0.0, 0.7, 12345.0, {3.0, -2.0}};
    VbiSubstructure sub = substructureOf(cfg);
    ASSERT_EQ(sub.channels(), 1u);
    sub.reference(0, 0.0, y);
    const double expected = (633.5 + 514.0 + 4223.25) * 9.81 + 12345.0 - 578.57 * 0.7;
    EXPECT_NEAR(signalOf(sub, "F_I"), expected, 1e-9 * expected);
    // load = moving-force: the constant load.force.
    cfg.set("load", "moving-force");
    cfg.set("load.force", "1000");
    VbiSubstructure moving = substructureOf(cfg);
    moving.reference(0, 0.0, y);
    EXPECT_DOUBLE_EQ(signalOf(moving, "F_I"), 1000.0);
}

TEST(VbiInterfaceForce, TheCarsOnTwoTablesIsEachTablesLoadCellLessItsPlatenSplitOverItsAxles) {
    // Two tables (table.scale auto: 4 x Tab. 2, m_t = 4 x 578.57 kg), axles
    // 1, 2 on table 1 and 3, 4 on table 2; each axle's weight
    // W = (m_c / 4 + m_t / 2 + m_w) g = (44000 / 4 + 2400 / 2 + 2400) 9.81;
    // R_i = W + (F_s,j - m_t a_j) / 2.
    Config cfg = defaults();
    cfg.set("specimen", "car");
    cfg.set("tables", "2");
    VbiSubstructure sub = substructureOf(cfg);
    ASSERT_EQ(sub.channels(), 2u);
    const Measurement y[2] = {{0.0, 0.0, 0.3, 20000.0, {}}, {0.0, 0.0, -0.2, -5000.0, {}}};
    double xr[2];
    sub.references(0, 0.0, y, xr);
    const double W = (44000.0 / 4 + 2400.0 / 2 + 2400.0) * 9.81, mt = 4 * 578.57;
    const double front = W + (20000.0 - mt * 0.3) / 2, rear = W + (-5000.0 + mt * 0.2) / 2;
    for (const auto& [name, expected] : std::vector<std::pair<std::string, double>>{
             {"F_I_1", front}, {"F_I_2", front}, {"F_I_3", rear}, {"F_I_4", rear}})
        EXPECT_NEAR(signalOf(sub, name), expected, 1e-9 * W) << name;
    // Each table's reference is the mean of its axles' targets.
    EXPECT_DOUBLE_EQ(xr[0], (signalOf(sub, "y_axle_1") + signalOf(sub, "y_axle_2")) / 2);
    EXPECT_DOUBLE_EQ(xr[1], (signalOf(sub, "y_axle_3") + signalOf(sub, "y_axle_4")) / 2);
    // load = moving-force: load.force on each of the car's axles.
    cfg.set("load", "moving-force");
    cfg.set("load.force", "1000");
    VbiSubstructure moving = substructureOf(cfg);
    moving.references(0, 0.0, y, xr);
    for (const char* name : {"F_I_1", "F_I_2", "F_I_3", "F_I_4"})
        EXPECT_DOUBLE_EQ(signalOf(moving, name), 1000.0);
}

TEST(VbiInterfaceForce, TheCarCarriesATrainsConstantLoadsOnItsOtherAxles) {
    // The car on 4 tables with a constant train behind it (the consist laid
    // out by hand: the car's four axles first, then two more 25 m and 27.5 m
    // behind the first): each sample's bridge step carries the car's R_i and
    // the train's axle loads at their mid-sample positions, as a modal bridge
    // loaded by hand.
    Config cfg = defaults();
    cfg.set("specimen", "car");
    const PlantParams plant = PlantParams::fromConfig(cfg);
    VbiParams vbi = VbiParams::fromConfig(cfg);
    ASSERT_EQ(vbi.physicalAxles, 4);
    vbi.train = TrainKind::Constant;
    vbi.axleOffsets.insert(vbi.axleOffsets.end(), {25.0, 27.5});
    vbi.approach = -40.0;  // every axle on the first span from the start
    const BridgeParams bp = BridgeParams::fromConfig(cfg);
    VbiSubstructure sub(bp, vbi, plant, TrackIrregularityParams{}, 1e-3);
    ModalBridge hand(bp, 1e-3);
    Eigen::VectorXd P(hand.numModes());
    const double W = (44000.0 / 4 + 2400.0 / 2 + 2400.0) * 9.81, mt = 2 * 578.57;
    std::vector<Measurement> y(4);
    std::vector<double> xr(4);
    for (long k = 0; k < 50; ++k) {
        const double t = double(k) * 1e-3;
        for (int j = 0; j < 4; ++j) y[size_t(j)] = {t, 0.0, 0.1 * j - 0.05 * double(k % 3), 1000.0 * j, {}};
        sub.references(k, t, y.data(), xr.data());
        EXPECT_NEAR(signalOf(sub, "midspan_1"), hand.midspanDeflection(0), 1e-12) << k;
        const double front = 40.0 + vbi.speed * (t + 0.5e-3);
        P.setZero();
        for (int i = 0; i < 4; ++i)
            hand.addModalLoad(W + 1000.0 * i - mt * (0.1 * i - 0.05 * double(k % 3)),
                              front - vbi.axleOffsets[size_t(i)], P);
        for (double d : {25.0, 27.5}) hand.addModalLoad(vbi.axleLoad, front - d, P);
        hand.stepWithModalLoad(P);
    }
    EXPECT_GT(hand.midspanDeflection(0), 1e-5);  // the loads did bend the span
}
