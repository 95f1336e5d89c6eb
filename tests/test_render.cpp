// Rendering and figures, headless: frames of recorded runs (frame count,
// size, content, where the moving parts are, a stored reference image),
// bad options of `vrths render`, the figures of `vrths study` and `vrths
// plot`, the study as a library call, and the H1 estimate / model response
// behind the Bode plot.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <tuple>

#include "SafetySupport.h"
#include "TestSupport.h"
#include "apps/reports/PaperStudy.h"
#include "apps/runs/AllParameters.h"
#include "models/Config.h"
#include "models/Parameters.h"
#include "models/Text.h"
#include "render/Animation.h"
#include "render/BitmapFont.h"
#include "render/Figures.h"
#include "render/FrequencyResponse.h"
#include "render/Image.h"
#include "render/RunRecording.h"
#include "render/SpecimenSketch.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

int countFrames(const std::string& dir) {
    static const std::regex frame("frame_[0-9]{5}\\.png");
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir))
        if (std::regex_match(e.path().filename().string(), frame)) ++n;
    return n;
}

/// Pixels differing from the top-left (background) pixel, as a fraction.
double nonBackgroundFraction(const Image& im) {
    const std::uint8_t* bg = im.pixel(0, 0);
    long n = 0;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width; ++x) {
            const std::uint8_t* p = im.pixel(x, y);
            if (p[0] != bg[0] || p[1] != bg[1] || p[2] != bg[2]) ++n;
        }
    return double(n) / (double(im.width) * im.height);
}

size_t distinctColours(const Image& im) {
    std::set<unsigned> colours;
    for (size_t i = 0; i + 2 < im.rgb.size(); i += 3)
        colours.insert(unsigned(im.rgb[i]) << 16 | unsigned(im.rgb[i + 1]) << 8 | im.rgb[i + 2]);
    return colours.size();
}

/// Pixels whose colour differs between a and b inside [x0, x1) x [y0, y1) (image rows).
long differingPixels(const Image& a, const Image& b, int x0, int y0, int x1, int y1) {
    long n = 0;
    for (int y = std::max(0, y0); y < std::min(a.height, y1); ++y)
        for (int x = std::max(0, x0); x < std::min(a.width, x1); ++x)
            if (std::memcmp(a.pixel(x, y), b.pixel(x, y), 3) != 0) ++n;
    return n;
}

/// A two-mass vehicle on a three-span bridge, as the default vbi run.
SceneStyle syntheticStyle() {
    SceneStyle st;
    st.command = "vbi";
    st.controller = "drc";
    st.specimen = describeSpecimen(PlantParams{});  // the quarter vehicle: bogie, carbody
    st.exaggeration = 200;
    st.traceRange = 1e-3;
    st.traceWindow = 2;
    st.bridgePanel = true;
    st.bridge.spans = {66, 66, 66};
    st.bridge.gap = 0.1;
    st.bridgeExaggeration = 20000;
    st.pathStart = -12;
    st.pathEnd = 300;
    return st;
}

/// A fixed state: the wheel on span 2, everything displaced.
SceneState syntheticState() {
    SceneState s;
    s.t = 1.234;
    s.xRef = -0.4e-3;
    s.xTable = -0.38e-3;
    s.coordinates = {-0.3e-3, -0.1e-3};
    s.xVehicle = 100;
    s.yRef = -0.41e-3;
    s.contactForce = 52700;
    s.midspans = {0.05e-3, 0.42e-3, 0.0};
    for (int i = 0; i <= 200; ++i) {
        const double t = s.t - 2 + 0.01 * i;
        s.trace.push_back({t, -0.4e-3 * std::sin(kPi * t), -0.38e-3 * std::sin(kPi * (t - 0.01))});
    }
    for (int i = 0; i <= 110; ++i)
        s.wheelPath.push_back({-10.0 + i, -0.4e-3 * std::sin(kPi * (i - 10) / 66.0)});
    return s;
}

/// The text of an SVG: character references decoded, tags dropped.
std::string svgText(const std::string& svg) {
    std::string out;
    bool inTag = false;
    for (size_t i = 0; i < svg.size(); ++i) {
        const char c = svg[i];
        if (c == '<') {
            inTag = true;
            continue;
        }
        if (c == '>') {
            inTag = false;
            continue;
        }
        if (inTag) continue;
        if (c == '&' && svg.compare(i, 3, "&#x") == 0) {
            const size_t end = svg.find(';', i);
            out += char(std::stoi(svg.substr(i + 3, end - i - 3), nullptr, 16));
            i = end;
            continue;
        }
        out += c;
    }
    return out;
}

}  // namespace

TEST(Render, FramesOfARecordedChirpRunCountSizeAndContent) {
    const std::string run = tempPath("render_chirp");
    ASSERT_EQ(runVrths("chirp --chirp.duration 1 --engine reference --out " + run), 0);
    std::string err, out;
    ASSERT_EQ(runVrths("render --run " + run + " --fps 10 --size 320x180 --exaggeration 40", &err, &out), 0)
        << err;
    const std::string frames = run + "/frames";
    // One frame per 1/fps of simulated time, the first at t = 0: 1 s * 10 + 1.
    EXPECT_EQ(countFrames(frames), 11);
    EXPECT_NE(out.find("render: 11 frames of 320x180 at 10 fps"), std::string::npos) << out;
    EXPECT_EQ(err, "");  // the progress line is a terminal's only
    const Image first = readPng(frames + "/frame_00000.png");
    const Image last = readPng(frames + "/frame_00010.png");
    EXPECT_EQ(first.width, 320);
    EXPECT_EQ(first.height, 180);
    EXPECT_EQ(last.width, 320);
    EXPECT_GT(nonBackgroundFraction(first), 0.10);  // drawn, not an empty clear
    EXPECT_GT(distinctColours(first), 20u);
    // The table has moved between t = 0 and t = 1 s: the table panel differs.
    const SceneLayout L = computeSceneLayout(320, 180, false);
    EXPECT_GT(differingPixels(first, last, int(L.table.x), L.table.imageTop(180), int(L.table.x + L.table.w),
                              L.table.imageTop(180) + int(L.table.h)),
              200);

    // `vrths plot` of the same run.
    ASSERT_EQ(runVrths("plot --run " + run), 0);
    const Image plot = readPng(run + "/plots/timeseries.png");
    EXPECT_EQ(plot.width, 1000);
    EXPECT_GT(distinctColours(plot), 8u);
    EXPECT_NE(svgText(slurp(run + "/plots/timeseries.svg")).find("load pressure"), std::string::npos);
    fs::remove_all(run);
}

