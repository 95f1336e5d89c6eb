// The RTHS benchmark's ranking (issue 36 item 5, studies/benchmark.ini):
// what outer, drc and dob know of the benchmark's table is a lab's
// identification of it (vrths excite, then vrths identify: the Eq. 5 model
// it writes into the study's [linked] keys), and that model is the
// benchmark's published transfer function (docs/MODEL.md section 17,
// written out here) within what the fit's own residual allows; the study
// file expands to the issue's cells, and a case of it runs through the
// sweep exactly as `vrths seismic` runs it.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "SweepSupport.h"
#include "TestSupport.h"
#include "apps/identify/Identification.h"
#include "apps/identify/Recording.h"
#include "apps/runs/Excitation.h"
#include "apps/runs/Seismic.h"
#include "apps/runs/Study.h"
#include "apps/runs/Sweep.h"
#include "apps/runs/Tune.h"
#include "bridge/SeismicData.h"
#include "controllers/Controller.h"
#include "models/Json.h"

using namespace vrths;
using namespace vrths::test;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string benchmarkStudyText() {
    std::ifstream in(sourceDir() / "studies/benchmark.ini");
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

/// The value of `key` the study links to actuator.model's value `model`.
double linkedValue(const Study& s, const std::string& key, const std::string& model) {
    for (size_t c = 0; c < s.cases.size(); ++c) {
        if (s.cases[c][0] != model) continue;
        for (const auto& [k, v] : s.caseValues(c))
            if (k == key) return std::stod(v);
    }
    ADD_FAILURE() << key << " is not linked for " << model;
    return NAN;
}

/// x/u of the benchmark's table with its spring, PLANT.md's transfer
/// functions with their published numbers: G_s = a1b0/(s^2 + b1 s + b2),
/// G_a = 1/(s + a3), G_e = 1/(m s^2 + c s + k), the velocity feedback a2 s,
/// G0 = G_a G_e / (1 + G_a G_e a2 s), x/u = g G_s G0 / (1 + G_s G0).
std::complex<double> publishedPlant(double hz) {
    const std::complex<double> s(0, 2 * kPi * hz);
    const double a1b0 = 2.1283e13, b1 = 425, b2 = 9.9976e4, a3 = 3.3, a2 = 4.2297e6, g = 1.0261;
    const double m = 29.13, k = 1.19e6, c = 2 * 0.0097 * std::sqrt(k * m);
    const std::complex<double> Gs = a1b0 / (s * s + b1 * s + b2), Ga = 1.0 / (s + a3),
                               Ge = 1.0 / (m * s * s + c * s + k);
    const std::complex<double> G0 = Ga * Ge / (1.0 + Ga * Ge * a2 * s);
    return g * Gs * G0 / (1.0 + Gs * G0);
}

/// Eq. 5's b3 / (s^3 - a33 s^2 - a32 s - a31).
std::complex<double> eq5Response(const LinearModelParams& p, double hz) {
    const std::complex<double> s(0, 2 * kPi * hz);
    return p.b3 / (s * s * s - p.a33 * s * s - p.a32 * s - p.a31);
}

}  // namespace

