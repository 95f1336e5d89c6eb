// The promises of README.md, docs/OUTPUTS.md, docs/PARAMETERS.md and docs/LINK.md that
// no other test checked (docs/TESTING.md "Promises and their tests" lists
// every promise and where it is tested):
//   - a second Ctrl-C kills a run that is still busy after the first, and
//     the first one's outputs carry "interrupted": {"signal", "sample", "time_s"};
//   - vbi and excite interrupted write their run directory (130/143);
//   - `vrths tune` interrupted by SIGINT writes its files with the
//     evaluations so far and exits 130;
//   - a run started into an --out holding every name a run owns (and each
//     one's .part) removes them all, removes standard/, frames/ and plots/
//     once empty, and keeps every other file;
//   - rows reach timeseries.csv.part within 0.5 s of wall time without a flush;
//   - bad input names the key and the value (PARAMETERS.md "Bad input"),
//     and the two examples there print exactly what they show;
//   - `vrths serve` stopped while it waits writes nothing (130/143).
// Processes are waited for with generous bounds; nothing here is timed.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>
#include <thread>

#include "SafetySupport.h"
#include "TestSupport.h"
#include "apps/cli/Process.h"
#include "controllers/loop/Interrupt.h"
#include "models/Json.h"
#include "models/TimeSeries.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

void writeText(const std::string& path, const std::string& text) {
    fs::create_directories(fs::path(path).parent_path());
    std::ofstream(path) << text;
}

/// pollFor with this file's bound of 120 s unless told.
bool waitFor(const std::function<bool()>& cond, double seconds = 120) { return pollFor(cond, seconds); }

/// Waits up to `seconds` for the child pid; its wait status, or nothing when
/// it did not end in time (it is then killed and reaped).
std::optional<int> waitBounded(pid_t pid, double seconds) {
    int status = 0;
    const bool ended = waitFor([&] { return ::waitpid(pid, &status, WNOHANG) == pid; }, seconds);
    if (ended) return status;
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
    return std::nullopt;
}