TEST(Render, TwoStatesDifferOnlyWhereThePartsMove) {
    SceneStyle st = syntheticStyle();
    st.bridgePanel = false;
    FrameRenderer renderer(st, 480, 270);
    SceneState rest;
    rest.t = 0.5;
    rest.coordinates = {0, 0};
    SceneState moved = rest;
    moved.xRef = 1.0e-3;
    moved.xTable = 0.8e-3;
    moved.coordinates = {0.6e-3, -0.5e-3};
    const Image a = renderer.render(rest), b = renderer.render(moved);
    const SceneLayout L = computeSceneLayout(480, 270, false);
    const int top = L.table.imageTop(270), bottom = top + int(L.table.h);
    const long inside = differingPixels(a, b, int(L.table.x), top, int(L.table.x + L.table.w), bottom);
    const long all = differingPixels(a, b, 0, 0, 480, 270);
    EXPECT_GT(inside, 500);  // platen, wheel set, bogie, car body, springs and the ghost moved
    EXPECT_EQ(all, inside);  // nothing else changed (same time, empty traces)
    // The fixed foundation at the bottom of the table panel did not move.
    EXPECT_EQ(differingPixels(a, b, int(L.table.x), bottom - int(0.02 * L.table.h),
                              int(L.table.x + L.table.w), bottom),
              0);
}

// Reference image: tests/data/render_reference_640x360.png, drawn by this
// renderer from syntheticState(). Regenerate after a deliberate change of
// the drawing with
//   VRTHS_UPDATE_REFERENCE=1 ./build/tests/vrths_tests --gtest_filter=Render.FixedState*
// Tolerance (software rasterizers differ in the last bit between CPUs):
// mean absolute difference per channel < 2/255, and fewer than 1 % of the
// pixels differing by more than 32/255 in any channel.
TEST(Render, FixedStateMatchesTheStoredReferenceImage) {
    const std::string reference = std::string(VRTHS_TEST_DATA) + "/render_reference_640x360.png";
    FrameRenderer renderer(syntheticStyle(), 640, 360);
    const Image frame = renderer.render(syntheticState());
    if (std::getenv("VRTHS_UPDATE_REFERENCE")) {
        writePng(reference, frame);
        GTEST_SKIP() << "wrote " << reference;
    }
    ASSERT_TRUE(fs::exists(reference)) << reference;
    const Image ref = readPng(reference);
    ASSERT_EQ(ref.width, frame.width);
    ASSERT_EQ(ref.height, frame.height);
    double sum = 0;
    long bad = 0;
    for (int y = 0; y < ref.height; ++y)
        for (int x = 0; x < ref.width; ++x) {
            int worst = 0;
            for (int c = 0; c < 3; ++c) {
                const int d = std::abs(int(ref.pixel(x, y)[c]) - int(frame.pixel(x, y)[c]));
                sum += d;
                worst = std::max(worst, d);
            }
            if (worst > 32) ++bad;
        }
    const double pixels = double(ref.width) * ref.height;
    EXPECT_LT(sum / (3 * pixels), 2.0);
    EXPECT_LT(double(bad) / pixels, 0.01);
    EXPECT_GT(nonBackgroundFraction(frame), 0.2);
}

TEST(Render, VbiFramesShowTheWheelMovingAlongTheBridge) {
    const std::string run = tempPath("render_vbi");
    ASSERT_EQ(runVrths("vbi --controller drc --engine reference --out " + run), 0);
    const RunRecording rec = RunRecording::load(run);
    ASSERT_TRUE(rec.hasBridge());
    EXPECT_EQ(rec.bridge().spans.size(), 3u);
    EXPECT_EQ(rec.controller(), "drc");
    const SceneStyle st = sceneStyleFor(rec, 0);
    FrameRenderer renderer(st, 480, 270);
    const Image a = renderer.render(rec.stateAt(0.3)), b = renderer.render(rec.stateAt(1.2));
    const SceneLayout L = computeSceneLayout(480, 270, true);
    const int top = L.bridge.imageTop(270);
    EXPECT_GT(
        differingPixels(a, b, int(L.bridge.x), top, int(L.bridge.x + L.bridge.w), top + int(L.bridge.h)),
        300);
    fs::remove_all(run);
}

