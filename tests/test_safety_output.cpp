// Output that survives: a run interrupted by SIGINT or SIGTERM
// writes a readable timeseries.csv up to its last sample and metrics.json
// with "status": "interrupted"; a run killed outright (SIGKILL) leaves its
// rows up to the last flush in timeseries.csv.part; no final file ever
// appears half-written.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <fstream>
#include <functional>
#include <optional>
#include <thread>

#include "OutputSupport.h"
#include "SafetySupport.h"
#include "apps/cli/Process.h"
#include "controllers/loop/Interrupt.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

pid_t spawnVrths(const std::vector<std::string>& args) {
    std::vector<std::string> argv{VRTHS_BINARY};
    argv.insert(argv.end(), args.begin(), args.end());
    ProcessOptions options;
    options.logFile = "/dev/null";
    return startProcess(argv, options);
}

/// Waits (up to a minute, polling) until path holds more than `bytes` bytes.
bool waitForBytes(const std::string& path, uintmax_t bytes) {
    for (int i = 0; i < 3000; ++i) {
        std::error_code ec;
        if (fs::exists(path, ec) && fs::file_size(path, ec) > bytes) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    return false;
}

/// A long Simbody run (200 s of chirp, tens of seconds of wall time) stopped
/// by a signal once it has streamed a few thousand rows (about 1 s after the
/// start); returns how it ended.
ProcessExit runAndSignal(const std::string& dir, int signo) {
    const pid_t pid = spawnVrths({"chirp", "--chirp.duration", "200", "--engine", "simbody", "--out", dir});
    EXPECT_GT(pid, 0);
    const bool streaming = waitForBytes(dir + "/timeseries.csv.part", 2000000);
    EXPECT_TRUE(streaming) << "no rows streamed to " << dir << "/timeseries.csv.part";
    ::kill(pid, signo);
    return waitProcess(pid);
}

void expectInterruptedOutputs(const std::string& dir, const char* signal) {
    EXPECT_FALSE(fs::exists(dir + "/timeseries.csv.part"));
    EXPECT_FALSE(fs::exists(dir + "/metrics.json.part"));
    EXPECT_TRUE(fs::exists(dir + "/config.ini"));
    const std::string json = slurp(dir + "/metrics.json");
    EXPECT_EQ(jsonRaw(json, "status"), "interrupted");
    EXPECT_EQ(jsonRaw(json, "signal"), signal);
    const std::string csv = slurp(dir + "/timeseries.csv");
    ASSERT_FALSE(csv.empty());
    EXPECT_EQ(csv.back(), '\n');                                         // the last row is complete
    const TimeSeries ts = TimeSeries::readCsv(dir + "/timeseries.csv");  // throws on a broken row
    ASSERT_GT(ts.rows(), 100u);
    EXPECT_EQ(long(ts.rows()), long(jsonNumber(json, "samples")));
    EXPECT_NEAR(ts.at(ts.rows() - 1, ts.column("t")), jsonNumber(json, "time_s"), 1e-9);
    EXPECT_LT(ts.rows(), 200001u);  // it did stop early
    // J1-J3 of what was recorded are still reported.
    EXPECT_TRUE(std::isfinite(jsonNumber(json, "J2_nrms_percent")));
}

/// A long run in tempPath(name) stopped by signo (named signalName): it ends with exitCode (not
/// by the signal) and writes the outputs of an interrupted run.
void expectSignalledRunInterrupted(const std::string& name, int signo, int exitCode, const char* signalName) {
    const std::string dir = tempPath(name);
    const ProcessExit child = runAndSignal(dir, signo);
    ASSERT_EQ(child.signal, 0) << "killed by signal " << child.signal;
    EXPECT_EQ(child.exitCode, exitCode);
    expectInterruptedOutputs(dir, signalName);
    fs::remove_all(dir);
}

/// Polls (every 10 ms) until done() or `seconds` have passed; whether done().
bool waitUntil(const std::function<bool()>& done, double seconds) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    while (!done()) {
        if (std::chrono::steady_clock::now() > end) return false;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return true;
}

/// How pid ended, waiting at most `seconds`; none (and the child killed
/// with SIGKILL, then reaped) when it is still running by then.
std::optional<ProcessExit> waitAtMost(pid_t pid, double seconds) {
    ProcessExit e;
    int status = 0;
    if (!waitUntil([&] { return ::waitpid(pid, &status, WNOHANG) == pid; }, seconds)) {
        ::kill(pid, SIGKILL);
        ::waitpid(pid, &status, 0);
        return std::nullopt;
    }
    e.pid = pid;
    if (WIFEXITED(status)) e.exitCode = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) e.signal = WTERMSIG(status);
    return e;
}

