// `vrths sweep`: a sweep's table equals its cases run one by one; the
// in-process sweep's table equals the process-per-case (--isolate) one,
// locally and over MPI; an interrupted sweep resumes to the same table; an
// MPI sweep (mpirun, 2 and 3 ranks on loopback) gives the local table;
// failing cases are recorded; sweep.save keeps what it says; a bad study is
// rejected before anything is written; keys on the command line join the
// base; random mode is seeded.
#include <gtest/gtest.h>
#include <sys/statvfs.h>
#include <sys/wait.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include "SweepSupport.h"
#include "TestSupport.h"
#include "apps/cli/Sweep.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

std::string slurp(const std::string& path) {
    std::ifstream in(path);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// A small vbi study: short bridge, reference engine, the wheel-set error.
const char* kVbiStudy =
    "# test study\n"
    "[base]\nengine = reference\nbridge.spans = 24\nbridge.modes = 4\nrun.lead_out = 0.1\n"
    "[axes]\ncontroller = outer,drc\nrun.speed_kmh = 300:400:100\n"
    "[sweep]\nmode = grid\ncommand = vbi\ncompare_standard = on\n";

/// Two chirps, the first with chirp.f1 = 0.05 <= chirp.f0 (a case its own run rejects).
const char* kFailingCaseStudy =
    "[base]\nengine = reference\ncontroller = outer\nchirp.duration = 0.5\n"
    "[axes]\nchirp.f1 = 0.05,5\n[sweep]\ncommand = chirp\n";

/// Two vbi cases of a constant-load train, physical axle 1 and 9.
const char* kPhysicalAxleStudy =
    "[base]\nengine = reference\ntrain = constant\nbridge.spans = 24\nbridge.modes = 4\n"
    "[axes]\ntrain.physical_axle = 1,9\n[sweep]\ncommand = vbi\n";

/// Runs the mpirun command line `cmd` of a sweep into out (its output to
/// out.log): it ends with 0, its cases ran on `workers` worker ranks (the
/// progress line, per case, is a terminal's only) and its table is that of
/// the sweep in `expected`; `trace` names the case.
void expectMpiSweepTable(const std::string& cmd, const std::string& out, int workers,
                         const std::string& expected, const std::string& trace) {
    const std::string line = cmd + " >" + out + ".log 2>&1";
    const int status = std::system(line.c_str());
    ASSERT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 0) << slurp(out + ".log");
    EXPECT_NE(slurp(out + ".log").find("on " + std::to_string(workers) + " MPI worker rank(s)"),
              std::string::npos)
        << slurp(out + ".log");
    EXPECT_EQ(physicsTable(out + "/results.csv"), physicsTable(expected + "/results.csv")) << trace;
    removePaths({out, out + ".log"});
}

}  // namespace