TEST(Render, BadOptionsExitTwoAndWriteNothing) {
    const std::string run = tempPath("render_bad");
    ASSERT_EQ(runVrths("chirp --chirp.duration 0.2 --engine reference --out " + run), 0);
    const std::vector<std::pair<std::string, std::string>> bad{
        {"render --run " + run + "_missing", "run"},
        {"render", "run"},
        {"render --run " + run + " --size 12x", "'12x' for size"},
        {"render --run " + run + " --size 0x720", "size"},
        {"render --run " + run + " --fps 0", "'0' for fps"},
        {"render --run " + run + " --fps -5", "fps"},
        {"render --run " + run + " --fps abc", "fps"},
        {"render --run " + run + " --exaggeration 0", "exaggeration"},
        {"plot --run " + run + "_missing", "run"},
    };
    for (const auto& [args, named] : bad) {
        std::string err;
        EXPECT_EQ(runVrths(args, &err), 2) << args;
        EXPECT_NE(err.find(named), std::string::npos) << args << ": " << err;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << args << ": " << err;
        EXPECT_FALSE(fs::exists(run + "/frames")) << args;
    }
    // --video without ffmpeg on PATH: a clear message, non-zero, nothing written.
    std::string err;
    const std::string saved = std::getenv("PATH") ? std::getenv("PATH") : "";
    ::setenv("PATH", "/nonexistent", 1);
    const int status = runVrths("render --run " + run + " --video out.mp4", &err);
    ::setenv("PATH", saved.c_str(), 1);
    EXPECT_NE(status, 0);
    EXPECT_NE(err.find("ffmpeg"), std::string::npos) << err;
    EXPECT_FALSE(fs::exists(run + "/frames"));
    fs::remove_all(run);
}

TEST(Render, FrameTimesAndLinearInterpolation) {
    const auto t = frameTimes(0, 1, 10);
    ASSERT_EQ(t.size(), 11u);
    EXPECT_DOUBLE_EQ(t.front(), 0.0);
    EXPECT_NEAR(t.back(), 1.0, 1e-12);
    EXPECT_EQ(frameTimes(0, 0.999, 10).size(), 10u);
    EXPECT_EQ(frameTimes(0, 20, 30).size(), 601u);

    TimeSeries ts({"t", "x_ref", "x_table", "x_bogie", "a_bogie"});
    for (int k = 0; k <= 10; ++k) ts.append({0.1 * k, 1e-3 * k, -2e-3 * k, 3e-3 * k, 0});
    const RunRecording rec(ts, "chirp", "none");
    ASSERT_EQ(rec.specimen().numBodies(), 1);
    EXPECT_EQ(rec.specimen().bodies[0].name, "bogie");
    const SceneState s = rec.stateAt(0.25);
    EXPECT_NEAR(s.xRef, 2.5e-3, 1e-15);
    EXPECT_NEAR(s.xTable, -5e-3, 1e-15);
    EXPECT_NEAR(s.coordinates.at(0), 7.5e-3, 1e-15);
    EXPECT_NEAR(rec.stateAt(5.0).xRef, 10e-3, 1e-15);  // clamped to the record
    EXPECT_DOUBLE_EQ(autoExaggeration(5e-3), 50.0);
}

TEST(Render, BitmapFontHasTheFrameCharacters) {
    for (char c : std::string("0123456789.=:-+ ()/_,%abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"))
        EXPECT_TRUE(hasGlyph(c)) << c;
    std::set<Glyph> digits;
    for (char c = '0'; c <= '9'; ++c) digits.insert(glyph(c));
    EXPECT_EQ(digits.size(), 10u);
    EXPECT_EQ(textWidth("t = 1.0 s", 2), (9 * kCellWidth - 1) * 2);
}

TEST(Figures, StudyWritesTheFiguresWithTheExpectedCurvesAndTheReport) {
    const std::string dir = tempPath("study");
    std::string err, out;
    ASSERT_EQ(runVrths("study --chirp.duration 4 --engine reference --size 800x480 --out " + dir, &err, &out),
              0)
        << err;
    for (const char* name : {"fig6_chirp_tracking", "fig6_tracking_error", "bode_table", "fig7_wheelset",
                             "fig7_wheelset_error"}) {
        const std::string base = dir + "/" + name;
        ASSERT_TRUE(fs::exists(base + ".png")) << base;
        const Image im = readPng(base + ".png");
        EXPECT_EQ(im.width, 800) << name;
        EXPECT_EQ(im.height, 480) << name;
        EXPECT_GT(distinctColours(im), 8u) << name;  // curves in several colours
        EXPECT_GT(nonBackgroundFraction(im), 0.02) << name;
        const std::string text = svgText(slurp(base + ".svg"));
        for (const char* label : {"outer", "drc", "dob"})
            EXPECT_NE(text.find(label), std::string::npos) << name << ": " << label;
    }
    EXPECT_NE(svgText(slurp(dir + "/fig6_chirp_tracking.svg")).find("reference"), std::string::npos);
    EXPECT_NE(svgText(slurp(dir + "/fig7_wheelset.svg")).find("standard model"), std::string::npos);
    EXPECT_NE(svgText(slurp(dir + "/bode_table.svg")).find("Eq. 5 model"), std::string::npos);
    const std::string report = slurp(dir + "/report.md");
    for (const char* s :
         {"![fig6_chirp_tracking](fig6_chirp_tracking.png)", "![fig7_wheelset](fig7_wheelset.png)", "| drc |",
          "J1 delay [ms]", "wheel-set NRMS error [%]"})
        EXPECT_NE(report.find(s), std::string::npos) << s;
    EXPECT_NE(out.find("report -> " + dir + "/report.md"), std::string::npos) << out;

    // The figure data: Fig. 6 has the reference and one curve per controller in both panels.
    std::vector<RunRecording> chirp;
    for (const char* c : {"outer", "drc", "dob"}) chirp.push_back(RunRecording::load(dir + "/chirp_" + c));
    const Figure f6 = chirpTrackingFigure(chirp, 2.0);
    ASSERT_EQ(f6.axes.size(), 2u);
    for (const auto& a : f6.axes) {
        ASSERT_EQ(a.curves.size(), 4u);
        EXPECT_EQ(a.curves[1].label, "outer");
        EXPECT_EQ(a.curves[3].label, "dob");
    }
    EXPECT_DOUBLE_EQ(f6.axes[1].xMin, 2.0);  // the last 2 s of a 4 s chirp
    fs::remove_all(dir);
}

