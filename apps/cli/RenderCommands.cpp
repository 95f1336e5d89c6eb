#include "RenderCommands.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "Process.h"
#include "RunSupport.h"
#include "apps/reports/CarStudy.h"
#include "apps/reports/PaperStudy.h"
#include "apps/reports/TrackReport.h"
#include "apps/reports/TuneFigure.h"
#include "controllers/loop/Interrupt.h"
#include "render/Figures.h"
#include "render/RunRecording.h"

namespace fs = std::filesystem;

namespace vrths {

namespace {

/// Strict number: the whole text parses, finite (models/Numbers.h).
bool parseNumber(const std::string& text, double& value) {
    const auto v = readReal(text);
    if (v) value = *v;
    return v.has_value();
}

/// True when an executable `program` is in a directory of PATH.
bool onPath(const std::string& program) {
    const char* path = std::getenv("PATH");
    if (!path) return false;
    std::stringstream ss(path);
    std::string dir;
    while (std::getline(ss, dir, ':')) {
        if (dir.empty()) dir = ".";
        const std::string candidate = dir + "/" + program;
        if (::access(candidate.c_str(), X_OK) == 0 && fs::is_regular_file(candidate)) return true;
    }
    return false;
}

/// Runs argv[0] (searched on PATH unless it has a '/'), inheriting stdout
/// and stderr. Returns its exit status, 128 + signal, or -1 if it cannot start.
int childStatus(const std::vector<std::string>& argv) {
    try {
        return runProcess(argv).status();
    } catch (const std::runtime_error&) {
        return -1;
    }
}

ExitStatus assembleVideo(const std::string& framesDir, double fps, const std::string& video) {
    const std::string rate = formatExact(fps);
    const std::vector<std::string> argv{"ffmpeg",     "-y",
                                        "-loglevel",  "error",
                                        "-framerate", rate,
                                        "-i",         framesDir + "/frame_%05d.png",
                                        "-c:v",       "libx264",
                                        "-pix_fmt",   "yuv420p",
                                        "-vf",        "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                                        video};
    const int status = childStatus(argv);
    if (status != 0) {
        std::fprintf(stderr, "vrths: ffmpeg failed (status %d) assembling %s\n", status, video.c_str());
        return kExitError;
    }
    std::printf("render: video -> %s\n", video.c_str());
    return kExitOk;
}

}  // namespace

RenderOptions renderOptionsFromCommandLine(const CommandLine& cl) {
    RenderOptions o;
    if (!cl.fps.empty()) {
        double fps = 0;
        if (!parseNumber(cl.fps, fps) || !(fps > 0) || fps > 10000)
            throw ConfigError("fps", cl.fps,
                              "must be a number of frames per simulated second, 0 < fps <= 10000");
        o.frames.fps = fps;
    }
    if (!cl.size.empty()) parseFigureSize(cl.size, o.frames.width, o.frames.height);
    if (!cl.exaggeration.empty() && cl.exaggeration != "auto") {
        double e = 0;
        if (!parseNumber(cl.exaggeration, e) || !(e > 0))
            throw ConfigError("exaggeration", cl.exaggeration, "must be a number > 0 or 'auto'");
        o.frames.exaggeration = e;
    }
    if (!cl.video.empty()) {
        if (!onPath("ffmpeg"))  // an environment problem, not bad input: exit 1
            throw std::runtime_error(
                "--video " + cl.video +
                " needs ffmpeg on PATH, and it is not installed (apt-get install ffmpeg); "
                "nothing was written (the frames alone need no --video)");
        o.video = cl.video;
    }
    return o;
}

ExitStatus renderRunDirectory(const RenderOptions& options, const std::string& runDir) {
    // A run command's --render: a stop request (SIGINT/SIGTERM, installed
    // for the run) ends the frames at the next one; those written stay.
    struct Interrupted {
        int done;
    };
    const std::string out = options.out.empty() ? runDir + "/frames" : options.out;
    Progress progress;
    try {
        if (interruptSignal()) throw Interrupted{0};
        const RunRecording run = RunRecording::load(runDir);
        prepareOutputDir(out);
        const std::string label = "render " + run.controller();
        const auto start = std::chrono::steady_clock::now();
        const int n = writeFrames(run, options.frames, out, [&](int done, int total) {
            if (interruptSignal()) throw Interrupted{done};
            progress.step(label, done, total, "frames");
        });
        progress.finish();
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        std::printf("render: %d frames of %dx%d at %g fps (%.1f frames/s wall) -> %s\n", n,
                    options.frames.width, options.frames.height, options.frames.fps,
                    wall > 0 ? n / wall : 0.0, out.c_str());
        if (!options.video.empty()) return assembleVideo(out, options.frames.fps, options.video);
        return kExitOk;
    } catch (const Interrupted& stop) {
        progress.finish();
        std::fprintf(stderr,
                     "vrths: render interrupted by %s after %d frames (the run's files are complete)\n",
                     signalName(interruptSignal()).c_str(), stop.done);
        return exitStatusFor(RunStatus::Interrupted);
    } catch (const std::exception& e) {  // after a run: its own files stay, the rendering failed
        const Failure f = failureOf(e);
        std::fprintf(stderr, "%s\n", f.message.c_str());
        return f.status;
    }
}

ExitStatus renderCommand(const CommandLine& cl) {
    RenderOptions o = renderOptionsFromCommandLine(cl);
    if (cl.run.empty())
        throw ConfigError("run", "", "vrths render needs --run DIR (a run's output directory)");
    o.out = cl.out;  // a bad run directory is reported (exit 2) before anything is written
    return renderRunDirectory(o, cl.run);
}

ExitStatus plotCommand(const CommandLine& cl) {
    if (cl.run.empty()) throw ConfigError("run", "", "vrths plot needs --run DIR (a run's output directory)");
    int width = 0, height = 0;
    if (!cl.size.empty()) parseFigureSize(cl.size, width, height);
    const std::string out = cl.out.empty() ? cl.run + "/plots" : cl.out;
    if (fs::is_regular_file(cl.run + "/study.ini")) {  // a sweep's directory: the car study's figure
        for (const auto& p : writeCarStudyFigure(cl.run, out, width, height))
            std::printf("plot: %s\n", p.c_str());
        return kExitOk;
    }
    if (fs::is_regular_file(cl.run + "/pareto.json")) {  // a front's directory: its figure again
        fs::create_directories(out);
        for (const auto& p : writeParetoFigure(paretoOfJson(cl.run + "/pareto.json"), out))
            std::printf("plot: %s\n", p.c_str());
        return kExitOk;
    }
    const RunRecording run = RunRecording::load(cl.run);
    prepareOutputDir(out);
    Figure f = runTimeSeriesFigure(run);
    resizeFigure(f, width, height);
    for (const auto& p : writeFigureFiles(f, out + "/timeseries")) std::printf("plot: %s\n", p.c_str());
    return kExitOk;
}

// ------------------------------------------------------------------- track

ExitStatus trackCommand(const CommandLine& cl) {
    int width = 0, height = 0;
    if (!cl.size.empty()) parseFigureSize(cl.size, width, height);
    const std::string out = outputDir(cl);
    const TrackReport r = writeTrackReport(cl.config, out, width, height);
    const TrackProfileSample& sample = r.sample;
    std::printf("track: %s, %zu points at %.4g m, x = %.6g .. %.6g m, RMS %.4g mm", sample.kind.c_str(),
                sample.z.size(), sample.spacing, sample.x.front(), sample.x.back(), 1e3 * r.rms);
    if (r.bandRms > 0) std::printf(" (the spectrum over the band: %.4g mm)", 1e3 * r.bandRms);
    std::printf("\n");
    for (const auto& p : r.files) std::printf("track: %s\n", p.c_str());
    return kExitOk;
}

// ------------------------------------------------------------------- study

namespace {

/// argv minus the program, the command, and the options the study sets itself.
std::vector<std::string> forwardedOptions(const std::vector<std::string>& args) {
    std::vector<std::string> out;
    for (size_t i = 1; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (i == 1 && a == "study") continue;
        if (a == "--out" || a == "--controller") {
            ++i;  // and its value
            continue;
        }
        if (a.rfind("--out=", 0) == 0 || a.rfind("--controller=", 0) == 0 || a == "--compare-standard")
            continue;
        out.push_back(a);
    }
    return out;
}

}  // namespace

ExitStatus studyCommand(const CommandLine& cl, const std::vector<std::string>& args) {
    PaperStudyOptions o;
    if (!cl.size.empty()) parseFigureSize(cl.size, o.figureWidth, o.figureHeight);
    o.invocation = forwardedOptions(args);
    o.configHeader = pluginHeader(cl);
    o.tuned = cl.tuned;
    if (cl.budget > 0) o.budget = cl.budget;
    if (cl.robust > 0) o.robust = cl.robust;
    o.heldOut = cl.heldOut;
    o.workers = cl.workers;
    o.pareto = cl.pareto;
    o.margin = cl.margin;
    o.givenKeys = cl.givenKeys;
    const std::string dir = outputDir(cl);
    PaperStudyProgress progress;
    progress.run = [&dir](size_t i, size_t n, const PaperStudyRun& r) {
        std::printf("study [%zu/%zu] %s %s -> %s/%s\n", i + 1, n, commandName(r.command),
                    r.controller.c_str(), dir.c_str(), r.name.c_str());
        std::fflush(stdout);
    };
    progress.warning = warn;
    progress.failed = [](const PaperStudyRun& r, const std::string& message) {
        if (!message.empty()) std::fprintf(stderr, "%s\n", message.c_str());
        std::fprintf(stderr, "vrths: study: %s failed (status %d)\n", r.name.c_str(), int(*r.status));
    };
    progress.figure = [&dir](const std::string& name) {
        std::printf("study: figure %s/%s.png (.svg)\n", dir.c_str(), name.c_str());
    };
    Progress tuning;
    progress.tuned = [&tuning](const std::string& text) {
        tuning.finish();  // the progress line stays above the result
        std::printf("study: tuned %s\n", text.c_str());
        std::fflush(stdout);
    };
    progress.tuning = [&tuning](long done, long total) {
        tuning.step("study --tuned", done, total, "tuning evaluations");
    };
    const PaperStudyResult r = runPaperStudy(cl.config, o, dir, progress);
    tuning.finish();
    for (const auto& p : r.problems) std::fprintf(stderr, "vrths: study: %s\n", p.c_str());
    std::printf("study: %ld of %zu runs ok, %zu figures; report -> %s\n", r.runsOk(), r.runs.size(),
                r.figures.size(), r.report.c_str());
    return r.exitStatus();
}

}  // namespace vrths