/// Starts vrths ARGS --out dir with its stdout and stderr to log.
pid_t startVrthsInto(const std::vector<std::string>& args, const std::string& dir, const std::string& log) {
    std::vector<std::string> argv{VRTHS_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.insert(argv.end(), {"--out", dir});
    ProcessOptions options;
    options.logFile = log;
    return startProcess(argv, options);
}

/// Sends signo to pid once ready() (within waitFor's bound), then waits up
/// to `seconds` for it: it exits (not by a signal) with `status`. `what`
/// starts the message of a child that did not stop; log is its output.
void expectSignalledExit(pid_t pid, const std::function<bool()>& ready, int signo, double seconds, int status,
                         const std::string& what, const std::string& log) {
    EXPECT_TRUE(waitFor(ready)) << slurp(log);
    ::kill(pid, signo);
    const std::optional<int> end = waitBounded(pid, seconds);
    ASSERT_TRUE(end.has_value()) << what << "did not stop within " << seconds << " s\n" << slurp(log);
    ASSERT_TRUE(WIFEXITED(*end)) << "ended by signal " << WTERMSIG(*end);
    EXPECT_EQ(WEXITSTATUS(*end), status) << slurp(log);
}

/// A pipe whose buffer is full: a write() to its write end blocks until
/// someone reads (nobody does). [0] read end, [1] write end (blocking).
std::array<int, 2> fullPipe() {
    int p[2];
    EXPECT_EQ(::pipe(p), 0);
    ::fcntl(p[1], F_SETFL, O_NONBLOCK);
    const std::string block(4096, 'x');
    while (::write(p[1], block.data(), block.size()) > 0) {
    }
    while (::write(p[1], "x", 1) > 0) {
    }
    EXPECT_EQ(errno, EAGAIN);
    ::fcntl(p[1], F_SETFL, 0);
    return {p[0], p[1]};
}

/// Starts vrths ARGS with stdout to /dev/null and stderr to the fd given,
/// every signal unblocked (as from a shell).
pid_t spawnWithStderr(const std::vector<std::string>& args, int stderrFd) {
    std::vector<std::string> argv{VRTHS_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    std::vector<char*> cargv;
    for (auto& a : argv) cargv.push_back(a.data());
    cargv.push_back(nullptr);
    const int devnull = ::open("/dev/null", O_WRONLY);
    sigset_t none;
    sigemptyset(&none);
    const pid_t pid = ::fork();
    if (pid == 0) {  // only async-signal-safe calls until exec
        ::sigprocmask(SIG_SETMASK, &none, nullptr);
        ::signal(SIGINT, SIG_DFL);
        ::signal(SIGTERM, SIG_DFL);
        ::dup2(devnull, 1);
        ::dup2(stderrFd, 2);
        ::execv(cargv[0], cargv.data());
        ::_exit(127);
    }
    ::close(devnull);
    return pid;
}

/// The child's CPU time so far [s] (utime + stime of /proc/PID/stat), all threads.
double cpuSecondsOf(pid_t pid) {
    const std::string stat = slurp("/proc/" + std::to_string(pid) + "/stat");
    const auto close = stat.rfind(')');
    if (close == std::string::npos) return 0;
    std::istringstream in(stat.substr(close + 2));
    std::string field;
    double ticks = 0;
    for (int i = 3; i <= 15 && in >> field; ++i)
        if (i == 14 || i == 15) ticks += std::stod(field);
    return ticks / double(::sysconf(_SC_CLK_TCK));
}

}  // namespace

// OUTPUTS.md "Output that survives": "SIGINT or SIGTERM stops the run cleanly
// ... the outputs are written with "status": "interrupted" and "interrupted":
// {"signal", "sample", "time_s"}; a second Ctrl-C kills immediately."
// The run's stderr is a full pipe, so after the first SIGINT it writes its
// outputs and then blocks in its message: still busy, as a run whose
// post-run work hangs would be. The second SIGINT must end it.
TEST(Promises, TheFirstCtrlCWritesTheInterruptedRecordAndASecondKills) {
    const std::string dir = tempPath("promise_second_sigint");
    const auto pipe = fullPipe();
    const pid_t pid =
        spawnWithStderr({"chirp", "--chirp.duration", "200", "--engine", "simbody", "--out", dir}, pipe[1]);
    ASSERT_GT(pid, 0);
    ASSERT_TRUE(waitFor([&] { return fileSizeOrZero(dir + "/timeseries.csv.part") > 200000; }))
        << "no rows streamed to " << dir << "/timeseries.csv.part";
    ::kill(pid, SIGINT);
    // The outputs of the interrupted run appear, timeseries.csv renamed the
    // last of them; the process stays (blocked on stderr).
    const bool written = waitFor([&] { return fs::exists(dir + "/timeseries.csv"); });
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) {
        ::close(pipe[0]);
        ::close(pipe[1]);
        FAIL() << "vrths ended before the second SIGINT (status " << status << ")";
    }
    EXPECT_TRUE(written) << "no timeseries.csv after the first SIGINT";
    ::kill(pid, SIGINT);
    const std::optional<int> end = waitBounded(pid, 60);
    ::close(pipe[0]);
    ::close(pipe[1]);
    ASSERT_TRUE(end.has_value()) << "the second SIGINT did not end vrths within 60 s";
    EXPECT_TRUE(WIFSIGNALED(*end) && WTERMSIG(*end) == SIGINT)
        << "ended by "
        << (WIFSIGNALED(*end) ? signalName(WTERMSIG(*end)) : "exit " + std::to_string(WEXITSTATUS(*end)));

    // What the first SIGINT wrote is complete and says where the run stopped.
    ASSERT_TRUE(written);
    const auto m = readJsonFile(dir + "/metrics.json");
    EXPECT_EQ(m.at("status"), "interrupted");
    ASSERT_TRUE(m.contains("interrupted"));
    const auto& rec = m.at("interrupted");
    EXPECT_EQ(rec.at("signal"), "SIGINT");
    const TimeSeries ts = TimeSeries::readCsv(dir + "/timeseries.csv");
    ASSERT_GT(ts.rows(), 100u);
    EXPECT_EQ(m.at("samples").get<long>(), long(ts.rows()));
    EXPECT_EQ(rec.at("sample").get<long>(), long(ts.rows()) - 1);  // the last recorded sample
    EXPECT_NEAR(rec.at("time_s").get<double>(), ts.at(ts.rows() - 1, ts.column("t")), 1e-9);
    EXPECT_NEAR(rec.at("time_s").get<double>(), 1e-3 * rec.at("sample").get<double>(), 1e-9);
    EXPECT_TRUE(partFiles(dir).empty());
    fs::remove_all(dir);
}