// The study as a library call (apps/reports/PaperStudy.h, what Python's
// vrths.study will call) writes the report the binary writes for the same
// configuration, its runs and figures come back as data, and a metric of the
// report is the one recorded in the run's metrics.json (read here, not
// through the report's code).
TEST(Figures, PaperStudyInProcessWritesTheReportOfTheBinary) {
    const std::string inProcess = tempPath("study_in_process"), binary = tempPath("study_binary");
    const std::vector<std::string> options{"--chirp.duration", "2", "--engine", "reference"};
    std::string args = "study";
    for (const auto& a : options) args += " " + a;
    std::string err;
    ASSERT_EQ(runVrths(args + " --out " + binary, &err), 0) << err;

    declareAllParameters();
    Config cfg;
    cfg.set("chirp.duration", "2");
    cfg.set("engine", "reference");
    PaperStudyOptions o;
    o.invocation = options;
    std::vector<std::string> started, figures;
    PaperStudyProgress progress;
    progress.run = [&](size_t i, size_t n, const PaperStudyRun& r) {
        EXPECT_EQ(n, 7u);
        EXPECT_EQ(i, started.size());
        started.push_back(r.name);
    };
    progress.failed = [](const PaperStudyRun& r, const std::string& m) {
        ADD_FAILURE() << r.name << ": " << m;
    };
    progress.figure = [&](const std::string& name) { figures.push_back(name); };
    const PaperStudyResult r = runPaperStudy(cfg, o, inProcess, progress);

    const std::vector<std::string> runs{"chirp_outer", "chirp_drc", "chirp_dob", "vbi_standard",
                                        "vbi_outer",   "vbi_drc",   "vbi_dob"};
    EXPECT_EQ(started, runs);
    ASSERT_EQ(r.runs.size(), runs.size());
    for (const auto& run : r.runs) EXPECT_TRUE(run.status == kExitOk) << run.name;
    EXPECT_EQ(r.runsOk(), 7);
    EXPECT_TRUE(r.problems.empty()) << r.problems.front();
    EXPECT_EQ(r.exitStatus(), kExitOk);
    EXPECT_EQ(figures, (std::vector<std::string>{"fig6_chirp_tracking", "fig6_tracking_error", "bode_table",
                                                 "fig7_wheelset", "fig7_wheelset_error"}));
    EXPECT_EQ(r.figures, figures);
    EXPECT_EQ(r.report, inProcess + "/report.md");
    const std::string report = slurp(r.report);
    EXPECT_EQ(report, slurp(binary + "/report.md"));
    EXPECT_NE(report.find("Written by `vrths study` with `--chirp.duration` `2` `--engine` `reference`."),
              std::string::npos);

    // drc's chirp row: J2 and J3 as metrics.json recorded them, two decimals.
    std::ifstream in(inProcess + "/chirp_drc/metrics.json");
    const auto m = nlohmann::json::parse(in);
    char row[160];
    std::snprintf(row, sizeof row, "| %.2f | %.2f |", m.at("J2_nrms_percent").get<double>(),
                  m.at("J3_peak_percent").get<double>());
    const size_t drc = report.find("| drc | ", report.find("## Chirp tracking"));
    ASSERT_NE(drc, std::string::npos);
    EXPECT_NE(report.substr(drc, report.find('\n', drc) - drc).find(row), std::string::npos) << row;
    fs::remove_all(inProcess);
    fs::remove_all(binary);
}

// H1 of a known system: y[k] = g x[k-d] + noise with white x gives H = g e^{-j 2 pi f d T_s}
// (Bendat & Piersol, section 9.2); Eq. 5's response against its transfer
// function b3 / (s^3 - a33 s^2 - a32 s - a31) written out by hand.
TEST(Figures, H1EstimateOfADelayAndTheEq5ModelResponse) {
    const double Ts = 1e-3, g = 0.5;
    const int d = 3, n = 40000;
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 1.0);
    std::vector<double> x(n), y(n, 0.0);
    for (int k = 0; k < n; ++k) x[k] = noise(rng);
    for (int k = d; k < n; ++k) y[k] = g * x[k - d] + 0.01 * noise(rng);
    const FrequencyResponse h = estimateTransferH1(x, y, Ts);
    EXPECT_EQ(h.segments, 2 * n / 4096 - 1);
    for (size_t k = 1; k < h.frequencyHz.size(); k += 97) {
        if (h.frequencyHz[k] > 100) break;
        const std::complex<double> expected = std::polar(g, -2 * kPi * h.frequencyHz[k] * d * Ts);
        EXPECT_LT(std::abs(h.value[k] - expected), 0.02) << h.frequencyHz[k];
        EXPECT_GT(h.coherence[k], 0.99);
    }

    Eigen::Matrix3d A;
    A << 0, 1, 0, 0, 0, 1, -1.5213e6, -5.0257e4, -815.2483;
    const Eigen::Vector3d B(0, 0, 1.5213e6);
    const Eigen::RowVector3d C(1, 0, 0);
    EXPECT_NEAR(std::abs(stateSpaceResponse(A, B, C, 0.0) - 1.0), 0.0, 1e-12);
    for (double f : {0.1, 1.0, 5.0, 30.0}) {
        const std::complex<double> s(0, 2 * kPi * f);
        const std::complex<double> tf = 1.5213e6 / (s * s * s + 815.2483 * s * s + 5.0257e4 * s + 1.5213e6);
        EXPECT_LT(std::abs(stateSpaceResponse(A, B, C, 2 * kPi * f) - tf), 1e-12 * std::abs(tf)) << f;
    }
    const auto phase =
        unwrappedPhaseDeg(stateSpaceFrequencyResponse(A, B, C, logFrequencies(0.1, 500, 400)).value);
    EXPECT_NEAR(phase.back(), -270, 20);  // third order: the phase reaches -270 deg without a jump
}

