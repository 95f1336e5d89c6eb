// Real tracks (docs/MODEL.md sections 10, 11a): the clean start, the FRA
// spectra, measured profiles and the preview of the track ahead. Checked
// against hand-derived values (the FRA unit conversion, the window's
// derivatives), an independent Welch estimate written here, the standard
// model (no start transient) and the designed closed loop simulated in the
// time domain (the preview's inverse).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <unsupported/Eigen/FFT>

#include "TestSupport.h"
#include "apps/runs/AllParameters.h"
#include "apps/runs/Batch.h"
#include "apps/runs/Run.h"
#include "bridge/BridgeParams.h"
#include "bridge/TrackIrregularity.h"
#include "bridge/VbiSubstructure.h"
#include "controllers/PreviewController.h"
#include "models/Metrics.h"

using namespace vrths;

namespace {

constexpr double kPi = 3.14159265358979323846;

Config trackConfig() {
    declareAllParameters();  // a test may run alone
    return Config();
}

/// A short vbi case on the reference engine (one 33 m span, 0.2 s lead-out).
Config shortVbi(const std::string& controller, const std::string& irregularity, int seed) {
    Config c = trackConfig();
    c.set("controller", controller);
    c.set("engine", "reference");
    c.set("irregularity", irregularity);
    c.set("run.seed", std::to_string(seed));
    c.set("bridge.spans", "33");
    c.set("run.lead_out", "0.2");
    return c;
}

std::string errorOf(const std::function<void()>& f) { return test::configErrorOf(f); }

void writeText(const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

/// One-sided PSD in Omega [m^2/(rad/m)] by Welch's method written here:
/// Hann-windowed segments of L samples, half overlap, S(Omega_k) =
/// 2 |X_k|^2 dx / (2 pi sum w^2) averaged, Omega_k = 2 pi k / (L dx).
void welchOmega(const std::vector<double>& z, double dx, int L, std::vector<double>& omega,
                std::vector<double>& S) {
    std::vector<double> w(static_cast<size_t>(L)), seg(static_cast<size_t>(L));
    double w2 = 0;
    for (int i = 0; i < L; ++i) w2 += (w[size_t(i)] = 0.5 - 0.5 * std::cos(2 * kPi * i / L)) * w[size_t(i)];
    S.assign(size_t(L / 2), 0.0);
    omega.resize(size_t(L / 2));
    Eigen::FFT<double> fft;
    std::vector<std::complex<double>> X;
    int n = 0;
    for (size_t start = 0; start + size_t(L) <= z.size(); start += size_t(L / 2), ++n) {
        for (int i = 0; i < L; ++i) seg[size_t(i)] = z[start + size_t(i)] * w[size_t(i)];
        fft.fwd(X, seg);
        for (int k = 1; k < L / 2; ++k) S[size_t(k)] += 2 * std::norm(X[size_t(k)]) * dx / (2 * kPi * w2);
    }
    for (int k = 0; k < L / 2; ++k) {
        S[size_t(k)] /= n;
        omega[size_t(k)] = 2 * kPi * k / (L * dx);
    }
}

}  // namespace

// --- spectra ------------------------------------------------------------------------

TEST(TrackSpectra, FraIsThePublishedUsSpectrumInSiUnits) {
    // S_US(Omega_ft) [in^2/(rad/ft)] = k A Omega_c^2 / (Omega_ft^2 (Omega_ft^2 + Omega_c^2)),
    // A [in^2 rad/ft], Omega_c = 0.8245 rad/ft. The same variance per band in SI:
    // S_SI(Omega) dOmega = S_US(Omega_ft) dOmega_ft * 0.0254^2, Omega_ft = 0.3048 Omega.
    const double A[6] = {1.2107, 1.0181, 0.6816, 0.5376, 0.2095, 0.0339};
    for (int c = 0; c < 6; ++c) {
        const TrackSpectrum s = spectrumOf(IrregularityKind(int(IrregularityKind::Fra1) + c));
        for (double Omega : {0.06, 0.3, 1.0, 2.7, 4.0}) {
            const double Of = 0.3048 * Omega, Oc = 0.8245;
            const double us = 0.25 * A[c] * Oc * Oc / (Of * Of * (Of * Of + Oc * Oc));
            EXPECT_NEAR(s.psd(Omega), us * 0.0254 * 0.0254 * 0.3048, 1e-12 * s.psd(Omega))
                << c + 1 << " " << Omega;
        }
        // The closed-form band variance against composite Simpson.
        const double O1 = 2 * kPi / 120, O2 = 2 * kPi / 1.5;
        const int n = 200000;
        const double h = (O2 - O1) / n;
        double q = s.psd(O1) + s.psd(O2);
        for (int i = 1; i < n; ++i) q += (i % 2 ? 4 : 2) * s.psd(O1 + i * h);
        EXPECT_NEAR(s.variance(O1, O2), q * h / 3, 1e-7 * q * h / 3) << c + 1;
    }
    EXPECT_NEAR(spectrumOf(IrregularityKind::Fra6).OmegaC, 2.70505, 1e-5);  // rad/m
    EXPECT_NEAR(spectrumOf(IrregularityKind::Fra6).Av, 7.1755e-5, 1e-9);    // m^2 rad/m
    EXPECT_EQ(spectrumOf(IrregularityKind::File).Av, 0.0);
}

TEST(TrackSpectra, WelchPsdOfTheSampleMatchesEachSpectrum) {
    // A 12.3 km record at dx = 0.25 m, Welch segments of 1024 m (resolution
    // 6.1e-3 rad/m, 1.5 cosine cells), compared per band of wavelengths
    // 2-4-8-16-32-64 m (inside the generated 1.5-120 m, away from its
    // edges): the estimate's mean over the band within 20 % of the
    // spectrum's mean (measured: at most 5.4 % over every kind and band).
    const double dx = 0.25;
    const int N = 49152, L = 4096;
    const std::vector<double> edges{2, 4, 8, 16, 32, 64};
    double worst = 0;
    for (const char* kind :
         {"german-low", "german-high", "fra-1", "fra-2", "fra-3", "fra-4", "fra-5", "fra-6"}) {
        Config cfg = trackConfig();
        cfg.set("irregularity", kind);
        cfg.set("irregularity.fade_in", "0");
        const TrackIrregularity z(TrackIrregularityParams::fromConfig(cfg));
        std::vector<double> s(N), omega, S;
        for (int i = 0; i < N; ++i) s[size_t(i)] = z.at(i * dx);
        welchOmega(s, dx, L, omega, S);
        for (size_t b = 0; b + 1 < edges.size(); ++b) {
            const double O1 = 2 * kPi / edges[b + 1], O2 = 2 * kPi / edges[b];
            double est = 0, spec = 0;
            int n = 0;
            for (size_t k = 1; k < omega.size(); ++k)
                if (omega[k] >= O1 && omega[k] < O2) {
                    est += S[k];
                    spec += z.spectrum().psd(omega[k]);
                    ++n;
                }
            ASSERT_GT(n, 3);
            EXPECT_NEAR(est / spec, 1.0, 0.2) << kind << " " << edges[b] << "-" << edges[b + 1] << " m";
            worst = std::max(worst, std::abs(est / spec - 1.0));
        }
    }
    std::printf("largest band deviation of the Welch estimate: %.3f\n", worst);
}

// --- the clean start's window -------------------------------------------------------

TEST(TrackWindow, FadesTheProfileInWithContinuousSlopeAndCurvature) {
    Config cfg = trackConfig();
    cfg.set("irregularity", "german-high");
    const TrackIrregularity faded(TrackIrregularityParams::fromConfig(cfg));
    cfg.set("irregularity.fade_in", "0");
    const TrackIrregularity raw(TrackIrregularityParams::fromConfig(cfg));
    EXPECT_EQ(faded.params().fadeStart, -10.0);  // -run.approach
    EXPECT_EQ(faded.params().fadeIn, 10.0);
    double z, dz, ddz;
    for (double x : {-200.0, -10.5, -10.0}) {
        faded.profile(x, z, dz, ddz);
        EXPECT_EQ(z, 0.0);
        EXPECT_EQ(dz, 0.0);
        EXPECT_EQ(ddz, 0.0);
    }
    for (double x : {0.0, 0.3, 50.0}) EXPECT_EQ(faded.at(x), raw.at(x));
    // Inside the ramp: W z with W = 10 s^3 - 15 s^4 + 6 s^5 (hand-derived), and
    // the derivatives against central differences of at().
    for (double x : {-9.9, -7.3, -5.0, -1.2, -0.01}) {
        const double s = (x + 10) / 10, W = s * s * s * (10 - 15 * s + 6 * s * s);
        EXPECT_NEAR(faded.at(x), W * raw.at(x), 1e-15);
        faded.profile(x, z, dz, ddz);
        const double h = 1e-3;
        EXPECT_NEAR(dz, (faded.at(x + h) - faded.at(x - h)) / (2 * h), 2e-5 * (std::abs(dz) + 1e-4)) << x;
        EXPECT_NEAR(ddz, (faded.at(x + h) - 2 * faded.at(x) + faded.at(x - h)) / (h * h),
                    2e-3 * (std::abs(ddz) + 1e-3))
            << x;
    }
}

TEST(TrackCleanStart, NoControllerTripsAtTheStartAndThePeakErrorIsOnTheTrack) {
    // Every controller, seeds 1-5, german-low and german-high, a short bridge
    // on the reference engine, compared with the standard model; in parallel.
    std::vector<Case> cases;
    std::vector<std::string> names;
    for (const char* irr : {"german-low", "german-high"})
        for (const char* c : {"none", "outer", "drc", "dob", "drc-preview"})
            for (int seed = 1; seed <= 5; ++seed) {
                cases.push_back(Case::vbi(shortVbi(c, irr, seed), true));
                names.push_back(std::string(irr) + " " + c + " seed " + std::to_string(seed));
            }
    std::vector<RunResult> results(cases.size());
    parallelFor(cases.size(), 0, [&](size_t i) {
        results[i] = cases[i].run();
        return true;
    });
    double worstRatio = 0;
    for (size_t i = 0; i < results.size(); ++i) {
        const RunResult& r = results[i];
        ASSERT_EQ(r.status, RunStatus::Ok) << names[i] << ": " << r.message;
        const auto xm = r.series().get("x_table"), xs = r.standard->series.get("x_table");
        const auto t = r.series().get("t");
        // The start: the first 20 ms (where the step of an unfaded profile
        // tripped at 1 ms) hold less than half the run's peak error (measured
        // at most 0.16 of it: the loop's lag on the rising window).
        double peak = 0, start = 0;
        for (size_t k = 0; k < xm.size(); ++k) {
            peak = std::max(peak, std::abs(xm[k] - xs[k]));
            if (t[k] < 0.02) start = std::max(start, std::abs(xm[k] - xs[k]));
        }
        EXPECT_LT(start, 0.5 * peak) << names[i];
        worstRatio = std::max(worstRatio, start / peak);
        EXPECT_LT(std::abs(r.series().get("x_ref")[0]), 1e-7)
            << names[i];  // the first target is the flat track
    }
    std::printf("largest start / peak wheel-set error: %.3f\n", worstRatio);
    // Without the window the first target is a step: drc on german-high,
    // seed 2 trips the force limit at the first samples.
    Config c = shortVbi("drc", "german-high", 2);
    c.set("irregularity.fade_in", "0");
    const RunResult step = Case::vbi(c).run();
    EXPECT_EQ(step.status, RunStatus::Interlock);
    EXPECT_LT(step.series().rows(), 5u);
}

TEST(TrackCleanStart, TheIssuesRunOnSimbodyNoLongerTrips) {
    Config c = shortVbi("drc", "german-high", 2);
    c.set("engine", "simbody");
    EXPECT_EQ(Case::vbi(c).run().status, RunStatus::Ok);
}

// --- measured profiles --------------------------------------------------------------

TEST(TrackFile, UnevenSpacingIsResampledLinearly) {
    // z = 2e-3 x + 1e-3 on uneven positions: the uniform grid and the spline
    // reproduce the line exactly (linear interpolation and a natural spline are
    // exact for a line).
    const std::string path = test::tempPath("uneven.csv");
    std::string text = "position,elevation\n";
    std::vector<double> xs{-20, -19.5, -17, -16.9, -10, 0, 3, 400};
    for (double x : xs) text += std::to_string(x) + "," + std::to_string(2 * x + 1) + "\n";  // mm
    writeText(path, text);
    const MeasuredProfile p = readMeasuredProfile(path, true);
    EXPECT_EQ(p.z.size(), xs.size());
    EXPECT_DOUBLE_EQ(p.h, 420.0 / 7);
    for (double x : {-20.0, -15.2, 0.0, 77.7, 399.0}) {
        double z, dz, ddz;
        p.profile(x, z, dz, ddz);
        EXPECT_NEAR(z, 2e-3 * x + 1e-3, 1e-15 * 400) << x;
        EXPECT_NEAR(dz, 2e-3, 1e-15 * 400) << x;
        EXPECT_NEAR(ddz, 0.0, 1e-15) << x;
    }
}

TEST(TrackFile, ASampleWrittenAndReadBackIsTheSameTrack) {
    Config cfg = shortVbi("none", "german-high", 3);
    const TrackProfileSample sample = trackProfileOf(cfg);
    const std::string path = test::tempPath("sample.csv");
    writeText(path, trackProfileCsv(sample));
    const TrackIrregularity spectral(TrackIrregularityParams::fromConfig(cfg));
    cfg.set("irregularity", "file");
    cfg.set("irregularity.file", path);
    const TrackIrregularity measured(TrackIrregularityParams::fromConfig(cfg));
    // 30 points per shortest wavelength: the spline is within 1e-4 of the RMS.
    // (Past the window only: read back, the written profile is faded in again.)
    double variance = 0;  // the sample's, sum_k a_k^2 / 2
    for (double a : spectral.amplitudes()) variance += 0.5 * a * a;
    const double rms = std::sqrt(variance);
    double worst = 0;
    for (double x = 0; x < sample.x.back(); x += 0.0137)
        worst = std::max(worst, std::abs(measured.at(x) - spectral.at(x)));
    EXPECT_LT(worst, 1e-4 * rms);
}

TEST(TrackFile, AProfileInMillimetresRunsExactlyAsInMetres) {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> n(0, 1);
    std::string mm = "position [m],elevation [mm]\n", m = "position,elevation\n";
    char buf[128];
    double zmm = 0;
    for (double x = -12; x <= 120; x += 0.25) {
        zmm = 0.98 * zmm + 0.2 * n(rng);
        std::snprintf(buf, sizeof buf, "%.17g,%.17g\n", x, zmm);
        mm += buf;
        std::snprintf(buf, sizeof buf, "%.17g,%.17g\n", x, zmm / 1000.0);
        m += buf;
    }
    const std::string pm = test::tempPath("m.csv"), pmm = test::tempPath("mm.csv");
    writeText(pm, m);
    writeText(pmm, mm);
    Config a = shortVbi("drc", "file", 1), b = a;
    a.set("irregularity.file", pm);
    b.set("irregularity.file", pmm);
    b.set("irregularity.units", "mm");
    const RunResult ra = Case::vbi(a).run(), rb = Case::vbi(b).run();
    ASSERT_EQ(ra.status, RunStatus::Ok) << ra.message;
    EXPECT_EQ(ra.series().get("x_table"), rb.series().get("x_table"));
    EXPECT_EQ(ra.series().get("irregularity"), rb.series().get("irregularity"));
    EXPECT_GT(test::peakOf(ra.series().get("irregularity")), 1e-4);
}

TEST(TrackFile, BadProfilesNameTheKeyAndTheRow) {
    struct Bad {
        std::string text, mustContain;
    };
    const std::string ok = "x,z\n-20,0\n";
    const std::vector<Bad> bad{
        {"", "empty file"},
        {"-20,0\n400,0\n", "row 1: expected a header"},
        {ok + "0,nan\n400,0\n", "row 3: elevation 'nan' is not a finite number"},
        {ok + "0,1e999\n400,0\n", "row 3: elevation '1e999'"},
        {ok + "abc,0\n", "row 3: position 'abc'"},
        {ok + "0,1\n-1,0\n400,0\n", "row 4: position -1 m is not above the previous row's 0 m"},
        {ok + "0,1\n0,0\n", "row 4: position 0 m is not above"},
        {ok + "0,1,2\n", "row 3: expected two fields"},
        {ok, "fewer than 2 rows"},
        {ok + "50,0\n", "shorter than the run"},
        {ok + std::string(5000, '1') + "\n", "row 3: line longer than 1000 characters"},
        {std::string("x,z\n\x01\xff\xfe,\x80\n"), "row 2: position"},
    };
    for (const Bad& b : bad) {
        const std::string path = test::tempPath("bad.csv");
        writeText(path, b.text);
        Config c = shortVbi("drc", "file", 1);
        c.set("irregularity.file", path);
        const std::string err = errorOf([&] { Case::vbi(c); });
        EXPECT_NE(err.find("irregularity.file"), std::string::npos) << err;
        EXPECT_NE(err.find(b.mustContain), std::string::npos) << err;
        EXPECT_EQ(err.find('\n'), std::string::npos) << err;
        for (unsigned char ch : err) EXPECT_TRUE(ch >= 0x20 || ch == '\t') << err;
    }
    Config c = shortVbi("drc", "file", 1);
    EXPECT_NE(errorOf([&] { Case::vbi(c); }).find("irregularity = file needs the path"), std::string::npos);
    c.set("irregularity.file", test::tempPath("missing.csv"));
    EXPECT_NE(errorOf([&] { Case::vbi(c); }).find("cannot open"), std::string::npos);
    EXPECT_NE(errorOf([&] { c.set("irregularity.units", "inch"); }).find("irregularity.units"),
              std::string::npos);
    // Hostile input: random bytes never crash the reader, they are a ConfigError.
    std::mt19937_64 rng(11);
    for (int trial = 0; trial < 50; ++trial) {
        std::string junk = "x,z\n";
        const int n = int(rng() % 3000);
        for (int i = 0; i < n; ++i) junk.push_back(char(rng() % 256));
        const std::string path = test::tempPath("junk.csv");
        writeText(path, junk);
        try {
            readMeasuredProfile(path, false);
        } catch (const ConfigError& e) {
            EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
        }
    }
}

// --- the preview of the track ahead -------------------------------------------------

TEST(TrackPreview, OffersTheIrregularityTheRunReachesLaterAndNothingElse) {
    // The substructure's preview at sample k, value j, is the irregularity
    // column (z at the target) recorded at sample k + j.
    const Config cfg = shortVbi("drc-preview", "german-high", 4);
    const RunResult r = Case::vbi(cfg).run();
    ASSERT_EQ(r.status, RunStatus::Ok);
    const auto z = r.series().get("irregularity"), t = r.series().get("t");
    const Case c = Case::vbi(cfg);
    VbiSubstructure sub(BridgeParams::fromConfig(cfg), VbiParams::fromConfig(cfg), c.plant(),
                        TrackIrregularityParams::fromConfig(cfg), 1e-3);
    std::vector<double> ahead(16);
    for (size_t k : {size_t(0), size_t(1), size_t(2), size_t(150), size_t(151), size_t(400)}) {
        ASSERT_EQ(sub.previewKnown(t[k], ahead.data(), ahead.size()), ahead.size());
        for (size_t j = 0; j < ahead.size(); ++j) EXPECT_NEAR(ahead[j], z[k + j], 1e-15) << k << " " << j;
    }
    // Not the bridge's part: the reference (y_ref) differs from the preview by -w.
    EXPECT_GT(test::maxAbsDiff(r.series().get("y_ref"), z), 1e-5);
    // No irregularity: no preview.
    VbiSubstructure flat(BridgeParams::fromConfig(cfg), VbiParams::fromConfig(cfg), c.plant(),
                         TrackIrregularityParams{}, 1e-3);
    EXPECT_EQ(flat.previewKnown(0.0, ahead.data(), ahead.size()), 0u);
}

TEST(TrackPreview, TheFeedforwardInvertsTheDesignedClosedLoopInItsBand) {
    // The designed loop simulated in the time domain, x[k+1] = (Phi - Gamma K_f) x[k]
    // + Gamma K_0 r[k], driven by r = sum_j h_j z[k + j] for z a 4 Hz and a
    // 12 Hz sine: x[k+1] follows z[k] (the target's timing) within 3 % of the
    // amplitude; the plain reference r = z lags by several samples.
    Config cfg = trackConfig();
    const DrcPreviewController law(controllerContext("drc-preview", cfg, 1e-3));
    const OuterLoop& loop = law.drc().loop();
    const auto& h = law.taps();
    const Eigen::Matrix3d Acl = loop.discreteModel().Phi - loop.discreteModel().Gamma * loop.design().Kf;
    for (double f : {4.0, 12.0}) {
        const auto zAt = [f](long k) { return std::sin(2 * kPi * f * 1e-3 * double(k)); };
        Eigen::Vector3d x = Eigen::Vector3d::Zero(), xPlain = x;
        double worst = 0, worstPlain = 0;
        for (long k = 0; k < 3000; ++k) {
            double r = 0;
            for (size_t j = 0; j < h.size(); ++j) r += h[j] * zAt(k + long(j));
            x = Acl * x + loop.discreteModel().Gamma * loop.design().K0 * r;
            xPlain = Acl * xPlain + loop.discreteModel().Gamma * loop.design().K0 * zAt(k);
            if (k > 1000) {
                worst = std::max(worst, std::abs(x[0] - zAt(k)));
                worstPlain = std::max(worstPlain, std::abs(xPlain[0] - zAt(k)));
            }
        }
        EXPECT_LT(worst, 0.03) << f << " Hz";
        EXPECT_GT(worstPlain, 3 * worst) << f << " Hz";
    }
}

TEST(TrackPreview, DrcPreviewIsDrcWithoutAPreviewAndBetterWithOne) {
    // A chirp has no known component offered: drc-preview runs exactly as drc.
    Config chirp = trackConfig();
    chirp.set("engine", "reference");
    chirp.set("chirp.duration", "2");
    chirp.set("controller", "drc");
    const RunResult a = Case::chirp(chirp).run();
    chirp.set("controller", "drc-preview");
    const RunResult b = Case::chirp(chirp).run();
    EXPECT_EQ(a.series().get("x_table"), b.series().get("x_table"));
    // On german-low the wheel-set error against the standard model falls.
    const RunResult drc = Case::vbi(shortVbi("drc", "german-low", 1), true).run();
    const RunResult pre = Case::vbi(shortVbi("drc-preview", "german-low", 1), true).run();
    const double eDrc = drc.metrics.json()["wheelset_nrms_error_percent"].get<double>();
    const double ePre = pre.metrics.json()["wheelset_nrms_error_percent"].get<double>();
    EXPECT_LT(ePre, 0.5 * eDrc) << ePre << " vs " << eDrc;
}
