#include "SampledStandard.h"

#include <Eigen/Dense>

#include <chrono>
#include <stdexcept>

namespace vrths {

namespace {

/// The sprung chain on a prescribed base (x_b(t) = xb0 + vb (t - t0)).
/// s = [x_0, v_0, x_1, v_1, ...] upward from static equilibrium.
void chainDerivative(const VehicleParams& v, int N, double xb, double vb, const Eigen::VectorXd& s,
                     Eigen::VectorXd& ds) {
    for (int i = 0; i < N; ++i) {
        const double xl = i == 0 ? xb : s[2 * (i - 1)], vl = i == 0 ? vb : s[2 * (i - 1) + 1];
        const double F = v.stiffnesses[size_t(i)] * (xl - s[2 * i]) + v.dampings[size_t(i)] * (vl - s[2 * i + 1]);
        if (i > 0) ds[2 * (i - 1) + 1] -= F / v.masses[size_t(i - 1)];
        ds[2 * i] = s[2 * i + 1];
        ds[2 * i + 1] = F / v.masses[size_t(i)];
    }
}

}  // namespace

EngineStats runSampledStandardEngine(const EngineParams& engine, const PlantParams& plant, SampledLoop& loop,
                                     long lastSample) {
    const auto start = std::chrono::steady_clock::now();
    EngineStats stats;
    stats.engine = "reference";
    const double T = engine.samplePeriod();
    const int N = plant.numMasses();
    const VehicleParams& v = plant.vehicle;
    Eigen::VectorXd s = Eigen::VectorXd::Zero(2 * N), ds(2 * N), k1(2 * N), k2(2 * N), k3(2 * N), k4(2 * N);
    double y0 = 0, y1 = 0, y2 = 0;  // wheel at t_k, t_k-1, t_k-2
    double vb = 0;                  // wheel velocity of the interval ending at t_k
    long k = 0;
    try {
        for (k = 0; k <= lastSample; ++k) {
            if (!s.allFinite()) throw std::runtime_error("non-finite state at t = " + std::to_string(k * T) + " s");
            PlantSample p;
            p.t = double(k) * T;
            p.x_table = y0;
            p.v_table = vb;
            p.a_table = k >= 2 ? (y0 - 2 * y1 + y2) / (T * T) : 0.0;
            chainDerivative(v, N, y0, vb, s, ds);
            for (int i = 0; i < N; ++i) {
                p.x_masses.push_back(s[2 * i]);
                p.a_masses.push_back(ds[2 * i + 1]);
            }
            const double target = loop.onSample(k, p);
            if (k == lastSample || loop.stopRequested()) break;
            // Advance the chain with the wheel moving linearly to the target.
            const double vNext = (target - y0) / T, h = T / double(engine.substeps);
            for (long j = 0; j < engine.substeps; ++j) {
                const double xb = y0 + vNext * double(j) * h;
                chainDerivative(v, N, xb, vNext, s, k1);
                chainDerivative(v, N, xb + 0.5 * h * vNext, vNext, s + 0.5 * h * k1, k2);
                chainDerivative(v, N, xb + 0.5 * h * vNext, vNext, s + 0.5 * h * k2, k3);
                chainDerivative(v, N, xb + h * vNext, vNext, s + h * k3, k4);
                s += (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
            }
            stats.steps += engine.substeps;
            y2 = y1;
            y1 = y0;
            y0 = target;
            vb = vNext;
        }
    } catch (const std::exception& e) {
        stats.status = "failed";
        stats.message = e.what();
    }
    loop.flushStream();
    stats.realizations = 4 * stats.steps;
    stats.simulatedTime = double(std::min(k, lastSample)) * T;
    stats.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

}  // namespace vrths