TEST(BenchmarkStudy, IdentifiedBenchmarkTableIsThePublishedTransferFunctionWithinTheFitsResidual) {
    // The lab's test on the simulated benchmark table, as
    // scripts/benchmark_ranking.py runs it: `vrths excite` (the default
    // chirp, 0.1-20 Hz, 2 mm, open loop, the spring on) at 4096 Hz with the
    // benchmark's sensor noise, then the Eq. 5 fit of `vrths identify`.
    const std::string dir = tempPath("benchmark_identify");
    Config cfg = configOf({{"engine", "reference"},
                           {"actuator.model", "benchmark"},
                           {"specimen", "spring"},
                           {"control.rate_hz", "4096"},
                           {"sensors.displacement_rms", "1.6e-5"},
                           {"sensors.force_rms", "2.18"},
                           {"run.seed", "1"}});
    RunOutput out;
    out.dir = dir;
    ASSERT_EQ(runExcitation(cfg, ExcitationKind::Chirp, out).status, RunStatus::Ok);
    const ColumnMap columns = ColumnMap::parse("", "");
    const Identification id = identify(readRecording(dir + "/timeseries.csv", columns), columns, "eq5", cfg);
    ASSERT_TRUE(id.eq5 && id.eq5->converged);
    const LinearModelParams& p = id.eq5->model;
    double fitX = 0;
    for (const ChannelFit& f : id.eq5->fits)
        if (f.channel == "x") fitX = f.percent;
    // The bound. The fit leaves a relative output error e = sqrt(1 - fit/100)
    // of x's variance (noise included). The log chirp spends the same time in
    // each octave of its band, so octave j carries a share of x's energy in
    // proportion to |H(f_j)|^2; a model error confined to the octave of f
    // would have to be e * sqrt(sum_j |H(f_j)|^2 / |H(f)|^2) there to leave e
    // over the record. No error at f can be larger and still fit as well.
    const double e = std::sqrt(1 - fitX / 100), f0 = 0.1, f1 = 20;
    const int octaves = int(std::ceil(std::log2(f1 / f0)));
    double energy = 0;
    for (int j = 0; j < octaves; ++j) energy += std::norm(publishedPlant(f0 * std::pow(2.0, j + 0.5)));
    for (double hz : {0.5, 1.0, 2.0, 5.0, 10.0, 15.0}) {
        const std::complex<double> h = publishedPlant(hz), m = eq5Response(p, hz);
        const double gap = std::abs(m - h) / std::abs(h), bound = e * std::sqrt(energy / std::norm(h));
        std::printf("%5.1f Hz: |H| %.4f, identified %.4f, relative gap %.4f (bound %.4f)\n", hz, std::abs(h),
                    std::abs(m), gap, bound);
        EXPECT_LT(gap, bound) << hz << " Hz";
    }
    // The paper's Eq. 5 (the keys' defaults), a table with 7.2 Hz poles, is
    // not the benchmark's: the test tells them apart.
    EXPECT_GT(std::abs(eq5Response(LinearModelParams{}, 10.0) - publishedPlant(10.0)) /
                  std::abs(publishedPlant(10.0)),
              e * std::sqrt(energy / std::norm(publishedPlant(10.0))));
    // The study's [linked] model of the benchmark table is this identification's, to its written digits.
    const Study s = parseStudy(benchmarkStudyText(), "studies/benchmark.ini");
    EXPECT_NEAR(linkedValue(s, "model.a31", "benchmark") / p.a31, 1.0, 1e-6);
    EXPECT_NEAR(linkedValue(s, "model.a32", "benchmark") / p.a32, 1.0, 1e-6);
    EXPECT_NEAR(linkedValue(s, "model.a33", "benchmark") / p.a33, 1.0, 1e-6);
    EXPECT_NEAR(linkedValue(s, "model.b3", "benchmark") / p.b3, 1.0, 1e-6);
}

TEST(BenchmarkStudy, StudyFileExpandsToTheIssuesCells) {
    const Study s = parseStudy(benchmarkStudyText(), "studies/benchmark.ini");
    EXPECT_EQ(s.command, CaseCommand::Seismic);
    EXPECT_STREQ(commandName(s.command), "seismic");
    // 2 actuator models x 3 records x 4 partitions x 4 controllers, the first axis slowest.
    ASSERT_EQ(s.cases.size(), 2u * 3u * 4u * 4u);
    EXPECT_EQ(s.cases.front(), (std::vector<std::string>{"benchmark", "el-centro", "1", "pi-lead"}));
    EXPECT_EQ(s.cases[5], (std::vector<std::string>{"benchmark", "el-centro", "2", "outer"}));
    EXPECT_EQ(s.cases.back(), (std::vector<std::string>{"eq13", "morgan-hill", "4", "dob"}));
    // The Eq. 13 table keeps the paper's own Eq. 5 (the keys' defaults) and its accelerometer.
    const Sweep sweep(s, Config(), SweepOutput{});
    const Config eq13 = sweep.caseConfig(s.cases.size() - 1);
    EXPECT_EQ(eq13.getReal("model.a33"), LinearModelParams{}.a33);
    EXPECT_EQ(eq13.getString("kalman.use_acceleration"), "on");
    const Config bench = sweep.caseConfig(1);
    EXPECT_EQ(bench.getString("kalman.use_acceleration"), "off");  // the benchmark measures x and f only
    EXPECT_EQ(bench.getString("specimen"), "spring");
    EXPECT_EQ(bench.getReal("control.rate_hz"), 4096.0);
    // Any other command is still chirp or vbi only.
    try {
        parseStudy("[sweep]\ncommand = quake\n", "s.ini");
        ADD_FAILURE() << "accepted command = quake";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("command"), std::string::npos) << e.what();
    }
}