/// t of the last whole row of a CSV file being written (NaN before a row).
double lastRowTime(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return NAN;
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    in.seekg(std::max<std::streamoff>(0, size - 8192));
    const std::string tail((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const size_t end = tail.rfind('\n');
    if (end == std::string::npos || end == 0) return NAN;
    const size_t start = tail.rfind('\n', end - 1);
    if (start == std::string::npos) return NAN;
    return std::strtod(tail.c_str() + start + 1, nullptr);
}

/// A chirp of `duration` s at `rateHz` on the reference engine into dir,
/// followed until its loop has ended: its last sample's row (t = duration)
/// is in timeseries.csv.part, or timeseries.csv is there (as main had it,
/// renamed before the metrics). Returns the child, or -1 (a test failure)
/// when that did not come within a bound.
pid_t startAndAwaitThePostRunPhase(const std::string& dir, const std::string& duration, double rateHz) {
    char rate[32];
    std::snprintf(rate, sizeof rate, "%g", rateHz);
    const pid_t pid = spawnVrths({"chirp", "--engine", "reference", "--chirp.duration", duration,
                                  "--control.rate_hz", rate, "--out", dir});
    EXPECT_GT(pid, 0);
    const double end = std::stod(duration);
    const bool after = waitUntil(
        [&] {
            return fs::exists(dir + "/timeseries.csv") ||
                   std::abs(lastRowTime(dir + "/timeseries.csv.part") - end) < 0.5 / rateHz;
        },
        600);
    EXPECT_TRUE(after) << "the run's last row never reached " << dir << "/timeseries.csv.part";
    if (after) return pid;
    waitAtMost(pid, 0);
    return -1;
}

}  // namespace

TEST(Interrupt, SigintMidRunWritesEverythingAndExits130) {
    expectSignalledRunInterrupted("sigint", SIGINT, 130, "SIGINT");
}

TEST(Interrupt, SigtermMidRunWritesEverythingAndExits143) {
    expectSignalledRunInterrupted("sigterm", SIGTERM, 143, "SIGTERM");
}

TEST(Interrupt, AKilledRunLeavesItsFlushedRowsInThePartFile) {
    const std::string dir = tempPath("sigkill");
    const ProcessExit child = runAndSignal(dir, SIGKILL);
    ASSERT_EQ(child.signal, SIGKILL);
    // Nothing final appeared half-written; the streamed rows are readable.
    EXPECT_FALSE(fs::exists(dir + "/timeseries.csv"));
    EXPECT_FALSE(fs::exists(dir + "/metrics.json"));
    // Rows are written whole at each flush; only a kill in the middle of a write() call
    // could cut the last one, so read up to the last newline.
    std::string part = slurp(dir + "/timeseries.csv.part");
    ASSERT_FALSE(part.empty());
    part.erase(part.rfind('\n') + 1);
    {
        std::ofstream out(dir + "/rows.csv");
        out << part;
    }
    const TimeSeries ts = TimeSeries::readCsv(dir + "/rows.csv");  // throws on a broken row
    EXPECT_GT(ts.rows(), 100u);
    EXPECT_EQ(ts.at(0, ts.column("t")), 0.0);
    fs::remove_all(dir);
}

TEST(Interrupt, SigtermDuringThePostRunMetricsAbandonsThemAndExits143) {
    // 1e6 samples (1 s at 1 MHz): the metrics after the run took minutes when
    // J1 searched every lag by direct sums, SIGTERM unanswered meanwhile; now
    // they are steps of O(n log n) with the stop request checked between.
    // SIGTERM once the loop has ended: the metrics are abandoned, the rows
    // all kept, exit 143. The wait is bounded (60 s), not timed.
    const std::string dir = tempPath("sigterm_metrics");
    const pid_t pid = startAndAwaitThePostRunPhase(dir, "1", 1e6);
    ASSERT_GT(pid, 0);
    ::kill(pid, SIGTERM);
    const std::optional<ProcessExit> child = waitAtMost(pid, 60);
    ASSERT_TRUE(child) << "SIGTERM after the run was not answered within 60 s (killed)";
    ASSERT_EQ(child->signal, 0);
    EXPECT_EQ(child->exitCode, 143);
    const std::string json = slurp(dir + "/metrics.json");
    EXPECT_EQ(jsonRaw(json, "status"), "interrupted");
    EXPECT_EQ(jsonRaw(json, "signal"), "SIGTERM");
    EXPECT_EQ(jsonRaw(json, "during"), "metrics");
    EXPECT_EQ(jsonRaw(json, "message"), "interrupted by SIGTERM during the metrics");
    EXPECT_EQ(jsonNumber(json, "samples"), 1000001.0);  // the whole run was recorded
    EXPECT_EQ(jsonNumber(json, "sample"), 1000000.0);
    EXPECT_EQ(jsonRaw(json, "J1_delay_ms"), "");  // abandoned, not half-computed
    EXPECT_EQ(jsonRaw(json, "FEI"), "");
    // Every row is in timeseries.csv, renamed last.
    EXPECT_FALSE(fs::exists(dir + "/timeseries.csv.part"));
    std::ifstream csv(dir + "/timeseries.csv");
    long lines = 0;
    for (std::string line; std::getline(csv, line);) ++lines;
    EXPECT_EQ(lines, 1000001 + 1);
    EXPECT_DOUBLE_EQ(lastRowTime(dir + "/timeseries.csv"), 1.0);
    fs::remove_all(dir);
}

TEST(Interrupt, AKillAfterTheRunLeavesNoTimeSeriesWithoutMetrics) {
    // SIGKILL after the loop of 2e5 samples: (1) once its last row is in
    // timeseries.csv.part, during the metrics; (2) the moment timeseries.csv
    // appears. timeseries.csv is renamed into place only after metrics.json,
    // so neither leaves a complete-looking timeseries.csv without
    // metrics.json (main renamed it first, then spent seconds on the metrics).
    for (const bool atTheRename : {false, true}) {
        SCOPED_TRACE(atTheRename ? "killed as timeseries.csv appeared" : "killed during the metrics");
        const std::string dir = tempPath("sigkill_metrics");
        const pid_t pid = startAndAwaitThePostRunPhase(dir, "1", 2e5);
        ASSERT_GT(pid, 0);
        if (atTheRename) EXPECT_TRUE(waitUntil([&] { return fs::exists(dir + "/timeseries.csv"); }, 600));
        ::kill(pid, SIGKILL);
        ASSERT_TRUE(waitAtMost(pid, 60));
        if (fs::exists(dir + "/timeseries.csv")) {
            EXPECT_TRUE(fs::exists(dir + "/metrics.json")) << "timeseries.csv without metrics.json";
            EXPECT_EQ(jsonRaw(slurp(dir + "/metrics.json"), "status"), "ok");
        } else {  // the rows are all in the .part, flushed when the loop ended
            EXPECT_NEAR(lastRowTime(dir + "/timeseries.csv.part"), 1.0, 1e-9);
        }
        fs::remove_all(dir);
    }
}

TEST(Interrupt, AKillDuringTheComparisonLeavesNoTimeSeriesWithoutMetrics) {
    // vbi --compare-standard runs the standard model after the case, into
    // standard/timeseries.csv.part: a kill then leaves neither time series
    // renamed (main had renamed the case's before the standard model ran).
    const std::string dir = tempPath("sigkill_compare");
    const pid_t pid = spawnVrths({"vbi", "--engine", "reference", "--controller", "drc", "--compare-standard",
                                  "--control.rate_hz", "2e4", "--out", dir});
    ASSERT_GT(pid, 0);
    EXPECT_TRUE(waitUntil([&] { return fs::exists(dir + "/standard/timeseries.csv.part"); }, 600));
    ::kill(pid, SIGKILL);
    ASSERT_TRUE(waitAtMost(pid, 60));
    EXPECT_FALSE(fs::exists(dir + "/metrics.json"));
    EXPECT_FALSE(fs::exists(dir + "/timeseries.csv")) << "the case's time series renamed before its metrics";
    EXPECT_FALSE(fs::exists(dir + "/standard/timeseries.csv"));
    EXPECT_TRUE(fs::exists(dir + "/timeseries.csv.part"));
    fs::remove_all(dir);
}

TEST(Interrupt, RobustnessKeepsTheDrawsDoneBeforeSigint) {
    const std::string dir = tempPath("robust_sigint");
    const pid_t pid = spawnVrths({"robustness", "--controller", "none", "--samples", "100000", "--out", dir});
    ASSERT_GT(pid, 0);
    // Its outputs appear at the end: wait until it has started (config.ini),
    // then give it about a second of draws.
    EXPECT_TRUE(waitForBytes(dir + "/config.ini", 0));
    std::this_thread::sleep_for(std::chrono::milliseconds(1000));
    ::kill(pid, SIGINT);
    const ProcessExit child = waitProcess(pid);
    ASSERT_EQ(child.signal, 0);
    EXPECT_EQ(child.exitCode, 130);
    const std::string json = slurp(dir + "/robustness.json");
    EXPECT_EQ(jsonRaw(json, "status"), "interrupted");
    const long samples = long(jsonNumber(json, "samples"));
    EXPECT_LT(samples, 100000);
    const std::string csv = slurp(dir + "/robustness.csv");
    EXPECT_EQ(long(std::count(csv.begin(), csv.end(), '\n')), samples + 1);  // header + one row per draw
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().string().find(".part"), std::string::npos) << e.path();
    fs::remove_all(dir);
}