TEST(Sweep, ResultsEqualTheCasesRunOneByOne) {
    const std::string study = writeStudy("sweep_study", kVbiStudy), out = tempPath("sweep_one_by_one");
    std::string err;
    ASSERT_EQ(runSweep(study, out, " --workers 2", &err), 0) << err;
    ASSERT_TRUE(fs::exists(out + "/summary.md"));
    std::ifstream in(out + "/results.csv");
    std::string line;
    std::getline(in, line);
    const auto header = splitCsv(line);
    ASSERT_GE(header.size(), 5u);
    EXPECT_EQ(header[0], "case");
    EXPECT_EQ(header[1], "controller");
    EXPECT_EQ(header[2], "run.speed_kmh");
    EXPECT_EQ(header[3], "status");
    // Grid order: the first axis slowest.
    const std::vector<std::pair<std::string, std::string>> cases{
        {"outer", "300"}, {"outer", "400"}, {"drc", "300"}, {"drc", "400"}};
    size_t row = 0;
    while (std::getline(in, line)) {
        ASSERT_LT(row, cases.size());
        const auto f = splitCsv(line);
        EXPECT_EQ(f[1], cases[row].first);
        EXPECT_EQ(f[2], cases[row].second);
        EXPECT_EQ(f[3], "ok");
        // The same case by hand.
        const std::string dir = tempPath("sweep_single_" + std::to_string(row));
        ASSERT_EQ(runVrths("vbi --engine reference --bridge.spans 24 --bridge.modes 4 --run.lead_out 0.1 "
                           "--controller " +
                           cases[row].first + " --run.speed_kmh " + cases[row].second +
                           " --compare-standard --out " + dir),
                  0);
        const auto single = flattenMetrics(slurp(dir + "/metrics.json"));
        fs::remove_all(dir);
        size_t compared = 0;
        for (size_t i = 5; i < header.size(); ++i) {
            if (timingColumn(header[i])) continue;
            const auto it = single.find(header[i]);
            ASSERT_NE(it, single.end()) << header[i];
            ASSERT_LT(i, f.size());
            EXPECT_DOUBLE_EQ(std::stod(f[i]), std::stod(formatTable(it->second)))
                << header[i] << " row " << row;
            ++compared;
        }
        EXPECT_GT(compared, 10u);
        ++row;
    }
    EXPECT_EQ(row, cases.size());
    for (const char* col :
         {"wheelset_nrms_error_percent", "max_midspan_deflection_m_max", "max_carbody_acceleration_m_s2"})
        EXPECT_NE(std::find(header.begin(), header.end(), col), header.end()) << col;
    fs::remove_all(out);
    fs::remove(study);
}

TEST(Sweep, InterruptedSweepResumesToTheSameTable) {
    const std::string study = writeStudy("sweep_resume", kVbiStudy), out = tempPath("sweep_resume");
    std::string err;
    ASSERT_EQ(runSweep(study, out, " --workers 2", &err), 0) << err;
    const auto full = physicsTable(out + "/results.csv");
    // Interrupted: case 1 never ran, case 2 was killed while writing its
    // metrics, case 3's directory holds a run of other parameters.
    fs::remove_all(out + "/cases/0001");
    writeText(out + "/cases/0002/metrics.json", "{\"command\": \"vbi\", \"status\": \"ok\", \"samp");
    writeText(out + "/cases/0003/case.ini", "command = vbi\ncontroller = none\n");
    fs::remove(out + "/results.csv");
    ASSERT_EQ(runSweep(study, out, " --workers 2", &err), 0) << err;
    EXPECT_NE(err.find("1 finished before, 3 to run"), std::string::npos) << err;
    EXPECT_EQ(physicsTable(out + "/results.csv"), full);
    // A finished sweep started again runs nothing and writes the same table.
    ASSERT_EQ(runSweep(study, out, "", &err), 0) << err;
    EXPECT_NE(err.find("4 finished before, 0 to run"), std::string::npos) << err;
    EXPECT_EQ(slurp(out + "/results.csv").empty(), false);
    EXPECT_EQ(physicsTable(out + "/results.csv"), full);
    fs::remove_all(out);
    fs::remove(study);
}

