// `vrths tune`: the search on functions whose minimum is known, the tuning
// of a controller reproduced from best.ini, the robust objective recomputed
// from the robustness draws, bad points, the command's outputs, and the
// fronts' count of their evaluations.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "SafetySupport.h"
#include "SeismicSupport.h"
#include "TestSupport.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/Pareto.h"
#include "apps/runs/Robustness.h"
#include "apps/runs/Tune.h"
#include "models/Json.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

/// (x - 1.3)^2 + (log10 y - log10 0.05)^2 on x in [-2, 3] (linear), y in
/// [1e-3, 10] (log): its minimum is at (1.3, 0.05). NaN for x < 0 (a region
/// of bad points) when `holes`.
TuneEvaluation bowl(const std::vector<double>& v, const std::string& stage, bool holes) {
    TuneEvaluation e;
    e.stage = stage;
    e.values = v;
    e.status = RunStatus::Ok;
    if (holes && v[0] < 0) {
        e.status = RunStatus::Interlock;
        return e;
    }
    e.objective = std::pow(v[0] - 1.3, 2) + std::pow(std::log10(v[1]) - std::log10(0.05), 2);
    return e;
}

TuneBox bowlBox() {
    TuneBox box;
    box.scale = {TuneScale::Linear, TuneScale::Log};
    box.lower = {-2, 1e-3};
    box.upper = {3, 10};
    return box;
}

const TuneEvaluation& bestOf(const TuneSearch& s) {
    const TuneEvaluation* best = nullptr;
    for (const auto& e : s.evaluations)
        if (std::isfinite(e.objective) && (!best || e.objective < best->objective)) best = &e;
    return *best;
}

/// Options of a tuning of `params` in `budget` runs, on `robust` perturbed plants (0: the nominal one).
TuneOptions tuneOptions(long budget, long robust, std::vector<std::string> params) {
    TuneOptions o;
    o.budget = budget;
    o.robust = robust;
    o.params = std::move(params);
    return o;
}

/// This file's chirp: 2 s on the reference engine.
Config shortChirp(const std::string& controller) { return referenceChirpConfig(controller, "2"); }

/// J2 of the case on the robustness draws first..last (run.seed 1, default
/// spreads), ascending: the draws recomputed independently of the tuner.
std::vector<double> sortedJ2OnDraws(const Case& c, long first, long last) {
    std::vector<double> v;
    for (long k = first; k <= last; ++k)
        v.push_back(c.runOn(perturbedPlant(c.plant(), SpreadParams::fromConfig(c.config()), 1, k))
                        .metrics.json()
                        .at("J2_nrms_percent")
                        .get<double>());
    std::sort(v.begin(), v.end());
    return v;
}

}  // namespace

TEST(TuneSearch, FindsTheMinimumOfABowlOnLinearAndLogCoordinates) {
    TuneOptions o;
    o.budget = 150;
    const TuneSearch s = searchBox(bowlBox(), {-1.0, 1.0}, o, 1,
                                   [](const auto& v, const auto& stage) { return bowl(v, stage, false); });
    EXPECT_LE(long(s.evaluations.size()), o.budget);
    EXPECT_EQ(s.evaluations.front().stage, "start");
    EXPECT_EQ(s.evaluations.front().values, (std::vector<double>{-1.0, 1.0}));
    const TuneEvaluation& best = bestOf(s);
    EXPECT_NEAR(best.values[0], 1.3, 1e-2);
    EXPECT_NEAR(std::log10(best.values[1]), std::log10(0.05), 1e-2);
    for (const auto& e : s.evaluations) {  // never outside the box
        EXPECT_GE(e.values[0], -2.0);
        EXPECT_LE(e.values[0], 3.0);
        EXPECT_GE(e.values[1], 1e-3 * (1 - 1e-12));
        EXPECT_LE(e.values[1], 10.0 * (1 + 1e-12));
    }
}

TEST(TuneSearch, BadPointsAreSkippedAndTheResultDoesNotDependOnThreads) {
    TuneOptions o;
    o.budget = 90;
    const auto f = [](const auto& v, const auto& stage) { return bowl(v, stage, true); };
    o.workers = 1;
    const TuneSearch one = searchBox(bowlBox(), {-1.5, 1.0}, o, 7, f);  // the start is a bad point
    o.workers = 2;
    const TuneSearch two = searchBox(bowlBox(), {-1.5, 1.0}, o, 7, f);
    ASSERT_EQ(one.evaluations.size(), two.evaluations.size());
    for (size_t i = 0; i < one.evaluations.size(); ++i) {
        EXPECT_EQ(one.evaluations[i].values, two.evaluations[i].values) << i;
        EXPECT_EQ(one.evaluations[i].stage, two.evaluations[i].stage) << i;
    }
    EXPECT_EQ(one.evaluations.front().status, RunStatus::Interlock);
    EXPECT_NEAR(bestOf(one).values[0], 1.3, 2e-2);
}