TEST(Interrupt, StopRequestEndsBothEnginesAfterTheNextSample) {
    for (const char* engine : {"reference", "simbody"}) {
        clearInterrupt();
        PlantParams plant;
        NoneController none;
        const ChirpParams chirp;
        TimeFunctionReference ref([&chirp](double t) { return chirp.at(t); });
        SensorParams quiet;
        quiet.noise = false;
        SampledLoop loop(none, ref, quiet, 1, plant.vehicle.massNames());
        // As the signal handler does, after sample 300 has been recorded.
        loop.progress = [](long k, double) {
            if (k == 300) requestInterrupt(SIGINT);
        };
        const EngineStats stats = runEngine(engineNamed(engine), plant, loop, 2000);
        clearInterrupt();
        EXPECT_EQ(stats.status, RunStatus::Interrupted) << engine;
        ASSERT_TRUE(loop.stop());
        EXPECT_EQ(loop.stop()->reason, "SIGINT");
        EXPECT_EQ(loop.samples(), 302) << engine;  // sample 301 saw the request
        const auto u = loop.series().get("u_cmd");
        EXPECT_EQ(u[301], u[300]) << engine;  // command held
    }
}

TEST(Output, CsvStreamWritesWholeRowsToPartAndRenamesOnCommit) {
    const std::string dir = tempPath("stream");
    fs::create_directories(dir);
    const std::string path = dir + "/ts.csv";
    TimeSeries ts({"t", "x"});
    {
        CsvStream s(path, 1e9);  // flush only when asked
        s.header(ts.columns());
        for (int k = 0; k < 3; ++k) {
            const std::vector<double> row{k * 1e-3, 1.0 / 3.0 + k};
            ts.append(row);
            s.row(row);
        }
        EXPECT_EQ(slurp(s.partPath()), "t,x\n");  // header flushed, rows buffered
        s.flush();
        EXPECT_EQ(slurp(s.partPath()), "t,x\n0,0.3333333333\n0.001,1.333333333\n0.002,2.333333333\n");
        EXPECT_FALSE(fs::exists(path));
        s.commit();
        EXPECT_FALSE(fs::exists(path + ".part"));
    }
    // The same bytes as TimeSeries::writeCsv.
    ts.writeCsv(dir + "/direct.csv");
    EXPECT_EQ(slurp(path), slurp(dir + "/direct.csv"));
    EXPECT_FALSE(fs::exists(dir + "/direct.csv.part"));
    // Without commit the .part stays with what was flushed (destructor flushes).
    {
        CsvStream s(dir + "/unfinished.csv");
        s.header({"t"});
        s.row({1.0});
    }
    EXPECT_FALSE(fs::exists(dir + "/unfinished.csv"));
    EXPECT_EQ(slurp(dir + "/unfinished.csv.part"), "t\n1\n");
    writeFileAtomically(dir + "/a.txt", "hello\n");
    EXPECT_EQ(slurp(dir + "/a.txt"), "hello\n");
    EXPECT_FALSE(fs::exists(dir + "/a.txt.part"));
    fs::remove_all(dir);
}