TEST(Sweep, InterruptedBySignalAndResumed) {
    // SIGTERM to the sweep after the first cases have finished: it stops the
    // running cases (in process, or its children with --isolate), leaves
    // them unfinished, writes no table and ends by the signal; started again
    // it runs only the rest. The cases are long enough (30 s chirps) to be
    // running when the signal comes.
    const std::string study = writeStudy("sweep_signal", kTwelveChirps), ref = tempPath("sweep_signal_ref");
    ASSERT_NO_FATAL_FAILURE(sweepReference(study, ref));
    for (const std::string mode : {"", " --isolate"}) {
        const std::string out = outFor("sweep_signal", mode);
        const std::string cmd = std::string(VRTHS_BINARY) + " sweep --study " + study + " --out " + out +
                                " --workers 1" + mode + " 2>" + out +
                                ".log & pid=$!; "
                                "while [ ! -f " +
                                out +
                                "/cases/0002/metrics.json ]; do sleep 0.01; done; "
                                "kill -TERM $pid; wait $pid; echo $? >" +
                                out + ".status; exit 0";
        ASSERT_EQ(std::system(cmd.c_str()), 0);
        EXPECT_EQ(slurp(out + ".status"), "143\n") << mode;
        EXPECT_NE(slurp(out + ".log").find("sweep: interrupted;"), std::string::npos) << slurp(out + ".log");
        EXPECT_FALSE(fs::exists(out + "/results.csv")) << mode;
        size_t finished = 0;
        for (int c = 0; c < 12; ++c) {
            char id[8];
            std::snprintf(id, sizeof id, "%04d", c);
            const std::string m = out + "/cases/" + id + "/metrics.json";
            if (!fs::exists(m)) continue;
            EXPECT_EQ(slurp(m).find("interrupted"), std::string::npos) << m;
            // Finished: recorded by the sweep (sweep.json, written last).
            if (fs::exists(out + "/cases/" + id + "/sweep.json")) ++finished;
        }
        // With --isolate a child that finished as the signal came is not
        // recorded (its exit was not seen) and runs again: at least the two before it.
        EXPECT_GE(finished, 2u) << mode;
        EXPECT_LT(finished, 12u) << mode;
        ASSERT_NO_FATAL_FAILURE(expectResumedToReference(study, out, ref, mode, finished));
        fs::remove_all(out);
        fs::remove(out + ".log");
        fs::remove(out + ".status");
    }
    fs::remove_all(ref);
    fs::remove(study);
}

TEST(Sweep, MpiSweepGivesTheLocalTable) {
    if (std::system("command -v mpirun >/dev/null 2>&1") != 0) GTEST_SKIP() << "mpirun is not installed";
    const std::string study = writeStudy("sweep_mpi", kVbiStudy);
    const std::string local = tempPath("sweep_mpi_local");
    std::string err;
    ASSERT_EQ(runSweep(study, local, " --workers 1", &err), 0) << err;
    for (int ranks : {2, 3}) {
        const std::string out = tempPath("sweep_mpi_" + std::to_string(ranks));
        const std::string cmd = mpiSanitizerEnv() +
                                "OMPI_MCA_btl=self,vader,tcp OMPI_MCA_btl_tcp_if_include=lo "
                                "mpirun --oversubscribe --allow-run-as-root -np " +
                                std::to_string(ranks) + " " + VRTHS_BINARY + " sweep --study " + study +
                                " --out " + out;
        ASSERT_NO_FATAL_FAILURE(
            expectMpiSweepTable(cmd, out, ranks - 1, local, std::to_string(ranks) + " ranks"));
    }
    fs::remove_all(local);
    fs::remove(study);
}

TEST(Sweep, FailingCaseIsRecordedAndTheSweepGoesOn) {
    // chirp.f1 = 0.05 <= chirp.f0: the case's own run rejects it (exit 2).
    const std::string study = writeStudy("sweep_fail", kFailingCaseStudy), out = tempPath("sweep_fail");
    std::string err;
    ASSERT_EQ(runSweep(study, out, "", &err), 0) << err;
    const auto rows = physicsTable(out + "/results.csv");
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[1].rfind("0000,0.05,bad-input,2,", 0), 0u) << rows[1];
    EXPECT_EQ(rows[2].rfind("0001,5,ok,0,", 0), 0u) << rows[2];
    EXPECT_NE(slurp(out + "/summary.md").find("1 bad-input"), std::string::npos);
    fs::remove_all(out);
    fs::remove(study);
}

