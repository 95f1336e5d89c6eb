// What a run's command costs (metrics.json command_noise_rms, command_rms,
// command_rate_peak; docs/MODEL.md section 15) against estimates made here:
// the noise figure against a Monte-Carlo estimate from runs that differ only
// in the sensor noise, the RMS and rate against the recorded command.
#include <gtest/gtest.h>

#include <cmath>

#include "TestSupport.h"
#include "apps/runs/Run.h"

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
