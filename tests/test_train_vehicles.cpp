// The full train of numerical quarter vehicles (train = vehicles): their
// parameters, the standard model on both engines, independent limits (soft
// massless vehicles carry their weight like constant loads; the parked train
// rests on the superposed static deflection; one car on one span against an
// ODE written here), and the RTHS substructure's staggered coupling against
// the exact one; the train behind the car on the Simbody standard model.
#include <Simbody.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <filesystem>
#include <fstream>

#include "TestSupport.h"
#include "apps/engines/SimbodyStandardPlant.h"
#include "apps/runs/AllParameters.h"
#include "bridge/BridgeParams.h"
#include "bridge/ModalBridge.h"
#include "bridge/StandardVbiModel.h"
#include "bridge/TrackIrregularity.h"
#include "bridge/VbiParams.h"
#include "models/Specimen.h"
#include "models/TimeSeries.h"

using namespace vrths;
using namespace vrths::test;
namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// The vehicle v with its wheel mass, masses, stiffnesses and dampings times f.
VehicleParams scaledVehicle(VehicleParams v, double f) {
    v.wheelMass *= f;
    for (auto* l : {&v.masses, &v.stiffnesses, &v.dampings})
        for (double& x : *l) x *= f;
    return v;
}

/// The model's derivative at t = 0 in state s (its outputs to out).
Eigen::VectorXd derivativeAt(const StandardVbiModel& model, const Eigen::VectorXd& s,
                             StandardVbiModel::Outputs& out) {
    Eigen::VectorXd ds(model.size());
    model.derivative(0.0, s, ds, &out);
    return ds;
}

TimeSeries vbiRun(const std::string& args, const std::string& name, std::string* metrics = nullptr) {
    const std::string dir = tempPath("trainveh_" + name);
    std::string err;
    EXPECT_EQ(runVrths("vbi " + args + " --out " + dir, &err), 0) << err;
    TimeSeries ts = TimeSeries::readCsv(dir + "/timeseries.csv");
    if (metrics) {
        std::ifstream in(dir + "/metrics.json");
        *metrics = std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    }
    fs::remove_all(dir);
    return ts;
}

double jsonNumber(const std::string& json, const std::string& key) {
    const auto p = json.find("\"" + key + "\": ");
    EXPECT_NE(p, std::string::npos) << key;
    return p == std::string::npos ? 0 : std::stod(json.substr(p + key.size() + 4));
}

/// Largest |a - b| over the midspan columns, relative to the largest |b|.
double midspanError(const TimeSeries& a, const TimeSeries& b, int spans) {
    double err = 0, peak = 0;
    for (int k = 1; k <= spans; ++k) {
        const std::string col = "midspan_" + std::to_string(k);
        err = std::max(err, maxAbsDiff(a.get(col), b.get(col)));
        peak = std::max(peak, peakOf(b.get(col)));
    }
    return err / peak;
}

}  // namespace

TEST(TrainVehicles, AxleLoadVehicleIsTheScaledPhysicalOne) {
    declareAllParameters();
    Config cfg;
    cfg.set("train", "vehicles");
    const VbiParams p = VbiParams::fromConfig(cfg);
    EXPECT_EQ(p.train, TrainKind::Vehicles);
    EXPECT_EQ(p.numTrainVehicles(), 31);  // 32 axles, the first is physical
    const VehicleParams& v = p.trainVehicle;
    ASSERT_EQ(v.masses.size(), 2u);
    // static load = train.axle_load, 14.5 t x 9.81
    EXPECT_NEAR((v.wheelMass + v.masses[0] + v.masses[1]) * 9.81, 142245.0, 1e-6);
    // Tab. 1 frequencies and damping ratios kept: k/m and c/m of each suspension
    EXPECT_NEAR(v.stiffnesses[0] / v.masses[0], 886000.0 / 514.0, 1e-9);
    EXPECT_NEAR(v.stiffnesses[1] / v.masses[1], 112500.0 / 4223.25, 1e-9);
    EXPECT_NEAR(v.dampings[1] / v.masses[1], 5000.0 / 4223.25, 1e-12);
    EXPECT_NEAR(v.wheelMass / v.masses[0], 633.5 / 514.0, 1e-12);
    cfg.set("train.vehicle", "copy");
    const VbiParams c = VbiParams::fromConfig(cfg);
    EXPECT_DOUBLE_EQ(c.trainVehicle.wheelMass, 633.5);
    EXPECT_EQ(c.trainVehicle.masses, (std::vector<double>{514.0, 4223.25}));
    // vehicles are numbered front first, skipping the physical axle
    cfg.set("train.physical_axle", "3");
    const VbiParams third = VbiParams::fromConfig(cfg);
    std::vector<double> x;
    third.forEachTrainVehicle(0.0, [&](int j, double xj) {
        EXPECT_EQ(j, int(x.size()));
        x.push_back(xj);
    });
    ASSERT_EQ(x.size(), 31u);
    EXPECT_DOUBLE_EQ(x[0], -10.0);         // axle 1
    EXPECT_DOUBLE_EQ(x[1], -10.0 - 2.5);   // axle 2
    EXPECT_DOUBLE_EQ(x[2], -10.0 - 20.0);  // axle 4 (axle 3 at 17.5 m is physical)
}

