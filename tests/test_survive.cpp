// Nothing finished is lost (docs/OUTPUTS.md "Output that survives"):
//   - a chirp or vbi run killed outright (SIGKILL) leaves whole rows in
//     timeseries.csv.part and nothing complete-looking; a run started again
//     into the same --out removes what the killed (or an earlier complete)
//     run left under the names a run owns, and keeps the user's other files;
//   - a sweep killed outright, locally or one MPI worker rank, resumes to
//     the table of an uninterrupted sweep;
//   - a plug-in controller that segfaults or aborts inside a sweep case
//     (tests/plugins/crash): with --isolate the case is recorded as crashed
//     with its signal and the rest equals a sweep without it; in process the
//     sweep dies, keeps its finished cases and resumes;
//   - a write that fails (file over the size limit, a full disk, the output
//     directory removed mid-run) ends the run with one line naming the file
//     and the reason, exit 1, and no timeseries.csv or metrics.json.
// Processes are polled for with generous timeouts; nothing here is timed.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <set>
#include <thread>
#include <tuple>

#include "SafetySupport.h"
#include "SweepSupport.h"
#include "TestSupport.h"
#include "apps/cli/Process.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

void writeText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

/// pollFor with this file's bound of 300 s unless told.
bool waitFor(const std::function<bool()>& cond, double seconds = 300) { return pollFor(cond, seconds); }

/// Starts a shell command line (its stdout and stderr to log) with core dumps off.
pid_t spawnShell(const std::string& command, const std::string& log) {
    ProcessOptions options;
    options.logFile = log;
    return startProcess({"/bin/sh", "-c", "ulimit -c 0; exec " + command}, options);
}

/// The pids of the processes whose command line contains `needle` (and,
/// when envNeedle is given, whose environment holds it).
std::vector<pid_t> processesWith(const std::string& needle, const std::string& envNeedle = "") {
    std::vector<pid_t> pids;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator("/proc", ec)) {
        const std::string name = e.path().filename().string();
        if (name.find_first_not_of("0123456789") != std::string::npos) continue;
        const pid_t pid = pid_t(std::stol(name));
        if (pid == ::getpid()) continue;
        std::string cmd = slurp(e.path().string() + "/cmdline");
        std::replace(cmd.begin(), cmd.end(), '\0', ' ');
        if (cmd.find(needle) == std::string::npos) continue;
        if (!envNeedle.empty()) {
            std::string env = slurp(e.path().string() + "/environ");
            std::replace(env.begin(), env.end(), '\0', '\n');
            if (("\n" + env).find("\n" + envNeedle + "\n") == std::string::npos) continue;
        }
        // A zombie has no command line; a process in exit may still show one.
        const std::string stat = slurp(e.path().string() + "/stat");
        const auto close = stat.rfind(')');
        if (close != std::string::npos && close + 2 < stat.size() && stat[close + 2] == 'Z') continue;
        pids.push_back(pid);
    }
    return pids;
}

bool parsesAsNumber(const std::string& s) {
    if (s.empty()) return false;
    char* end = nullptr;
    std::strtod(s.c_str(), &end);
    return end && *end == '\0';
}

/// Checks that text is a CSV header and whole rows of numbers, as many
/// fields each as the header; returns the number of rows. cutTail: the
/// last line may lack its newline (a kill inside a write() call), and is
/// then ignored if it is a prefix of a row.
long expectWholeRows(const std::string& text, bool cutTail, const std::string& what) {
    EXPECT_FALSE(text.empty()) << what;
    if (text.empty()) return 0;
    std::string body = text;
    if (body.back() != '\n') {
        EXPECT_TRUE(cutTail) << what << " does not end with a newline";
        std::printf("note: %s ends inside a row (killed inside a write() call)\n", what.c_str());
        const std::string tail = body.substr(body.rfind('\n') + 1);
        body.erase(body.rfind('\n') + 1);
        EXPECT_LE(splitCsv(tail).size(), splitCsv(body.substr(0, body.find('\n'))).size()) << tail;
    }
    std::istringstream in(body);
    std::string line;
    std::getline(in, line);
    const size_t fields = splitCsv(line).size();
    EXPECT_GT(fields, 3u) << what << ": header " << line;
    EXPECT_EQ(line.rfind("t,", 0), 0u) << what << ": header " << line;
    long rows = 0;
    while (std::getline(in, line)) {
        const auto f = splitCsv(line);
        EXPECT_EQ(f.size(), fields) << what << " row " << rows << ": " << line;
        for (const auto& v : f)
            if (!parsesAsNumber(v)) {
                ADD_FAILURE() << what << " row " << rows << ": '" << v << "' is not a number";
                break;
            }
        ++rows;
    }
    return rows;
}

