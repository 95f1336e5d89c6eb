// Wall-clock pacing (realtime = on, apps/link/Pacer.h): the columns and the
// bookkeeping of a paced run on both engines, a forced overrun (a slow
// controller) counted or stopping the run as an interlock, the scheduler
// request granted or refused and said so, and the histogram the figures
// come from against exact order statistics. No latency is asserted: the
// machine's timing is whatever it is; what is asserted holds on any machine
// (an absolute sleep never returns early, a 5 ms stall in a 1 ms period is
// an overrun).
#include <gtest/gtest.h>
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <thread>

#include "SafetySupport.h"
#include "TestSupport.h"
#include "apps/link/DurationHistogram.h"
#include "apps/link/Pacer.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/Run.h"

using namespace vrths;
using namespace vrths::test;

namespace {

Config pacedChirp(const std::string& engine, double duration) {
    declareAllParameters();
    Config cfg;
    cfg.set("controller", "drc");
    cfg.set("engine", engine);
    cfg.set("chirp.duration", std::to_string(duration));
    cfg.set("realtime", "on");
    return cfg;
}

/// drc's law, with one update that takes `stall` of wall time (sleeps) at sample `at`.
class SlowAt : public Controller {
public:
    SlowAt(std::unique_ptr<Controller> inner, long at, std::chrono::microseconds stall)
        : m_inner(std::move(inner)), m_at(at), m_stall(stall) {}
    double update(double x_ref, const Measurement& y) override {
        if (m_k++ == m_at) std::this_thread::sleep_for(m_stall);
        return m_inner->update(x_ref, y);
    }

private:
    std::unique_ptr<Controller> m_inner;
    long m_at;
    std::chrono::microseconds m_stall;
    long m_k = 0;
};

const nlohmann::ordered_json& realtimeOf(const RunResult& r) { return r.metrics.json().at("realtime"); }

/// The bookkeeping every paced run must keep, whatever the machine's timing.
void expectConsistentBookkeeping(const RunResult& r, double Ts) {
    const TimeSeries& ts = r.series();
    const auto w = ts.get("wake_lateness"), c = ts.get("compute_time"), d = ts.get("slack");
    ASSERT_GE(ts.rows(), 2u);
    EXPECT_EQ(w[0], 0.0);  // row 0: no period before it
    EXPECT_EQ(c[0], 0.0);
    EXPECT_EQ(d[0], 0.0);
    long overruns = 0, missed = 0;
    for (size_t k = 1; k < ts.rows(); ++k) {
        EXPECT_GE(w[k], 0.0) << "an absolute sleep returned before its instant at row " << k;
        EXPECT_GT(c[k], 0.0) << k;
        overruns += d[k] < 0;
        missed += w[k] >= Ts;
    }
    const auto& rt = realtimeOf(r);
    EXPECT_EQ(rt["paced_samples"].get<long>(), long(ts.rows()));
    EXPECT_EQ(rt["overruns"].get<long>(), overruns);
    EXPECT_EQ(rt["missed_samples"].get<long>(), missed);
    for (const char* q : {"wake_lateness_s", "compute_time_s", "slack_s"}) {
        const auto& s = rt[q];
        EXPECT_LE(s["min"].get<double>(), s["p50"].get<double>()) << q;
        EXPECT_LE(s["p50"].get<double>(), s["p99"].get<double>()) << q;
        EXPECT_LE(s["p99"].get<double>(), s["p99_9"].get<double>()) << q;
        EXPECT_LE(s["p99_9"].get<double>(), s["max"].get<double>()) << q;
    }
    // The exact extremes of the rows are the histograms' min and max.
    EXPECT_EQ(rt["wake_lateness_s"]["max"].get<double>(), *std::max_element(w.begin() + 1, w.end()));
    EXPECT_EQ(rt["slack_s"]["min"].get<double>(), *std::min_element(d.begin() + 1, d.end()));
    EXPECT_EQ(rt["compute_time_s"]["max"].get<double>(), *std::max_element(c.begin() + 1, c.end()));
}

}  // namespace

TEST(Realtime, APacedRunRecordsItsTimingPerSampleOnBothEngines) {
    for (const char* engine : {"reference", "simbody"}) {
        SCOPED_TRACE(engine);
        const Case c = Case::chirp(pacedChirp(engine, 0.2));
        const auto start = std::chrono::steady_clock::now();
        const RunResult r = c.run();
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
        expectConsistentBookkeeping(r, c.engine().samplePeriod());
        // Sample 200 cannot start before t0 + 200 T_s: the run is paced, not free running.
        EXPECT_GE(wall, 0.2);
        EXPECT_EQ(realtimeOf(r)["overrun_policy"], "count");
        EXPECT_EQ(realtimeOf(r)["scheduler"], "SCHED_OTHER");  // realtime.priority 0 asks nothing
    }
}

