#pragma once
// SampledLoop: the engine-independent part of the sampled control loop.
// At each sample instant t_k = k*T_s an engine (Simbody or the Eigen
// reference) hands over the true plant quantities (PlantSample); the loop
//   1. turns them into sensor readings y[k] (adding seeded Gaussian noise
//      when sensors.noise = on),
//   2. asks the reference source for x_r[k] (it may use y[k], e.g. the
//      bridge substructure takes F_I from measured accelerations),
//   3. asks the controller for u[k],
//   4. records one time-series row,
// and returns u[k], which the engine holds until t_{k+1} (zero-order hold).
// The engines own the timing; this class owns what happens at a sample.

#include "Controller.h"
#include "models/TimeSeries.h"

#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

namespace vrths {

/// True plant quantities at a sample instant, read by an engine.
struct PlantSample {
    double t = 0;
    double x_table = 0, v_table = 0, a_table = 0;  // platen [m, m/s, m/s^2]
    double p_load = 0;                              // load pressure p_L [Pa]
    double F_actuator = 0;                          // A_p*p_L [N]
    std::vector<double> x_masses, a_masses;         // sprung masses, wheel upward
    bool valveSaturated = false;                    // sqrt argument <= 0 now
    /// Further named plant quantities an engine reports (recorded as columns).
    std::vector<std::pair<std::string, double>> extras;
};

/// Source of the reference x_r[k] sent to the table controller.
class ReferenceSource {
public:
    virtual ~ReferenceSource() = default;
    virtual double reference(long k, double t, const Measurement& y) = 0;
    /// Named signals of the last reference() call (recorded as columns).
    virtual std::vector<std::pair<std::string, double>> signals() const { return {}; }
};

/// A reference that is a known function of time (the chirp).
class TimeFunctionReference : public ReferenceSource {
public:
    explicit TimeFunctionReference(std::function<double(double)> f) : m_f(std::move(f)) {}
    double reference(long, double t, const Measurement&) override { return m_f(t); }
private:
    std::function<double(double)> m_f;
};

/// Sensors: platen LVDT, platen accelerometer, actuator load cell, one
/// accelerometer per sprung mass; zero-mean Gaussian noise when enabled.
class SensorModel {
public:
    SensorModel(const SensorParams& params, unsigned long seed);
    Measurement measure(const PlantSample& s);
private:
    SensorParams m_p;
    std::mt19937_64 m_rng;
    std::normal_distribution<double> m_normal{0.0, 1.0};
};

class SampledLoop {
public:
    SampledLoop(Controller& controller, ReferenceSource& reference, const SensorParams& sensors,
                unsigned long seed, std::vector<std::string> massNames);

    /// Runs sample k on the true plant quantities s; returns u[k] to hold.
    double onSample(long k, const PlantSample& s);

    const TimeSeries& series() const { return m_series; }
    long samples() const { return long(m_series.rows()); }
    long valveSaturatedSamples() const { return m_saturated; }
    /// Called after every sample with (k, t); used for progress display.
    std::function<void(long, double)> progress;

private:
    void makeColumns(const PlantSample& s);
    Controller& m_controller;
    ReferenceSource& m_reference;
    SensorModel m_sensors;
    std::vector<std::string> m_massNames;
    TimeSeries m_series;
    std::vector<double> m_row;
    long m_saturated = 0;
};

}  // namespace vrths
