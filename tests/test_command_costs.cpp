// What a run's command costs (metrics.json command_noise_rms, command_rms,
// command_rate_peak; docs/MODEL.md section 15) against estimates made here:
// the noise figure against a Monte-Carlo estimate from runs that differ only
// in the sensor noise, the RMS and rate against the recorded command.
#include <gtest/gtest.h>

#include <cmath>

#include "TestSupport.h"
#include "apps/runs/Run.h"
#include "apps/runs/Tune.h"
#include "controllers/LoopAnalysis.h"

using namespace vrths;

namespace {

Config bareChirp(const std::string& controller) {
    Config cfg = test::shortDrcChirpConfig();
    cfg.set("controller", controller);
    cfg.set("specimen", "off");  // the designed loop is the bare table's (Eq. 5)
    cfg.set("chirp.duration", "3");
    return cfg;
}

}  // namespace

// On the bare table the recorded command of a noisy run minus that of the
// same run without noise is the noise's command; over four seeds its mean
// square estimates command_noise_rms^2 (Monte-Carlo spread here ~2 %; the
// designed loop's Eq. 5 is the identified fit of the simulated Eq. 13, a
// further ~1 %).
TEST(CommandCosts, NoiseFigureAgreesWithRunsThatDifferOnlyInTheNoise) {
    for (const char* controller : {"outer", "dob"}) {
        Config quiet = bareChirp(controller);
        quiet.set("sensors.noise", "off");
        const RunResult off = Case::chirp(quiet).run();
        const std::vector<double> uOff = off.series().get("u_cmd");
        double sum = 0;
        size_t n = 0;
        double figure = 0;
        for (int seed = 1; seed <= 4; ++seed) {
            Config noisy = bareChirp(controller);
            noisy.set("run.seed", std::to_string(seed));
            const RunResult on = Case::chirp(noisy).run();
            figure = on.metrics.json().at("command_noise_rms").get<double>();
            const std::vector<double> u = on.series().get("u_cmd");
            ASSERT_EQ(u.size(), uOff.size());
            for (size_t k = 0; k < u.size(); ++k) sum += (u[k] - uOff[k]) * (u[k] - uOff[k]);
            n += u.size();
        }
        EXPECT_NEAR(std::sqrt(sum / double(n)) / figure, 1.0, 0.05) << controller;
        EXPECT_EQ(off.metrics.json().at("command_noise_rms").get<double>(), 0.0);
    }
}

TEST(CommandCosts, RmsAndPeakRateAreTheRecordedCommands) {
    const RunResult r = Case::chirp(bareChirp("drc")).run();
    const std::vector<double> u = r.series().get("u_cmd");
    const double Ts = 1e-3;
    double sum = 0, rate = 0;
    for (size_t k = 0; k < u.size(); ++k) {
        sum += u[k] * u[k];
        if (k) rate = std::max(rate, std::fabs(u[k] - u[k - 1]) / Ts);
    }
    EXPECT_DOUBLE_EQ(r.metrics.json().at("command_rms").get<double>(), std::sqrt(sum / double(u.size())));
    EXPECT_DOUBLE_EQ(r.metrics.json().at("command_rate_peak").get<double>(), rate);
}

// A tuning of outer's Kalman process noise alone: J2 falls as the estimator
// opens up and the command's noise rises, so a bound on the noise below the
// unconstrained best's must end the search on it.
TEST(ConstrainedTuning, TheBestMeetsItsConstraintOnTheBoundAndSaysSo) {
    Config cfg = bareChirp("outer");
    cfg.set("specimen", "quarter");
    cfg.set("chirp.duration", "2");
    TuneOptions o;
    o.params = {"kalman.process_noise_rms"};
    o.budget = 30;
    o.starts = 1;
    const TuneResult free = runTune(cfg, {}, o);
    ASSERT_GE(free.best, 0);
    const auto noiseOf = [](const Config& c) {
        return Case::chirp(c).run().metrics.json().at("command_noise_rms").get<double>();
    };
    const double bound = 1.2e-5;
    EXPECT_GT(noiseOf(free.bestConfig), 1.5 * bound);

    o.constraints = {TuneConstraint::parse("command_noise_rms<=1.2e-5")};
    const TuneResult bounded = runTune(cfg, {}, o);
    ASSERT_GE(bounded.best, 0);
    const double noise = noiseOf(bounded.bestConfig);  // the best point run again
    EXPECT_LE(noise, bound);
    EXPECT_GT(noise, 0.98 * bound);
    ASSERT_EQ(bounded.active.size(), 1u);
    EXPECT_EQ(bounded.active[0], "command_noise_rms<=1.2e-5");
    EXPECT_GT(bounded.bestNominal, free.bestNominal);  // the bound costs tracking
    EXPECT_EQ(bounded.json.json().at("constraints").at(0).at("satisfied"), true);

    // A margin: the best design's phase margin, computed again here, meets it.
    o.params = {"outer.poles.pair_hz"};
    o.budget = 20;
    o.constraints = {TuneConstraint::parse("phase_margin_deg>=70")};
    const TuneResult margin = runTune(cfg, {}, o);
    ASSERT_GE(margin.best, 0);
    EXPECT_GE(designMarginsOf(Case::chirp(margin.bestConfig)).phaseDeg, 70.0);
}

TEST(ConstrainedTuning, ABadConstraintOrPenaltyNamesItself) {
    for (const char* bad : {"command_noise_rms", "<=3", "phase_margin_deg>=x", "J2<=inf"})
        EXPECT_THROW(TuneConstraint::parse(bad), ConfigError) << bad;
    EXPECT_THROW(TunePenalty::parse("command_noise_rms"), ConfigError);
    const TuneConstraint k = TuneConstraint::parse("phase_margin_deg >= 45");
    EXPECT_EQ(k.name, "phase_margin_deg");
    EXPECT_FALSE(k.atMost);
    EXPECT_EQ(k.bound, 45.0);
    Config cfg = bareChirp("outer");
    TuneOptions o;
    o.budget = 20;
    o.constraints = {TuneConstraint::parse("no_such_field<=1")};
    try {
        runTune(cfg, {}, o);
        ADD_FAILURE() << "an unknown figure was accepted";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("no_such_field"), std::string::npos) << e.what();
    }
}
