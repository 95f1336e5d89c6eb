// What a caller brings to a run (RunHooks: its own controller or reference),
// the pool that runs many cases (Batch.h) and the Boost-free INI reader
// (models/Config.h) that programs without the CLI use.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "TestSupport.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/Batch.h"
#include "apps/runs/Run.h"
#include "bridge/BridgeParams.h"
#include "controllers/Controller.h"

using namespace vrths;

namespace {

/// This file's chirp: 0.5 s on the reference engine.
Config shortChirp(const std::string& controller) {
    return vrths::test::referenceChirpConfig(controller, "0.5");
}

/// The `none` law written by a caller: u = x_ref.
class PassThrough : public Controller {
public:
    double update(double x_ref, const Measurement&) override { return x_ref; }
};

class Throws : public Controller {
public:
    double update(double, const Measurement& y) override {
        if (y.t >= 0.1) throw std::runtime_error("mine: gave up");
        return 0;
    }
};

class Step : public ReferenceSource {
public:
    double reference(long, double t, const Measurement&) override { return t >= 0.1 ? 1e-3 : 0.0; }
};

/// Hooks that bring the caller's law, named `name` in the metrics.
RunHooks controllerHooks(Controller& law, const std::string& name) {
    RunHooks hooks;
    hooks.controller = &law;
    hooks.controllerName = name;
    return hooks;
}

/// Hooks that bring the caller's reference, named `name` in the metrics.
RunHooks referenceHooks(ReferenceSource& reference, const std::string& name) {
    RunHooks hooks;
    hooks.reference = &reference;
    hooks.referenceName = name;
    return hooks;
}

}  // namespace

TEST(RunHooks, ACallersControllerRunsInTheLoopAndIsNamedInTheMetrics) {
    const Case c = Case::chirp(shortChirp("none"));
    PassThrough law;
    const RunResult mine = c.run({}, {}, controllerHooks(law, "mine")), builtin = c.run();
    ASSERT_EQ(mine.status, RunStatus::Ok);
    EXPECT_EQ(mine.metrics.json()["controller"], "mine");
    EXPECT_EQ(mine.series().get("x_table"), builtin.series().get("x_table"));
    EXPECT_EQ(mine.series().get("u_cmd"), builtin.series().get("u_cmd"));
}

TEST(RunHooks, ACallersReferenceReplacesTheChirp) {
    const Case c = Case::chirp(shortChirp("drc"));
    Step step;
    const RunResult r = c.run({}, {}, referenceHooks(step, "step"));
    ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
    EXPECT_EQ(r.metrics.json()["reference"], "step");
    EXPECT_EQ(r.series().get("x_ref").back(), 1e-3);
    EXPECT_NEAR(r.series().get("x_table").back(), 1e-3, 2e-5);  // drc settles on the step
}

TEST(RunHooks, AThrowingControllerStopsTheRunAsControllerError) {
    Throws law;
    RunHooks hooks;
    hooks.controller = &law;
    const RunResult r = Case::chirp(shortChirp("none")).run({}, {}, hooks);
    EXPECT_EQ(r.status, RunStatus::Interlock);
    ASSERT_TRUE(r.stop());
    EXPECT_EQ(r.stop()->reason, "controller.error");
    EXPECT_NE(r.message.find("mine: gave up"), std::string::npos);
}

TEST(RunHooks, HooksWhereTheCaseHasNoPlaceForThemAreBadInput) {
    Config cfg = shortChirp("standard");
    cfg.set("run.speed_kmh", "300");
    PassThrough law;
    Step step;
    RunHooks controller, reference;
    controller.controller = &law;
    reference.reference = &step;
    EXPECT_THROW(Case::vbi(cfg).run({}, {}, controller), ConfigError);
    cfg.set("controller", "drc");
    EXPECT_THROW(Case::vbi(cfg).run({}, {}, reference), ConfigError);
}

TEST(Batch, ParallelForRunsEachCaseOnceAndGivesTheSingleRunsResults) {
    std::vector<Case> cases;
    for (const char* law : {"none", "outer", "drc"}) {
        Config cfg = shortChirp(law);
        cfg.set("sensors.noise", "on");
        cases.push_back(Case::chirp(cfg));
    }
    Config trips = shortChirp("drc");
    trips.set("limits.force", "1");
    cases.push_back(Case::chirp(trips));
    std::vector<RunResult> results(cases.size());
    std::vector<int> calls(cases.size(), 0);
    parallelFor(cases.size(), 2, [&](size_t i) {
        results[i] = cases[i].run();
        ++calls[i];
        return true;
    });
    EXPECT_EQ(calls, std::vector<int>(cases.size(), 1));
    for (size_t i = 0; i < 3; ++i) {
        EXPECT_EQ(results[i].status, RunStatus::Ok);
        EXPECT_EQ(results[i].series().get("x_table"), cases[i].run().series().get("x_table"));
    }
    EXPECT_EQ(results[3].status, RunStatus::Interlock);
    EXPECT_GE(availableWorkers(), 1);
}

TEST(IniReader, ReadsWhatTheCliReadsAndNamesBadLines) {
    Config cfg = shortChirp("drc");
    cfg.set("table.kp", "0.3");
    Config back;
    applyIni(cfg.toIni(), back);
    EXPECT_EQ(back.values(), cfg.values());
    const std::string text = "controller = outer  # a comment\n[table]\nkp = 0.2\n[chirp]\nduration=3\n";
    Config ini;
    applyIni(text, ini);
    EXPECT_EQ(ini.getString("controller"), "outer");
    EXPECT_EQ(ini.getReal("table.kp"), 0.2);
    EXPECT_EQ(ini.getReal("chirp.duration"), 3.0);
    const auto message = [](const std::string& t) {
        try {
            Config c;
            applyIni(t, c, "f.ini");
        } catch (const ConfigError& e) {
            return std::string(e.what());
        }
        return std::string();
    };
    EXPECT_EQ(message("[table]\nnope = 1\n"), "unknown key 'table.nope' (f.ini:2)");
    EXPECT_EQ(message("just words\n"), "invalid line 'just words' (f.ini:1): expected 'key = value'");
    EXPECT_NE(message("[table]\nkp = -1\n").find("table.kp"), std::string::npos);
    EXPECT_NE(message("[table]\nkp = 1\nkp = 2\n").find("more than once"), std::string::npos);
    EXPECT_THROW(applyIniFile("/nonexistent/x.ini", ini), ConfigError);
}