// OUTPUTS.md "Tuning": tune writes its files "at the end (also after
// Ctrl-C, with the evaluations so far)"; "130/143 interrupted".
TEST(Promises, TuneInterruptedBySigintWritesTheEvaluationsSoFarAndExits130) {
    const std::string dir = tempPath("promise_tune_sigint"), log = dir + ".log";
    ProcessOptions options;
    options.logFile = log;
    // Evaluations of 100 s chirps: a search that is still running when the signal comes.
    const pid_t pid = startProcess({VRTHS_BINARY, "tune", "--controller", "dob", "--engine", "reference",
                                    "--chirp.duration", "100", "--budget", "400", "--out", dir},
                                   options);
    ASSERT_GT(pid, 0);
    // A second of work (CPU time, whichever the machine's load), then Ctrl-C.
    EXPECT_TRUE(waitFor([&] { return cpuSecondsOf(pid) >= 1.5; })) << slurp(log);
    ::kill(pid, SIGINT);
    const std::optional<int> end = waitBounded(pid, 300);
    ASSERT_TRUE(end.has_value()) << "tune did not stop within 300 s of SIGINT\n" << slurp(log);
    ASSERT_TRUE(WIFEXITED(*end)) << "ended by signal " << WTERMSIG(*end);
    EXPECT_EQ(WEXITSTATUS(*end), 130) << slurp(log);
    for (const char* f : {"tune.json", "best.ini", "convergence.png", "convergence.svg"})
        EXPECT_TRUE(fs::exists(dir + "/" + f)) << f;
    EXPECT_TRUE(partFiles(dir).empty());
    const auto j = readJsonFile(dir + "/tune.json");
    EXPECT_EQ(j.at("status"), "interrupted");
    const long run = j.at("evaluations_run").get<long>();
    EXPECT_EQ(long(j.at("evaluations").size()), run);
    EXPECT_GE(run, 1);
    EXPECT_LT(run, 400);
    std::printf("tune interrupted after %ld evaluations\n", run);
    fs::remove_all(dir);
    fs::remove(log);
}

// OUTPUTS.md "Output that survives": a run started into the same --out
// "first removes ... config.ini, metrics.json, timeseries.csv,
// track_profile.csv, results.mat, standard/timeseries.csv, each with its
// .part; frames/frame_NNNNN.png, plots/timeseries.png and .svg; standard/,
// frames/, plots/ when they are empty then ... Files of other names are
// never touched."
TEST(Promises, ARunRemovesEveryNameARunOwnsWithItsPartAndNothingElse) {
    const std::string dir = tempPath("promise_owned");
    const std::vector<std::string> owned{"config.ini",
                                         "metrics.json",
                                         "timeseries.csv",
                                         "track_profile.csv",
                                         "results.mat",
                                         "standard/timeseries.csv",
                                         "frames/frame_00000.png",
                                         "frames/frame_01234.png",
                                         "plots/timeseries.png",
                                         "plots/timeseries.svg"};
    for (const auto& name : owned) {
        writeText(dir + "/" + name, "stale\n");
        if (name.rfind("frames/", 0) != 0) writeText(dir + "/" + name + ".part", "stale\n");
    }
    // Names a run does not own, beside and among them.
    const std::vector<std::string> mine{"notes.txt", "metrics.json.bak", "frames/frame_1.png",
                                        "frames/frame_000001.png", "config.ini.orig"};
    for (const auto& name : mine) writeText(dir + "/" + name, "mine\n");

    std::string err;
    ASSERT_EQ(runVrths("chirp --engine reference --chirp.duration 0.2 --out " + dir, &err), 0) << err;
    // The new run's own files, complete.
    EXPECT_EQ(jsonRaw(slurp(dir + "/metrics.json"), "status"), "ok");
    EXPECT_EQ(TimeSeries::readCsv(dir + "/timeseries.csv").rows(), 201u);
    EXPECT_NE(slurp(dir + "/config.ini").find("duration = 0.2"), std::string::npos);
    // What this run does not write is gone, and every .part.
    for (const char* gone : {"track_profile.csv", "results.mat", "standard", "frames/frame_00000.png",
                             "frames/frame_01234.png", "plots"})
        EXPECT_FALSE(fs::exists(dir + "/" + gone)) << gone;
    EXPECT_TRUE(partFiles(dir).empty());
    // frames/ keeps the user's files, so it stays.
    for (const auto& name : mine) EXPECT_EQ(slurp(dir + "/" + name), "mine\n") << name;
    fs::remove_all(dir);
}