// The run-directory readers refuse what is not a recorded run with a
// ConfigError of one printable line (tests/fuzz/fuzz_run_recording.cpp).
TEST(Render, BadRunFilesGiveOneCleanLine) {
    const std::string run = tempPath("render_bad_run");
    const auto refused = [&run](const std::string& csv, const std::string& ini, const std::string& names) {
        fs::remove_all(run);
        fs::create_directories(run);
        std::ofstream(run + "/timeseries.csv", std::ios::binary) << csv;
        if (!ini.empty()) std::ofstream(run + "/config.ini", std::ios::binary) << ini;
        try {
            RunRecording::load(run);
            ADD_FAILURE() << "loaded: " << csv.substr(0, 80);
        } catch (const ConfigError& e) {
            const std::string m = e.what();
            EXPECT_NE(m.find(names), std::string::npos) << m;
            EXPECT_EQ(oneLine(m), m);
            EXPECT_LE(m.size(), 300u) << m;
        }
    };
    // A field with trailing bytes was read as its number prefix (std::stod).
    refused("t,x_ref,x_table\n0,0,0\n0.001,1x,0\n", "", "'1x' is not a number");
    // Columns and line length are bounded (indexColumns is quadratic in the columns).
    std::string wide = "t,x_ref,x_table";
    for (int i = 0; i < 5000; ++i) wide += ",c" + std::to_string(i);
    refused(wide + "\n", "", "more than 4096 columns");
    refused("t,x_ref,x_table\n" + std::string(1100000, '1') + "\n", "", "line longer than");
    // A binary field is quoted clipped and printable.
    refused("t,x_ref,x_table\n0,0," + std::string(1000, '\x9b') + "\n", "", "is not a number");
    // The bridge's gap was read by std::stod (its prefix) and the spans' reader quoted all of it.
    const std::string vbi = "t,x_ref,x_table,x_vehicle,y_ref,midspan_1\n0,0,0,0,0,0\n0.001,0,0,0.1,0,0\n";
    refused(vbi, "[bridge]\nspans = 66\ngap = 0.1abc\n", "bridge.gap");
    refused(vbi, "[bridge]\nspans = 66," + std::string(2000, '\x01') + "\n",
            "for bridge.spans: expected a number");
    fs::remove_all(run);
}

TEST(Figures, TheLatencyHistogramIsEachDistributionsShareInTenthsOfADecade) {
    // By hand: 1 sample at 0.15 us, 1 at 1.5 us and 2 at 2.0 us (its bin is [1.585, 1.995) us,
    // the tenth of a decade 10^0.2 .. 10^0.3 us), of 4: 25 %, 25 % and 50 %.
    DurationBins d;
    d.label = "lateness";
    for (const auto& [lower, upper, n] : std::vector<std::tuple<double, double, long>>{
             {0.15e-6, 0.1515e-6, 1}, {1.5e-6, 1.515e-6, 1}, {1.9e-6, 1.919e-6, 2}}) {
        d.lower.push_back(lower);
        d.upper.push_back(upper);
        d.count.push_back(n);
    }
    const Figure f = durationHistogramFigure("t", {d});
    ASSERT_EQ(f.axes.size(), 1u);
    const Axes& a = f.axes[0];
    EXPECT_TRUE(a.logX);
    ASSERT_EQ(a.curves.size(), 1u);
    const Curve& c = a.curves[0];
    // The share [%] drawn over the decade-tenth bin that holds x [us].
    const auto shareAt = [&c](double us) {
        for (size_t i = 0; i + 1 < c.x.size(); ++i)
            if (c.x[i] < c.x[i + 1] && c.x[i] <= us && us < c.x[i + 1]) return c.y[i];
        return -1.0;
    };
    EXPECT_DOUBLE_EQ(shareAt(0.15), 25.0);                       // [0.1259, 0.1585) us
    EXPECT_DOUBLE_EQ(shareAt(1.52), 25.0);                       // [1.259, 1.585) us
    EXPECT_DOUBLE_EQ(shareAt(1.9), 50.0);                        // [1.585, 1.995) us
    EXPECT_DOUBLE_EQ(shareAt(1.0), 0.0);                         // an empty bin between them
    EXPECT_NEAR(c.x.front(), 0.1 * std::pow(10.0, 0.1), 1e-12);  // the first bin's lower edge
    EXPECT_NEAR(c.x.back(), std::pow(10.0, 0.3), 1e-12);         // the last one's upper edge
    EXPECT_DOUBLE_EQ(a.yMax, 1.15 * 50.0);
}

namespace {

/// The car on 4 tables, nothing displaced but the body's pitch.
SceneStyle carStyle(double pitchExaggeration, double halfBogieSpacing) {
    SceneStyle st;
    st.command = "vbi";
    st.controller = "drc";
    st.exaggeration = 100;
    PlantParams car;
    car.specimen = SpecimenKind::Car;
    car.tables = 4;
    car.car.halfBogieSpacing = halfBogieSpacing;
    car.car.halfWheelbase = 1.25;
    st.specimen = describeSpecimen(car);
    st.numberedTables = true;
    st.pitchExaggeration = pitchExaggeration;
    return st;
}

/// Rows the car body's top edge rises from its rear (left) end to its
/// front (right) end: the top row of the body's colour 12 px inside each end.
int bodyRise(const Image& im) {
    const auto isBody = [&](int x, int y) {  // kMassColors[1] (0.18, 0.55, 0.60)
        const std::uint8_t* p = im.pixel(x, y);
        return std::abs(p[0] - 46) <= 3 && std::abs(p[1] - 140) <= 3 && std::abs(p[2] - 153) <= 3;
    };
    int x0 = im.width, x1 = -1;
    for (int y = 0; y < im.height; ++y)
        for (int x = 0; x < im.width / 2 + 100; ++x)
            if (isBody(x, y)) {
                x0 = std::min(x0, x);
                x1 = std::max(x1, x);
            }
    const auto topRow = [&](int x) {
        for (int y = 0; y < im.height; ++y)
            if (isBody(x, y)) return y;
        return -1;
    };
    EXPECT_GT(x1 - x0, 200) << "no car body drawn";
    return topRow(x0 + 12) - topRow(x1 - 12);
}

}  // namespace