TEST(BenchmarkStudy, ShortCellSweepsAsVrthsSeismicRunsIt) {
    // The study with one record (the first 6 s of El Centro, its strong part), one partition
    // and one controller: its two cases (benchmark, eq13) in the sweep.
    const std::string dir = tempPath("benchmark_study_sweep"), record = tempPath("benchmark_short.csv");
    {
        const GroundMotion g = benchmarkRecord("el-centro");
        std::ofstream f(record);
        f.precision(17);
        f << "t,a_g\n";
        for (size_t i = 0; i < g.t.size() && g.t[i] <= 6.0; ++i) f << g.t[i] << "," << g.a[i] << "\n";
    }
    std::string text = benchmarkStudyText();
    const auto replace = [&text](const std::string& from, const std::string& to) {
        const size_t at = text.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        text.replace(at, from.size(), to);
    };
    replace("seismic.record = el-centro,kobe,morgan-hill", "seismic.record = file");
    replace("seismic.partition = 1,2,3,4", "seismic.partition = 2");
    replace("controller = pi-lead,outer,drc,dob", "controller = outer");
    replace("[base]\n", "[base]\nseismic.file = " + record + "\n");
    const std::string study = dir + ".ini";
    std::ofstream(study) << text;
    std::string err;
    ASSERT_EQ(runVrths("sweep --study " + study + " --workers 1 --out " + dir, &err), 0) << err;
    const auto rows = tableRows(dir + "/results.csv");
    ASSERT_EQ(rows.size(), 2u);
    std::ifstream caseIni(dir + "/cases/0000/case.ini");
    std::stringstream ci;
    ci << caseIni.rdbuf();
    EXPECT_NE(ci.str().find("command = seismic\n"), std::string::npos) << ci.str();
    // The benchmark's case as `vrths seismic` runs it with the same keys.
    const std::string single = tempPath("benchmark_study_single");
    ASSERT_EQ(runVrths("seismic --engine reference --control.rate_hz 4096 --sensors.displacement_rms 1.6e-5 "
                       "--sensors.force_rms 2.18 --run.seed 1 --actuator.model benchmark --specimen spring "
                       "--seismic.record file --seismic.file " +
                           record +
                           " --seismic.partition 2 --controller outer --model.a31 -2711608.228 "
                           "--model.a32 -68015.20044 --model.a33 -273.4573482 --model.b3 2739829.471 "
                           "--kalman.use_acceleration off --out " +
                           single,
                       &err),
              0)
        << err;
    const auto m = readJsonFile(single + "/metrics.json");
    const auto swept = readJsonFile(dir + "/cases/0000/metrics.json");
    EXPECT_EQ(swept["command"], "seismic");
    ASSERT_TRUE(swept.contains("controller_uses_specimen"));
    EXPECT_EQ(swept["controller_uses_specimen"], false);
    EXPECT_EQ(rows[0].at("status"), "ok");
    for (const char* j : {"J1", "J2", "J4", "J6"}) {
        const double single = m["benchmark"][j].get<double>();
        EXPECT_EQ(swept["benchmark"][j].get<double>(), single) << j;
        // results.csv's digits (SWEEPS.md) of the same value.
        EXPECT_NEAR(std::stod(rows[0].at(std::string("benchmark.") + j)), single, 1e-9 * single) << j;
    }
    for (const char* j : {"J2", "J4", "J6"})  // the Eq. 13 table's case ran its own loop
        EXPECT_GT(std::stod(rows[1].at(std::string("benchmark.") + j)), 0.0) << j;
    EXPECT_EQ(rows[1].at("actuator.model"), "eq13");
}

TEST(BenchmarkStudy, ATableControllerCannotReadTheSpringNorTheFrame) {
    // What outer, drc and dob design from is the identified model: the
    // spring's true parameters and the frame (the numerical substructure,
    // as bridge.* is in a vbi run) are the specimen's and the test's.
    Config cfg = configOf({{"actuator.model", "benchmark"}, {"specimen", "spring"}});
    for (const char* name : {"outer", "drc", "dob", "pi-lead"}) {
        const ControllerContext ctx = controllerContext(name, cfg, 1.0 / 4096);
        EXPECT_NO_THROW(ctx.config->getReal("model.a33"));
        EXPECT_NO_THROW(ctx.config->getReal("benchmark.a3"));  // the table's actuator: the lab's own
        for (const char* key :
             {"spring.stiffness", "spring.mass", "spring.damping_ratio", "seismic.partition"}) {
            try {
                ctx.config->getString(key);
                ADD_FAILURE() << name << " read " << key;
            } catch (const ConfigError& e) {
                EXPECT_NE(std::string(e.what()).find("specimen knowledge"), std::string::npos) << e.what();
            }
        }
    }
}