TEST(Sweep, BadStudyIsRejectedBeforeAnythingIsWritten) {
    const std::vector<std::pair<std::string, std::string>> bad{
        {"[axes]\ntable.nonsense = 1,2\n", "table.nonsense"},
        {"[axes]\ntable.kp = 0.1:x\n", "table.kp"},
        {"[axes]\ntable.kp = 0.3:0.1\n", "table.kp"},
        {"[base]\ntable.kp = -1\n", "table.kp"},
        {"[axes]\ncontroller = outer,nosuch\n", "nosuch"},
        {"[axes]\nrun.speed_kmh = 300,-5\n", "run.speed_kmh"},
        {"[sweep]\nmode = lattice\n", "lattice"},
        {"[sweep]\nworkers = 3\n", "workers"},
        {"[sweep]\nmode = random\n", "samples"},
        {"[fancy]\nx = 1\n", "fancy"},
        {"[base]\nbridge.spans = 66\n[axes]\nbridge.modes = 0,5\n", "bridge.modes"},
    };
    for (size_t i = 0; i < bad.size(); ++i) {
        const std::string study = writeStudy("sweep_bad" + std::to_string(i), bad[i].first);
        const std::string out = tempPath("sweep_bad_out" + std::to_string(i));
        std::string err;
        EXPECT_EQ(runSweep(study, out, "", &err), 2) << bad[i].first;
        EXPECT_NE(err.find(bad[i].second), std::string::npos) << err;
        EXPECT_FALSE(fs::exists(out)) << bad[i].first;
        fs::remove(study);
    }
    std::string err;
    EXPECT_EQ(runVrths("sweep --out " + tempPath("sweep_nostudy"), &err), 2);
    EXPECT_NE(err.find("study"), std::string::npos) << err;
}

TEST(Sweep, ConfigThatMakesACaseInvalidIsRefusedBeforeAnythingIsWritten) {
    // The 8-car train has 32 axles: both cases are valid on the defaults.
    // --config with train.cars = 2 leaves 8, so case 1 (physical axle 9) is
    // invalid: the sweep refuses it (exit 2, one line naming the key, the
    // value and the case) before any case runs or anything is written, also
    // when the cases would run as child processes (which would have found it
    // only while running).
    const std::string study = writeStudy("sweep_config_invalid", kPhysicalAxleStudy);
    const std::string config = tempPath("sweep_config_invalid_cfg.ini");
    writeText(config, "[train]\ncars = 2\n");
    for (const std::string mode : {"", " --isolate"}) {
        const std::string out = tempPath("sweep_config_invalid_out");
        std::string err;
        EXPECT_EQ(runVrths("sweep --study " + study + " --config " + config + " --out " + out + mode, &err),
                  2)
            << mode;
        EXPECT_EQ(err, "vrths: invalid value '9' for train.physical_axle: the train has 8 axles (case 1 of " +
                           study + ")\n")
            << mode;
        EXPECT_FALSE(fs::exists(out)) << mode;
    }
    // The same check in the run API: on the defaults every case passes, on
    // the --config's base the second case is refused.
    const Study s = readStudy(study);
    EXPECT_NO_THROW({ const Sweep onDefaults(s, Config(), SweepOutput{}); });
    Config twoCars;
    twoCars.set("train.cars", "2");
    try {
        const Sweep refused(s, twoCars, SweepOutput{});
        ADD_FAILURE() << "a case with axle 9 of 8 accepted";
    } catch (const ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("train.physical_axle"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("(case 1 of "), std::string::npos) << e.what();
    }
    fs::remove(config);
    fs::remove(study);
}

TEST(Sweep, KeysOnTheCommandLineJoinTheBaseAndOnesTheStudySetsAreRefused) {
    // The same study without bridge.modes in [base]: --bridge.modes 4 on the
    // command line gives kVbiStudy's table (the default 10 modes would not).
    std::string reduced = kVbiStudy;
    const std::string modes = "bridge.modes = 4\n";
    reduced.erase(reduced.find(modes), modes.size());
    const std::string study = writeStudy("sweep_cli_keys", reduced);
    const std::string full = writeStudy("sweep_cli_keys_full", kVbiStudy);
    const std::string out = tempPath("sweep_cli_keys_out"), ref = tempPath("sweep_cli_keys_ref"),
                      plain = tempPath("sweep_cli_keys_plain");
    std::string err;
    ASSERT_EQ(runVrths("sweep --study " + study + " --bridge.modes 4 --out " + out + " --workers 2", &err), 0)
        << err;
    ASSERT_EQ(runSweep(full, ref, " --workers 2", &err), 0) << err;
    ASSERT_EQ(runSweep(study, plain, " --workers 2", &err), 0) << err;
    EXPECT_EQ(physicsTable(out + "/results.csv"), physicsTable(ref + "/results.csv"));
    EXPECT_NE(physicsTable(plain + "/results.csv"), physicsTable(ref + "/results.csv"));
    // A key of [axes] or [base] on the command line: exit 2, nothing written.
    for (const auto& [option, section] : std::vector<std::pair<std::string, std::string>>{
             {"--controller dob", "axes"}, {"--engine simbody", "base"}}) {
        const std::string refused = tempPath("sweep_cli_keys_refused");
        EXPECT_EQ(runVrths("sweep --study " + study + " " + option + " --out " + refused, &err), 2) << option;
        EXPECT_NE(err.find("the study sets it in its [" + section + "]"), std::string::npos) << err;
        EXPECT_FALSE(fs::exists(refused)) << option;
    }
    for (const std::string& d : {out, ref, plain}) fs::remove_all(d);
    fs::remove(study);
    fs::remove(full);
}