// OUTPUTS.md "Output that survives": "the rows stream to timeseries.csv.part,
// flushed in whole rows at least every 0.5 s" (the stream a run writes with,
// at its default interval): a row given 0.5 s after the last hand-over takes
// the rows before it to the file, without a flush().
TEST(Promises, RowsReachThePartFileWithinHalfASecondWithoutAFlush) {
    const std::string dir = tempPath("promise_flush");
    fs::create_directories(dir);
    CsvStream s(dir + "/timeseries.csv");  // the default interval, as a run's
    s.header({"t", "x"});
    s.row({0.0, 1.0});
    s.row({0.001, 2.0});
    std::this_thread::sleep_for(std::chrono::milliseconds(600));
    s.row({0.002, 3.0});  // 0.6 s after the hand-over of the header: this hands the rows over
    const std::string expected = "t,x\n0,1\n0.001,2\n0.002,3\n";
    EXPECT_TRUE(waitFor([&] { return slurp(s.partPath()) == expected; }, 30)) << slurp(s.partPath());
    EXPECT_FALSE(fs::exists(dir + "/timeseries.csv"));
    s.commit();
    EXPECT_EQ(slurp(dir + "/timeseries.csv"), expected);
    fs::remove_all(dir);
}

// PARAMETERS.md "Bad input": each of its kinds "prints one line naming the
// key and the value and exits with status 2 before anything is written",
// and its two examples print what they show.
TEST(Promises, BadInputNamesTheKeyAndTheValue) {
    struct Bad {
        std::string args, key, value;
    };
    const std::vector<Bad> bad{
        {"chirp --table.nokey 1", "table.nokey", ""},  // unknown: the key is all there is
        {"nosuchcommand", "nosuchcommand", ""},
        {"chirp --table.kp x1", "table.kp", "'x1'"},
        {"chirp --table.platen_mass 0", "table.platen_mass", "'0'"},
        {"chirp --vehicle.masses 514,-1", "vehicle.masses", "'514,-1'"},
        {"chirp --table.piston_area -3", "table.piston_area", "'-3'"},
        {"chirp --table.volume 0", "table.volume", "'0'"},
        {"chirp --table.bulk_modulus -7.8e8", "table.bulk_modulus", "'-7.8e8'"},
        {"chirp --table.supply_pressure -1", "table.supply_pressure", "'-1'"},
        {"chirp --control.rate_hz 0", "control.rate_hz", "'0'"},
        {"chirp --chirp.duration -2", "chirp.duration", "'-2'"},
        {"chirp --chirp.f0 3 --chirp.f1 2", "chirp.f1", "'2'"},
        {"chirp --vehicle.dampings 1", "vehicle.dampings", "'1'"},
        {"chirp --vehicle.masses ''", "vehicle.masses", "''"},
    };
    for (const Bad& b : bad) {
        SCOPED_TRACE(b.args);
        const std::string dir = tempPath("promise_bad");
        std::string err, out;
        EXPECT_EQ(runVrths(b.args + " --out " + dir, &err, &out), 2) << err;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
        EXPECT_NE(err.find(b.key), std::string::npos) << "does not name " << b.key << ": " << err;
        EXPECT_NE(err.find(b.value), std::string::npos) << "does not name " << b.value << ": " << err;
        EXPECT_TRUE(out.empty()) << out;
        EXPECT_FALSE(fs::exists(dir));
    }
    // The examples of PARAMETERS.md, verbatim.
    const std::string dir = tempPath("promise_bad_examples");
    std::string err;
    EXPECT_EQ(runVrths("chirp --vehicle.masses 1,2,3 --out " + dir, &err), 2);
    EXPECT_EQ(err,
              "vrths: invalid value '886000,112500' for vehicle.stiffnesses: has 2 element(s) but "
              "vehicle.masses has 3\n");
    EXPECT_EQ(runVrths("chirp --robust 10 --out " + dir, &err), 2);
    EXPECT_EQ(err, "vrths: option '--robust' is not read by vrths chirp (it belongs to: tune, study)\n");
    EXPECT_FALSE(fs::exists(dir));
}