namespace {

/// The first `seconds` of El Centro as a record file (seismic.record = file).
std::string shortRecord(const std::string& name, double seconds) {
    const std::string record = tempPath(name);
    const GroundMotion g = benchmarkRecord("el-centro");
    std::ofstream f(record);
    f.precision(17);
    f << "t,a_g\n";
    for (size_t i = 0; i < g.t.size() && g.t[i] <= seconds; ++i) f << g.t[i] << "," << g.a[i] << "\n";
    return record;
}

}  // namespace

TEST(BenchmarkStudy, TheSeismicCaseIsACaseCommandOfTheRunApi) {
    EXPECT_EQ(caseCommandOf("seismic", "case"), CaseCommand::Seismic);
    EXPECT_STREQ(commandName(CaseCommand::Seismic), "seismic");
    try {
        caseCommandOf("quake", "case");
        ADD_FAILURE() << "accepted quake";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("expected chirp, vbi or seismic"), std::string::npos)
            << e.what();
    }
    const std::string record = shortRecord("seismic_case_record.csv", 6.0);  // its strong part starts at 5 s
    Config cfg = withSeismicDefaults(configOf({{"engine", "reference"},
                                               {"seismic.record", "file"},
                                               {"seismic.file", record},
                                               {"seismic.partition", "2"}}),
                                     {"engine", "seismic.record", "seismic.file", "seismic.partition"});
    // Its keys are checked by the case, as `vrths seismic` checks them.
    Config bad = cfg;
    bad.set("seismic.actuator", "plant");
    bad.set("specimen", "quarter");
    EXPECT_THROW(Case(CaseCommand::Seismic, bad), ConfigError);
    const Case c(CaseCommand::Seismic, cfg);
    ASSERT_TRUE(c.hasLoop());
    EXPECT_EQ(c.command(), CaseCommand::Seismic);
    EXPECT_EQ(c.controllerName(), "pi-lead");
    const RunResult r = c.run();
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    EXPECT_EQ(r.command, "seismic");
    EXPECT_EQ(r.metrics.json()["command"], "seismic");
    EXPECT_EQ(r.series().rows(),
              size_t(std::lround(r.metrics.json()["simulated_time_s"].get<double>() * 4096)) + 1);
    // The same as the loop's run through runSeismicLoop, and on its own plant through runOn.
    const SeismicLoopRun loop = runSeismicLoop(cfg, RunOutput{});
    const RunResult on = c.runOn(c.plant());
    for (size_t j = 0; j < 9; ++j) {
        ASSERT_TRUE(std::isfinite(loop.J[j])) << j;
        EXPECT_EQ(benchmarkOf(r.metrics)[j], loop.J[j]) << j;
        EXPECT_EQ(benchmarkOf(on.metrics)[j], loop.J[j]) << j;
    }
    // A stiffer spring: the substructure is built from the simulated k_e (KN = K - KE).
    PlantParams stiffer = c.plant();
    stiffer.spring.stiffness *= 1.5;
    EXPECT_NE(benchmarkOf(c.runOn(stiffer).metrics)[1], loop.J[1]);
    // The ideal actuator: a case without a loop, run by the same call.
    cfg.set("seismic.actuator", "ideal");
    const Case ideal(CaseCommand::Seismic, cfg);
    EXPECT_FALSE(ideal.hasLoop());
    const RunResult i = ideal.run();
    EXPECT_EQ(i.status, RunStatus::Ok);
    EXPECT_EQ(i.metrics.json()["seismic"]["actuator"], "ideal");
    EXPECT_THROW(ideal.runOn(c.plant()), ConfigError);
}

