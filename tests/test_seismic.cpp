// The RTHS benchmark's seismic case (docs/MODEL.md section 18) against
// independent results: the shipped data against its JSON and CSV files read
// here, the frame's exact discretization against the modal (and, for the
// non-classically damped substructure, the complex-modal) closed forms, the
// substructure with the specimen's exact force against the reference
// structure, pi-lead's Tustin maps written out by hand, and the criteria
// J1-J9 of hand-made signals.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "bridge/SeismicData.h"
#include "bridge/SeismicFrame.h"
#include "controllers/Controller.h"
#include "controllers/PiLeadController.h"
#include "models/BenchmarkCriteria.h"

using namespace vrths;

namespace {

constexpr double kTs = 1.0 / 4096;

std::string sourceFile(const std::string& relative) {
    std::ifstream in(std::string(VRTHS_TEST_DATA) + "/../../" + relative);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
}

Eigen::MatrixXd matrixOfJson(const nlohmann::json& rows) {
    Eigen::MatrixXd m(rows.size(), rows.size());
    for (size_t i = 0; i < rows.size(); ++i)
        for (size_t j = 0; j < rows.size(); ++j)
            m(Eigen::Index(i), Eigen::Index(j)) = rows[i][j].get<double>();
    return m;
}

Config seismicConfig(std::initializer_list<std::pair<const char*, std::string>> keys) {
    for (const ParamSpec& s : seismicParameterSpecs()) declareParameter(s);
    Config cfg;
    for (const auto& [k, v] : keys) cfg.set(k, v);
    return cfg;
}

std::string configErrorKey(const std::function<void()>& f) {
    try {
        f();
    } catch (const ConfigError& e) {
        return e.key();
    }
    return "(no ConfigError)";
}

}  // namespace

// ---- the shipped data ----

TEST(SeismicData, ShippedPartitionsEqualTheJsonFile) {
    const nlohmann::json cases =
        nlohmann::json::parse(sourceFile("studies/benchmark/partitions.json"))["cases"];
    ASSERT_EQ(cases.size(), 4u);
    const double masses[] = {1000, 1100, 1300, 1000};
    for (int c = 1; c <= 4; ++c) {
        const nlohmann::json& j = cases[std::to_string(c)];
        const FrameMatrices f = benchmarkFrame(c);
        EXPECT_EQ(f.M, matrixOfJson(j["M"])) << c;
        EXPECT_EQ(f.K, matrixOfJson(j["K"])) << c;
        EXPECT_EQ(f.C, matrixOfJson(j["C"])) << c;
        EXPECT_EQ(f.zetas, j["zetas"].get<std::vector<double>>()) << c;
        EXPECT_EQ(f.M, masses[c - 1] * Eigen::Matrix3d::Identity()) << c;
    }
    EXPECT_EQ(benchmarkFrame(1).K(0, 0), 26054883.879603837);
    EXPECT_EQ(configErrorKey([] { benchmarkFrame(5); }), "seismic.partition");
}

TEST(SeismicData, PartitionLeavesTheSpecimenOnlyInFloorOne) {
    const PhysicalPart part;
    const double ce = 2 * 0.0097 * std::sqrt(1.19e6 * 29.13);
    EXPECT_NEAR(part.damping(), 114.22, 0.005);  // PLANT.md's rounded c_e
    EXPECT_DOUBLE_EQ(part.damping(), ce);
    for (int c = 1; c <= 4; ++c) {
        const FramePartition p = partitionFrame(benchmarkFrame(c), part);
        Eigen::Matrix3d ME = Eigen::Matrix3d::Zero(), KE = ME, CE = ME;
        ME(0, 0) = 29.13;
        KE(0, 0) = 1.19e6;
        CE(0, 0) = ce;
        EXPECT_EQ(p.experimental.M, ME);
        EXPECT_EQ(p.experimental.K, KE);
        EXPECT_NEAR((p.experimental.C - CE).norm(), 0.0, 1e-12);
        EXPECT_EQ(p.numerical.M, p.whole.M - ME);
        EXPECT_EQ(p.numerical.K, p.whole.K - KE);
        EXPECT_NEAR((p.numerical.C - (p.whole.C - CE)).norm(), 0.0, 1e-9);
        EXPECT_EQ(p.numerical.M(1, 1), p.whole.M(1, 1));
    }
}

