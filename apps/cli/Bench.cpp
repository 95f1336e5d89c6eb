// `vrths bench`: the measurements are apps/runs/Bench.h's; here the whole
// runs' child processes (this binary, each one's peak memory its own, from
// wait4's rusage) and the tables.

#include "Bench.h"

#include <cstdio>
#include <filesystem>

#include "Process.h"
#include "apps/runs/Bench.h"

namespace fs = std::filesystem;

namespace vrths {

namespace {

std::string selfExe() {
    std::error_code ec;
    const auto p = fs::read_symlink("/proc/self/exe", ec);
    return ec ? "vrths" : p.string();
}

/// `vrths ARGS` as a child of this binary, its output thrown away.
ProcessMeasurement runSelf(const std::vector<std::string>& args) {
    std::vector<std::string> argv{selfExe()};
    argv.insert(argv.end(), args.begin(), args.end());
    ProcessOptions options;
    options.logFile = "/dev/null";
    const ProcessExit child = runProcess(argv, options);
    return {child.exitCode, child.wallSeconds, double(child.maxRssKb) / 1024.0};
}

void printCases(const char* title, const std::vector<BenchMeasurement>& list) {
    std::printf("%s\n%-28s %-9s %9s %9s %9s %9s %9s %11s %8s\n", title, "case", "engine", "sim [s]",
                "engine[s]", "median[s]", "total[s]", "RTF", "steps", "peak MB");
    for (const auto& c : list)
        std::printf("%-28s %-9s %9.3f %9.3f %9.3f %9.3f %9.1f %11ld %8.1f%s\n", c.name.c_str(),
                    c.engine.c_str(), c.simulated, c.engineWall, c.engineWallMedian, c.processWall,
                    c.realTimeFactor(), c.steps, c.peakMB, c.status == RunStatus::Ok ? "" : "  FAILED");
    std::printf("\n");
}

void printTiming(const char* name, const CommandTiming& t) {
    std::printf("%-52s %8.3f %8.3f %8.3f%s\n", name, t.fastest, t.median, t.slowest,
                t.status == RunStatus::Ok ? "" : "  FAILED");
}

}  // namespace

ExitStatus benchCommand(const CommandLine& cl, const std::string& jsonPath) {
    BenchOptions o;
    o.repeat = cl.repeat;
    const BenchResult b = runBench(
        o, runSelf, [](const std::string& text) { std::fprintf(stderr, "bench: %s\n", text.c_str()); });
    const int R = b.repeat;
    std::printf("vrths bench on %s (%ld cores)\n%s\n\n", b.machine.c_str(), b.cores,
                b.simbodyDescription.c_str());
    std::printf("whole runs: fastest of %d (engine[s], RTF, total[s]) and median engine wall time\n\n", R);
    printCases("whole runs (RTF = simulated / engine wall time)", b.runs);
    std::printf("sweep throughput: whole commands, fastest / median / slowest of %d [s]\n", R);
    printTiming("sweep 200 x 2 s reference drc chirps, 2 workers", b.sweep);
    printTiming("the same sweep --isolate (a process per case)", b.sweepIsolated);
    printTiming("chirp 400 s, reference drc (the same simulated time)", b.chirp400);
    std::printf("sweep / 400 s chirp: %.2f (medians %.2f; target <= 1); --isolate / in process: %.1f\n\n",
                b.sweepToChirp(), b.sweepToChirpMedian(), b.isolatedToInProcessMedian());
    printCases("run time against control.rate_hz", b.rateScaling);
    printCases("run time against bridge modes", b.modeScaling);
    std::printf("per-sample code (%ld samples each)\n%-28s %9s %9s %9s %12s %12s\n", b.samples, "piece",
                "median us", "p99 us", "max us", "p99/1kHz", "p99/4096Hz");
    for (const SampleCost& s : b.perSample)
        std::printf("%-28s %9.3f %9.3f %9.2f %11.3f%% %11.3f%%\n", s.piece.c_str(), s.median, s.p99, s.max,
                    100 * s.p99FractionOf(1000), 100 * s.p99FractionOf(4096));
    if (!jsonPath.empty()) {
        b.json().write(jsonPath);
        std::printf("\nwrote %s\n", jsonPath.c_str());
    }
    return kExitOk;
}

}  // namespace vrths