TEST(Output, ACompletedRunHasStatusOkAndNoPartFiles) {
    const std::string dir = tempPath("complete");
    ASSERT_EQ(runVrths("vbi --engine reference --controller drc --compare-standard --out " + dir), 0);
    EXPECT_EQ(jsonRaw(slurp(dir + "/metrics.json"), "status"), "ok");
    for (const auto& e : fs::recursive_directory_iterator(dir))
        EXPECT_EQ(e.path().string().find(".part"), std::string::npos) << e.path();
    EXPECT_TRUE(fs::exists(dir + "/standard/timeseries.csv"));
    fs::remove_all(dir);
}

// A path the user named that is not a regular file is written through,
// never replaced (models/Files.h outputTargetOf), end to end: the device
// nodes are the test's own (mknod, root only), so a binary that still renamed
// over them would replace those, not /dev/null.
TEST(Output, ModesJsonWritesThroughDevicesFifosAndLinks) {
    const std::string dir = makeTempDir("modes_json");
    std::string err;
    // A symbolic link to a regular file: the link stays, the target gets the JSON.
    std::ofstream(dir + "/target.json") << "stale\n";
    fs::create_symlink("target.json", dir + "/link.json");
    ASSERT_EQ(runVrths("modes --specimen car --json " + dir + "/link.json", &err), 0) << err;
    EXPECT_TRUE(S_ISLNK(lstatOf(dir + "/link.json").st_mode));
    EXPECT_EQ(jsonRaw(fileBytes(dir + "/target.json"), "specimen"), "car");
    EXPECT_FALSE(fs::exists(dir + "/link.json.part"));
    // A FIFO: a reader gets the JSON, the FIFO stays.
    const std::string fifo = dir + "/modes.fifo";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    {
        FifoReader reader(fifo);
        ASSERT_EQ(runVrths("modes --specimen car --json " + fifo, &err), 0) << err;
        EXPECT_EQ(jsonRaw(reader.text(), "specimen"), "car");
    }
    EXPECT_TRUE(S_ISFIFO(lstatOf(fifo).st_mode));
    EXPECT_FALSE(fs::exists(fifo + ".part"));
    // Its standard output by name (what /dev/stdout links to; never /dev/stdout
    // itself here: a binary that still renamed would replace that link).
    std::string out;
    ASSERT_EQ(runVrths("modes --specimen car --json /proc/self/fd/1", &err, &out), 0) << err;
    EXPECT_EQ(jsonRaw(out, "specimen"), "car");
    // Devices: /dev/null's numbers stay a device; /dev/full's refuse the write.
    const std::string null = dir + "/null", full = dir + "/full";
    if (!makeCharDevice(null, 1, 3) || !makeCharDevice(full, 1, 7))
        GTEST_SKIP() << "cannot make a device node here: " << std::strerror(errno);
    ASSERT_EQ(runVrths("modes --specimen car --json " + null, &err), 0) << err;
    EXPECT_TRUE(S_ISCHR(lstatOf(null).st_mode));
    EXPECT_FALSE(fs::exists(null + ".part"));
    EXPECT_EQ(runVrths("modes --specimen car --json " + full, &err), 1);
    EXPECT_NE(err.find(full + ": " + std::strerror(ENOSPC)), std::string::npos) << err;
    EXPECT_TRUE(S_ISCHR(lstatOf(full).st_mode));
    EXPECT_FALSE(fs::exists(full + ".part"));
    fs::remove_all(dir);
}