// The car's frame shows the body's pitch: nose up (theta > 0) lifts the front
// (right) end, linearly in theta, opposite for theta < 0, level for 0; with
// the displacements' own factor (pitchExaggeration 0) a point at its true xi
// moves by e xi theta, so twice l_c tilts the body twice as much.
TEST(Render, CarFrameShowsTheBodyPitch) {
    const auto rise = [](const SceneStyle& st, double theta) {
        FrameRenderer renderer(st, 1280, 720);
        SceneState s;
        s.xTables.assign(4, 0.0);
        s.xRefs.assign(4, 0.0);
        s.coordinates.assign(6, 0.0);
        s.coordinates[1] = theta;  // theta_carbody
        return bodyRise(renderer.render(s));
    };
    const SceneStyle scaled = carStyle(100, 8.6875);
    const int r = rise(scaled, 5e-4), r2 = rise(scaled, 1e-3), rn = rise(scaled, -5e-4), r0 = rise(scaled, 0);
    EXPECT_GT(r, 10);
    EXPECT_NEAR(r2, 2 * r, 2);
    EXPECT_NEAR(rn, -r, 2);
    EXPECT_NEAR(r0, 0, 1);
    const int g1 = rise(carStyle(0, 8.6875), 1.4e-4), g2 = rise(carStyle(0, 2 * 8.6875), 1.4e-4);
    EXPECT_GT(g1, 10);
    EXPECT_NEAR(g2, 2 * g1, 2);
}

// A recorded car: its tables, bodies and pitch read back per table, table 1
// as x_ref/x_table; its pitch factor the largest pitch as a tilt of 0.06
// rounded down to 1, 2, 5 x 10^k: 4e-4 rad -> 150 -> 100.
TEST(Render, RecordedCarRunGivesTheCarsScene) {
    TimeSeries ts({"t", "x_ref_1", "x_ref_2", "x_table_1", "x_table_2", "x_carbody", "theta_carbody",
                   "x_bogie_1", "theta_bogie_1", "x_bogie_2", "theta_bogie_2", "a_carbody", "a_bogie_1"});
    ts.append({0.0, 1e-3, 2e-3, 0.9e-3, 1.9e-3, 0.5e-3, -4e-4, 0.7e-3, 1e-4, 0.8e-3, -1e-4, 0, 0});
    ts.append({0.1, 3e-3, 4e-3, 2.9e-3, 3.9e-3, 1.5e-3, 2e-4, 1.7e-3, 3e-4, 1.8e-3, 1e-4, 0, 0});
    const RunRecording rec(ts, "chirp", "drc");
    EXPECT_EQ(rec.tables(), 2);
    EXPECT_TRUE(rec.numberedTables());
    EXPECT_EQ(rec.specimen().kind, SpecimenKind::Car);  // the car is drawn as the car, not as a chain
    EXPECT_EQ(rec.specimen().coordinateNames(),
              (std::vector<std::string>{"x_carbody", "theta_carbody", "x_bogie_1", "theta_bogie_1",
                                        "x_bogie_2", "theta_bogie_2"}));
    const SceneState s = rec.stateAt(0.05);
    ASSERT_EQ(s.xTables.size(), 2u);
    EXPECT_NEAR(s.xTables[1], 2.9e-3, 1e-12);
    EXPECT_NEAR(s.xRefs[0], 2e-3, 1e-12);
    EXPECT_NEAR(s.xTable, 1.9e-3, 1e-12);
    ASSERT_EQ(s.coordinates.size(), 6u);
    EXPECT_NEAR(s.coordinates[1], -1e-4, 1e-12);   // theta_carbody
    EXPECT_NEAR(s.coordinates[4], 1.3e-3, 1e-12);  // x_bogie_2
    EXPECT_NEAR(s.coordinates[3], 2e-4, 1e-12);    // theta_bogie_1
    EXPECT_NEAR(rec.maxTableDisplacement(), 4e-3, 1e-15);
    const SceneStyle st = sceneStyleFor(rec, 0);
    EXPECT_EQ(st.specimen.tables, 2);
    EXPECT_EQ(st.pitchExaggeration, 100);
    // No config.ini: the default car (secondary_1 acts at l_c on the body).
    EXPECT_EQ(st.specimen.elements[4].upper.xi, CarParams().halfBogieSpacing);
    EXPECT_EQ(autoPitchExaggeration(1e-4), 500);  // 0.06 / 1e-4 = 600 -> 500
}

