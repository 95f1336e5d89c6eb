#include "SampledStandard.h"

#include <Eigen/Dense>
#include <stdexcept>

#include "CarEngines.h"
#include "EngineLoop.h"
#include "bridge/QuarterVehicleChain.h"

namespace vrths {

EngineStats runSampledStandardEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                     long lastSample) {
    if (plant.isCar()) return runCarSampledStandardEngine(engine, plant, loop, lastSample);
    const auto start = EngineClock::now();
    EngineStats stats;
    stats.engine = "reference";
    const double T = engine.samplePeriod();
    const int N = plant.numMasses();
    VehicleParams v = plant.vehicle;  // the chain on the table (none on a bare table)
    v.masses.resize(size_t(N));
    v.stiffnesses.resize(size_t(N));
    v.dampings.resize(size_t(N));
    Eigen::VectorXd s = Eigen::VectorXd::Zero(2 * N), ds(2 * N), k1(2 * N), k2(2 * N), k3(2 * N), k4(2 * N),
                    tmp(2 * N);
    double y0 = 0, y1 = 0, y2 = 0;  // wheel at t_k, t_k-1, t_k-2
    double vb = 0;                  // wheel velocity of the interval ending at t_k
    long k = 0;
    try {
        for (k = 0; k <= lastSample; ++k) {
            if (!s.allFinite())
                throw std::runtime_error("non-finite state at t = " + std::to_string(k * T) + " s");
            PlantSample p;
            p.t = double(k) * T;
            p.x_table = y0;
            p.v_table = vb;
            p.a_table = k >= 2 ? (y0 - 2 * y1 + y2) / (T * T) : 0.0;
            sprungChainDerivative(v, y0, vb, s, ds);
            for (int i = 0; i < N; ++i) {
                p.x_masses.push_back(s[2 * i]);
                p.a_masses.push_back(ds[2 * i + 1]);
            }
            const double target = loop.onSample(k, p);
            if (k == lastSample || loop.stopRequested()) break;
            // Advance the chain with the wheel moving linearly to the target.
            const double vNext = (target - y0) / T, h = T / double(engine.substeps);
            for (long j = 0; j < engine.substeps; ++j)
                advanceSprungChain(v, y0 + vNext * double(j) * h, vNext, h, s, k1, k2, k3, k4, tmp);
            stats.steps += engine.substeps;
            y2 = y1;
            y1 = y0;
            y0 = target;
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