TEST(TuneSearch, TheBestIsConvergedOnlyWhereItsLocalSearchStoppedByItsTolerance) {
    TuneEvaluation e;
    const std::vector<std::string> reasons{"budget used", "xtol reached", "ftol reached", "interrupted"};
    e.stage = "local-1";
    EXPECT_FALSE(searchConverged(e, reasons));
    e.stage = "local-2";
    EXPECT_TRUE(searchConverged(e, reasons));
    e.stage = "local-3";
    EXPECT_TRUE(searchConverged(e, reasons));
    e.stage = "local-4";
    EXPECT_FALSE(searchConverged(e, reasons));
    e.stage = "local-5";  // no such search
    EXPECT_FALSE(searchConverged(e, reasons));
    for (const char* stage : {"start", "global"}) {
        e.stage = stage;
        EXPECT_FALSE(searchConverged(e, reasons)) << stage;
    }
}

TEST(Tune, BestIniReproducesTheBestObjectiveExactly) {
    const Config cfg = shortChirp("drc");
    const TuneOptions o = tuneOptions(12, 0, {"outer.poles.pair_hz", "drc.filter_time_constant"});
    const TuneResult r = runTune(cfg, {"controller", "chirp.duration"}, o);
    ASSERT_EQ(r.status, RunStatus::Ok);
    ASSERT_GE(r.best, 0);
    EXPECT_EQ(r.metric, "J2_nrms_percent");
    const double best = r.evaluations[size_t(r.best)].objective;
    EXPECT_LE(best, r.evaluations[0].objective);
    EXPECT_EQ(r.bestNominal, best);
    // best.ini read as a user's --config file, into a fresh configuration.
    Config again;
    applyIni(r.bestIni, again, "best.ini");
    EXPECT_EQ(again.getString("chirp.duration"), "2");
    EXPECT_EQ(again.getString("engine"), "reference");
    const vrths::RunResult rerun = Case::chirp(again).run();
    EXPECT_EQ(rerun.metrics.json().at("J2_nrms_percent").get<double>(), best);
}

TEST(Tune, RobustObjectiveIsThe95thPercentileOfTheRobustnessDraws) {
    const Config cfg = shortChirp("outer");
    const TuneOptions o = tuneOptions(5, 3, {"kalman.process_noise_rms"});
    const TuneResult r = runTune(cfg, {}, o);  // best.ini keeps what differs from the defaults
    ASSERT_EQ(r.evaluations[0].stage, "start");
    // The start point again, on the same three perturbed plants.
    Config start = cfg;
    r.params[0].set(start, r.evaluations[0].values[0]);
    const Case c = Case::chirp(start);
    const std::vector<double> v = sortedJ2OnDraws(c, 1, 3);
    // 95th percentile of 3 values: position 0.95 * 2 = 1.9 between v[1] and v[2].
    EXPECT_DOUBLE_EQ(r.evaluations[0].objective, v[1] + 0.9 * (v[2] - v[1]));
    // The nominal objective of the best point is its plain chirp J2.
    Config best;
    applyIni(r.bestIni, best);
    EXPECT_EQ(Case::chirp(best).run().metrics.json().at("J2_nrms_percent").get<double>(), r.bestNominal);
}

TEST(Tune, PointsThatTripAreBadPointsNotErrors) {
    Config cfg = shortChirp("drc");
    cfg.set("limits.stroke", "1e-4");  // the 5 mm chirp trips every design
    const TuneOptions o = tuneOptions(6, 0, {"drc.filter_time_constant"});
    TuneResult r;
    ASSERT_NO_THROW(r = runTune(cfg, {}, o));
    EXPECT_EQ(r.best, -1);
    ASSERT_FALSE(r.evaluations.empty());
    for (const auto& e : r.evaluations) {
        EXPECT_EQ(e.status, RunStatus::Interlock);
        EXPECT_TRUE(std::isnan(e.objective));
    }
}