/// Starts `vrths ARGS` (stdout, stderr to log), waits until DIR's
/// timeseries.csv.part holds more than `bytes`, kills it with SIGKILL.
ProcessExit startAndKill(const std::string& args, const std::string& dir, uintmax_t bytes,
                         const std::string& log) {
    const pid_t pid = spawnShell(std::string(VRTHS_BINARY) + " " + args + " --out " + dir, log);
    EXPECT_GT(pid, 0);
    const bool streaming = waitFor([&] { return fileSizeOrZero(dir + "/timeseries.csv.part") > bytes; });
    EXPECT_TRUE(streaming) << "no rows streamed to " << dir << "/timeseries.csv.part\n" << slurp(log);
    // Not at the moment the file grows (a write() in progress, most likely):
    // a while later, as a kill would come at any time. Not a timing check.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(pid, SIGKILL);
    return waitProcess(pid);
}

}  // namespace

// --- kill -9 of a run ------------------------------------------------------------

TEST(Survive, KilledChirpLeavesWholeRowsAndARerunMixesNothing) {
    const std::string dir = tempPath("survive_chirp"), log = dir + ".log";
    const ProcessExit killed = startAndKill("chirp --chirp.duration 200 --engine simbody", dir, 1000000, log);
    ASSERT_EQ(killed.signal, SIGKILL);
    // Nothing complete-looking; the streamed rows are whole.
    EXPECT_FALSE(fs::exists(dir + "/timeseries.csv"));
    EXPECT_FALSE(fs::exists(dir + "/metrics.json"));
    EXPECT_TRUE(fs::exists(dir + "/config.ini"));
    const long rows = expectWholeRows(slurp(dir + "/timeseries.csv.part"), true, "timeseries.csv.part");
    EXPECT_GT(rows, 1000);
    EXPECT_LT(rows, 200001);
    std::printf("killed chirp: %ld whole rows in timeseries.csv.part\n", rows);

    // Started again into the same --out, shorter and with another controller:
    // only its own files, the user's file kept.
    writeText(dir + "/notes.txt", "mine\n");
    std::string err;
    ASSERT_EQ(runVrths("chirp --chirp.duration 0.5 --engine reference --controller drc --out " + dir, &err),
              0)
        << err;
    EXPECT_TRUE(partFiles(dir).empty());
    EXPECT_EQ(TimeSeries::readCsv(dir + "/timeseries.csv").rows(), 501u);
    const std::string json = slurp(dir + "/metrics.json");
    EXPECT_EQ(jsonRaw(json, "status"), "ok");
    EXPECT_EQ(jsonRaw(json, "controller"), "drc");
    EXPECT_NE(slurp(dir + "/config.ini").find("duration = 0.5"), std::string::npos);
    EXPECT_EQ(slurp(dir + "/notes.txt"), "mine\n");
    removePaths({dir, log});
}