// LINK.md: `vrths serve` waits for its peer; "SIGINT/SIGTERM while
// waiting: exit 130/143, nothing written" — for the link and for OpenFresco.
TEST(Promises, ServeStoppedWhileWaitingExits130Or143AndWritesNothing) {
    struct Wait {
        std::vector<std::string> args;
        int signo, status;
    };
    const std::vector<Wait> waits{
        {{"serve", "--listen", "udp://127.0.0.1:0"}, SIGTERM, 143},
        {{"serve", "--protocol", "openfresco", "--listen", "tcp://127.0.0.1:0"}, SIGINT, 130},
    };
    for (const Wait& w : waits) {
        SCOPED_TRACE(w.args.back() + " " + signalName(w.signo));
        const std::string dir = tempPath("promise_serve_wait"), log = dir + ".log";
        const pid_t pid = startVrthsInto(w.args, dir, log);
        ASSERT_GT(pid, 0);
        ASSERT_NO_FATAL_FAILURE(expectSignalledExit(
            pid, [&] { return slurp(log).find("listening on") != std::string::npos; }, w.signo, 60, w.status,
            "serve ", log));
        EXPECT_FALSE(fs::exists(dir)) << slurp(log);
        fs::remove(log);
        fs::remove_all(dir);
    }
}

// README "Command line": "130 / 143 interrupted by SIGINT / SIGTERM (outputs
// written)" for every run command, not only chirp: a vbi comparison and an
// identification record stopped mid-run write their run directory.
TEST(Promises, InterruptedVbiAndExciteWriteTheirRunAndExit130Or143) {
    struct Stop {
        std::vector<std::string> args;
        int signo, status;
        const char* name;
    };
    const std::vector<Stop> stops{
        {{"vbi", "--engine", "simbody", "--run.speed_kmh", "10", "--compare-standard"},
         SIGTERM,
         143,
         "SIGTERM"},
        {{"excite", "--signal", "chirp", "--engine", "simbody", "--excite.duration", "200"},
         SIGINT,
         130,
         "SIGINT"},
    };
    for (const Stop& s : stops) {
        SCOPED_TRACE(s.args.front() + " " + s.name);
        const std::string dir = tempPath("promise_interrupted_" + s.args.front()), log = dir + ".log";
        const pid_t pid = startVrthsInto(s.args, dir, log);
        ASSERT_GT(pid, 0);
        ASSERT_NO_FATAL_FAILURE(expectSignalledExit(
            pid, [&] { return fileSizeOrZero(dir + "/timeseries.csv.part") > 200000; }, s.signo, 300,
            s.status, "", log));
        EXPECT_TRUE(partFiles(dir).empty());
        EXPECT_TRUE(fs::exists(dir + "/config.ini"));
        const auto m = readJsonFile(dir + "/metrics.json");
        EXPECT_EQ(m.at("status"), "interrupted");
        EXPECT_EQ(m.at("interrupted").at("signal"), s.name);
        const TimeSeries ts = TimeSeries::readCsv(dir + "/timeseries.csv");
        EXPECT_GT(ts.rows(), 100u);
        EXPECT_EQ(m.at("samples").get<long>(), long(ts.rows()));
        EXPECT_EQ(m.at("interrupted").at("sample").get<long>(), long(ts.rows()) - 1);
        fs::remove_all(dir);
        fs::remove(log);
    }
}