TEST(SeismicData, RecordInterpolatesLinearlyBetweenSamples) {
    const GroundMotion g = parseRecordCsv("t_s,a\n0,0\n0.5,2\n1.5,-2\n", "seismic.file", "test");
    EXPECT_DOUBLE_EQ(g.at(0.25), 1.0);
    EXPECT_DOUBLE_EQ(g.at(0.5), 2.0);
    EXPECT_DOUBLE_EQ(g.at(1.0), 0.0);
    EXPECT_DOUBLE_EQ(g.at(1.25), -1.0);
    EXPECT_DOUBLE_EQ(g.at(1.5), -2.0);
    EXPECT_EQ(g.at(-0.1), 0.0);  // the ground at rest outside its record
    EXPECT_EQ(g.at(1.6), 0.0);
    EXPECT_DOUBLE_EQ(g.scaled(0.4).at(0.25), 0.4);

    // The shipped El Centro against its CSV read here: row 101 and 102, and midway.
    const std::string csv = sourceFile("studies/benchmark/el_centro.csv");
    std::istringstream in(csv);
    std::string line;
    std::vector<std::pair<double, double>> rows;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
        const size_t comma = line.find(',');
        rows.emplace_back(std::stod(line.substr(0, comma)), std::stod(line.substr(comma + 1)));
    }
    const GroundMotion el = benchmarkRecord("el-centro");
    ASSERT_EQ(el.t.size(), rows.size());
    EXPECT_EQ(el.t.size(), 2060u);
    size_t i = 0;
    while (rows[i].second == 0) ++i;  // the first non-zero sample
    i += 100;
    const double mid = 0.5 * (rows[i].first + rows[i + 1].first);
    EXPECT_EQ(el.at(rows[i].first), rows[i].second);
    EXPECT_NEAR(el.at(mid), 0.5 * (rows[i].second + rows[i + 1].second), 1e-12);
    EXPECT_NEAR(el.at(rows[i].first + 0.25 * 0.02), 0.75 * rows[i].second + 0.25 * rows[i + 1].second, 1e-12);
    EXPECT_EQ(benchmarkRecord("kobe").t.size(), 5095u);
    EXPECT_EQ(benchmarkRecord("morgan-hill").t.size(), 7995u);
}

TEST(SeismicData, RefusesBadRecordsFramesAndKeys) {
    EXPECT_EQ(configErrorKey([] { parseRecordCsv("0,0\n0,1\n", "seismic.file", "f"); }), "seismic.file");
    EXPECT_EQ(configErrorKey([] { parseRecordCsv("0,0\n1,x\n", "seismic.file", "f"); }), "seismic.file");
    EXPECT_EQ(configErrorKey([] { parseRecordCsv("0,0,1\n", "seismic.file", "f"); }), "seismic.file");
    EXPECT_EQ(configErrorKey([] { parseRecordCsv("0,0\n", "seismic.file", "f"); }), "seismic.file");
    EXPECT_EQ(configErrorKey([] { benchmarkRecord("loma-prieta"); }), "seismic.record");
    const std::string k = "seismic.frame_file";
    EXPECT_EQ(configErrorKey([&] { parseFrameJson(R"({"M": [[1]], "K": [[1, 2]], "C": [[0]]})", k, "f"); }),
              k);
    EXPECT_EQ(configErrorKey([&] { parseFrameJson(R"({"M": [[1]], "K": [[1]]})", k, "f"); }), k);
    EXPECT_EQ(
        configErrorKey([&] { parseFrameJson(R"({"M": [[1, 0], [0, 1]], "K": [[1]], "C": [[0]]})", k, "f"); }),
        k);
    EXPECT_EQ(configErrorKey([&] { parseFrameJson("[", k, "f"); }), k);
    // Found by fuzzing (tests/fuzz/regressions/seismic/long_json_message): a
    // parse error's message quoted the JSON library's long one after the file's name.
    try {
        parseFrameJson(std::string("{\"M : [[1]],\0, \"K\": [[1]]}", 26), k, "frame.json");
        ADD_FAILURE() << "no error";
    } catch (const ConfigError& e) {
        EXPECT_LE(std::string(e.what()).size(), 300u) << e.what();
    }
    const FrameMatrices one = parseFrameJson(R"({"M": [[2]], "K": [[8]], "C": [[0.5]]})", k, "f");
    EXPECT_EQ(one.K(0, 0), 8.0);

    EXPECT_EQ(configErrorKey([] {
                  SeismicParams::fromConfig(seismicConfig({{"seismic.record", "file"}}));
              }),
              "seismic.file");
    EXPECT_EQ(configErrorKey([] {
                  SeismicParams::fromConfig(seismicConfig({{"seismic.file", "x.csv"}}));
              }),
              "seismic.file");
    EXPECT_EQ(configErrorKey([] {
                  SeismicParams::fromConfig(seismicConfig({{"seismic.partition", "file"}}));
              }),
              "seismic.frame_file");
    const SeismicParams s = SeismicParams::fromConfig(seismicConfig({{"seismic.record", "kobe"}}));
    EXPECT_EQ(s.intensity, 0.4);
    const GroundMotion kobe = s.groundMotion(), raw = benchmarkRecord("kobe");
    for (size_t i = 0; i < raw.a.size(); i += 97) EXPECT_EQ(kobe.a[i], raw.a[i] * 0.4);
    EXPECT_EQ(s.frame().whole.M, benchmarkFrame(1).M);
}