TEST(Survive, KilledVbiLeavesNoFileOfTheEarlierRunBehind) {
    const std::string dir = tempPath("survive_vbi"), log = dir + ".log";
    // A complete comparison first, with what is made from it (frames, plots)
    // and files of the user's beside them.
    std::string err;
    ASSERT_EQ(runVrths("vbi --engine reference --bridge.spans 24 --bridge.modes 4 --run.lead_out 0.1 "
                       "--compare-standard --out " +
                           dir,
                       &err),
              0)
        << err;
    ASSERT_TRUE(fs::exists(dir + "/standard/timeseries.csv"));
    fs::create_directories(dir + "/frames");
    fs::create_directories(dir + "/plots");
    for (const char* f : {"/frames/frame_00000.png", "/frames/frame_00001.png", "/plots/timeseries.png",
                          "/plots/timeseries.svg", "/frames/mine.txt", "/notes.txt"})
        writeText(dir + f, "x\n");

    // A long run (10 km/h over the default bridge) killed while it streams.
    const ProcessExit killed = startAndKill("vbi --engine simbody --run.speed_kmh 10", dir, 200000, log);
    ASSERT_EQ(killed.signal, SIGKILL);
    EXPECT_FALSE(fs::exists(dir + "/timeseries.csv"));
    EXPECT_FALSE(fs::exists(dir + "/metrics.json"));
    // The earlier run's outputs went at the new run's start ...
    EXPECT_FALSE(fs::exists(dir + "/standard"));
    EXPECT_FALSE(fs::exists(dir + "/frames/frame_00000.png"));
    EXPECT_FALSE(fs::exists(dir + "/frames/frame_00001.png"));
    EXPECT_FALSE(fs::exists(dir + "/plots"));
    // ... the user's files did not.
    EXPECT_EQ(slurp(dir + "/frames/mine.txt"), "x\n");
    EXPECT_EQ(slurp(dir + "/notes.txt"), "x\n");
    const long rows = expectWholeRows(slurp(dir + "/timeseries.csv.part"), true, "timeseries.csv.part");
    EXPECT_GT(rows, 100);
    std::printf("killed vbi: %ld whole rows in timeseries.csv.part\n", rows);

    // Started again, without the comparison: its files only.
    ASSERT_EQ(
        runVrths("vbi --engine reference --bridge.spans 24 --bridge.modes 4 --run.lead_out 0.1 --out " + dir,
                 &err),
        0)
        << err;
    EXPECT_TRUE(partFiles(dir).empty());
    EXPECT_FALSE(fs::exists(dir + "/standard"));
    EXPECT_EQ(jsonRaw(slurp(dir + "/metrics.json"), "status"), "ok");
    EXPECT_EQ(slurp(dir + "/frames/mine.txt"), "x\n");
    removePaths({dir, log});
}

// --- kill -9 of a sweep ------------------------------------------------------------

namespace {

/// The cases of a sweep directory that have a sweep.json (finished).
size_t finishedCases(const std::string& out) {
    size_t n = 0;
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(out + "/cases", ec))
        if (fs::exists(e.path() / "sweep.json")) ++n;
    return n;
}

}  // namespace

TEST(Survive, KilledSweepResumesToTheUninterruptedTable) {
    const std::string study = writeStudy("survive_sweep", kTwelveChirps), ref = tempPath("survive_sweep_ref");
    ASSERT_NO_FATAL_FAILURE(sweepReference(study, ref));
    for (const std::string mode : {"", " --isolate"}) {
        const std::string out = outFor("survive_sweep", mode);
        const std::string log = out + ".log";
        const pid_t pid = spawnShell(
            std::string(VRTHS_BINARY) + " sweep --study " + study + " --out " + out + " --workers 2" + mode,
            log);
        ASSERT_GT(pid, 0);
        EXPECT_TRUE(waitFor([&] { return finishedCases(out) >= 3; })) << slurp(log);
        ::kill(pid, SIGKILL);
        EXPECT_EQ(waitProcess(pid).signal, SIGKILL);
        // Isolated cases die with the sweep (PR_SET_PDEATHSIG): none writes on.
        EXPECT_TRUE(waitFor([&] { return processesWith(out + "/cases").empty(); }, 60));
        EXPECT_FALSE(fs::exists(out + "/results.csv")) << mode;
        const size_t finished = finishedCases(out);
        EXPECT_GE(finished, 3u) << mode;
        EXPECT_LT(finished, 12u) << mode;
        std::printf("sweep%s killed with %zu of 12 cases finished\n", mode.c_str(), finished);
        ASSERT_NO_FATAL_FAILURE(expectResumedToReference(study, out, ref, mode, finished));
        EXPECT_EQ(physicsTable(out + "/results.csv").size(), 13u);
        removePaths({out, log});
    }
    removePaths({ref, study});
}