TEST(BenchmarkStudy, ASeismicSweepCellGetsVrthsSeismicDefaultsUnderWhatItSets) {
    const Study s =
        parseStudy("[axes]\nseismic.record = kobe,el-centro\n[sweep]\ncommand = seismic\n", "s.ini");
    const Config cell = Sweep(s, Config(), SweepOutput{}).caseConfig(0);
    EXPECT_EQ(cell.getReal("control.rate_hz"), 4096.0);
    EXPECT_EQ(cell.getString("controller"), "pi-lead");
    EXPECT_EQ(cell.getString("actuator.model"), "benchmark");
    EXPECT_EQ(cell.getString("specimen"), "spring");
    EXPECT_NEAR(cell.getReal("sensors.force_rms"), std::sqrt(1.16e-3 * 4096), 1e-9);
    EXPECT_NEAR(cell.getReal("sensors.displacement_rms"), std::sqrt(6.25e-14 * 4096), 1e-15);
    EXPECT_EQ(cell.getString("seismic.record"), "kobe");
    // What the study and the sweep's base set win; the noise follows the rate given.
    const Study given = parseStudy(
        "[base]\ncontrol.rate_hz = 2048\n[axes]\ncontroller = outer\n[sweep]\ncommand = seismic\n", "g.ini");
    Config base;
    base.set("actuator.model", "eq13");  // its default, set: it wins too
    base.set("spring.mass", "20");       // off its default: set, whoever set it
    const Config mine = Sweep(given, base, SweepOutput{}, {"actuator.model"}).caseConfig(0);
    EXPECT_EQ(mine.getReal("control.rate_hz"), 2048.0);
    EXPECT_EQ(mine.getString("controller"), "outer");
    EXPECT_EQ(mine.getString("actuator.model"), "eq13");
    EXPECT_EQ(mine.getString("specimen"), "spring");
    EXPECT_EQ(mine.getReal("spring.mass"), 20.0);
    EXPECT_NEAR(mine.getReal("sensors.force_rms"), std::sqrt(1.16e-3 * 2048), 1e-9);
    // Other commands keep the keys' own defaults.
    const Study chirp = parseStudy("[axes]\ncontroller = drc\n[sweep]\ncommand = chirp\n", "c.ini");
    EXPECT_EQ(Sweep(chirp, Config(), SweepOutput{}).caseConfig(0).getString("specimen"), "quarter");
}

TEST(BenchmarkStudy, TuneTracesTheSeismicCasesFront) {
    const std::string record = shortRecord("seismic_pareto_record.csv", 0.5);
    const std::string dir = tempPath("seismic_pareto");
    std::string err;
    ASSERT_EQ(runVrths("tune --case seismic --record file --seismic.file " + record +
                           " --pareto 2 --budget 5 --held-out 1 --workers 1 --out " + dir,
                       &err),
              0)
        << err;
    const auto p = readJsonFile(dir + "/pareto.json");
    EXPECT_EQ(p["case"], "seismic");
    EXPECT_EQ(p["objective"], "J2");
    EXPECT_EQ(p["metric"], "benchmark.J2");
    // Each tuning's best is the seismic case's (tune.json of the unconstrained point).
    const auto t = readJsonFile(dir + "/pi-lead_0/tune.json");
    EXPECT_EQ(t["case"], "seismic");
    EXPECT_EQ(t["metric"], "benchmark.J2");
}

TEST(BenchmarkStudy, CompareTunedTakesTheSeismicCase) {
    // What `vrths study --tuned` runs per case, here for the seismic one.
    const std::string record = shortRecord("seismic_tuned_record.csv", 0.5);
    const Config cfg = withSeismicDefaults(
        configOf({{"engine", "reference"}, {"seismic.record", "file"}, {"seismic.file", record}}),
        {"engine", "seismic.record", "seismic.file"});
    TuneOptions o;
    o.budget = 5;
    o.robust = 1;
    o.workers = 1;
    const TunedComparison c = compareTuned(cfg, CaseCommand::Seismic, {"pi-lead"}, o, 1);
    EXPECT_EQ(c.metric, "benchmark.J2");
    ASSERT_EQ(c.tunings.size(), 2u);
    EXPECT_EQ(c.tunings[0].runCase, CaseCommand::Seismic);
    ASSERT_GE(c.rows.size(), 2u);
    EXPECT_EQ(c.rows[0].settings, "paper");
    // The paper row's nominal is the seismic run's J2.
    const RunResult r = Case(CaseCommand::Seismic, cfg).run();
    EXPECT_EQ(c.rows[0].nominal, benchmarkOf(r.metrics)[1]);
}