TEST(Sweep, RandomModeIsSeededAndStaysInItsRanges) {
    const std::string text =
        "[axes]\ntable.kp = 0.2:0.3\nrun.seed = 1:5\ncontroller = outer,drc\n"
        "[sweep]\nmode = random\nsamples = 40\nseed = 7\n";
    const std::string path = writeStudy("sweep_random", text);
    const Study a = readStudy(path), b = readStudy(path);
    ASSERT_EQ(a.cases.size(), 40u);
    EXPECT_EQ(a.cases, b.cases);
    std::set<std::string> seeds, controllers;
    for (const auto& c : a.cases) {
        const double kp = std::stod(c[0]);
        EXPECT_GE(kp, 0.2);
        EXPECT_LE(kp, 0.3);
        const long seed = std::stol(c[1]);
        EXPECT_GE(seed, 1);
        EXPECT_LE(seed, 5);
        EXPECT_EQ(c[1], std::to_string(seed));  // integers stay integers
        seeds.insert(c[1]);
        controllers.insert(c[2]);
    }
    EXPECT_EQ(seeds.size(), 5u);
    EXPECT_EQ(controllers.size(), 2u);
    writeText(path, "[axes]\ntable.kp = 0.2:0.3\n[sweep]\nmode = random\nsamples = 40\nseed = 8\n");
    EXPECT_NE(readStudy(path).cases[0], a.cases[0]);
    fs::remove(path);
}

namespace {

/// 24 short chirps: outer and drc over three noise seeds, each with the
/// default force limit and with 1 N (an interlock at once), each with a
/// valid sweep and one the case itself rejects (chirp.f1 <= chirp.f0: bad input).
const char* kChirpStudy =
    "[base]\nengine = reference\nchirp.duration = 0.2\n"
    "[axes]\ncontroller = outer,drc\nrun.seed = 1:3\nlimits.force = 70000,1\nchirp.f1 = 5,0.05\n"
    "[sweep]\ncommand = chirp\n";

/// The status and exit_code columns of a physicsTable row ("case,axes...,status,exit_code,...").
std::pair<std::string, std::string> statusOf(const std::string& row, size_t axes) {
    const auto f = splitCsv(row);
    return {f.at(axes + 1), f.at(axes + 2)};
}

}  // namespace