TEST(TrainVehicles, BadVehicleInputIsRejected) {
    std::string err;
    for (const std::string& args :
         {std::string("--train vehicles --train.vehicle heavy"),
          std::string("--train vehicles --train.axle_load 0"), std::string("--train vehicles --gravity 0")}) {
        const std::string dir = tempPath("trainveh_bad");
        EXPECT_EQ(runVrths("vbi " + args + " --out " + dir, &err), 2) << args;
        EXPECT_NE(err.find("train."), std::string::npos) << err;
        EXPECT_FALSE(fs::exists(dir));
    }
}

// The standard model with 31 numerical vehicles on both engines: the
// Simbody BridgeCoupling (the chains as Z states, the wheels' masses by a
// Woodbury capacitance solve) against the monolithic Eigen model (the chains'
// matrices from their description, a dense LDL^T per span for the numerical
// wheels and a Woodbury correction for the physical one, its RK4 split where
// an axle passes a support), with a German-low irregularity under every wheel
// (20 cosines). Stated tolerance 1e-5 of the peak for the wheel set and the
// midspans at the default accuracies (measured 4.1e-7 .. 8.5e-7), 1e-2 for
// the physical car body's small motion and the numerical car bodies'
// accelerations (measured 7e-6, 7.4e-5).
TEST(TrainVehicles, StandardModelWithVehiclesAgreesOnBothEngines) {
    const std::string args =
        "--controller standard --train vehicles --irregularity german-low --irregularity.components 20 "
        "--engine ";
    const TimeSeries a = vbiRun(args + "simbody", "std_sb"), b = vbiRun(args + "reference", "std_ref");
    ASSERT_EQ(a.rows(), b.rows());
    for (const char* col :
         {"x_table", "midspan_1", "midspan_2", "midspan_3", "x_carbody", "a_train_carbody_max"}) {
        const auto xa = a.get(col), xb = b.get(col);
        EXPECT_GT(peakOf(xb), 0) << col;
        const bool fine = std::string(col) == "x_table" || std::string(col).rfind("midspan", 0) == 0;
        EXPECT_LT(maxAbsDiff(xa, xb), (fine ? 1e-5 : 1e-2) * peakOf(xb)) << col;
    }
}

// Independent limit: massless wheels on very soft undamped suspensions
// (100 N/m) carry their weight and nothing else, so the bridge sees the
// constant-load train (train = constant, the same axle loads). The physical
// axle is a moving force in both. Stated 1e-4 of the peak (measured ~1.3e-5,
// the springs' k x).
TEST(TrainVehicles, SoftMasslessVehiclesActLikeConstantLoads) {
    const std::string common = "--load moving-force --load.force 142245 --sensors.noise off --engine ";
    const std::string soft =
        " --train vehicles --vehicle.wheel_mass 0 --vehicle.stiffnesses 100,100"
        " --vehicle.dampings 0,0";
    for (const char* engine : {"reference", "simbody"}) {
        const TimeSeries constant =
            vbiRun(common + engine + " --controller standard --train constant", "soft_c");
        const TimeSeries vehicles = vbiRun(common + engine + " --controller standard" + soft, "soft_v");
        EXPECT_LT(midspanError(vehicles, constant, 3), 1e-4) << engine;
    }
    // the RTHS substructure (controller none: the bridge step alone)
    const TimeSeries constant = vbiRun(common + "reference --controller none --train constant", "soft_nc");
    const TimeSeries vehicles = vbiRun(common + "reference --controller none" + soft, "soft_nv");
    EXPECT_LT(midspanError(vehicles, constant, 3), 1e-4);
}