TEST(Survive, MpiSweepWithAKilledRankResumesToTheLocalTable) {
    const std::string launch = mpirun(3);
    if (launch.empty()) GTEST_SKIP() << "mpirun is not installed";
    const std::string study = writeStudy("survive_mpi", kTwelveChirps), ref = tempPath("survive_mpi_ref");
    const std::string out = tempPath("survive_mpi"), log = out + ".log";
    ASSERT_NO_FATAL_FAILURE(sweepReference(study, ref));
    std::string err;
    // mpirun under `timeout`: a launcher that hung after losing a rank would fail the test, not stall it.
    const std::string sweep = std::string(VRTHS_BINARY) + " sweep --study " + study + " --out " + out;
    const pid_t pid = spawnShell("timeout 600 env " + launch + sweep, log);
    ASSERT_GT(pid, 0);
    // Rank 2's own process (the sweep command with OMPI_COMM_WORLD_RANK=2),
    // once a few cases have finished.
    std::vector<pid_t> rank2;
    EXPECT_TRUE(waitFor([&] {
        rank2 = processesWith(out, "OMPI_COMM_WORLD_RANK=2");
        return finishedCases(out) >= 2 && rank2.size() == 1;
    })) << slurp(log);
    ASSERT_EQ(rank2.size(), 1u) << slurp(log);
    ASSERT_EQ(::kill(rank2[0], SIGKILL), 0);
    const ProcessExit launcher = waitProcess(pid);
    EXPECT_NE(launcher.status(), 0) << slurp(log);
    EXPECT_NE(launcher.status(), 124) << "mpirun did not end after losing a rank\n" << slurp(log);
    EXPECT_TRUE(waitFor([&] { return processesWith(out).empty(); }, 60));
    EXPECT_FALSE(fs::exists(out + "/results.csv"));
    const size_t finished = finishedCases(out);
    EXPECT_LT(finished, 12u);
    std::printf("MPI sweep: rank 2 killed with %zu of 12 cases finished (mpirun ended with %d)\n", finished,
                launcher.status());
    // Started again (the same command): the rest runs, the table is the local one.
    const std::string cmd = launch + sweep + " >" + log + " 2>&1";
    const int status = std::system(cmd.c_str());
    ASSERT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 0) << slurp(log);
    EXPECT_NE(slurp(log).find(std::to_string(finished) + " finished before"), std::string::npos)
        << slurp(log);
    EXPECT_EQ(physicsTable(out + "/results.csv"), physicsTable(ref + "/results.csv"));
    removePaths({out, ref, log, study});
}

// --- a crashing plug-in ----------------------------------------------------------

TEST(Survive, CrashPluginFailsOnlyAsTold) {
    const std::string plugin = std::string("--plugin ") + CRASH_PLUGIN + " ";
    const std::string a = tempPath("crash_none"), b = tempPath("crash_outer");
    std::string err;
    // crash.mode = none is its inner controller, byte for byte.
    ASSERT_EQ(runVrths("chirp " + plugin +
                           "--engine reference --chirp.duration 0.3 --controller crash "
                           "--crash.mode none --out " +
                           a,
                       &err),
              0)
        << err;
    ASSERT_EQ(runVrths("chirp --engine reference --chirp.duration 0.3 --controller outer --out " + b, &err),
              0)
        << err;
    EXPECT_EQ(slurp(a + "/timeseries.csv"), slurp(b + "/timeseries.csv"));
    // throw: a C++ exception is the loop's controller.error interlock.
    EXPECT_EQ(runVrths("chirp " + plugin +
                           "--engine reference --chirp.duration 0.3 --controller crash "
                           "--crash.mode throw --out " +
                           a,
                       &err),
              3)
        << err;
    EXPECT_EQ(jsonRaw(slurp(a + "/metrics.json"), "limit"), "controller.error");
    // segv and abort end the process by their signal.
    for (const auto& [mode, sig] :
         std::vector<std::pair<std::string, int>>{{"segv", SIGSEGV}, {"abort", SIGABRT}}) {
        const pid_t pid = spawnShell(std::string(VRTHS_BINARY) + " chirp " + plugin +
                                         "--engine reference --chirp.duration 0.3 --controller crash "
                                         "--crash.mode " +
                                         mode + " --out " + a,
                                     a + ".log");
        EXPECT_EQ(waitProcess(pid).signal, sig) << mode;
        EXPECT_FALSE(fs::exists(a + "/metrics.json")) << mode;
        EXPECT_FALSE(fs::exists(a + "/timeseries.csv")) << mode;
    }
    // Its keys exist only when it is loaded (the docs list no test plug-in).
    std::string config;
    ASSERT_EQ(runVrths("config", nullptr, &config), 0);
    EXPECT_EQ(config.find("[crash]"), std::string::npos);
    ASSERT_EQ(runVrths("config " + plugin, nullptr, &config), 0);
    EXPECT_NE(config.find("after_samples"), std::string::npos);
    removePaths({a, b, a + ".log"});
}