// The header's lines fit the frame at every size (before, the factors and
// the bridge's were one line of 111 characters, wider than a frame holds at
// any size: clipped on the right at 640x360 and 1280x720), and the title
// does not run into the time.
TEST(Render, HeaderTextFitsTheFrame) {
    SceneStyle car = carStyle(100, 8.6875);
    car.bridgePanel = true;
    car.bridge = syntheticStyle().bridge;
    car.bridgeExaggeration = 2000;
    car.controller = "drc-preview";
    for (const SceneStyle& st : {syntheticStyle(), car, carStyle(0, 8.6875)})
        for (const auto& [w, h] : {std::pair{640, 360}, {1280, 720}, {800, 480}, {480, 270}, {1920, 1080}}) {
            const SceneLayout L = computeSceneLayout(w, h, st.bridgePanel);
            const int fs = L.fontScale;
            const double m = 12 * L.unit;
            SceneState s;
            s.t = 123.456;
            const HeaderText text = SceneDrawer(st).headerText(s, w, h);
            EXPECT_EQ(text.lines.size(), st.bridgePanel ? 2u : 1u);
            for (const std::string& line : text.lines)
                EXPECT_LE(m + textWidth(line, fs), w - m) << w << "x" << h << ": " << line;
            EXPECT_LT(m + textWidth(text.title, fs) + 2 * kCellWidth * fs, w - m - textWidth(text.time, fs))
                << w << "x" << h;
            // Every line inside the header's band.
            const double lines = double(1 + text.lines.size());
            EXPECT_LE(lines * kCellHeight * fs + lines * m, L.header.h + 1e-9) << w << "x" << h;
        }
}

// The car on the bridge: a wheel at each of its four axles (before, axle 1
// only), axle 1 at x_vehicle and the others behind it at 2 l_t, 2 l_c,
// 2 (l_c + l_t).
TEST(Render, CarBridgePanelHasAWheelPerAxle) {
    SceneStyle st = carStyle(100, 8.6875);
    st.bridgePanel = true;
    st.bridge.spans = {66};
    st.bridgeExaggeration = 2000;
    st.pathStart = 0;
    st.pathEnd = 80;
    SceneState s;
    s.xTables.assign(4, 0.0);
    s.xRefs.assign(4, 0.0);
    s.xVehicle = 50;
    s.midspans = {0.0};
    s.axleYRefs.assign(4, 0.0);
    s.axleForces.assign(4, 143e3);
    const int W = 1280, H = 720;
    const Image im = FrameRenderer(st, W, H).render(s);
    const SceneLayout L = computeSceneLayout(W, H, true);
    // The wheels sit on the undeformed track (y_axle = 0): 0.52 of the panel up, radius up to 7 px.
    const int trackRow = H - int(L.bridge.y + 0.52 * L.bridge.h);
    const auto isWheel = [&](int x) {  // kWheel (0.18, 0.18, 0.20)
        for (int y = trackRow - 12; y < trackRow - 2; ++y) {
            const std::uint8_t* p = im.pixel(x, y);
            if (std::abs(p[0] - 46) <= 4 && std::abs(p[1] - 46) <= 4 && std::abs(p[2] - 51) <= 4) return true;
        }
        return false;
    };
    std::vector<int> centres;
    for (int x = int(L.bridge.x), start = -1; x < int(L.bridge.x + L.bridge.w); ++x) {
        if (isWheel(x) && start < 0) start = x;
        if (!isWheel(x) && start >= 0) {
            centres.push_back((start + x - 1) / 2);
            start = -1;
        }
    }
    ASSERT_EQ(centres.size(), 4u);
    const double sx = (L.bridge.w - 40 * L.unit) / 80.0;  // px per metre (pad 20 px each side)
    const double offsets[4] = {2 * (8.6875 + 1.25), 2 * 8.6875, 2 * 1.25, 0};  // rear first, left to right
    for (int i = 0; i < 4; ++i)
        EXPECT_NEAR(centres[size_t(i)], L.bridge.x + 20 * L.unit + (50 - offsets[i]) * sx, 2.0) << i;
}

// A car run's time series (`vrths plot --run` of a car chirp): each table's
// columns as curves with their data, named by table (before, the axes of
// x_ref and x_table had no data: the car records x_table_1 .. x_table_N),
// one reference curve when every table follows the same, named by all of them.
TEST(Figures, CarRunTimeSeriesHasEachTablesCurves) {
    TimeSeries ts({"t", "x_ref_1", "x_ref_2", "x_table_1", "x_table_2", "u_cmd_1", "u_cmd_2", "p_load_1",
                   "p_load_2", "x_carbody", "theta_carbody", "x_bogie_1", "theta_bogie_1", "x_bogie_2",
                   "theta_bogie_2", "a_carbody", "a_bogie_1"});
    for (int k = 0; k < 3; ++k) {
        const double t = 0.1 * k, x = 1e-3 * k;
        ts.append({t, x, x, 0.9 * x, 0.8 * x, x, x, 1e6 * x, 2e6 * x, 0, 0, 0, 0, 0, 0, 0, 0});
    }
    const Figure f = runTimeSeriesFigure(RunRecording(ts, "chirp", "drc"));
    ASSERT_EQ(f.axes.size(), 3u);  // displacement, command, load pressure
    std::vector<std::string> labels;
    for (const Curve& c : f.axes[0].curves) {
        labels.push_back(c.label);
        EXPECT_EQ(c.x.size(), 3u) << c.label;
        EXPECT_EQ(c.y.size(), 3u) << c.label;
    }
    EXPECT_EQ(labels, (std::vector<std::string>{"x#dref,1,2#u", "x#dtable,1#u", "x#dtable,2#u"}));
    EXPECT_NEAR(f.axes[0].curves[2].y[2], 1.6, 1e-12);  // x_table_2 at t = 0.2 s [mm]
    ASSERT_EQ(f.axes[2].curves.size(), 2u);
    EXPECT_NEAR(f.axes[2].curves[1].y[2], 4.0, 1e-12);  // p_load_2 [MPa]
}

namespace {

/// The tables a legend names: "x#dref,1-2,4#u" -> {1, 2, 4} (after `symbol,`).
std::set<int> tablesNamed(const std::string& label, const std::string& symbol) {
    std::set<int> out;
    if (label.rfind(symbol + ",", 0) != 0) return out;
    std::string list = label.substr(symbol.size() + 1);
    list = list.substr(0, list.find('#'));
    std::stringstream items(list);
    for (std::string item; std::getline(items, item, ',');) {
        const size_t dash = item.find('-');
        const int a = std::stoi(item.substr(0, dash)),
                  b = dash == std::string::npos ? a : std::stoi(item.substr(dash + 1));
        for (int j = a; j <= b; ++j) out.insert(j);
    }
    return out;
}

}  // namespace