// Independent limit: the train parked on the bridge (v -> 0), every chain
// resting on its wheel, rests on the superposed static deflection of the
// axle weights, q_n = sum_i 2 W_i sin(n pi x_i / L) / (m L omega_n^2): the
// standard model's derivative vanishes there (asserted 1e-9 m/s^2,
// measured 4.7e-12).
TEST(TrainVehicles, ParkedTrainRestsOnTheSuperposedStaticDeflection) {
    const BridgeParams bp;  // 3 x 66 m, gap 0.1 m, EI 1.1e12, 35 t/m, 10 modes
    const ModalBridge bridge(bp, 1e-3);
    VbiParams vbi;
    vbi.speed = 1e-9;
    vbi.approach = -190;  // the first axle at x = 190 m: 30 axles on the three spans, 2 before them
    vbi.train = TrainKind::Vehicles;
    vbi.axleOffsets = trainAxleOffsets(8, 25, 17.5, 2.5);
    vbi.physicalAxle = 0;
    const PlantParams plant;
    const double physicalWeight = 5370.75 * 9.81, axleLoad = 142245.0;
    vbi.trainVehicle = scaledVehicle(plant.vehicle, axleLoad / physicalWeight);
    const TrackIrregularity flat{TrackIrregularityParams{}};
    StandardVbiModel model(bridge, vbi, flat, plant);

    const int N = 10, n = 30;
    const double L = 66, EI = 1.1e12, m = 35000;
    Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
    std::vector<double> x;  // axle positions, front first
    for (double d : vbi.axleOffsets) x.push_back(190.0 - d);
    auto spanOf = [&](double xi, double& local) {
        for (int k = 0; k < 3; ++k) {
            local = xi - k * (L + 0.1);
            if (local >= 0 && local <= L) return k;
        }
        return -1;
    };
    int onBridge = 0;
    for (size_t i = 0; i < x.size(); ++i) {
        double local = 0;
        const int k = spanOf(x[i], local);
        if (k < 0) continue;
        ++onBridge;
        const double W = i == 0 ? physicalWeight : axleLoad;
        for (int j = 1; j <= N; ++j) {
            const double wj = std::pow(j * kPi / L, 2) * std::sqrt(EI / m);
            q[k * N + j - 1] += 2 * W * std::sin(j * kPi * local / L) / (m * L * wj * wj);
        }
    }
    EXPECT_EQ(onBridge, 30);
    auto trackAt = [&](double xi) {  // upward
        double local = 0, w = 0;
        const int k = spanOf(xi, local);
        if (k >= 0)
            for (int j = 1; j <= N; ++j) w += std::sin(j * kPi * local / L) * q[k * N + j - 1];
        return -w;
    };
    Eigen::VectorXd s = Eigen::VectorXd::Zero(model.size());
    ASSERT_EQ(model.size(), 2 * n + 4 + 31 * 4);
    s.head(n) = q;
    for (int i = 0; i < 2; ++i) s[2 * n + 2 * i] = trackAt(x[0]);  // the physical chain
    for (int j = 0; j < 31; ++j)
        for (int i = 0; i < 2; ++i) s[2 * n + 4 + 4 * j + 2 * i] = trackAt(x[size_t(j + 1)]);
    StandardVbiModel::Outputs out;
    const Eigen::VectorXd ds = derivativeAt(model, s, out);
    // a 1 m/s^2 scale: omega_1^2 q_1 = 0.8 m/s^2 here
    EXPECT_GT(q.cwiseAbs().maxCoeff(), 4e-3);
    EXPECT_LT(ds.cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_NEAR(out.axleLoad[0], physicalWeight, 1e-6);
}

namespace {

/// The car (specimen = car) leading a consist of `cars` cars: its own four
/// axles (car.* geometry), then the other cars' (train.* defaults).
VbiParams carConsist(const PlantParams& plant, int cars, TrainKind train) {
    VbiParams vbi;
    vbi.train = train;
    vbi.axleOffsets = carAxleOffsets(plant.car);
    const std::vector<double> consist = trainAxleOffsets(cars, 25, 17.5, 2.5);
    vbi.axleOffsets.insert(vbi.axleOffsets.end(), consist.begin() + 4, consist.end());
    vbi.physicalAxle = 0;
    vbi.physicalAxles = 4;
    return vbi;
}

}  // namespace

// The car with a train behind it (train = constant) under load =
// moving-force: every axle a constant force (the car's load.force, here its
// static load W, the train's train.axle_load), so the bridge is linear in the loads. The
// standard model's midspans against the same moving forces stepped here on
// ModalBridge alone (its exact modal step, the forces held at each 0.1 ms
// step's middle position), and the train's part superposed: the run equals
// the car alone's (the train's loads zero) plus the train's alone (the car's
// load.force zero). Stated 1e-6 of the peak against ModalBridge
// (measured 2.5e-8) and 1e-12 for the superposition (the same steps;
// measured 6e-15). Dropping the train's axles from the model fails both.
TEST(TrainVehicles, CarWithATrainOfConstantLoadsCarriesEveryAxle) {
    const BridgeParams bp;  // 3 x 66 m, 10 modes
    PlantParams plant;
    plant.specimen = SpecimenKind::Car;
    plant.tables = 2;
    VbiParams vbi = carConsist(plant, 3, TrainKind::Constant);
    vbi.load = LoadKind::MovingForce;
    vbi.force = plant.car.axleWeight(vbi.gravity);
    ASSERT_EQ(vbi.axleOffsets.size(), 12u);
    const TrackIrregularity flat{TrackIrregularityParams{}};
    const ModalBridge bridge(bp, 1e-3);
    const double T = 1e-3, duration = 2.0;
    const int samples = int(duration / T);
    auto midspans = [&](const VbiParams& p) {
        StandardVbiModel model(bridge, p, flat, plant);
        Eigen::VectorXd s = Eigen::VectorXd::Zero(model.size());
        std::vector<Eigen::Vector3d> mid;
        for (int k = 0; k < samples; ++k) {
            model.advance(k * T, s, T, 10);
            mid.emplace_back(model.midspan(s, 0), model.midspan(s, 1), model.midspan(s, 2));
        }
        return mid;
    };
    const auto all = midspans(vbi);
    VbiParams carAlone = vbi, trainAlone = vbi;
    carAlone.axleLoad = 0;
    trainAlone.force = 0;
    const auto car = midspans(carAlone), train = midspans(trainAlone);

    // Every axle's moving force on ModalBridge, 10 steps per sample.
    ModalBridge reference(bp, T / 10);
    const double W = plant.car.axleWeight(vbi.gravity);
    Eigen::VectorXd P(reference.numModes());
    double peak = 0, err = 0, superposition = 0, trainPeak = 0;
    for (int k = 0; k < samples; ++k) {
        for (int i = 0; i < 10; ++i) {
            const double front = vbi.frontAt((k + (i + 0.5) / 10) * T);
            P.setZero();
            for (size_t a = 0; a < vbi.axleOffsets.size(); ++a)
                reference.addModalLoad(a < 4 ? W : vbi.axleLoad, front - vbi.axleOffsets[a], P);
            reference.stepWithModalLoad(P);
        }
        for (int j = 0; j < 3; ++j) {
            const double m = reference.midspanDeflection(j);
            peak = std::max(peak, std::abs(m));
            trainPeak = std::max(trainPeak, std::abs(train[size_t(k)][j]));
            err = std::max(err, std::abs(all[size_t(k)][j] - m));
            superposition = std::max(superposition,
                                     std::abs(all[size_t(k)][j] - car[size_t(k)][j] - train[size_t(k)][j]));
        }
    }
    EXPECT_GT(peak, 1e-3);
    EXPECT_GT(trainPeak, 0.5 * peak);  // the train's axles are on the bridge
    EXPECT_LT(err, 1e-6 * peak);
    EXPECT_LT(superposition, 1e-12 * peak);
}

// The car on two tables leading a train of numerical quarter vehicles
// (train = vehicles), parked on the bridge (v -> 0): every axle's weight on
// the superposed static deflection, each numerical chain resting on its
// wheel, the car on its platens (the mean of each bogie's two axles' track;
// statically determinate, so it rests without suspension forces): the
// standard model's derivative vanishes there (asserted 1e-9 m/s^2,
// measured 1.4e-11), each car axle carrying its static load and each
// platen at the mean of its axles' track.
TEST(TrainVehicles, ParkedCarAndTrainRestOnTheSuperposedStaticDeflection) {
    const BridgeParams bp;  // 3 x 66 m, gap 0.1 m, EI 1.1e12, 35 t/m, 10 modes
    const ModalBridge bridge(bp, 1e-3);
    PlantParams plant;
    plant.specimen = SpecimenKind::Car;
    plant.tables = 2;
    VbiParams vbi = carConsist(plant, 8, TrainKind::Vehicles);
    vbi.speed = 1e-9;
    vbi.approach = -190;  // the first axle at x = 190 m
    vbi.trainVehicle = scaledVehicle(plant.vehicle, vbi.axleLoad / (5370.75 * 9.81));
    const TrackIrregularity flat{TrackIrregularityParams{}};
    StandardVbiModel model(bridge, vbi, flat, plant);

    const int N = 10, n = 30;
    const double L = 66, EI = 1.1e12, m = 35000, W = plant.car.axleWeight(vbi.gravity);
    auto spanOf = [&](double xi, double& local) {
        for (int k = 0; k < 3; ++k) {
            local = xi - k * (L + 0.1);
            if (local >= 0 && local <= L) return k;
        }
        return -1;
    };
    std::vector<double> x;  // axle positions, front first
    for (double d : vbi.axleOffsets) x.push_back(190.0 - d);
    Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
    for (size_t i = 0; i < x.size(); ++i) {
        double local = 0;
        const int k = spanOf(x[i], local);
        for (int j = 1; j <= N && k >= 0; ++j) {
            const double wj = std::pow(j * kPi / L, 2) * std::sqrt(EI / m);
            q[k * N + j - 1] +=
                2 * (i < 4 ? W : vbi.axleLoad) * std::sin(j * kPi * local / L) / (m * L * wj * wj);
        }
    }
    auto trackAt = [&](double xi) {  // upward
        double local = 0, w = 0;
        const int k = spanOf(xi, local);
        for (int j = 1; j <= N && k >= 0; ++j) w += std::sin(j * kPi * local / L) * q[k * N + j - 1];
        return -w;
    };
    // The car's bogies each at the mean of its two axles' track, level; the
    // body on their centres (MODEL.md 14.1 coordinates).
    const double zt1 = 0.5 * (trackAt(x[0]) + trackAt(x[1])), zt2 = 0.5 * (trackAt(x[2]) + trackAt(x[3]));
    const double lc = plant.car.halfBogieSpacing;
    const double car[6] = {0.5 * (zt1 + zt2), (zt1 - zt2) / (2 * lc), zt1, 0.0, zt2, 0.0};
    const int J = int(x.size()) - 4;
    ASSERT_EQ(model.size(), 2 * n + 12 + 4 * J);
    Eigen::VectorXd s = Eigen::VectorXd::Zero(model.size());
    s.head(n) = q;
    for (int c = 0; c < 6; ++c) s[2 * n + 2 * c] = car[c];
    for (int j = 0; j < J; ++j)
        for (int i = 0; i < 2; ++i) s[2 * n + 12 + 4 * j + 2 * i] = trackAt(x[size_t(j + 4)]);
    StandardVbiModel::Outputs out;
    const Eigen::VectorXd ds = derivativeAt(model, s, out);
    EXPECT_GT(q.cwiseAbs().maxCoeff(), 4e-3);
    EXPECT_LT(ds.cwiseAbs().maxCoeff(), 1e-9);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(out.axleLoad[size_t(i)], W, 1e-6) << i;
    ASSERT_EQ(out.tableX.size(), 2u);
    EXPECT_NEAR(out.tableX[0], zt1, 1e-15);
    EXPECT_NEAR(out.tableX[1], zt2, 1e-15);
}

namespace {

/// One car (4 axles) on one 66 m span written here: the first axle carries
/// no load (the physical axle as a zero moving force), axles 2..4 each a
/// Tab. 1 quarter vehicle (train.vehicle copy) whose wheel follows the
/// deflected span rigidly; or (d, loads) any vehicles at offsets d behind
/// the first axle and constant loads P_l at offsets dl. State [q (N), q'
/// (N), per vehicle x_b, x_b', x_c, x_c']; the bridge rows
/// (M I + sum m_w phi phi^T) q'' = -C q' - K q + sum phi (W + F_b - m_w b)
/// + sum phi_l P_l, the whole matrix by partial-pivot LU; RK4.
struct OneCarOneSpan {
    static constexpr int N = 10;
    const double L = 66, EI = 1.1e12, m = 35000, zeta = 0.02, v = 350 / 3.6, g = 9.81;
    const double mw = 633.5, mb = 514, mc = 4223.25, kb = 886000, cb = 10000, kc = 112500, cc = 5000;
    std::vector<double> d{2.5, 17.5, 20.0};
    std::vector<double> dl, loads;
    int size() const { return 2 * N + 4 * int(d.size()); }
    double omega(int j) const { return std::pow(j * kPi / L, 2) * std::sqrt(EI / m); }
    Eigen::VectorXd shape(double x) const {
        Eigen::VectorXd phi = Eigen::VectorXd::Zero(N);
        if (x >= 0 && x <= L)
            for (int j = 1; j <= N; ++j) phi[j - 1] = std::sin(j * kPi / L * x);
        return phi;
    }
    Eigen::VectorXd f(double t, const Eigen::VectorXd& s) const {
        const double M = 0.5 * m * L;
        Eigen::MatrixXd A = M * Eigen::MatrixXd::Identity(N, N);
        Eigen::VectorXd rhs(N), ds(s.size());
        for (int j = 1; j <= N; ++j)
            rhs[j - 1] = -2 * zeta * omega(j) * M * s[N + j - 1] - omega(j) * omega(j) * M * s[j - 1];
        for (size_t l = 0; l < dl.size(); ++l) rhs += shape(-10 - dl[l] + v * t) * loads[l];
        for (int i = 0; i < int(d.size()); ++i) {
            const double x = -10 - d[size_t(i)] + v * t;
            const Eigen::VectorXd phi = shape(x);
            double y = 0, yd = 0, b = 0;
            if (x >= 0 && x <= L)
                for (int j = 1; j <= N; ++j) {
                    const double a = j * kPi / L;
                    y -= std::sin(a * x) * s[j - 1];
                    yd -= std::sin(a * x) * s[N + j - 1] + v * a * std::cos(a * x) * s[j - 1];
                    b += 2 * v * a * std::cos(a * x) * s[N + j - 1] -
                         v * v * a * a * std::sin(a * x) * s[j - 1];
                }
            const int o = 2 * N + 4 * i;
            const double Fb = kb * (y - s[o]) + cb * (yd - s[o + 1]);
            const double Fc = kc * (s[o] - s[o + 2]) + cc * (s[o + 1] - s[o + 3]);
            ds[o] = s[o + 1];
            ds[o + 1] = (Fb - Fc) / mb;
            ds[o + 2] = s[o + 3];
            ds[o + 3] = Fc / mc;
            rhs += phi * ((mw + mb + mc) * g + Fb - mw * b);
            A += mw * phi * phi.transpose();
        }
        ds.head(N) = s.segment(N, N);
        ds.segment(N, N) = A.partialPivLu().solve(rhs);
        return ds;
    }
    /// The midspan deflection and the largest |a_c| of the vehicles at each
    /// sample t (RK4, `sub` steps per 1 ms sample).
    void run(const std::vector<double>& t, std::vector<double>& w, std::vector<double>& acc,
             int sub = 10) const {
        Eigen::VectorXd s = Eigen::VectorXd::Zero(size());
        const double h = 1e-3 / sub;
        for (size_t k = 0; k < t.size(); ++k) {
            double wm = 0;
            for (int j = 1; j <= N; ++j) wm += std::sin(j * kPi / 2) * s[j - 1];
            w.push_back(wm);
            const Eigen::VectorXd ds = f(t[k], s);
            double a = 0;
            for (int i = 0; i < int(d.size()); ++i) a = std::max(a, std::abs(ds[2 * N + 4 * i + 3]));
            acc.push_back(a);
            for (int i = 0; i < sub; ++i) {
                const double ti = t[k] + i * h;
                const Eigen::VectorXd k1 = f(ti, s), k2 = f(ti + h / 2, s + h / 2 * k1),
                                      k3 = f(ti + h / 2, s + h / 2 * k2), k4 = f(ti + h, s + h * k3);
                s += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
            }
        }
    }
};

/// The Simbody standard model (apps/engines/SimbodyStandardPlant) of the car
/// at the head of the consist vbi on one 66 m span (10 modes, 2 %), sampled
/// every 1 ms for `samples` samples: t, midspan_1, a_train_carbody_max (0
/// without the column), the car body's bounce x_c.
struct StandardRun {
    std::vector<double> t, midspan, trainAcc, carbody;
};
StandardRun simbodyCarStandard(const VbiParams& vbi, int samples) {
    BridgeParams bp;
    bp.spans = {66.0};
    const ModalBridge bridge(bp, 1e-3);
    PlantParams plant;
    plant.specimen = SpecimenKind::Car;
    plant.tables = 4;
    const TrackIrregularity flat{TrackIrregularityParams{}};
    SimbodyStandardPlant model(plant, bridge, vbi, flat);
    SimTK::State state = model.makeInitialState();
    SimTK::RungeKuttaMersonIntegrator integ(model.updSystem());
    integ.setAccuracy(1e-9);
    SimTK::TimeStepper stepper(model.updSystem(), integ);
    stepper.initialize(state);
    StandardRun r;
    for (int k = 0; k < samples; ++k) {
        const double tk = 1e-3 * k;
        if (k > 0) stepper.stepTo(tk);
        SimTK::State s = stepper.getState();
        model.updSystem().realize(s, SimTK::Stage::Acceleration);
        const PlantSample p = model.sample(s);
        r.t.push_back(s.getTime());
        r.carbody.push_back(p.x_masses[0]);
        double mid = 0, acc = 0;
        for (const auto& [name, value] : p.extras) {
            if (name == "midspan_1") mid = value;
            if (name == "a_train_carbody_max") acc = value;
        }
        r.midspan.push_back(mid);
        r.trainAcc.push_back(acc);
    }
    return r;
}

/// The car (its four axles 0, 2.5, 17.5, 20 m) at the head of a two-car
/// consist, the second car's axles 25, 27.5, 42.5, 45 m behind the first.
VbiParams carAtTheHead(TrainKind train) {
    VbiParams vbi;
    vbi.axleOffsets = trainAxleOffsets(2, 25, 17.5, 2.5);
    vbi.physicalAxle = 0;
    vbi.physicalAxles = 4;
    vbi.train = train;
    vbi.load = LoadKind::MovingForce;
    vbi.force = PlantParams{}.car.axleWeight(vbi.gravity);
    vbi.axleLoad = 142245;
    vbi.trainVehicle = PlantParams{}.vehicle;  // train.vehicle copy
    return vbi;
}

}  // namespace

// One car on one span: the standard model (monolithic RK4, 10 substeps)
// against the ODE above (RK4, 0.1 ms). Stated 1e-5 of the peak midspan
// deflection and 1e-3 of the peak numerical car-body acceleration (measured
// 6e-12 m, 5e-9 of the peak, and 2e-7 m/s^2, 7e-6 of it: the same RK4 steps
// but where an axle enters or leaves the span, there the model splits its
// step and the ODE here steps across the kink).
TEST(TrainVehicles, OneCarOnOneSpanMatchesAnIndependentOde) {
    const TimeSeries ts = vbiRun(
        "--controller standard --engine reference --reference.substeps 10 --train vehicles"
        " --train.cars 1 --train.vehicle copy --load moving-force --load.force 0"
        " --bridge.spans 66 --bridge.modes 10 --bridge.damping_ratio 0.02",
        "onecar");
    const auto t = ts.get("t"), w = ts.get("midspan_1"), acc = ts.get("a_train_carbody_max");
    const OneCarOneSpan ode;
    std::vector<double> expected, expectedAcc;
    ode.run(t, expected, expectedAcc);
    // up to three Tab. 1 vehicles on the span at once: above one's static deflection
    EXPECT_GT(peakOf(expected), 1.5 * 5370.75 * 9.81 * std::pow(66.0, 3) / (48 * 1.1e12));
    EXPECT_LT(maxAbsDiff(w, expected), 1e-5 * peakOf(expected));
    EXPECT_GT(peakOf(expectedAcc), 0.0);
    EXPECT_LT(maxAbsDiff(acc, expectedAcc), 1e-3 * peakOf(expectedAcc));
}

// The train behind the car (train = vehicles, hand-built VbiParams: the
// config still refuses train with the car): the car's four axles massless
// moving forces (load = moving-force: each load.force = its static load W), the second car's four
// axles Tab. 1 quarter vehicles, on the Simbody standard model (the
// BridgeCoupling's chains as Z states) against the ODE above with the same
// vehicles and loads. Stated 1e-6 of the peak midspan deflection and 1e-4
// of the peak car-body acceleration of the vehicles (integrator accuracy
// 1e-9 against RK4 at 0.1 ms; measured 9e-9 and 2.3e-5).
TEST(TrainBehindTheCar, VehiclesMatchAnIndependentOde) {
    const int samples =
        int((10 + 45 + 66) / (350 / 3.6) * 1000) + 200;  // until the last axle has left, + 0.2 s
    const StandardRun r = simbodyCarStandard(carAtTheHead(TrainKind::Vehicles), samples);
    OneCarOneSpan ode;
    ode.d = {25, 27.5, 42.5, 45};
    ode.dl = {0, 2.5, 17.5, 20};
    ode.loads.assign(4, PlantParams{}.car.axleWeight(9.81));
    std::vector<double> expected, expectedAcc;
    ode.run(r.t, expected, expectedAcc);
    // the car's loads and three or four vehicles on the span: above one vehicle's static deflection
    EXPECT_GT(peakOf(expected), 2.0 * 5370.75 * 9.81 * std::pow(66.0, 3) / (48 * 1.1e12));
    EXPECT_LT(maxAbsDiff(r.midspan, expected), 1e-6 * peakOf(expected));
    EXPECT_GT(peakOf(expectedAcc), 0.0);
    EXPECT_LT(maxAbsDiff(r.trainAcc, expectedAcc), 1e-4 * peakOf(expectedAcc));
    EXPECT_GT(peakOf(r.carbody), 1e-5);  // the car rides the deflected track
}

// The constant train behind the car (train = constant, hand-built
// VbiParams): with load = moving-force every load is constant, so the
// midspan is linear in them: the Simbody standard model's midspan equals
// the sum of the ODE's for the car's four static loads W alone and for the
// second car's four 142245 N axle loads alone. Stated 1e-6 of the peak
// (measured 4e-9).
TEST(TrainBehindTheCar, ConstantLoadsGiveTheSumOfTheirMidspans) {
    const int samples = int((10 + 45 + 66) / (350 / 3.6) * 1000) + 200;
    const StandardRun r = simbodyCarStandard(carAtTheHead(TrainKind::Constant), samples);
    std::vector<double> sum(r.t.size(), 0.0);
    for (const auto& [offsets, P] :
         {std::pair<std::vector<double>, double>{{0, 2.5, 17.5, 20}, PlantParams{}.car.axleWeight(9.81)},
          std::pair<std::vector<double>, double>{{25, 27.5, 42.5, 45}, 142245.0}}) {
        OneCarOneSpan ode;
        ode.d.clear();
        ode.dl = offsets;
        ode.loads.assign(4, P);
        std::vector<double> w, acc;
        ode.run(r.t, w, acc);
        for (size_t k = 0; k < w.size(); ++k) sum[k] += w[k];
    }
    EXPECT_GT(peakOf(sum), 4 * 142245.0 * std::pow(66.0, 3) / (48 * 1.1e12) * 0.5);
    EXPECT_LT(maxAbsDiff(r.midspan, sum), 1e-6 * peakOf(sum));
    EXPECT_GT(peakOf(r.carbody), 1e-5);
}

// The RTHS substructure's staggered coupling of the numerical vehicles
// (VbiSubstructure.h) against the exact coupling of the standard model:
// the physical axle a moving force (controller none: the bridge and the
// numerical vehicles alone). Stated 5e-5 of the peak midspan deflection at
// 1 kHz (measured 7e-6) and converging with the sample rate (measured 2.6e-6
// at 2 kHz).
TEST(TrainVehicles, StaggeredCouplingMatchesTheExactCoupling) {
    double err[2];
    int i = 0;
    for (const char* rate : {"1000", "2000"}) {
        const std::string common = std::string(
                                       "--train vehicles --load moving-force --sensors.noise off --engine "
                                       "reference --reference.substeps 10 --control.rate_hz ") +
                                   rate;
        const TimeSeries rths = vbiRun(common + " --controller none", "stag_none");
        const TimeSeries exact = vbiRun(common + " --controller standard", "stag_std");
        ASSERT_EQ(rths.rows(), exact.rows());
        err[i++] = midspanError(rths, exact, 3);
    }
    EXPECT_LT(err[0], 5e-5);
    EXPECT_LT(err[1], 0.6 * err[0]);
}

// The ideal table with the sampled RTHS substructure (standard-sampled)
// against the continuously coupled standard model, with the numerical
// vehicles: the sampling adds little (measured 0.001 %, constant loads
// 0.0006 %); drc at 350 km/h keeps the wheel set within a few % of the
// standard model (measured 2.76 %), at most 3/4 of outer's (7.17 %).
TEST(TrainVehicles, RthsWithVehiclesAgainstTheStandardModel) {
    std::string m;
    vbiRun("--engine reference --compare-standard --controller standard-sampled --train vehicles", "ss", &m);
    EXPECT_LT(jsonNumber(m, "wheelset_nrms_error_percent"), 0.05);
    EXPECT_GT(jsonNumber(m, "max_train_carbody_acceleration_m_s2"), 0.0);
    double nrms[2];
    int i = 0;
    for (const char* controller : {"drc", "outer"}) {
        vbiRun(
            std::string("--engine reference --compare-standard --train vehicles --controller ") + controller,
            controller, &m);
        nrms[i++] = jsonNumber(m, "wheelset_nrms_error_percent");
    }
    EXPECT_LT(nrms[0], 5.0);
    EXPECT_LE(nrms[0], 0.75 * nrms[1]);
}

// The irregularity under the axles by angle addition (one cos/sin per cosine
// and time) against TrackIrregularity::profile at every axle's own position.
TEST(TrainVehicles, AxleIrregularityEqualsTheProfileAtEachAxle) {
    TrackIrregularityParams p;
    p.kind = IrregularityKind::GermanHigh;
    const TrackIrregularity irregularity(p);
    const std::vector<double> d = trainAxleOffsets(8, 25, 17.5, 2.5);
    const AxleIrregularity axles(irregularity, d);
    Eigen::VectorXd z(d.size()), dz(d.size()), ddz(d.size()), h(d.size());
    for (double front : {-10.0, 3.7, 150.0, 391.2}) {
        axles.profile(front, z, dz, ddz);
        axles.heights(front, h);
        for (size_t i = 0; i < d.size(); ++i) {
            double z0, dz0, ddz0;
            irregularity.profile(front - d[i], z0, dz0, ddz0);
            EXPECT_NEAR(z[long(i)], z0, 1e-13);
            EXPECT_EQ(h[long(i)], z[long(i)]);
            EXPECT_NEAR(dz[long(i)], dz0, 1e-12);
            EXPECT_NEAR(ddz[long(i)], ddz0, 1e-11);
        }
        EXPECT_GT(z.cwiseAbs().maxCoeff(), 1e-4);  // a real profile (german-high: mm)
    }
}