namespace {

/// Six short chirps, two of them with the crashing controller (crash.mode in [base]).
std::string crashStudy(const std::string& mode) {
    return "[base]\nengine = reference\nchirp.duration = 0.3\ncrash.mode = " + mode +
           "\ncrash.after_samples = 100\n[axes]\ncontroller = outer,crash,drc\nrun.seed = 1:2\n"
           "[sweep]\ncommand = chirp\n";
}

const char* kWithoutCrash =
    "[base]\nengine = reference\nchirp.duration = 0.3\n[axes]\ncontroller = outer,drc\nrun.seed = 1:2\n"
    "[sweep]\ncommand = chirp\n";

}  // namespace

TEST(Survive, CrashingPluginCaseIsRecordedWithItsSignal) {
    const std::string plugin = std::string("--plugin ") + CRASH_PLUGIN + " ";
    const std::string refStudy = writeStudy("crash_ref", kWithoutCrash), ref = tempPath("crash_ref");
    std::string err;
    ASSERT_EQ(runVrths("sweep " + plugin + "--study " + refStudy + " --out " + ref + " --workers 2", &err), 0)
        << err;
    std::map<std::string, std::map<std::string, std::string>> expected;  // controller/seed -> row
    for (auto row : tableRows(ref + "/results.csv")) {
        const std::string id = row["controller"] + "/" + row["run.seed"];
        row.erase("case");
        expected[id] = row;
    }
    ASSERT_EQ(expected.size(), 4u);
    for (const auto& [mode, sig, name] : std::vector<std::tuple<std::string, int, std::string>>{
             {"segv", SIGSEGV, "SIGSEGV"}, {"abort", SIGABRT, "SIGABRT"}}) {
        const std::string study = writeStudy("crash_" + mode, crashStudy(mode)),
                          out = tempPath("crash_" + mode);
        const std::string log = out + ".log";
        const pid_t pid = spawnShell(std::string(VRTHS_BINARY) + " " + "sweep " + plugin + "--study " +
                                         study + " --out " + out + " --workers 2 --isolate",
                                     log);
        const ProcessExit sweep = waitProcess(pid);
        // The sweep itself succeeded: a case's failure is in its row, not the exit status.
        ASSERT_EQ(sweep.status(), 0) << slurp(log);
        EXPECT_NE(slurp(log).find("crashed (" + name + ")"), std::string::npos) << slurp(log);
        size_t crashed = 0, compared = 0;
        for (auto row : tableRows(out + "/results.csv")) {
            const std::string id = row["controller"] + "/" + row["run.seed"];
            const std::string c = row["case"];
            row.erase("case");
            if (row["controller"] == "crash") {
                ++crashed;
                EXPECT_EQ(row["status"], "crashed") << id;
                EXPECT_EQ(row["exit_code"], std::to_string(128 + sig)) << id;
                EXPECT_EQ(row["signal"], std::to_string(sig)) << id;
                const std::string record = slurp(out + "/cases/" + c + "/sweep.json");
                EXPECT_EQ(jsonRaw(record, "signal"), std::to_string(sig)) << record;
                EXPECT_EQ(jsonRaw(record, "signal_name"), name) << record;
                EXPECT_EQ(jsonRaw(record, "exit_code"), std::to_string(128 + sig)) << record;
                EXPECT_EQ(jsonRaw(slurp(out + "/cases/" + c + "/metrics.json"), "status"), "crashed");
                EXPECT_NE(slurp(out + "/cases/" + c + "/log.txt").find("ended by " + name),
                          std::string::npos);
                // Its header and whatever rows were flushed before the crash stay whole.
                EXPECT_GE(expectWholeRows(slurp(out + "/cases/" + c + "/timeseries.csv.part"), true, id), 0);
                continue;
            }
            // The other cases: the sweep without the crashing one, column for column.
            EXPECT_EQ(row["signal"], "") << id;
            row.erase("signal");
            ASSERT_TRUE(expected.count(id)) << id;
            EXPECT_EQ(row, expected[id]) << id;
            ++compared;
        }
        EXPECT_EQ(crashed, 2u);
        EXPECT_EQ(compared, 4u);
        EXPECT_NE(slurp(out + "/summary.md").find("crashed (" + name + ")"), std::string::npos);
        // Started again, a crashed case counts as finished (its record is kept).
        const auto before = tableRows(out + "/results.csv");
        ASSERT_EQ(runVrths("sweep " + plugin + "--study " + study + " --out " + out + " --isolate", &err), 0)
            << err;
        EXPECT_NE(err.find("6 finished before, 0 to run"), std::string::npos) << err;
        EXPECT_EQ(tableRows(out + "/results.csv"), before);
        removePaths({out, log, study});
    }
    removePaths({ref, refStudy});
}

