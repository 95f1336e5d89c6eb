// System identification (apps/identify, `vrths excite`, `vrths identify`;
// docs/MODEL.md section 12): the round trip from a simulated table whose
// Tab. 2 values were changed back to those values, the Eq. 5 fit against
// data of a known linear model, a recording read through --columns/--units,
// the excitation signals, and every refused recording.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "TestSupport.h"
#include "apps/identify/Identification.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/Excitation.h"
#include "models/Files.h"
#include "models/Json.h"
#include "models/Text.h"
#include "render/FrequencyResponse.h"
#include "render/RunRecording.h"

namespace vrths {
namespace {

using test::configOf;
using test::runVrths;
using test::tempPath;

constexpr double kPi = 3.14159265358979323846;

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

void writeText(const std::string& path, const std::string& text) {
    std::ofstream out(path);
    out << text;
}

/// The changed table of the round trip: beta_e -20 %, valve gain -10 %,
/// leakage x2 (Tab. 2 otherwise), bare, open loop, sensor noise on.
Config changedTableConfig(const std::string& engine, const std::string& duration) {
    return configOf({{"controller", "none"},  // configOf declares the model.* and excite.* keys
                     {"specimen", "off"},
                     {"engine", engine},
                     {"sensors.noise", "on"},
                     {"table.bulk_modulus", "6.24e8"},
                     {"table.valve_gain", "0.00216"},
                     {"table.leakage", "5.74e-10"},
                     {"excite.duration", duration}});
}

/// One excitation run's timeseries.csv (made once per process and signal).
const std::string& changedTableRecord() {
    static const std::string path = [] {
        const std::string dir = tempPath("identify_roundtrip");
        RunOutput out;
        out.dir = dir;
        const RunResult r = runExcitation(changedTableConfig("simbody", "20"), ExcitationKind::Chirp, out);
        EXPECT_EQ(r.status, RunStatus::Ok) << r.message;
        return dir + "/timeseries.csv";
    }();
    return path;
}

const Identification& changedTableIdentification() {
    static const Identification id = [] {
        declareAllParameters();
        const ColumnMap m = ColumnMap::parse("", "");
        const Recording rec = readRecording(changedTableRecord(), m);
        const Config startValues;  // Tab. 2 and the paper's Eq. 5
        return identify(rec, m, "both", startValues);
    }();
    return id;
}

double valueOf(const std::vector<IdentifiedValue>& values, const std::string& name) {
    for (const auto& v : values)
        if (v.name == name) return v.value;
    ADD_FAILURE() << "no " << name;
    return NAN;
}

TEST(Identification, RoundTripRecoversTheChangedTableValuesWithin5Percent) {
    // The record comes from the Simbody plant (forces/HydraulicActuator); the
    // fit simulates the Eigen reference model: two implementations of Eq. 13.
    const Identification& id = changedTableIdentification();
    ASSERT_TRUE(id.eq13.has_value());
    const auto& p = id.eq13->parameters;
    EXPECT_NEAR(valueOf(p, "bulk_modulus") / 6.24e8, 1.0, 0.05);
    EXPECT_NEAR(valueOf(p, "valve_gain_kp") / (0.00216 * 0.25), 1.0, 0.05);
    EXPECT_NEAR(valueOf(p, "leakage") / 5.74e-10, 1.0, 0.05);
    EXPECT_NEAR(valueOf(p, "moving_mass") / 578.57, 1.0, 0.05);
    for (const auto& v : p) {
        EXPECT_TRUE(std::isfinite(v.stdError) && v.stdError > 0) << v.name;
        EXPECT_LT(v.stdError, 0.05 * v.value) << v.name;
    }
    for (const auto& f : id.eq13->fits) EXPECT_GT(f.percent, 99.0) << f.channel;
    // identified.ini carries them as table.* keys (valve_gain = K_v / k_p).
    Config cfg;
    applyIni(identifiedIni(id), cfg);
    EXPECT_NEAR(cfg.getReal("table.valve_gain") / 0.00216, 1.0, 0.05);
    EXPECT_NEAR(cfg.getReal("table.bulk_modulus") / 6.24e8, 1.0, 0.05);
}

TEST(Identification, RoundTripEq5ResponseWithin1dBAnd5DegOfTheH1EstimateUpTo10Hz) {
    const Identification& id = changedTableIdentification();
    ASSERT_TRUE(id.eq5.has_value());
    // The H1 estimate is computed here from the file's columns (render's
    // Welch estimator) and the model's response from its A, B (render's
    // state-space response), not from the identification's own numbers.
    const TimeSeries ts = TimeSeries::readCsv(changedTableRecord());
    WelchOptions w;
    w.segment = 4096;
    const FrequencyResponse h1 = estimateTransferH1(ts.get("u_cmd"), ts.get("x_table_meas"), 1e-3, w);
    const LinearTableModel model(id.eq5->model);
    int bins = 0;
    for (size_t k = 1; k < h1.frequencyHz.size() && h1.frequencyHz[k] <= 10.0; ++k) {
        if (h1.frequencyHz[k] < 0.2) continue;  // below the chirp's first seconds' content
        const auto h =
            stateSpaceResponse(model.A(), model.B(), LinearTableModel::Cx(), 2 * kPi * h1.frequencyHz[k]);
        const auto ratio = h / h1.value[k];
        EXPECT_LT(std::abs(20 * std::log10(std::abs(ratio))), 1.0) << h1.frequencyHz[k] << " Hz";
        EXPECT_LT(std::abs(std::arg(ratio)) * 180 / kPi, 5.0) << h1.frequencyHz[k] << " Hz";
        ++bins;
    }
    EXPECT_GT(bins, 15);
    EXPECT_NEAR(id.eq5->dcGain, 1.0, 0.02);
    for (const auto& p : id.eq5->poles) EXPECT_LT(p.real(), 0);
}

TEST(Identification, MultisineAndPrbsRecordsGiveTheChangedTableToo) {
    // The other two signals, on the reference engine (the data and the fit
    // then share Eq. 13's implementation; the Simbody round trip is above).
    for (const ExcitationKind kind : {ExcitationKind::Multisine, ExcitationKind::Prbs}) {
        const std::string dir = tempPath(std::string("identify_") + excitationName(kind));
        RunOutput out;
        out.dir = dir;
        ASSERT_EQ(runExcitation(changedTableConfig("reference", "12"), kind, out).status, RunStatus::Ok);
        const ColumnMap m = ColumnMap::parse("", "");
        const Config startValues;
        const Identification id = identify(readRecording(dir + "/timeseries.csv", m), m, "both", startValues);
        const auto& p = id.eq13->parameters;
        EXPECT_NEAR(valueOf(p, "bulk_modulus") / 6.24e8, 1.0, 0.05) << excitationName(kind);
        EXPECT_NEAR(valueOf(p, "valve_gain_kp") / (0.00216 * 0.25), 1.0, 0.05) << excitationName(kind);
        EXPECT_NEAR(valueOf(p, "leakage") / 5.74e-10, 1.0, 0.05) << excitationName(kind);
        EXPECT_NEAR(valueOf(p, "moving_mass") / 578.57, 1.0, 0.05) << excitationName(kind);
        const ResponseDeviation d = eq5Deviation(id.eq5->model, id.h1, 10.0);
        EXPECT_GT(d.bins, 10) << excitationName(kind);
        EXPECT_LT(d.maxDb, 1.0) << excitationName(kind);
        EXPECT_LT(d.maxDeg, 5.0) << excitationName(kind);
    }
}

TEST(Identification, Eq5FitRecoversAKnownLinearModelFromItsOwnResponse) {
    // Data from Eq. 5 with changed coefficients, integrated here by RK4 at
    // 1/20 of the sample (not the ZOH map the fit uses), noise off.
    LinearModelParams truth;
    truth.a31 = -1.2e6;
    truth.a32 = -4.2e4;
    truth.a33 = -1100;
    truth.b3 = 1.25e6;
    Recording rec;
    rec.Ts = 1e-3;
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    const LinearTableModel m(truth);
    for (int k = 0; k < 3000; ++k) {
        const double t = k * rec.Ts;
        const double u = 0.002 * std::sin(2 * kPi * (0.2 * t + 2.0 * t * t));
        rec.t.push_back(t);
        rec.u.push_back(u);
        rec.x.push_back(s[0]);
        rec.a.push_back(s[2]);
        const double h = rec.Ts / 20;
        for (int i = 0; i < 20; ++i) {
            const auto f = [&](const Eigen::Vector3d& y) -> Eigen::Vector3d { return m.A() * y + m.B() * u; };
            const Eigen::Vector3d k1 = f(s), k2 = f(s + h / 2 * k1), k3 = f(s + h / 2 * k2),
                                  k4 = f(s + h * k3);
            s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
        }
    }
    const Eq5Identification id = identifyEq5(rec, LinearModelParams());  // from the paper's Eq. 5
    EXPECT_NEAR(id.model.a31 / truth.a31, 1.0, 1e-4);
    EXPECT_NEAR(id.model.a32 / truth.a32, 1.0, 1e-4);
    EXPECT_NEAR(id.model.a33 / truth.a33, 1.0, 1e-4);
    EXPECT_NEAR(id.model.b3 / truth.b3, 1.0, 1e-4);
    EXPECT_NEAR(id.dcGain, 1.25 / 1.2, 1e-4);
    // Bandwidth: |H(j 2 pi f_b)| = DC / sqrt(2), checked on the transfer function directly.
    const std::complex<double> sb(0, 2 * kPi * id.bandwidthHz);
    const double mag = std::abs(truth.b3 / (sb * sb * sb - truth.a33 * sb * sb - truth.a32 * sb - truth.a31));
    EXPECT_NEAR(mag / (1.25 / 1.2), 1 / std::sqrt(2.0), 1e-3);
}

TEST(Identification, ExternalColumnNamesAndUnitsGiveTheSameResultAsTheSIFile) {
    // The round trip's record rewritten as a laboratory might export it:
    // other names, command and displacement in mm, force in kN, acceleration in g.
    const TimeSeries ts = TimeSeries::readCsv(changedTableRecord());
    const std::string dir = tempPath("identify_external");
    std::filesystem::create_directories(dir);
    const std::string file = dir + "/lab.csv";
    {
        std::ofstream out(file);
        out << "time,servo_cmd_mm,lvdt_mm,accel_g,load_cell_kN,spare\n";
        char line[256];
        const auto t = ts.get("t"), u = ts.get("u_cmd"), x = ts.get("x_table_meas"),
                   a = ts.get("a_table_meas"), F = ts.get("F_actuator_meas");
        for (size_t k = 0; k < t.size(); ++k) {
            std::snprintf(line, sizeof line, "%.10g,%.12g,%.12g,%.12g,%.12g,0\n", t[k], u[k] * 1e3,
                          x[k] * 1e3, a[k] / 9.80665, F[k] * 1e-3);
            out << line;
        }
    }
    const std::string outDir = dir + "/out";
    std::string err;
    ASSERT_EQ(runVrths("identify --data " + file +
                           " --columns t=time,u=servo_cmd_mm,x=lvdt_mm,a=accel_g,F=load_cell_kN --units "
                           "u=mm,x=mm,a=g,F=kN --out " +
                           outDir,
                       &err),
              0)
        << err;
    const auto j = readJsonFile(outDir + "/identified.json");
    const Identification& si = changedTableIdentification();
    for (const auto& v : si.eq13->parameters)
        EXPECT_NEAR(j["eq13"]["parameters"][v.name]["value"].get<double>() / v.value, 1.0, 1e-5) << v.name;
    for (const auto& v : si.eq5->parameters)
        EXPECT_NEAR(j["eq5"]["parameters"][v.name]["value"].get<double>() / v.value, 1.0, 1e-5) << v.name;
    for (const char* f : {"identified.ini", "identification.png", "identification.svg"})
        EXPECT_TRUE(std::filesystem::exists(outDir + "/" + f)) << f;
    // identified.ini is read as it is by design (the model.* keys) and config (the table.* keys).
    std::string out;
    ASSERT_EQ(runVrths("design --controller drc --config " + outDir + "/identified.ini", &err, &out), 0)
        << err;
    ASSERT_EQ(runVrths("config --config " + outDir + "/identified.ini", &err, &out), 0) << err;
    writeText(dir + "/effective.ini", out);
    const auto ini = readIniFile(dir + "/effective.ini");
    EXPECT_NEAR(std::stod(ini.at("model.a31")) / j["eq5"]["parameters"]["a31"]["value"].get<double>(), 1.0,
                1e-9);
    EXPECT_NEAR(
        std::stod(ini.at("table.leakage")) / j["eq13"]["parameters"]["leakage"]["value"].get<double>(), 1.0,
        1e-9);
}

TEST(Identification, ProblemsAreNonConvergenceADecadeFromTheStartAndAnUnstablePole) {
    // A usable identification, then each departure from it alone.
    Identification id;
    Eq5Identification e;
    e.converged = true;
    e.iterations = 7;
    e.parameters = {{"a31", "1/s^3", -9.0e6, 0, -1.0e6}, {"b3", "1/s^3", 1.0e5, 0, 0.95e6}};  // x9, x0.105
    e.poles = {{-762, 0}, {-32, 34}, {-32, -34}};
    id.eq5 = e;
    EXPECT_TRUE(identificationProblems(id).empty());
    id.eq5->parameters[0].value = -11.0e6;  // 11 x its start
    auto p = identificationProblems(id);
    ASSERT_EQ(p.size(), 1u);
    EXPECT_NE(p[0].find("a31"), std::string::npos) << p[0];
    id.eq5->parameters[0].value = -9.0e6;
    id.eq5->parameters[1].value = 0.9e5;  // 1/10.6 of its start
    p = identificationProblems(id);
    ASSERT_EQ(p.size(), 1u);
    EXPECT_NE(p[0].find("b3"), std::string::npos) << p[0];
    id.eq5->parameters[1].value = 1.0e5;
    id.eq5->parameters[1].value = -1.0e5;  // a sign flipped: no ratio within the factor
    EXPECT_EQ(identificationProblems(id).size(), 1u);
    id.eq5->parameters[1].value = 1.0e5;
    id.eq5->poles[0] = {0.0, 0};  // on the imaginary axis
    p = identificationProblems(id);
    ASSERT_EQ(p.size(), 1u);
    EXPECT_NE(p[0].find("pole"), std::string::npos) << p[0];
    id.eq5->poles[0] = {-762, 0};
    id.eq5->converged = false;
    p = identificationProblems(id);
    ASSERT_EQ(p.size(), 1u);
    EXPECT_NE(p[0].find("converge"), std::string::npos) << p[0];
    id.eq5.reset();
    Eq13Identification t;
    t.converged = true;
    t.parameters = {{"bulk_modulus", "Pa", 4.6e13, 0, 7.8e8}};  // the 4.6e13 Pa
    id.eq13 = t;
    p = identificationProblems(id);
    ASSERT_EQ(p.size(), 1u);
    EXPECT_NE(p[0].find("bulk_modulus"), std::string::npos) << p[0];
}

TEST(Identification, AFitOfARecordReadInTheWrongUnitsIsNotWrittenAsAConfiguration) {
    // The record in metres read as centimetres (the issue's `--units x=cm`):
    // the fit cannot explain it with a table near Tab. 2. An earlier,
    // usable identified.ini in the same directory goes too. A 2 s record of
    // the reference engine: the fits take a fraction of a second.
    const std::string dir = tempPath("identify_wrong_units");
    RunOutput out;
    out.dir = dir + "/record";
    ASSERT_EQ(runExcitation(changedTableConfig("reference", "2"), ExcitationKind::Chirp, out).status,
              RunStatus::Ok);
    const std::string record = out.dir + "/timeseries.csv";
    writeText(dir + "/identified.ini", "[model]\na31 = -1\n");
    std::string err;
    EXPECT_EQ(runVrths("identify --data " + record + " --units x=cm --out " + dir, &err), 3) << err;
    EXPECT_NE(err.find("identified.ini not written"), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/identified.ini"));
    const auto j = readJsonFile(dir + "/identified.json");
    EXPECT_FALSE(j.at("usable").get<bool>());
    ASSERT_FALSE(j.at("problems").empty());
    // The rejected values are there to read, but --config reads none of them.
    const std::string rejected = dir + "/identified.rejected.ini";
    ASSERT_TRUE(std::filesystem::exists(rejected));
    std::string withRejected, defaults;
    ASSERT_EQ(runVrths("config --config " + rejected, &err, &withRejected), 0) << err;
    ASSERT_EQ(runVrths("config", &err, &defaults), 0) << err;
    EXPECT_EQ(withRejected, defaults);
    EXPECT_NE(readFile(rejected, "file").find("NOT USABLE"), std::string::npos);
    // The same record in its own units: usable, and the rejected file of before is gone.
    EXPECT_EQ(runVrths("identify --data " + record + " --out " + dir, &err), 0) << err;
    EXPECT_TRUE(std::filesystem::exists(dir + "/identified.ini"));
    EXPECT_FALSE(std::filesystem::exists(rejected));
    EXPECT_TRUE(readJsonFile(dir + "/identified.json").at("usable").get<bool>());
}

TEST(Excitation, SignalsHaveTheirBandAmplitudeAndLevels) {
    ExcitationParams p;
    p.duration = 4;
    const long n = 4001;
    const double Ts = 1e-3;
    // multisine: peak = A; its DFT over whole periods has lines only at j/period inside [f0, f1].
    const auto ms = excitationSamples(ExcitationKind::Multisine, p, n, Ts, 7);
    EXPECT_NEAR(test::peakOf(ms), p.amplitude, 1e-12);
    for (int j = 1; j < 60; ++j) {  // correlation with cos/sin at j / period over one period (2000 samples)
        double c = 0, s = 0;
        for (int k = 0; k < 2000; ++k) {
            c += ms[size_t(k)] * std::cos(2 * kPi * j * k / 2000.0);
            s += ms[size_t(k)] * std::sin(2 * kPi * j * k / 2000.0);
        }
        const double amp = 2 * std::hypot(c, s) / 2000;
        const double f = j / 2.0;
        if (f >= p.f0 && f <= p.f1)
            EXPECT_GT(amp, 0.05 * p.amplitude) << f;
        else
            EXPECT_LT(amp, 1e-9) << f;
    }
    // prbs: +-A, bits held round(1000 / (2.5 * 20)) = 20 samples, both levels about equally often.
    const auto pr = excitationSamples(ExcitationKind::Prbs, p, n, Ts, 3);
    long high = 0;
    for (size_t k = 0; k < pr.size(); ++k) {
        EXPECT_EQ(std::abs(pr[k]), p.amplitude);
        if (k % 20 != 0 && k > 0) EXPECT_EQ(pr[k], pr[k - 1]) << k;
        high += pr[k] > 0;
    }
    EXPECT_NEAR(double(high) / double(n), 0.5, 0.15);
    // The H1 estimate treats the multisine as periodic (whole periods, no window), nothing else.
    EXPECT_EQ(commandPeriod(ms), 2000);
    EXPECT_EQ(commandPeriod(pr), 0);
    // chirp: zero crossings follow f(t) = f0 (f1/f0)^(t/T): half-periods near t = 2 s, f = sqrt(f0 f1).
    const auto ch = excitationSamples(ExcitationKind::Chirp, p, n, Ts, 1);
    EXPECT_NEAR(test::peakOf(ch), p.amplitude, 1e-6);
    EXPECT_EQ(commandPeriod(ch), 0);
    int crossings = 0;
    for (size_t k = 1900; k < 2100; ++k) crossings += (ch[k - 1] < 0) != (ch[k] < 0);
    EXPECT_NEAR(crossings, 2 * std::sqrt(0.1 * 20) * 0.2, 1.0);
}

TEST(Excitation, ExciteCommandWritesARunDirectoryAndRefusesAnUnknownSignal) {
    const std::string dir = tempPath("excite_cli");
    std::string err;
    ASSERT_EQ(runVrths("excite --signal prbs --excite.duration 1 --engine reference --out " + dir, &err), 0)
        << err;
    const auto m = readJsonFile(dir + "/metrics.json");
    EXPECT_EQ(m["reference"], "excite:prbs");
    EXPECT_EQ(m["controller"], "none");
    EXPECT_NE(slurp(dir + "/config.ini").find("# vrths excite --signal prbs"), std::string::npos);
    const TimeSeries ts = TimeSeries::readCsv(dir + "/timeseries.csv");
    EXPECT_EQ(ts.rows(), 1001u);
    EXPECT_LT(ts.column("x_bogie"), 0);  // the bare table by default
    const std::string bad = tempPath("excite_bad");
    EXPECT_EQ(runVrths("excite --signal sweep --out " + bad, &err), 2);
    EXPECT_NE(err.find("signal"), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(bad));
}

// ---- refused recordings: exit 2, one line naming the row or column, nothing written ----

/// A valid small recording in vrths's names; `edit` changes its text.
std::string recordingText(int rows = 800) {
    std::ostringstream os;
    os << "t,x_ref,x_table,u_cmd,x_table_meas,a_table_meas,F_actuator_meas\n";
    for (int k = 0; k < rows; ++k) {
        const double t = k * 1e-3, u = 0.002 * std::sin(2 * kPi * 3 * t);
        os << t << "," << u << "," << 0.9 * u << "," << u << "," << 0.9 * u << "," << -300 * u << ","
           << 5e5 * u << "\n";
    }
    return os.str();
}

struct BadCase {
    const char* name;
    std::string text;
    std::string options;
    std::string mentions;  ///< what the message must name
};

std::string replaceLine(std::string text, int line, const std::string& with) {
    size_t pos = 0;
    for (int i = 0; i < line; ++i) pos = text.find('\n', pos) + 1;
    const size_t end = text.find('\n', pos);
    return text.replace(pos, end - pos + (with.empty() ? 1 : 0), with);
}

TEST(BadRecording, EachCaseExitsTwoWithOneLineNamingTheRowOrColumnAndWritesNothing) {
    const std::string good = recordingText();
    const std::vector<BadCase> cases{
        {"missing_row", replaceLine(good, 300, ""), "", "row 301"},
        {"non_uniform", replaceLine(good, 10, "0.00915,0,0,0.001,0,0,0"), "", "row 11"},
        {"empty_field", replaceLine(good, 20, "0.019,0,0,,0,0,0"), "", "row 21: column 'u_cmd' (u) is empty"},
        {"nan", replaceLine(good, 30, "0.029,0,0,0.001,nan,0,0"), "", "row 31: column 'x_table_meas' (x)"},
        {"infinite", replaceLine(good, 31, "0.03,0,0,0.001,0,inf,0"), "", "column 'a_table_meas' (a)"},
        {"not_a_number", replaceLine(good, 40, "0.039,0,0,0.001,abc,0,0"), "", "'abc' is not a number"},
        {"short_row", replaceLine(good, 50, "0.049,0,0"), "", "row 51: 3 fields"},
        {"too_short", recordingText(100), "", "too short a record: 100 samples"},
        {"constant_input",
         [] {
             std::string s = "t,u_cmd,x_table_meas\n";
             for (int k = 0; k < 600; ++k) s += std::to_string(k * 1e-3) + ",0.001,0.001\n";
             return s;
         }(),
         "", "column 'u_cmd' (u): the command is constant"},
        {"absent_column", "t,u_cmd,x_table\n0,0,0\n", "", "column 'x_table_meas' (x) is not in the header"},
        {"absent_named_column", good, "--columns F=load_cell", "column 'load_cell' (F) is not in the header"},
        {"no_force_for_eq13",
         "t,u_cmd,x_table_meas\n" +
             [] {
                 std::string s;
                 for (int k = 0; k < 600; ++k)
                     s += std::to_string(k * 1e-3) + "," + std::to_string(std::sin(k * 0.1)) + ",0\n";
                 return s;
             }(),
         "--model eq13", "needs the actuator force (F) or the load pressure (p)"},
        {"columns_syntax", good, "--columns t:time", "for columns"},
        {"columns_quantity", good, "--columns q=time", "unknown quantity 'q'"},
        // Found by tests/fuzz/fuzz_recording.cpp: a column name that is not
        // UTF-8 was printed and written into identified.ini and .json.
        // Found by fuzz_recording too: --units quoted whole and its entry
        // quoted again made a message of 330 characters.
        {"units_long", good, "--units " + std::string(200, 'u'), "got 'uuu"},
        {"columns_not_utf8", good, "--columns 'x=x_table\xff\x01meas'",
         "has control characters or bytes that are not UTF-8"},
        {"units_unknown", good, "--units x=furlong", "x: unknown unit 'furlong'"},
        {"units_wrong_kind", good, "--units F=mm", "F: unknown unit 'mm'"},
        {"units_negative", good, "--units x=-1", "for units"},
        {"model", good, "--model eq7", "for model"},
        {"binary", std::string("t,u_cmd,x_table_meas\n\x01\xff\xfe\x80,\x1b[2J,\n"), "", "row 2"},
        {"empty_file", "", "", "the file is empty"},
        {"long_line", std::string(70000, 'a') + "\n", "", "longer than 64 KiB"},
    };
    const std::string dir = tempPath("bad_recordings");
    std::filesystem::create_directories(dir);
    for (const BadCase& c : cases) {
        const std::string file = dir + "/" + c.name + ".csv";
        writeText(file, c.text);
        const std::string out = dir + "/out_" + c.name;
        std::string err;
        EXPECT_EQ(runVrths("identify --data " + file + " " + c.options + " --out " + out, &err), 2)
            << c.name << ": " << err;
        EXPECT_NE(err.find(c.mentions), std::string::npos) << c.name << ": " << err;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << c.name << ": " << err;
        EXPECT_LE(err.size(), 301u) << c.name << ": " << err;  // 300 characters and the newline
        EXPECT_EQ(oneLine(err.substr(0, err.size() - 1)), err.substr(0, err.size() - 1)) << c.name;
        EXPECT_FALSE(std::filesystem::exists(out)) << c.name;
    }
    std::string err;
    EXPECT_EQ(runVrths("identify --out " + dir + "/none", &err), 2);
    EXPECT_NE(err.find("--data"), std::string::npos) << err;
    EXPECT_EQ(runVrths("identify --data " + dir + "/no_such.csv --out " + dir + "/none", &err), 2);
}

TEST(BadRecording, ReaderFuzzNeverCrashesAndFailsOnlyWithConfigError) {
    // Random bytes and mutated good recordings: the reader either accepts
    // the text or throws ConfigError with a one-line message.
    const std::string good = recordingText(600);
    const std::string dir = tempPath("recording_fuzz");
    std::filesystem::create_directories(dir);
    const std::string file = dir + "/f.csv";
    const ColumnMap m = ColumnMap::parse("", "");
    std::mt19937 rng(11);
    for (int i = 0; i < 200; ++i) {
        std::string text = good;
        const int edits = 1 + int(rng() % 8);
        for (int e = 0; e < edits; ++e) text[rng() % text.size()] = char(rng() % 256);
        if (i % 10 == 0) {
            text.assign(1 + rng() % 3000, '\0');
            for (char& ch : text) ch = char(rng() % 256);
        }
        writeText(file, text);
        try {
            (void)readRecording(file, m);
        } catch (const ConfigError& e) {
            const std::string what = e.what();
            EXPECT_EQ(what.find('\n'), std::string::npos);
            EXPECT_LT(what.size(), 600u);
        }
    }
}

}  // namespace
}  // namespace vrths
