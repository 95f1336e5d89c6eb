#include "CarEngines.h"

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "SimbodyCarPlant.h"
#include "SimbodyCarStandardPlant.h"
#include "SimbodyLoop.h"
#include "bridge/CarStandardModel.h"
#include "bridge/VbiSubstructure.h"
#include "models/CarReferenceModel.h"
#include "models/Specimen.h"
#include "models/Text.h"

namespace vrths {

namespace {

/// RK4 substeps for the bridge's highest mode (as the quarter vehicle's standard model).
long bridgeSubsteps(const ModalBridge& bridge, const EngineParams& engine) {
    double omegaMax = 0;
    for (double f : bridge.naturalFrequenciesHz()) omegaMax = std::max(omegaMax, 2 * M_PI * f);
    return std::max(engine.substeps, long(std::ceil(omegaMax * engine.samplePeriod() / 2.0)));
}

}  // namespace

EngineStats runSimbodyCarEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                long lastSample) {
    const auto start = EngineClock::now();
    EngineStats stats;
    stats.engine = "simbody";
    SimbodyCarPlant model(plant);
    runSimbodyLoop(
        model.updSystem(), [&model] { return model.makeInitialState(); }, engine, loop, lastSample,
        [&model](const SimTK::State& s) { return model.sample(s); },
        [&model](SimTK::State& s, const std::vector<double>& u) { model.setCommands(s, u); }, stats);
    stats.clampedEvaluations = model.clampedEvaluations();
    stats.wallSeconds = secondsSince(start);
    return stats;
}

EngineStats runCarReferenceEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                  long lastSample) {
    const auto start = EngineClock::now();
    EngineStats stats;
    stats.engine = "reference";
    const double Ts = engine.samplePeriod();
    CarReferenceModel model(plant);
    const int N = model.numTables();
    loop.reserveRows(lastSample + 1);
    std::vector<double> x(size_t(model.size()), 0.0), dx(size_t(model.size()), 0.0);
    std::vector<double> u(size_t(N), 0.0);  // commands held before the first sample
    PlantSample s;                          // one sample's storage, reused
    s.x_masses.resize(6);
    s.a_masses.resize(6);
    long k = 0;
    try {
        for (k = 0; k <= lastSample; ++k) {
            // A non-finite state shows in the sample and trips the loop's numerical.non_finite check.
            s.t = double(k) * Ts;
            model.derivative(x.data(), u.data(), dx.data());
            for (int j = 0; j < N; ++j) {
                TableSample t;
                t.x_table = x[size_t(12 + 3 * j)];
                t.v_table = x[size_t(13 + 3 * j)];
                t.a_table = dx[size_t(13 + 3 * j)];
                t.p_load = x[size_t(14 + 3 * j)];
                t.F_actuator = plant.tableParams(j).pistonArea * t.p_load;
                t.valveSaturated = model.valveClamped(x.data(), j, u[size_t(j)]);
                s.setTable(size_t(j), t);
            }
            for (int i = 0; i < 6; ++i) {
                s.x_masses[size_t(i)] = x[size_t(i)];
                s.a_masses[size_t(i)] = dx[size_t(6 + i)];
            }
            loop.onSample(k, s);
            u = loop.commands();
            if (loop.stopRequested()) break;
            if (k < lastSample) {
                stats.clampedEvaluations += model.advance(x.data(), u.data(), Ts, engine.substeps);
                stats.steps += engine.substeps;
            }
        }
    } catch (const std::exception& e) {
        loop.engineFailure(double(k) * Ts, "numerical.integrator", oneLine(e.what()));
    }
    finishFixedStepRun(loop, k, lastSample, Ts, stats);
    stats.wallSeconds = secondsSince(start);
    return stats;
}

EngineStats runCarStandardEngine(const EngineParams& engine, const PlantParams& plant,
                                 const StandardVbiSetup& setup, SampledLoop& loop, long lastSample) {
    const auto start = EngineClock::now();
    EngineStats stats;
    stats.engine = engine.engine;
    const double Ts = engine.samplePeriod();
    const ModalBridge bridge(setup.bridge, Ts);
    const TrackIrregularity irregularity(setup.irregularity);
    if (engine.engine == "simbody") {
        SimbodyCarStandardPlant model(plant, bridge, setup.vbi, irregularity);
        runSimbodyLoop(
            model.updSystem(), [&model] { return model.makeInitialState(); }, engine, loop, lastSample,
            [&model](const SimTK::State& s) { return model.sample(s); },
            [](SimTK::State&, const std::vector<double>&) {}, stats);
        stats.wallSeconds = secondsSince(start);
        return stats;
    }
    CarStandardModel model(bridge, setup.vbi, irregularity, plant);
    const long substeps = bridgeSubsteps(bridge, engine);
    const int n = model.numModes(), spans = bridge.numSpans();
    Eigen::VectorXd x = Eigen::VectorXd::Zero(model.size()), dx(model.size());
    long k = 0;
    try {
        for (k = 0; k <= lastSample; ++k) {
            const double t = double(k) * Ts;
            CarStandardModel::Outputs out;
            model.derivative(t, x, dx, &out);
            PlantSample s;
            s.t = t;
            for (int j = 0; j < model.numTables(); ++j) {
                TableSample tj;
                tj.x_table = out.tableX[size_t(j)];
                tj.v_table = out.tableV[size_t(j)];
                tj.a_table = out.tableA[size_t(j)];
                s.setTable(size_t(j), tj);
            }
            for (int i = 0; i < 6; ++i) s.x_masses.push_back(x[2 * n + i]);
            s.a_masses = out.carAcceleration;
            std::vector<double> mid;
            for (int j = 0; j < spans; ++j) mid.push_back(model.midspan(x, j));
            s.extras =
                carStandardExtras(setup.vbi.frontAt(t), out.axleLoad, out.axleTrack, out.irregularity, mid);
            loop.onSample(k, s);
            if (loop.stopRequested()) break;
            if (k < lastSample) {
                model.advance(t, x, Ts, substeps);
                stats.steps += substeps;
            }
        }
    } catch (const std::exception& e) {
        loop.engineFailure(double(k) * Ts, "numerical.integrator", oneLine(e.what()));
    }
    finishFixedStepRun(loop, k, lastSample, Ts, stats);
    stats.wallSeconds = secondsSince(start);
    return stats;
}