TEST(Realtime, PacingChangesNoResultOfTheRun) {
    Config cfg = pacedChirp("reference", 0.2);
    const RunResult paced = Case::chirp(cfg).run();
    cfg.set("realtime", "off");
    const RunResult free = Case::chirp(cfg).run();
    ASSERT_EQ(paced.status, RunStatus::Ok);
    for (const auto& col : free.series().columns())
        EXPECT_EQ(paced.series().get(col), free.series().get(col)) << col;
    EXPECT_EQ(free.series().column("slack"), -1);  // an unpaced run's files stay as they were
    EXPECT_FALSE(free.metrics.json().contains("realtime"));
    EXPECT_EQ(paced.metrics.json()["J2_nrms_percent"], free.metrics.json()["J2_nrms_percent"]);
}

TEST(Realtime, ASlowUpdateIsAnOverrunCountedOrStoppingTheRun) {
    constexpr long kSlowSample = 50;
    for (const char* engine : {"reference", "simbody"}) {
        SCOPED_TRACE(engine);
        Config cfg = pacedChirp(engine, 0.2);
        for (const char* policy : {"count", "stop"}) {
            SCOPED_TRACE(policy);
            cfg.set("realtime.overrun", policy);
            const Case c = Case::chirp(cfg);
            // 5 ms of work in a 1 ms period: the period's work ends at least 4 ms late.
            SlowAt law(c.makeController(), kSlowSample, std::chrono::microseconds(5000));
            RunHooks hooks;
            hooks.controller = &law;
            const RunResult r = c.run({}, {}, hooks);
            const TimeSeries& ts = r.series();
            const auto slack = ts.get("slack");
            if (std::string(policy) == "count") {
                ASSERT_EQ(r.status, RunStatus::Ok) << r.message;
                ASSERT_GT(ts.rows(), size_t(kSlowSample + 1));
                EXPECT_LE(slack[kSlowSample + 1], -0.004);
                EXPECT_GE(ts.get("compute_time")[kSlowSample + 1], 0.005);
                EXPECT_GE(realtimeOf(r)["overruns"].get<long>(), 1);
                // The schedule catches up: every sample is taken, none skipped.
                EXPECT_EQ(ts.rows(), size_t(c.lastSample() + 1));
                expectConsistentBookkeeping(r, c.engine().samplePeriod());
            } else {
                // The first overrun stops the run as an interlock, the rows up to it
                // kept: the forced one at the latest (a busy machine may overrun before).
                ASSERT_EQ(r.status, RunStatus::Interlock);
                EXPECT_EQ(r.exitStatus(), kExitStopped);
                ASSERT_TRUE(r.stop());
                EXPECT_EQ(r.stop()->reason, "realtime.overrun");
                long first = -1;
                for (size_t k = 1; k < slack.size() && first < 0; ++k)
                    if (slack[k] < 0) first = long(k);
                ASSERT_GE(first, 1);
                EXPECT_LE(first, kSlowSample + 1);
                if (first == kSlowSample + 1) EXPECT_LE(slack[size_t(first)], -0.004);
                EXPECT_EQ(r.stop()->sample, first);
                EXPECT_EQ(long(ts.rows()), first + 1);
                EXPECT_EQ(realtimeOf(r)["overruns"].get<long>(), 1);
                const auto& rec = r.metrics.json().at("interlock");
                EXPECT_EQ(rec["limit"], "realtime.overrun");
                EXPECT_EQ(rec["quantity"], "slack");
                // The interlock holds the command of the row before.
                EXPECT_EQ(ts.get("u_cmd")[size_t(first)], ts.get("u_cmd")[size_t(first - 1)]);
            }
        }
    }
}

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif

TEST(Realtime, ThePriorityRequestIsGrantedOrRefusedAndSaidPlainly) {
    // In process: either outcome is possible; what is reported must match the thread's policy.
    {
        Config cfg = pacedChirp("reference", 0.2);
        cfg.set("realtime.priority", "10");
        const RunResult r = Case::chirp(cfg).run();
        ASSERT_EQ(r.status, RunStatus::Ok);
        const auto& rt = realtimeOf(r);
        EXPECT_EQ(rt["priority_requested"].get<long>(), 10);
        const std::string policy = rt["scheduler"];
        if (policy == "SCHED_FIFO 10") {
            EXPECT_FALSE(rt.contains("refused") &&
                         rt["refused"].get<std::string>().find("SCHED_FIFO") != std::string::npos);
        } else {
            EXPECT_EQ(policy, "SCHED_OTHER");
            EXPECT_NE(rt["refused"].get<std::string>().find("SCHED_FIFO 10 refused"), std::string::npos);
        }
        // The pacer gives the policy back after the run.
        EXPECT_EQ(sched_getscheduler(0), SCHED_OTHER);
    }
    // Without CAP_SYS_NICE and CAP_IPC_LOCK (dropped from the bounding set by
    // setpriv) both requests are refused: one warning line each, the run goes on.
    if (std::system("command -v setpriv >/dev/null 2>&1") != 0 || ::geteuid() != 0)
        GTEST_SKIP() << "setpriv and root are needed to drop the capabilities";
    const std::string dir = tempPath("refused");
    const std::string cmd = "setpriv --bounding-set -sys_nice,-ipc_lock " + std::string(VRTHS_BINARY) +
                            " chirp --engine reference --chirp.duration 0.2 --realtime on "
                            "--realtime.priority 50 --out " +
                            dir + " >/dev/null 2>" + dir + ".err";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const std::string err = slurp(dir + ".err");
    EXPECT_NE(
        err.find("vrths: warning: realtime.priority 50: SCHED_FIFO 50 refused: Operation not permitted"),
        std::string::npos)
        << err;
    const std::string metrics = slurp(dir + "/metrics.json");
    EXPECT_EQ(jsonRaw(metrics, "scheduler"), "SCHED_OTHER");
    // AddressSanitizer intercepts mlockall and returns success without
    // locking anything, so only an uninstrumented build sees the refusal.
    if (!kAddressSanitizer) {
        EXPECT_NE(err.find("mlockall refused"), std::string::npos) << err;
        EXPECT_EQ(jsonRaw(metrics, "memory_locked"), "false");
    }
    EXPECT_EQ(jsonRaw(metrics, "status"), "ok");
}

TEST(Realtime, BadPacingKeysAreRefusedNamingKeyAndValue) {
    declareAllParameters();
    Config cfg;
    EXPECT_NE(configErrorOf([&] { cfg.set("realtime.priority", "-1"); }).find("realtime.priority"),
              std::string::npos);
    cfg.set("realtime.priority", "100");  // parses; the range is the struct's check
    EXPECT_NE(configErrorOf([&] { Case::chirp(cfg); }).find("realtime.priority"), std::string::npos);
    EXPECT_NE(configErrorOf([&] { cfg.set("realtime.overrun", "ignore"); }).find("realtime.overrun"),
              std::string::npos);
    EXPECT_NE(configErrorOf([&] { cfg.set("realtime", "yes"); }).find("realtime"), std::string::npos);
}

TEST(DurationHistogram, QuantilesAreTheOrderStatisticsWithinHalfABin) {
    std::mt19937_64 rng(7);
    // Log-uniform magnitudes over 1e-7..1 s, a fifth of them negative.
    std::uniform_real_distribution<double> decades(-7.0, 0.0), u(0.0, 1.0);
    DurationHistogram h;
    std::vector<double> values;
    for (int i = 0; i < 20000; ++i) {
        const double v = std::pow(10.0, decades(rng)) * (u(rng) < 0.2 ? -1.0 : 1.0);
        values.push_back(v);
        h.add(v);
    }
    std::sort(values.begin(), values.end());
    EXPECT_EQ(h.count(), 20000);
    EXPECT_EQ(h.min(), values.front());
    EXPECT_EQ(h.max(), values.back());
    for (double q : {0.001, 0.1, 0.19, 0.21, 0.5, 0.9, 0.99, 0.999}) {
        const double exact = values[size_t(std::ceil(q * double(values.size()))) - 1];
        // A bin spans a factor 1.01; its geometric centre is within a factor sqrt(1.01) of any value in it.
        EXPECT_NEAR(h.quantile(q), exact, std::abs(exact) * (std::sqrt(1.01) - 1.0) * 1.0001) << q;
    }
    EXPECT_EQ(h.quantile(1.0), values.back());
    EXPECT_EQ(h.quantile(0.0), values.front());
    long binned = 0;
    for (const auto& b : h.positiveBins()) {
        EXPECT_LT(b.lower, b.upper);
        binned += b.count;
    }
    EXPECT_EQ(binned, long(std::count_if(values.begin(), values.end(), [](double v) { return v >= 0; })));
    EXPECT_TRUE(std::isnan(DurationHistogram().quantile(0.5)));
}