TEST(Sweep, InProcessTableEqualsIsolatedTable) {
    const std::string study = writeStudy("sweep_inproc", kChirpStudy);
    const std::string threads = tempPath("sweep_inproc_threads"),
                      isolated = tempPath("sweep_inproc_isolated");
    std::string err;
    ASSERT_EQ(runSweep(study, isolated, " --workers 2 --isolate", &err), 0) << err;
    ASSERT_EQ(runSweep(study, threads, " --workers 2", &err), 0) << err;
    const auto a = physicsTable(threads + "/results.csv"), b = physicsTable(isolated + "/results.csv");
    ASSERT_EQ(a.size(), 25u);
    EXPECT_EQ(a, b);
    std::map<std::string, int> statuses;
    for (size_t r = 1; r < a.size(); ++r) {
        const auto [status, code] = statusOf(a[r], 4);
        ++statuses[status + " " + code];
    }
    EXPECT_EQ(statuses["ok 0"], 6) << a[1];
    EXPECT_EQ(statuses["interlock 3"], 6);
    EXPECT_EQ(statuses["bad-input 2"], 12);
    // Every case is recorded the same way on disk too.
    for (const char* c : {"0000", "0001", "0002"}) {
        const std::string d = std::string("/cases/") + c;
        EXPECT_EQ(slurp(threads + d + "/case.ini"), slurp(isolated + d + "/case.ini")) << c;
        EXPECT_EQ(slurp(threads + d + "/sweep.json"), slurp(isolated + d + "/sweep.json")) << c;
        // A case rejected before it ran (0001) has no config.ini either way.
        EXPECT_EQ(fs::exists(threads + d + "/config.ini"), std::string(c) != "0001") << c;
        EXPECT_EQ(slurp(threads + d + "/config.ini"), slurp(isolated + d + "/config.ini")) << c;
    }
    EXPECT_EQ(slurp(threads + "/cases/0001/metrics.json"), slurp(isolated + "/cases/0001/metrics.json"));
    EXPECT_NE(slurp(threads + "/cases/0001/log.txt").find("chirp.f1"), std::string::npos);
    EXPECT_FALSE(fs::exists(threads + "/cases/0000/timeseries.csv"));  // sweep.save = metrics
    EXPECT_FALSE(fs::exists(isolated + "/cases/0000/timeseries.csv"));
    fs::remove_all(threads);
    fs::remove_all(isolated);
    fs::remove(study);
}

TEST(Sweep, MpiInProcessTableEqualsIsolatedTable) {
    const std::string launch = mpirun(2);
    if (launch.empty()) GTEST_SKIP() << "mpirun is not installed";
    const std::string study = writeStudy("sweep_mpi_inproc", kChirpStudy);
    const std::string isolated = tempPath("sweep_mpi_inproc_isolated");
    std::string err;
    ASSERT_EQ(runSweep(study, isolated, " --workers 2 --isolate", &err), 0) << err;
    for (const std::string mode : {"", " --isolate"}) {
        const std::string out = outFor("sweep_mpi_inproc_2", mode);
        const std::string cmd =
            launch + VRTHS_BINARY + " sweep --study " + study + " --out " + out + " --workers 2" + mode;
        ASSERT_NO_FATAL_FAILURE(expectMpiSweepTable(cmd, out, 1, isolated, mode));
    }
    fs::remove_all(isolated);
    fs::remove(study);
}

TEST(Sweep, SaveSummaryKeepsNoCaseFiles) {
    const std::string study =
        writeStudy("sweep_save_summary",
                   std::string(kChirpStudy)
                       .replace(std::string(kChirpStudy).find("[axes]"), 0, "sweep.save = summary\n"));
    const std::string study2 = writeStudy("sweep_save_metrics", kChirpStudy);
    const std::string out = tempPath("sweep_save_summary"), ref = tempPath("sweep_save_metrics");
    const std::string cli = tempPath("sweep_save_summary_cli");
    std::string err;
    ASSERT_EQ(runSweep(study, out, " --workers 2", &err), 0) << err;
    ASSERT_EQ(runSweep(study2, ref, " --workers 2", &err), 0) << err;
    EXPECT_EQ(physicsTable(out + "/results.csv"), physicsTable(ref + "/results.csv"));
    EXPECT_TRUE(fs::exists(out + "/summary.md"));
    EXPECT_FALSE(fs::exists(out + "/cases"));
    // Started again it keeps nothing to resume from: every case runs again.
    ASSERT_EQ(runSweep(study, out, " --workers 2", &err), 0) << err;
    EXPECT_NE(err.find("0 finished before, 24 to run"), std::string::npos) << err;
    // On the command line it wins over [base]; --isolate keeps nothing either.
    ASSERT_EQ(
        runVrths("sweep --study " + study2 + " --out " + cli + " --workers 2 --sweep.save summary --isolate",
                 &err),
        0)
        << err;
    EXPECT_EQ(physicsTable(cli + "/results.csv"), physicsTable(ref + "/results.csv"));
    size_t metricsFiles = 0;
    for (const auto& e : fs::recursive_directory_iterator(cli))
        if (e.path().filename() == "metrics.json") ++metricsFiles;
    EXPECT_EQ(metricsFiles, 0u);
    for (const auto& d : {out, ref, cli}) fs::remove_all(d);
    fs::remove(study);
    fs::remove(study2);
}