TEST(Output, ARunWritesThroughTheDevicesAndLinksInItsDirectory) {
    const std::string dir = makeTempDir("run_devices"), out = dir + "/run";
    fs::create_directories(out);
    // metrics.json a link to a regular file elsewhere: the link stays, the target is the run's.
    std::ofstream(dir + "/kept_metrics.json") << "{\"status\": \"stale\"}\n";
    fs::create_symlink("../kept_metrics.json", out + "/metrics.json");
    if (!makeCharDevice(out + "/timeseries.csv", 1, 3) || !makeCharDevice(out + "/results.mat", 1, 3))
        GTEST_SKIP() << "cannot make a device node here: " << std::strerror(errno);
    const std::string run = "chirp --engine reference --chirp.duration 0.5 --output.mat on --out " + out;
    std::string err;
    ASSERT_EQ(runVrths(run, &err), 0) << err;
    EXPECT_TRUE(S_ISCHR(lstatOf(out + "/timeseries.csv").st_mode));
    EXPECT_TRUE(S_ISCHR(lstatOf(out + "/results.mat").st_mode));
    EXPECT_TRUE(S_ISLNK(lstatOf(out + "/metrics.json").st_mode));
    EXPECT_EQ(jsonRaw(fileBytes(dir + "/kept_metrics.json"), "status"), "ok");
    EXPECT_TRUE(S_ISREG(lstatOf(out + "/config.ini").st_mode));
    for (const auto& e : fs::directory_iterator(out))
        EXPECT_EQ(e.path().string().find(".part"), std::string::npos) << e.path();
    // results.mat a device refusing writes: exit 1 naming it, the device stays.
    fs::remove(out + "/results.mat");
    ASSERT_TRUE(makeCharDevice(out + "/results.mat", 1, 7));
    EXPECT_EQ(runVrths(run, &err), 1);
    EXPECT_NE(err.find(out + "/results.mat: " + std::strerror(ENOSPC)), std::string::npos) << err;
    EXPECT_TRUE(S_ISCHR(lstatOf(out + "/results.mat").st_mode));
    EXPECT_FALSE(fs::exists(out + "/results.mat.part"));
    fs::remove_all(dir);
}