TEST(Survive, CrashInProcessKeepsTheFinishedCasesAndResumesIsolated) {
    const std::string plugin = std::string("--plugin ") + CRASH_PLUGIN + " ";
    const std::string study = writeStudy("crash_inproc", crashStudy("segv"));
    const std::string out = tempPath("crash_inproc"), isolated = tempPath("crash_inproc_isolated");
    const std::string log = out + ".log";
    std::string err;
    ASSERT_EQ(
        runVrths("sweep " + plugin + "--study " + study + " --out " + isolated + " --workers 2 --isolate",
                 &err),
        0)
        << err;
    // In process, one worker: cases 0000 and 0001 (outer) finish, 0002 (crash) takes the sweep down.
    const pid_t pid = spawnShell(std::string(VRTHS_BINARY) + " " + "sweep " + plugin + "--study " + study +
                                     " --out " + out + " --workers 1",
                                 log);
    EXPECT_EQ(waitProcess(pid).signal, SIGSEGV) << slurp(log);
    EXPECT_FALSE(fs::exists(out + "/results.csv"));
    for (const char* c : {"0000", "0001"}) {
        EXPECT_EQ(jsonRaw(slurp(out + "/cases/" + c + "/metrics.json"), "status"), "ok") << c;
        EXPECT_TRUE(fs::exists(out + "/cases/" + c + "/sweep.json")) << c;
    }
    EXPECT_FALSE(fs::exists(out + "/cases/0002/metrics.json"));
    EXPECT_FALSE(fs::exists(out + "/cases/0002/sweep.json"));
    // Started again with --isolate: the finished cases stay, the rest runs.
    ASSERT_EQ(
        runVrths("sweep " + plugin + "--study " + study + " --out " + out + " --workers 2 --isolate", &err),
        0)
        << err;
    EXPECT_NE(err.find("2 finished before, 4 to run"), std::string::npos) << err;
    EXPECT_EQ(physicsTable(out + "/results.csv"), physicsTable(isolated + "/results.csv"));
    removePaths({out, isolated, log, study});
}

// --- failed writes ---------------------------------------------------------------