TEST(Sweep, SaveAllKeepsEachTimeSeries) {
    const std::string study = writeStudy("sweep_save_all", kChirpStudy);
    const std::string out = tempPath("sweep_save_all");
    std::string err;
    ASSERT_EQ(runSweep(study, out, " --workers 2 --sweep.save all", &err), 0) << err;
    const auto rows = physicsTable(out + "/results.csv");
    ASSERT_EQ(rows.size(), 25u);
    for (size_t r = 1; r < rows.size(); ++r) {
        const std::string d = out + "/cases/" + splitCsv(rows[r])[0];
        if (statusOf(rows[r], 4).first == "bad-input") continue;  // rejected before it ran
        ASSERT_TRUE(fs::exists(d + "/timeseries.csv")) << d;
        EXPECT_FALSE(fs::exists(d + "/timeseries.csv.part")) << d;
        EXPECT_EQ(slurp(d + "/timeseries.csv").rfind("t,", 0), 0u) << d;
    }
    // A finished sweep with `all` is only finished where the time series is kept.
    fs::remove(out + "/cases/0000/timeseries.csv");
    ASSERT_EQ(runSweep(study, out, " --workers 2 --sweep.save all", &err), 0) << err;
    EXPECT_NE(err.find("23 finished before, 1 to run"), std::string::npos) << err;
    EXPECT_TRUE(fs::exists(out + "/cases/0000/timeseries.csv"));
    fs::remove_all(out);
    fs::remove(study);
}

TEST(Sweep, PartialSweepResumesOnlyTheMissingCases) {
    const std::string study = writeStudy("sweep_partial", kChirpStudy);
    const std::string full = tempPath("sweep_partial_full"), out = tempPath("sweep_partial");
    std::string err;
    ASSERT_EQ(runSweep(study, full, " --workers 2", &err), 0) << err;
    ASSERT_EQ(runSweep(study, out, " --workers 2", &err), 0) << err;
    // What an interrupted sweep leaves: cases never started, and a case
    // stopped by the signal (its run says interrupted: not finished).
    for (const char* c : {"0004", "0010", "0017"}) fs::remove_all(out + "/cases/" + c);
    const std::string m = out + "/cases/0020/metrics.json";
    std::string text = slurp(m);
    text.replace(text.find("\"status\": \"ok\""), 14, "\"status\": \"interrupted\"");
    writeText(m, text);
    fs::remove(out + "/results.csv");
    // The finished cases' records are left as they are: only the four run again.
    std::map<std::string, fs::file_time_type> kept;
    for (const auto& e : fs::directory_iterator(out + "/cases"))
        if (e.path().filename() != "0020")
            kept[e.path().filename()] = fs::last_write_time(e.path() / "metrics.json");
    ASSERT_EQ(kept.size(), 20u);
    ASSERT_EQ(runSweep(study, out, " --workers 2", &err), 0) << err;
    EXPECT_NE(err.find("20 finished before, 4 to run"), std::string::npos) << err;
    for (const auto& [c, time] : kept)
        EXPECT_EQ(fs::last_write_time(out + "/cases/" + c + "/metrics.json"), time) << c;
    for (const char* c : {"0004", "0010", "0017", "0020"})
        EXPECT_EQ(slurp(out + "/cases/" + c + "/metrics.json").find("\"interrupted\""), std::string::npos)
            << c;
    EXPECT_EQ(physicsTable(out + "/results.csv"), physicsTable(full + "/results.csv"));
    fs::remove_all(out);
    fs::remove_all(full);
    fs::remove(study);
}