// `vrths plot --run` and `vrths render` of car runs on 4 tables, a chirp and
// a vbi run: the displacement panel draws every table's reference and
// displacement, each curve the recorded column (in mm), and the frames are
// drawn with the tables moving (before, a car chirp's legend named table
// 1's reference only).
TEST(Render, CarRunsPlotAndRenderEveryTable) {
    for (const std::string command : {"chirp --chirp.duration 0.5", "vbi"}) {
        const std::string run = tempPath("render_car");
        ASSERT_EQ(
            runVrths(command + " --specimen car --tables 4 --controller drc --engine reference --out " + run),
            0)
            << command;
        std::string err, out;
        ASSERT_EQ(runVrths("plot --run " + run + " --size 640x480", &err, &out), 0) << err;
        EXPECT_NE(out.find(run + "/plots/timeseries.png"), std::string::npos) << out;
        const RunRecording rec = RunRecording::load(run);
        ASSERT_EQ(rec.tables(), 4);
        const Figure f = runTimeSeriesFigure(rec);
        std::set<int> references, tables;
        for (const Curve& c : f.axes.at(0).curves) {
            for (const char* symbol : {"x#dref", "x#dtable"}) {
                const std::set<int> named = tablesNamed(c.label, symbol);
                if (named.empty()) continue;
                (std::string(symbol) == "x#dref" ? references : tables).insert(named.begin(), named.end());
                for (int j : named) {  // the curve is each named table's column
                    const auto column = rec.column((std::string(symbol) == "x#dref" ? "x_ref_" : "x_table_") +
                                                   std::to_string(j));
                    ASSERT_EQ(c.y.size(), column.size()) << c.label;
                    ASSERT_FALSE(column.empty());
                    for (size_t i = 0; i < column.size(); i += 97)
                        EXPECT_EQ(c.y[i], 1e3 * column[i]) << c.label;
                }
            }
        }
        EXPECT_EQ(references, (std::set<int>{1, 2, 3, 4})) << command;
        EXPECT_EQ(tables, (std::set<int>{1, 2, 3, 4})) << command;

        ASSERT_EQ(runVrths("render --run " + run + " --fps 4 --size 320x180", &err), 0) << err;
        const int frames = countFrames(run + "/frames");
        ASSERT_GT(frames, 2);
        const Image first = readPng(run + "/frames/frame_00000.png"),
                    later = readPng(run + "/frames/" + frameFileName(frames / 2));
        EXPECT_GT(nonBackgroundFraction(first), 0.10);
        const SceneLayout L = computeSceneLayout(320, 180, rec.hasBridge());
        EXPECT_GT(differingPixels(first, later, int(L.table.x), L.table.imageTop(180),
                                  int(L.table.x + L.table.w), L.table.imageTop(180) + int(L.table.h)),
                  50)
            << command;
        fs::remove_all(run);
    }
}

// Any specimen is drawn from its description: a third kind (a beam that
// bounces and pitches on two wheel sets, one on each of two tables) is laid
// out along the vehicle (its wheel sets under its ends' points, a platen
// under each), and its pitch shows in the frame.
TEST(Render, AnySpecimenIsDrawnFromItsDescription) {
    SpecimenDescription d;
    d.kind = SpecimenKind::Car;  // not one describeSpecimen makes: only the data matter
    d.tables = 2;
    d.bodies.push_back({"beam", 1000, 500, true, 0.0, 1});
    for (int i = 0; i < 2; ++i) {
        SpecimenElement e;
        e.name = "spring_" + std::to_string(i + 1);
        e.upper = {0, -1, i == 0 ? 2.0 : -2.0};
        e.lower.wheelset = i;
        e.stiffness = 1e5;
        d.elements.push_back(e);
        d.wheelsets.push_back({100, i, 4.0 * i, i == 0 ? 2.0 : -2.0, 600});
    }
    const SpecimenSketch k = sketchSpecimen(d);
    EXPECT_TRUE(k.alongVehicle);
    ASSERT_EQ(k.wheelsets.size(), 2u);
    EXPECT_NEAR(k.wheelsets[0].x, 0.6, 1e-12);  // the farthest point of a level-1 body at 0.6 display m
    EXPECT_NEAR(k.wheelsets[1].x, -0.6, 1e-12);
    ASSERT_EQ(k.tables.size(), 2u);
    EXPECT_GT(k.tables[0].x0, k.tables[1].x1);  // table 1 in front (right), each under its wheel set
    EXPECT_EQ(k.wheelsetsUnder.at(0), (std::vector<int>{0, 1}));

    SceneStyle st;
    st.specimen = d;
    st.numberedTables = true;
    st.exaggeration = 100;
    st.pitchExaggeration = 100;
    FrameRenderer renderer(st, 480, 270);
    SceneState level, pitched;
    level.xTables = level.xRefs = {0.0, 0.0};
    level.coordinates = {0.0, 0.0};
    pitched = level;
    pitched.coordinates[1] = 1e-3;  // theta_beam
    const Image a = renderer.render(level), b = renderer.render(pitched);
    const SceneLayout L = computeSceneLayout(480, 270, false);
    const int top = L.table.imageTop(270);
    EXPECT_GT(differingPixels(a, b, int(L.table.x), top, int(L.table.x + L.table.w), top + int(L.table.h)),
              100);
    EXPECT_EQ(differingPixels(a, b, 0, 0, 480, 270),
              differingPixels(a, b, int(L.table.x), top, int(L.table.x + L.table.w), top + int(L.table.h)));
}