// ---- the frame ----

namespace {

// Undamped modes of (K, M): the generalized symmetric eigenproblem, K made
// symmetric (the file's K differs from its transpose in the 17th digit).
struct Modes {
    Eigen::VectorXd omega;
    Eigen::MatrixXd shapes;  // mass-normalized columns
};
Modes undampedModes(const FrameMatrices& f) {
    const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> es(0.5 * (f.K + f.K.transpose()), f.M);
    return {es.eigenvalues().cwiseSqrt(), es.eigenvectors()};
}

// The free decay of a viscously damped mode from q(0) = 1, q'(0) = 0.
double modalFreeDecay(double w, double zeta, double t) {
    const double wd = w * std::sqrt(1 - zeta * zeta);
    return std::exp(-zeta * w * t) *
           (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
}

// The frame with the classical damping its ratios define, C = M Phi diag(2 zeta w) Phi^T M
// (the file's C is that to a relative 2e-4: FileDampingIsClassicalWithItsRatios).
FrameMatrices classicallyDamped(const FrameMatrices& f, const Modes& m) {
    Eigen::VectorXd d(3);
    for (int i = 0; i < 3; ++i) d[i] = 2 * f.zetas[size_t(i)] * m.omega[i];
    FrameMatrices c = f;
    c.C = f.M * m.shapes * d.asDiagonal() * m.shapes.transpose() * f.M;
    return c;
}

}  // namespace

TEST(SeismicFrame, FileDampingIsClassicalWithItsRatios) {
    for (int c = 1; c <= 4; ++c) {
        const FrameMatrices f = benchmarkFrame(c);
        const Modes m = undampedModes(f);
        const Eigen::MatrixXd Cm = m.shapes.transpose() * f.C * m.shapes;
        for (int i = 0; i < 3; ++i) {
            EXPECT_NEAR(Cm(i, i) / (2 * m.omega[i]), f.zetas[size_t(i)], 2e-4 * f.zetas[size_t(i)]) << c;
            for (int j = 0; j < 3; ++j)
                if (j != i) EXPECT_LT(std::abs(Cm(i, j)), 1e-3 * Cm(i, i)) << c;
        }
    }
}

TEST(SeismicFrame, SingleModeFreeVibrationMatchesTheModalSolution) {
    for (int c = 1; c <= 4; ++c) {
        const Modes m = undampedModes(benchmarkFrame(c));
        const FrameMatrices f = classicallyDamped(benchmarkFrame(c), m);
        for (int mode = 0; mode < 3; ++mode) {
            SeismicFrame frame = SeismicFrame::reference(partitionFrame(f, PhysicalPart{}), kTs);
            const Eigen::VectorXd phi = m.shapes.col(mode) / m.shapes.col(mode).cwiseAbs().maxCoeff() * 1e-3;
            frame.setState(phi, Eigen::VectorXd::Zero(3));
            double worst = 0;
            for (int k = 1; k <= 2048; ++k) {
                frame.step(0, 0);
                const Eigen::VectorXd exact =
                    phi * modalFreeDecay(m.omega[mode], f.zetas[size_t(mode)], k * kTs);
                worst = std::max(worst, (frame.displacement() - exact).cwiseAbs().maxCoeff());
            }
            EXPECT_LT(worst, 1e-12) << "case " << c << " mode " << mode;  // of a 1 mm peak
        }
    }
}

TEST(SeismicFrame, HeldGroundAccelerationMatchesTheModalStepResponse) {
    const Modes m = undampedModes(benchmarkFrame(3));
    const FrameMatrices f = classicallyDamped(benchmarkFrame(3), m);
    SeismicFrame frame = SeismicFrame::reference(partitionFrame(f, PhysicalPart{}), kTs);
    const double ag = 1.5;  // m/s^2, held from t = 0
    const Eigen::VectorXd load = -f.M * Eigen::VectorXd::Ones(3) * ag;
    double worst = 0, peak = 0;
    for (int k = 1; k <= 4096; ++k) {
        frame.step(ag, 0);
        Eigen::VectorXd exact = Eigen::VectorXd::Zero(3);
        for (int i = 0; i < 3; ++i) {
            const double qStatic = m.shapes.col(i).dot(load) / (m.omega[i] * m.omega[i]);
            exact +=
                m.shapes.col(i) * qStatic * (1 - modalFreeDecay(m.omega[i], f.zetas[size_t(i)], k * kTs));
        }
        worst = std::max(worst, (frame.displacement() - exact).cwiseAbs().maxCoeff());
        peak = std::max(peak, exact.cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-9 * peak);
}

TEST(SeismicFrame, Rk4StepAgreesWithTheExactStepWhenItsInputsAreHeld) {
    // With a_g and f constant the exact step has no hold error, so the two
    // differ by RK4's own error alone, (w T_s)^5 / 120 per step.
    const FramePartition p = partitionFrame(benchmarkFrame(1), PhysicalPart{});
    SeismicFrame exact = SeismicFrame::numerical(p, kTs), rk4 = SeismicFrame::numerical(p, kTs);
    const GroundMotion ground{{0.0, 10.0}, {1.5, 1.5}};
    double worst = 0, peak = 0;
    for (int k = 0; k < 4096; ++k) {
        exact.step(1.5, 200.0);
        rk4.stepRk4(ground, k * kTs, 200.0);
        worst = std::max(worst, (exact.displacement() - rk4.displacement()).cwiseAbs().maxCoeff());
        peak = std::max(peak, exact.displacement().cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-8 * peak);
    EXPECT_GT(peak, 1e-3);
}

TEST(SeismicFrame, DifferenceForceOfASinusoidIsTheBackwardDifferencesClosedForm) {
    // x = A sin(w t + p) sampled at t_k = k h. The backward differences are
    //   D x[k]    = (2/h) sin(w h/2) A cos(w (t_k - h/2) + p)
    //   D(Dx)[k]  = -(4/h^2) sin^2(w h/2) A sin(w (t_k - h) + p)      (k >= 2)
    // so against f = k x + c x' + m x'' the velocity lags by h/2 and the
    // acceleration by h, each with an amplitude of 1 - O((w h)^2); to first
    // order in h, f_D - f = -c (h/2) x'' - m h x''' (docs/MODEL.md section 18).
    const PhysicalPart part;  // the benchmark's m_e, c_e, k_e
    const double h = kTs, A = 2e-3, w = 2 * M_PI * 20, p = 0.3;
    const double m = part.mass, c = part.damping(), kk = part.stiffness;
    DifferenceForce force(part, h);
    const auto x = [&](int k) { return A * std::sin(w * k * h + p); };
    const double amplitude = A * kk;
    double worstClosed = 0, worstLag = 0, worstFirstOrder = 0;
    for (int k = 0; k < 2000; ++k) {
        const double f = force(x(k)), t = k * h;
        if (k == 0) {
            EXPECT_EQ(f, kk * x(0));  // the Derivative blocks' first output is 0
            continue;
        }
        if (k == 1) {
            const double v = (x(1) - x(0)) / h;
            EXPECT_NEAR(f, kk * x(1) + c * v + m * v / h, 1e-9 * amplitude);
            continue;
        }
        const double s = std::sin(w * h / 2);
        const double closed = kk * x(k) + c * (2 / h) * s * A * std::cos(w * (t - h / 2) + p) -
                              m * (4 / (h * h)) * s * s * A * std::sin(w * (t - h) + p);
        worstClosed = std::max(worstClosed, std::abs(f - closed));
        const double lagged =
            kk * x(k) + c * A * w * std::cos(w * (t - h / 2) + p) - m * A * w * w * std::sin(w * (t - h) + p);
        worstLag = std::max(worstLag, std::abs(f - lagged));
        const double exact =
            kk * x(k) + c * A * w * std::cos(w * t + p) - m * A * w * w * std::sin(w * t + p);
        const double firstOrder =
            c * (h / 2) * A * w * w * std::sin(w * t + p) + m * h * A * w * w * w * std::cos(w * t + p);
        worstFirstOrder = std::max(worstFirstOrder, std::abs((f - exact) - firstOrder));
    }
    EXPECT_LT(worstClosed, 1e-9 * amplitude);
    // The lags alone leave the amplitudes' shares of order (w h)^2.
    EXPECT_LT(worstLag, m * A * w * w * (w * h) * (w * h) / 4);
    const double firstOrderPeak = A * h * std::hypot(c * w * w / 2, m * w * w * w);
    EXPECT_LT(worstFirstOrder, 0.05 * firstOrderPeak);
    EXPECT_GT(firstOrderPeak, 0.1);  // N: an effect there to be seen
}

TEST(SeismicFrame, SubstructureStepResponsesMatchItsComplexModes) {
    // MN, CN, KN are not classically damped (CE is floor 1's alone), so the
    // independent result is z(t) = V diag((e^{l t} - 1)/l) V^-1 B u + V e^{L t} V^-1 z0
    // from the complex eigen-decomposition of the first-order matrix.
    const FramePartition p = partitionFrame(benchmarkFrame(2), PhysicalPart{});
    const FrameMatrices& n = p.numerical;
    Eigen::MatrixXd A = Eigen::MatrixXd::Zero(6, 6), B = Eigen::MatrixXd::Zero(6, 2);
    A.topRightCorner(3, 3).setIdentity();
    A.bottomLeftCorner(3, 3) = -n.M.inverse() * n.K;
    A.bottomRightCorner(3, 3) = -n.M.inverse() * n.C;
    B.bottomRows(3).col(0) = -n.M.inverse() * p.whole.M * Eigen::Vector3d::Ones();
    B.bottomRows(3).col(1) = -n.M.inverse() * Eigen::Vector3d::UnitX();
    const Eigen::EigenSolver<Eigen::MatrixXd> es(A);
    const Eigen::MatrixXcd V = es.eigenvectors(), Vi = V.inverse();
    const Eigen::VectorXcd lambda = es.eigenvalues();

    SeismicFrame frame = SeismicFrame::numerical(p, kTs);
    Eigen::VectorXd z0(6);
    z0 << 1e-3, -2e-3, 0.5e-3, 0.01, 0, -0.02;
    frame.setState(z0.head(3), z0.tail(3));
    const Eigen::Vector2d u(-0.8, 2000.0);  // a_g [m/s^2], f_e [N]
    double worst = 0, peak = 0;
    for (int k = 1; k <= 2048; ++k) {
        frame.step(u[0], u[1]);
        const double t = k * kTs;
        Eigen::VectorXcd free = (lambda * t).array().exp(),
                         forced = ((lambda * t).array().exp() - 1) / lambda.array();
        const Eigen::VectorXd exact = (V * free.asDiagonal() * Vi * z0.cast<std::complex<double>>() +
                                       V * forced.asDiagonal() * Vi * (B * u).cast<std::complex<double>>())
                                          .real();
        worst = std::max(worst, (frame.displacement() - exact.head(3)).cwiseAbs().maxCoeff());
        peak = std::max(peak, exact.head(3).cwiseAbs().maxCoeff());
    }
    EXPECT_LT(worst, 1e-9 * peak);
}

namespace {

struct IdealRun {
    double worst = 0, peak = 0;  // max |x_sub - x_ref| over all floors; the reference's peak
    BenchmarkCriteria J{};
};

// The substructure with f_e the specimen's exact force at t_k held over the
// sample (no delay), the reference alongside, El Centro x 0.4.
IdealRun idealRun(double Ts) {
    const FramePartition p = partitionFrame(benchmarkFrame(1), PhysicalPart{});
    const GroundMotion g = benchmarkRecord("el-centro").scaled(0.4);
    SeismicFrame sub = SeismicFrame::numerical(p, Ts), ref = SeismicFrame::reference(p, Ts);
    IdealRun r;
    std::array<std::vector<double>, 3> xs, xr;
    for (long k = 0; k * Ts <= 30.0; ++k) {
        const double ag = g.at(k * Ts);
        const double fe = idealSpecimenForce(sub, PhysicalPart{}, ag);
        for (int i = 0; i < 3; ++i) {
            xs[size_t(i)].push_back(sub.displacement()[i]);
            xr[size_t(i)].push_back(ref.displacement()[i]);
            r.worst = std::max(r.worst, std::abs(sub.displacement()[i] - ref.displacement()[i]));
            r.peak = std::max(r.peak, std::abs(ref.displacement()[i]));
        }
        sub.step(ag, fe);
        ref.step(ag, 0);
    }
    r.J = benchmarkCriteria(xs[0], xs, xr, Ts);
    return r;
}

}  // namespace

TEST(SeismicFrame, SubstructureWithTheSpecimensExactForceReproducesTheReference) {
    // The force held over a sample is the only difference: an error of first
    // order in T_s, so halving T_s halves it.
    const IdealRun r = idealRun(kTs), fine = idealRun(kTs / 2);
    EXPECT_GT(r.peak, 1e-3);  // El Centro x 0.4 moves the frame by millimetres
    EXPECT_LT(r.worst, 5e-3 * r.peak);
    EXPECT_NEAR(r.worst / fine.worst, 2.0, 0.2);
    // Measured: J4-J9 0.32-0.60 % at 4096 Hz (the held force acts as half a
    // sample's delay of k_e x1, about -k_e T_s/2 = -145 N s/m of damping
    // against the specimen's c_e = 114 N s/m), 0.16-0.30 % at 8192 Hz.
    for (int j = 3; j < 9; ++j) {
        EXPECT_LT(r.J[size_t(j)], 1.0) << "J" << j + 1;
        EXPECT_NEAR(r.J[size_t(j)] / fine.J[size_t(j)], 2.0, 0.1) << "J" << j + 1;
    }
    EXPECT_EQ(r.J[1], 0.0);  // x_m is x_n
    EXPECT_EQ(r.J[0], 0.0);
}

// ---- pi-lead ----

TEST(PiLeadController, TustinMapsOfThePiAndTheLeadWrittenOut) {
    const double kp = 2, ki = 95, b1 = 50.83163360273612, b0 = 8570.397339444286, a0 = 8570.397339444286;
    const double T = kTs, w = 2 / T;
    // s = w (1 - z^-1)/(1 + z^-1):
    //   PI   (kp s + ki)/s      -> [(kp w + ki) + (ki - kp w) z^-1] / [w - w z^-1]
    //   lead (b1 s + b0)/(s + a0) -> [(b1 w + b0) + (b0 - b1 w) z^-1] / [(w + a0) + (a0 - w) z^-1]
    const std::vector<double> piB = {kp + ki / w, ki / w - kp}, piA = {1, -1};
    const std::vector<double> leadB = {(b1 * w + b0) / (w + a0), (b0 - b1 * w) / (w + a0)},
                              leadA = {1, (a0 - w) / (w + a0)};
    const PiLeadController c(PiLeadSettings{}, T);
    ASSERT_EQ(c.pi().numerator().size(), 2u);
    ASSERT_EQ(c.lead().numerator().size(), 2u);
    for (size_t i = 0; i < 2; ++i) {
        EXPECT_NEAR(c.pi().numerator()[i], piB[i], 1e-13 * std::abs(piB[i]));
        EXPECT_NEAR(c.pi().denominator()[i], piA[i], 1e-15);
        EXPECT_NEAR(c.lead().numerator()[i], leadB[i], 1e-13 * std::abs(leadB[i]));
        EXPECT_NEAR(c.lead().denominator()[i], leadA[i], 1e-13);
    }
    EXPECT_NEAR(piB[0], 2.0115967, 1e-6);                   // kp + ki T/2
    EXPECT_NEAR(leadB[0] + leadB[1], 1 + leadA[1], 1e-12);  // unit static gain: b0/a0 = 1

    // The controller's response: an impulse of the target, then a step of the measurement.
    PiLeadController run(PiLeadSettings{}, T);
    double w1 = 0, r1 = 0, e1 = 0, u1 = 0;
    for (int k = 0; k < 200; ++k) {
        const double r = k == 0 ? 1e-3 : 0.0, xm = k >= 100 ? 2e-4 : 0.0;
        const double wk = leadB[0] * r + leadB[1] * r1 - leadA[1] * w1;  // lead difference equation
        const double ek = wk - xm;
        const double uk = u1 + piB[0] * ek + piB[1] * e1;  // PI difference equation
        Measurement y;
        y.x_table = xm;
        EXPECT_NEAR(run.update(r, y), uk, 1e-15) << k;
        w1 = wk, r1 = r, e1 = ek, u1 = uk;
    }
}

TEST(PiLeadController, IsRegisteredWithItsKeys) {
    Config cfg = [] {
        ControllerRegistry::instance();
        return Config();
    }();
    cfg.set("controller", "pi-lead");
    cfg.set("pi_lead.kp", "3");
    cfg.set("pi_lead.lead_b1", "1");
    auto c = ControllerRegistry::instance().create("pi-lead", controllerContext("pi-lead", cfg, kTs));
    PiLeadSettings s;
    s.kp = 3;
    s.leadB1 = 1;
    PiLeadController direct(s, kTs);
    Measurement y;
    for (int k = 0; k < 20; ++k) {
        y.x_table = 1e-4 * k;
        EXPECT_EQ(c->update(1e-3, y), direct.update(1e-3, y)) << k;
    }
}

// ---- the criteria ----

TEST(BenchmarkCriteria, J1OfACopyDelayedByDSamples) {
    const auto signal = [](double t) {
        return std::sin(2 * M_PI * 1.3 * t) + 0.4 * std::sin(2 * M_PI * 7.1 * t + 1);
    };
    for (int d : {0, 1, 7, 24, 49}) {
        std::vector<double> xn, xm;
        for (int k = 0; k < 8192; ++k) {
            xn.push_back(signal(k * kTs));
            xm.push_back(signal((k - d) * kTs));
        }
        EXPECT_DOUBLE_EQ(benchmarkDelayMs(xm, xn, kTs), 1e3 * d / 4096) << d;
    }
}

TEST(BenchmarkCriteria, J2ToJ9OfHandMadeSignals) {
    // x_n alternates +-1; every error below is a multiple of it or a constant.
    const size_t N = 60;
    std::vector<double> xn(N);
    for (size_t k = 0; k < N; ++k) xn[k] = k % 2 ? -1.0 : 1.0;
    const auto times = [&](double a, double b) {
        std::vector<double> v(N);
        for (size_t k = 0; k < N; ++k) v[k] = a * xn[k] + b;
        return v;
    };
    std::vector<double> xm = times(1.1, 0);  // x_m - x_n = 0.1 x_n
    xm[30] += 0.5;                           // one spike where x_n = 1: the peak error 0.1 + 0.5
    const std::array<std::vector<double>, 3> numerical = {xn, times(3, 0.05), times(1.2, 0)};
    const std::array<std::vector<double>, 3> reference = {times(2, 0), times(3, 0), xn};
    const BenchmarkCriteria J = benchmarkCriteria(xm, numerical, reference, kTs);
    // std(0.1 x_n + spike): the spike's 0.5 at one sample of N, by hand.
    std::vector<double> e(N);
    for (size_t k = 0; k < N; ++k) e[k] = xm[k] - xn[k];
    double mean = 0, var = 0;
    for (double v : e) mean += v / N;
    for (double v : e) var += (v - mean) * (v - mean) / (N - 1);
    const double stdXn = std::sqrt(double(N) / (N - 1));  // alternating +-1, mean 0
    EXPECT_NEAR(J[1], 100 * std::sqrt(var) / stdXn, 1e-12);
    EXPECT_NEAR(J[2], 100 * 0.6 / 1.0, 1e-12);
    // x_m - x_r1 = -0.9 x_n, at the spike -0.9 + 0.5 = -0.4: the peak error 0.9.
    std::vector<double> e4(N);
    for (size_t k = 0; k < N; ++k) e4[k] = xm[k] - 2 * xn[k];
    mean = var = 0;
    for (double v : e4) mean += v / N;
    for (double v : e4) var += (v - mean) * (v - mean) / (N - 1);
    EXPECT_NEAR(J[3], 100 * std::sqrt(var) / (2 * stdXn), 1e-12);
    EXPECT_NEAR(J[4], 100 * 0.9 / 2, 1e-12);
    EXPECT_NEAR(J[5], 0.0, 1e-12);   // floor 2: a constant offset has no spread
    EXPECT_NEAR(J[6], 20.0, 1e-12);  // floor 3: 0.2 x_r3
    EXPECT_NEAR(J[7], 100 * 0.05 / 3, 1e-12);
    EXPECT_NEAR(J[8], 20.0, 1e-12);
    EXPECT_THROW(benchmarkCriteria(std::vector<double>(N - 1), numerical, reference, kTs),
                 std::invalid_argument);
}