EngineStats runCarSampledStandardEngine(const EngineParams& engine, const PlantParams& plant,
                                        SampledLoop& loop, long lastSample) {
    const auto start = EngineClock::now();
    EngineStats stats;
    stats.engine = "reference";
    const double T = engine.samplePeriod();
    const int N = plant.numTables();
    const SpecimenMatrices m = carMatrices(plant.car);
    const Eigen::Matrix<double, 4, 6> E = carAxleBoxMap(plant.car);
    const Eigen::VectorXd invM = m.M.diagonal().cwiseInverse();
    std::vector<int> tableOf(4, 0);
    for (int j = 0; j < N; ++j)
        for (int i : wheelsetsOnTable(N, j)) tableOf[size_t(i)] = j;
    // The car on its platens moving at positions x and rates v (per table).
    const auto wheelsets = [&](const std::vector<double>& x, const std::vector<double>& v,
                               Eigen::Vector4d& zw, Eigen::Vector4d& zwd) {
        for (int i = 0; i < 4; ++i)
            zw[i] = x[size_t(tableOf[size_t(i)])], zwd[i] = v[size_t(tableOf[size_t(i)])];
    };
    const auto derivative = [&](const Eigen::VectorXd& s, const Eigen::Vector4d& zw,
                                const Eigen::Vector4d& zwd, Eigen::VectorXd& ds) {
        ds.head(6) = s.tail(6);
        ds.tail(6) = invM.asDiagonal() * (-m.C * s.tail(6) - m.K * s.head(6) + m.Kw * zw + m.Cw * zwd);
    };
    Eigen::VectorXd s = Eigen::VectorXd::Zero(12), ds(12), k1(12), k2(12), k3(12), k4(12), tmp(12);
    std::vector<double> y0(size_t(N), 0.0), y1 = y0, y2 = y0, vb = y0, vNext = y0, xs = y0;
    long k = 0;
    try {
        for (k = 0; k <= lastSample; ++k) {
            if (!s.allFinite())
                throw std::runtime_error("non-finite state at t = " + std::to_string(k * T) + " s");
            PlantSample p;
            p.t = double(k) * T;
            Eigen::Vector4d zw, zwd;
            wheelsets(y0, vb, zw, zwd);
            derivative(s, zw, zwd, ds);
            const Eigen::Vector4d F1 = plant.car.primaryStiffness * (zw - E * s.head(6)) +
                                       plant.car.primaryDamping * (zwd - E * s.tail(6));
            for (int j = 0; j < N; ++j) {
                TableSample t;
                t.x_table = y0[size_t(j)];
                t.v_table = vb[size_t(j)];
                t.a_table = k >= 2 ? (y0[size_t(j)] - 2 * y1[size_t(j)] + y2[size_t(j)]) / (T * T) : 0.0;
                double FL = 0;
                for (int i : wheelsetsOnTable(N, j)) FL += plant.car.wheelsetMass * t.a_table + F1[i];
                t.F_actuator = plant.table.platenMass * t.a_table + FL;
                p.setTable(size_t(j), t);
            }
            for (int i = 0; i < 6; ++i) {
                p.x_masses.push_back(s[i]);
                p.a_masses.push_back(ds[6 + i]);
            }
            loop.onSample(k, p);
            if (k == lastSample || loop.stopRequested()) break;
            // Each platen moves linearly to its target over the sample.
            const std::vector<double>& target = loop.commands();
            for (int j = 0; j < N; ++j) vNext[size_t(j)] = (target[size_t(j)] - y0[size_t(j)]) / T;
            const double h = T / double(engine.substeps);
            for (long q = 0; q < engine.substeps; ++q) {
                const auto at = [&](double tau, Eigen::Vector4d& x4, Eigen::Vector4d& v4) {
                    for (int j = 0; j < N; ++j) xs[size_t(j)] = y0[size_t(j)] + vNext[size_t(j)] * tau;
                    wheelsets(xs, vNext, x4, v4);
                };
                const double tau = double(q) * h;
                Eigen::Vector4d xa, va;
                at(tau, xa, va);
                derivative(s, xa, va, k1);
                at(tau + 0.5 * h, xa, va);
                tmp = s + 0.5 * h * k1;
                derivative(tmp, xa, va, k2);
                tmp = s + 0.5 * h * k2;
                derivative(tmp, xa, va, k3);
                at(tau + h, xa, va);
                tmp = s + h * k3;
                derivative(tmp, xa, va, k4);
                s += (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
            }
            stats.steps += engine.substeps;
            y2 = y1;
            y1 = y0;
            for (int j = 0; j < N; ++j) y0[size_t(j)] = target[size_t(j)];
            vb = vNext;
        }
    } catch (const std::exception& e) {
        stats.status = RunStatus::Failed;
        stats.message = e.what();
    }
    finishFixedStepRun(loop, k, lastSample, T, stats);
    stats.wallSeconds = secondsSince(start);
    return stats;
}

}  // namespace vrths