TEST(Sweep, ConfigListsSweepSave) {
    std::string out;
    ASSERT_EQ(runVrths("config", nullptr, &out), 0);
    EXPECT_NE(out.find("[sweep]"), std::string::npos) << out;
    EXPECT_NE(out.find("save = metrics"), std::string::npos) << out;
    std::string err;
    EXPECT_EQ(runVrths("config --sweep.save everything", &err), 2);
    EXPECT_NE(err.find("sweep.save"), std::string::npos) << err;
}

namespace {

/// The bytes of a figure as the sweep's message writes it ("16 PiB", "79.2 GiB"), -1 if none follows `after`.
double bytesAfter(const std::string& text, const std::string& after) {
    const auto p = text.find(after);
    if (p == std::string::npos) return -1;
    std::istringstream in(text.substr(p + after.size()));
    double value = 0;
    std::string unit;
    if (!(in >> value >> unit)) return -1;
    const std::vector<std::string> units{"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
    for (size_t u = 0; u < units.size(); ++u)
        if (unit.rfind(units[u], 0) == 0 &&
            (unit.size() == units[u].size() || !std::isalpha(unit[units[u].size()])))
            return value * std::pow(1024.0, double(u));
    return -1;
}

}  // namespace

TEST(Sweep, ASweepLargerThanItsDiskIsRefusedBeforeAnythingIsWritten) {
    // A million cases, each keeping 1e8 rows of time series (1e5 s of chirp at
    // 1 kHz, sweep.save = all): at the fewest 18 columns of 10 bytes, 18 GB a
    // case, 1.8e16 bytes in all, more than any disk holds. Should a sweep
    // start it anyway, each case trips limits.stroke within 10 ms (a few KB)
    // and the sweep is killed after 120 s: the test fails without filling the disk.
    const std::string study = writeStudy(
        "sweep_huge",
        "[base]\nengine = reference\nchirp.duration = 100000\nsweep.save = all\nlimits.stroke = 1e-7\n"
        "[axes]\nrun.seed = 1:1000000\n[sweep]\ncommand = chirp\n");
    const std::string top = tempPath("sweep_huge"), out = top + "/deeper/out";  // on the nearest ancestor's
    const std::string errFile = tempPath("sweep_huge_stderr");
    const int status = std::system(("timeout -s KILL 120 " + std::string(VRTHS_BINARY) + " sweep --study " +
                                    study + " --out " + out + " --workers 1 >/dev/null 2>" + errFile)
                                       .c_str());
    const std::string err = slurp(errFile);
    fs::remove(errFile);
    EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 2) << err;
    EXPECT_NE(err.find("'" + out + "' for out"), std::string::npos) << err;
    const double needed = bytesAfter(err, "needs about "), free = bytesAfter(err, "has ");
    EXPECT_GE(needed, 1e6 * 1e8 * 18 * 10 * 0.99) << err;
    EXPECT_LE(needed, 1e6 * 1e8 * 80 * 17) << err;  // not more than the widest rows take
    struct statvfs vfs {};
    ASSERT_EQ(::statvfs(fs::path(top).parent_path().c_str(), &vfs), 0);
    const double available = double(vfs.f_bavail) * double(vfs.f_frsize);
    EXPECT_NEAR(free, available, 0.05 * available + 1e8) << err;  // others write beside this test
    EXPECT_NE(err.find(" free"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(top)) << "nothing written";
    fs::remove_all(top);
    // A small sweep into the same place still runs and keeps its series.
    writeText(study,
              "[base]\nengine = reference\nchirp.duration = 0.2\nsweep.save = all\n"
              "[axes]\nrun.seed = 1:2\n[sweep]\ncommand = chirp\n");
    std::string smallErr;
    ASSERT_EQ(runVrths("sweep --study " + study + " --out " + out, &smallErr), 0) << smallErr;
    EXPECT_TRUE(fs::exists(out + "/results.csv"));
    EXPECT_TRUE(fs::exists(out + "/cases/0001/timeseries.csv"));
    fs::remove_all(top);
    fs::remove(study);
}