TEST(TuneCommand, WritesItsFilesAndChirpWithBestIniReportsTheSameJ2) {
    const std::string dir = tempPath("tune_cli"), rerun = tempPath("tune_cli_rerun");
    std::string err, out;
    ASSERT_EQ(
        runVrths("tune --controller dob --chirp.duration 2 --budget 8 --params dob.cutoff_hz --out " + dir,
                 &err, &out),
        0)
        << err;
    for (const char* f : {"tune.json", "best.ini", "convergence.png", "convergence.svg"})
        EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
    const auto j = parseJson(slurp(dir + "/tune.json"));
    EXPECT_EQ(j.at("controller"), "dob");
    EXPECT_EQ(j.at("objective"), "J2");
    EXPECT_EQ(j.at("evaluations").size(), size_t(j.at("evaluations_run").get<long>()));
    // 8 runs: the start, one global point, 3 for each of the two local
    // searches, which spend them before their tolerance: no optimum is
    // shown, and the summary must not call the best one.
    for (const auto& why : j.at("optimizer").at("stop_reasons")) EXPECT_EQ(why, "budget used");
    EXPECT_EQ(j.at("converged"), false);
    EXPECT_EQ(out.find("interior optimum"), std::string::npos) << out;
    EXPECT_NE(out.find("the budget was spent before a local search converged"), std::string::npos) << out;
    ASSERT_EQ(runVrths("chirp --config " + dir + "/best.ini --out " + rerun, &err), 0) << err;
    const auto m = parseJson(slurp(rerun + "/metrics.json"));
    EXPECT_EQ(m.at("J2_nrms_percent").get<double>(), j.at("best").at("objective").get<double>());
    EXPECT_EQ(m.at("controller_uses_specimen"), false);
    fs::remove_all(dir);
    fs::remove_all(rerun);
}

TEST(TuneCommand, RefusesWhatCannotBeTuned) {
    const std::string dir = tempPath("tune_bad");
    std::string err;
    EXPECT_EQ(runVrths("tune --controller none --out " + dir, &err), 2);
    EXPECT_NE(err.find("controller"), std::string::npos) << err;
    EXPECT_EQ(runVrths("tune --controller drc --params outer.gain --out " + dir, &err), 2);
    EXPECT_NE(err.find("outer.gain"), std::string::npos) << err;
    EXPECT_EQ(runVrths("tune --controller drc --objective wheelset_nrms --out " + dir, &err), 2);
    EXPECT_EQ(
        runVrths("tune --controller drc --chirp.duration 1 --objective no_such_field --out " + dir, &err), 2);
    EXPECT_NE(err.find("no_such_field"), std::string::npos) << err;
    EXPECT_EQ(runVrths("tune --controller drc --optimizer newton --out " + dir, &err), 2);
    EXPECT_FALSE(fs::exists(dir));
    // Every point tripping is a finished search with nothing good: exit 3.
    EXPECT_EQ(runVrths("tune --controller drc --chirp.duration 1 --limits.stroke 1e-4 --budget 5 --params "
                       "drc.filter_time_constant --out " +
                           dir,
                       &err),
              3);
    EXPECT_TRUE(fs::exists(dir + "/tune.json"));
    fs::remove_all(dir);
}

TEST(Tune, BestAgainstBestRunsEverySettingOnHeldOutPlants) {
    const Config cfg = shortChirp("drc");
    const TuneOptions o = tuneOptions(6, 2, {"drc.filter_time_constant"});
    const TunedComparison c = compareTuned(cfg, CaseCommand::Chirp, {"drc"}, o, 3);
    ASSERT_EQ(c.rows.size(), 3u);
    EXPECT_EQ(c.rows[0].settings, "paper");
    EXPECT_EQ(c.rows[1].settings, "tuned");
    EXPECT_EQ(c.rows[2].settings, "tuned-robust");
    ASSERT_EQ(c.tunings.size(), 2u);
    EXPECT_EQ(c.tunings[0].robust, 0);
    EXPECT_EQ(c.tunings[1].robust, 2);
    // The paper's row: the configured drc on the nominal plant and on the
    // held-out draws 1001-1003, recomputed here.
    Config paper = cfg;
    const Case pc = Case::chirp(paper);
    EXPECT_EQ(c.rows[0].nominal, pc.run().metrics.json().at("J2_nrms_percent").get<double>());
    const std::vector<double> v = sortedJ2OnDraws(pc, 1001, 1003);
    EXPECT_DOUBLE_EQ(c.rows[0].heldOutMedian, v[1]);
    EXPECT_DOUBLE_EQ(c.rows[0].heldOutP95, v[1] + 0.9 * (v[2] - v[1]));
    // The tuned row is the nominal tuning's best point, run again.
    EXPECT_EQ(c.rows[1].nominal, c.tunings[0].bestNominal);
}

// The fronts count their evaluations on over their tunings: points + 1 per
// controller of the budget each (the noise bounds, then the margin row), so
// a progress line reaches its total once, at the end.
TEST(Tune, FrontsCountEveryTuningsEvaluations) {
    const Config cfg = shortChirp("outer");
    const TuneOptions o = tuneOptions(5, 0, {"kalman.process_noise_rms"});
    std::mutex m;
    long last = 0, total = 0, calls = 0;
    const ParetoResult r = traceFronts(cfg, {"outer"}, o, 2, 1, 60, "", {}, [&](long done, long all, double) {
        std::lock_guard<std::mutex> lock(m);
        last = std::max(last, done), total = all, ++calls;
    });
    ASSERT_EQ(r.fronts.size(), 1u);
    EXPECT_EQ(r.fronts[0].points.size(), 2u);
    EXPECT_EQ(frontEvaluations(o, 1, 2), 3 * 5);  // unconstrained, one noise bound, the margin row
    EXPECT_EQ(total, 15);
    EXPECT_EQ(last, 15);
    EXPECT_EQ(calls, 15);
}