namespace {

/// Runs a command line under `ulimit -f KIB` (no SIGXFSZ set up: vrths itself
/// must turn the limit into an error); returns its exit status, stderr in err.
int runLimited(int kib, const std::string& args, std::string& err) {
    const std::string errFile = tempPath("limited_stderr");
    const std::string cmd =
        "ulimit -f " + std::to_string(kib) + "; " + VRTHS_BINARY + " " + args + " >/dev/null 2>" + errFile;
    const int status = std::system(("bash -c '" + cmd + "'").c_str());  // bash: KiB (sh: 512-byte blocks)
    err = slurp(errFile);
    fs::remove(errFile);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// The one line of err ("" when it has another count of lines).
std::string oneLineOf(const std::string& err) {
    if (std::count(err.begin(), err.end(), '\n') != 1) return "";
    return err.substr(0, err.size() - 1);
}

/// The last line of err: a long run's progress lines (printed on a slow
/// machine, e.g. under the sanitizers) come before its error.
std::string lastLineOf(const std::string& err) {
    const std::string body = !err.empty() && err.back() == '\n' ? err.substr(0, err.size() - 1) : err;
    return body.substr(body.rfind('\n') + 1);  // npos + 1 == 0: the only line
}

}  // namespace

TEST(Survive, FileSizeLimitFailsTheRunWithAClearError) {
    const std::string dir = tempPath("fsize");
    std::string err;
    // 64 KiB: config.ini fits, the time series (about 2 MB) does not.
    EXPECT_EQ(runLimited(64, "chirp --engine reference --chirp.duration 20 --out " + dir, err), 1) << err;
    const std::string line = oneLineOf(err);
    EXPECT_EQ(line, "vrths: error: error while writing " + dir + "/timeseries.csv.part: File too large")
        << err;
    EXPECT_FALSE(fs::exists(dir + "/timeseries.csv"));
    EXPECT_FALSE(fs::exists(dir + "/metrics.json"));
    EXPECT_TRUE(fs::exists(dir + "/config.ini"));
    // What was written is whole rows: the failed write was cut back.
    const std::string part = slurp(dir + "/timeseries.csv.part");
    EXPECT_LE(part.size(), 64u * 1024u);
    const long rows = expectWholeRows(part, false, "timeseries.csv.part");
    EXPECT_GT(rows, 10);
    std::printf("ulimit -f 64: %zu bytes, %ld whole rows in timeseries.csv.part\n", part.size(), rows);
    // A vbi comparison: the same for either model's stream.
    const std::string vbi = tempPath("fsize_vbi");
    EXPECT_EQ(runLimited(64, "vbi --engine reference --compare-standard --out " + vbi, err), 1) << err;
    EXPECT_NE(oneLineOf(err).find("timeseries.csv.part: File too large"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(vbi + "/metrics.json"));
    EXPECT_FALSE(fs::exists(vbi + "/timeseries.csv"));
    // 4 KiB: not even config.ini (about 10 KB) can be written; no .part is left of it.
    fs::remove_all(dir);
    EXPECT_EQ(runLimited(4, "chirp --engine reference --chirp.duration 1 --out " + dir, err), 1) << err;
    EXPECT_EQ(oneLineOf(err), "vrths: error: error while writing " + dir + "/config.ini.part: File too large")
        << err;
    EXPECT_FALSE(fs::exists(dir + "/config.ini"));
    EXPECT_FALSE(fs::exists(dir + "/config.ini.part"));
    EXPECT_FALSE(fs::exists(dir + "/metrics.json"));
    removePaths({dir, vbi});
}

TEST(Survive, SweepTableThatCannotBeWrittenFailsAndTheCasesStay) {
    const std::string study = writeStudy("fsize_sweep",
                                         "[base]\nengine = reference\nchirp.duration = 0.2\n"
                                         "[axes]\ncontroller = outer,drc,none\nrun.seed = 1:30\n"
                                         "[sweep]\ncommand = chirp\n");
    const std::string ref = tempPath("fsize_sweep_ref"), out = tempPath("fsize_sweep");
    std::string err;
    ASSERT_EQ(runSweep(study, ref, " --workers 2", &err), 0) << err;
    // A size limit between the largest file of a case (config.ini) and the table.
    uintmax_t caseMax = err.size();
    for (const auto& e : fs::recursive_directory_iterator(ref + "/cases"))
        if (e.is_regular_file()) caseMax = std::max(caseMax, e.file_size());
    const uintmax_t table = fileSizeOrZero(ref + "/results.csv");
    ASSERT_GT(table, caseMax + 4096) << "the table is too small for this test";
    const int kib = int((caseMax + table) / 2 / 1024);
    EXPECT_EQ(runLimited(kib, "sweep --study " + study + " --out " + out + " --workers 2", err), 1) << err;
    EXPECT_NE(err.find("vrths: error: error while writing " + out + "/results.csv.part: File too large"),
              std::string::npos)
        << err;
    EXPECT_FALSE(fs::exists(out + "/results.csv"));
    EXPECT_FALSE(fs::exists(out + "/results.csv.part"));
    EXPECT_EQ(finishedCases(out), 90u);
    std::printf("ulimit -f %d: the cases' files fit (largest %ju bytes), results.csv (%ju bytes) does not\n",
                kib, caseMax, table);
    // Started again without the limit: nothing runs again, the table is written.
    ASSERT_EQ(runSweep(study, out, "", &err), 0) << err;
    EXPECT_NE(err.find("90 finished before, 0 to run"), std::string::npos) << err;
    EXPECT_EQ(physicsTable(out + "/results.csv"), physicsTable(ref + "/results.csv"));
    removePaths({out, ref, study});
}

TEST(Survive, RemovedOutputDirectoryFailsTheRun) {
    const std::string dir = tempPath("vanish"), log = tempPath("vanish.log");
    const pid_t pid = spawnShell(
        std::string(VRTHS_BINARY) + " chirp --chirp.duration 200 --engine simbody --out " + dir, log);
    ASSERT_GT(pid, 0);
    EXPECT_TRUE(waitFor([&] { return fileSizeOrZero(dir + "/timeseries.csv.part") > 100000; })) << slurp(log);
    fs::remove_all(dir);
    const ProcessExit child = waitProcess(pid);
    EXPECT_EQ(child.signal, 0);
    EXPECT_EQ(child.exitCode, 1) << slurp(log);
    const std::string line = lastLineOf(slurp(log));
    EXPECT_EQ(line.rfind("vrths: error: error while writing " + dir + "/timeseries.csv.part: ", 0), 0u)
        << slurp(log);
    EXPECT_NE(line.find("removed"), std::string::npos) << line;
    EXPECT_FALSE(fs::exists(dir + "/metrics.json"));
    EXPECT_FALSE(fs::exists(dir + "/timeseries.csv"));
    removePaths({dir, log});
}

TEST(Survive, FullDiskFailsTheRunWithAClearError) {
    // A 256 KiB tmpfs: only where this process may mount (root with CAP_SYS_ADMIN).
    const std::string mnt = tempPath("tmpfs");
    fs::create_directories(mnt);
    if (::mount("vrths_test", mnt.c_str(), "tmpfs", 0, "size=256k") != 0) {
        fs::remove(mnt);
        GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
    }
    const std::string dir = mnt + "/run";
    std::string err;
    EXPECT_EQ(runVrths("chirp --engine reference --chirp.duration 20 --out " + dir, &err), 1) << err;
    EXPECT_EQ(oneLineOf(err),
              "vrths: error: error while writing " + dir + "/timeseries.csv.part: No space left on device")
        << err;
    EXPECT_FALSE(fs::exists(dir + "/timeseries.csv"));
    EXPECT_FALSE(fs::exists(dir + "/metrics.json"));
    const long rows = expectWholeRows(slurp(dir + "/timeseries.csv.part"), false, "timeseries.csv.part");
    EXPECT_GT(rows, 10);
    std::printf("256 KiB tmpfs: %ld whole rows in timeseries.csv.part\n", rows);
    ::umount2(mnt.c_str(), MNT_DETACH);
    fs::remove_all(mnt);
}