TEST(TuneCommand, SeismicCaseLowersJ2FromAPoorStartAndSeismicWithBestIniReproducesIt) {
    // pi-lead from a deliberately poor start (k_p 0.3, k_i 5: a sluggish
    // loop) on 3 s of El Centro's strong motion.
    const std::string record = shortElCentroFile(3.0);
    const std::string keys = " --seismic.record file --seismic.file " + record;
    const std::string dir = tempPath("tune_seismic"), rerun = tempPath("tune_seismic_rerun");
    std::string err, out;
    ASSERT_EQ(
        runVrths("tune --case seismic --pi_lead.kp 0.3 --pi_lead.ki 5 --budget 12" + keys + " --out " + dir,
                 &err, &out),
        0)
        << err;
    const auto j = parseJson(slurp(dir + "/tune.json"));
    EXPECT_EQ(j.at("case"), "seismic");
    EXPECT_EQ(j.at("controller"), "pi-lead");  // vrths seismic's defaults
    EXPECT_EQ(j.at("objective"), "J2");
    EXPECT_EQ(j.at("metric"), "benchmark.J2");
    const double start = j.at("start").at("objective").get<double>();
    const double best = j.at("best").at("objective").get<double>();
    EXPECT_LT(best, 0.5 * start) << "start " << start << ", best " << best;
    // The start point's J2 is a plain seismic run's with those gains.
    const std::string plain = tempPath("tune_seismic_start");
    ASSERT_EQ(
        runVrths("seismic --engine reference --pi_lead.kp 0.3 --pi_lead.ki 5" + keys + " --out " + plain,
                 &err),
        0)
        << err;
    EXPECT_EQ(parseJson(slurp(plain + "/metrics.json")).at("benchmark").at("J2").get<double>(), start);
    // best.ini, run by vrths seismic, gives the best J2 exactly.
    EXPECT_NE(slurp(dir + "/best.ini").find("vrths seismic --config best.ini"), std::string::npos);
    ASSERT_EQ(runVrths("seismic --config " + dir + "/best.ini --out " + rerun, &err), 0) << err;
    EXPECT_EQ(parseJson(slurp(rerun + "/metrics.json")).at("benchmark").at("J2").get<double>(), best);
    // Bad input: exit 2, nothing written.
    const std::string bad = tempPath("tune_seismic_bad");
    EXPECT_EQ(runVrths("tune --case seismic --objective wheelset_nrms" + keys + " --out " + bad, &err), 2);
    EXPECT_NE(err.find("wheelset_nrms"), std::string::npos) << err;
    EXPECT_EQ(runVrths("tune --case seismic --seismic.actuator ideal" + keys + " --out " + bad, &err), 2);
    EXPECT_NE(err.find("seismic.actuator"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(bad));
    for (const auto& d : {dir, rerun, plain}) fs::remove_all(d);
}

TEST(TuneCommand, SeismicRobustObjectiveIsThe95thPercentileOfTheSeismicRobustnessDraws) {
    const std::string record = shortElCentroFile(2.0);
    const std::string keys = " --seismic.record file --seismic.file " + record + " --pi_lead.kp 0.5";
    const std::string dir = tempPath("tune_seismic_robust"), draws = tempPath("tune_seismic_draws");
    std::string err;
    ASSERT_EQ(
        runVrths("tune --case seismic --robust 3 --budget 5 --params pi_lead.kp" + keys + " --out " + dir,
                 &err),
        0)
        << err;
    ASSERT_EQ(runVrths("robustness --case seismic --samples 3" + keys + " --out " + draws, &err), 0) << err;
    // The start point's objective: the p95 of J2 over the robustness command's draws 1..3.
    std::vector<double> v;
    std::ifstream csv(draws + "/robustness.csv");
    std::string line, header;
    std::getline(csv, header);
    size_t column = 0;
    for (std::stringstream h(header); std::getline(h, line, ',') && line != "J2";) ++column;
    while (std::getline(csv, line)) {
        std::stringstream row(line);
        std::string cell;
        for (size_t c = 0; c <= column; ++c) std::getline(row, cell, ',');
        v.push_back(std::stod(cell));
    }
    ASSERT_EQ(v.size(), 3u);
    std::sort(v.begin(), v.end());
    const auto j = parseJson(slurp(dir + "/tune.json"));
    EXPECT_NEAR(j.at("start").at("objective").get<double>(), v[1] + 0.9 * (v[2] - v[1]), 1e-8 * v[2]);
    for (const auto& d : {dir, draws}) fs::remove_all(d);
}
