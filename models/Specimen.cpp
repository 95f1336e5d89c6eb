#include "Specimen.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>

namespace vrths {

namespace {

constexpr double kTwoPi = 6.283185307179586476925;

/// The orthonormal bases of the joint eigenspaces of commuting involutions.
std::vector<Eigen::MatrixXd> jointEigenspaces(int n, const std::vector<Eigen::MatrixXd>& symmetries) {
    std::vector<Eigen::MatrixXd> spaces{Eigen::MatrixXd::Identity(n, n)};
    for (const Eigen::MatrixXd& P : symmetries) {
        std::vector<Eigen::MatrixXd> split;
        for (const Eigen::MatrixXd& B : spaces) {
            const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(B.transpose() * P * B);
            std::vector<int> plus, minus;
            for (int i = 0; i < eig.eigenvalues().size(); ++i)
                (eig.eigenvalues()[i] > 0 ? plus : minus).push_back(i);
            for (const auto* part : {&minus, &plus}) {
                if (part->empty()) continue;
                Eigen::MatrixXd b(n, int(part->size()));
                for (size_t c = 0; c < part->size(); ++c)
                    b.col(int(c)) = B * eig.eigenvectors().col((*part)[c]);
                split.push_back(b);
            }
        }
        spaces = std::move(split);
    }
    return spaces;
}

/// A damped eigenvalue of a subspace: a complex one (Im > 0; its conjugate
/// belongs to the same mode, weight 2) or a real one (weight 1), with its
/// displacement part.
struct Root {
    std::complex<double> lambda;
    Eigen::VectorXcd displacement;
    int weight = 1;
    int mode = -1;
};

/// The coordinate of x whose suspension-point displacement |x_i lever_i| is
/// the largest (the first of equals).
size_t largestPoint(const std::vector<double>& x, const std::vector<double>& lever) {
    size_t big = 0;
    for (size_t i = 1; i < x.size(); ++i)
        if (std::abs(x[i] * lever[i]) > std::abs(x[big] * lever[big])) big = i;
    return big;
}

/// Longitudinal position xi of each wheel set on the car, forward positive [m].
std::vector<double> carWheelsetPositions(const CarParams& car) {
    const double lc = car.halfBogieSpacing, lt = car.halfWheelbase;
    return {lc + lt, lc - lt, -lc + lt, -lc - lt};
}

}  // namespace

std::vector<double> carAxleOffsets(const CarParams& car) {
    const std::vector<double> xi = carWheelsetPositions(car);
    std::vector<double> d;
    for (double x : xi) d.push_back(xi[0] - x);
    return d;
}

std::vector<SpecimenMode> specimenModes(const SpecimenMatrices& m,
                                        const std::vector<Eigen::MatrixXd>& symmetries,
                                        const std::function<std::string(const std::vector<double>&)>& label) {
    const int n = int(m.M.rows());
    std::vector<SpecimenMode> modes;
    for (const Eigen::MatrixXd& B : jointEigenspaces(n, symmetries)) {
        const int d = int(B.cols());
        const Eigen::MatrixXd Ms = B.transpose() * m.M * B, Ks = B.transpose() * m.K * B,
                              Cs = B.transpose() * m.C * B;
        // Undamped: K phi = w^2 M phi (M-orthonormal phi).
        const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::MatrixXd> undamped(Ks, Ms);
        const Eigen::MatrixXd& Phi = undamped.eigenvectors();
        // Damped: the state matrix's eigenvalues, each given to the mode its
        // displacement correlates with best (mass-weighted), two per mode.
        Eigen::MatrixXd A = Eigen::MatrixXd::Zero(2 * d, 2 * d);
        A.topRightCorner(d, d).setIdentity();
        A.bottomLeftCorner(d, d) = -Ms.ldlt().solve(Ks);
        A.bottomRightCorner(d, d) = -Ms.ldlt().solve(Cs);
        const Eigen::EigenSolver<Eigen::MatrixXd> damped(A);
        std::vector<Root> roots;
        for (int i = 0; i < 2 * d; ++i) {
            const std::complex<double> l = damped.eigenvalues()[i];
            const bool real = std::abs(l.imag()) <= 1e-12 * std::abs(l);
            if (!real && l.imag() < 0) continue;
            roots.push_back({real ? std::complex<double>(l.real(), 0) : l,
                             damped.eigenvectors().col(i).head(d), real ? 1 : 2, -1});
        }
        struct Pair {
            double correlation;
            int root, mode;
        };
        std::vector<Pair> pairs;
        for (int r = 0; r < int(roots.size()); ++r)
            for (int k = 0; k < d; ++k) {
                const Eigen::VectorXcd& u = roots[size_t(r)].displacement;
                const Eigen::VectorXcd Mu = Ms.cast<std::complex<double>>() * u;
                const double num = std::norm(Phi.col(k).cast<std::complex<double>>().dot(Mu));
                pairs.push_back({num / std::abs(u.dot(Mu)), r, k});
            }
        std::stable_sort(pairs.begin(), pairs.end(),
                         [](const Pair& a, const Pair& b) { return a.correlation > b.correlation; });
        std::vector<int> taken(size_t(d), 0);
        for (const Pair& p : pairs) {
            Root& r = roots[size_t(p.root)];
            if (r.mode >= 0 || taken[size_t(p.mode)] + r.weight > 2) continue;
            r.mode = p.mode;
            taken[size_t(p.mode)] += r.weight;
        }
        for (int k = 0; k < d; ++k) {
            SpecimenMode mode;
            mode.frequencyHz = std::sqrt(std::max(0.0, undamped.eigenvalues()[k])) / kTwoPi;
            std::vector<std::complex<double>> own;
            for (const Root& r : roots)
                if (r.mode == k) own.push_back(r.lambda);
            if (own.size() == 1) {  // a complex pair
                mode.dampingRatio = -own[0].real() / std::abs(own[0]);
            } else if (own.size() == 2) {  // two real roots
                const double l1 = own[0].real(), l2 = own[1].real();
                mode.dampingRatio = -(l1 + l2) / (2 * std::sqrt(l1 * l2));
                mode.overdamped = true;
            } else {
                throw std::logic_error("specimenModes: the damped roots do not pair with the modes");
            }
            // The shape, scaled by its largest suspension-point displacement.
            const Eigen::VectorXd phi = B * Phi.col(k);
            mode.shape.assign(phi.data(), phi.data() + n);
            const size_t big = largestPoint(mode.shape, m.lever);
            const double scale = mode.shape[big] * m.lever[big];
            for (double& x : mode.shape) x /= scale;
            mode.label = label(mode.shape);
            modes.push_back(std::move(mode));
        }
    }
    std::stable_sort(modes.begin(), modes.end(), [](const SpecimenMode& a, const SpecimenMode& b) {
        return a.frequencyHz < b.frequencyHz;
    });
    return modes;
}

std::vector<SpecimenMode> carModes(const CarParams& car) {
    PlantParams plant;
    plant.specimen = SpecimenKind::Car;
    plant.car = car;
    const SpecimenMatrices m = specimenMatrices(describeSpecimen(plant));
    // The front-rear mirror xi -> -xi: z_c, -theta_c, bogies swapped with their pitch reversed.
    Eigen::MatrixXd mirror = Eigen::MatrixXd::Zero(6, 6);
    mirror(0, 0) = 1, mirror(1, 1) = -1;
    mirror(2, 4) = mirror(4, 2) = 1;
    mirror(3, 5) = mirror(5, 3) = -1;
    // Both bogies' pitch reversed (with the wheel sets fixed each bogie's
    // pitch is uncoupled from everything else).
    Eigen::MatrixXd pitch = Eigen::MatrixXd::Identity(6, 6);
    pitch(3, 3) = pitch(5, 5) = -1;
    const std::vector<double> lever = m.lever;
    return specimenModes(m, {mirror, pitch}, [lever](const std::vector<double>& s) {
        const size_t big = largestPoint(s, lever);
        if (big == 0) return std::string("body bounce");
        if (big == 1) return std::string("body pitch");
        const bool bounce = big == 2 || big == 4;
        const double a = bounce ? s[2] : s[3], b = bounce ? s[4] : s[5];
        return std::string(bounce ? "bogie bounce" : "bogie pitch") +
               (a * b > 0 ? ", in phase" : ", anti-phase");
    });
}

std::vector<SpecimenMode> quarterModes(const VehicleParams& vehicle) {
    PlantParams plant;
    plant.vehicle = vehicle;
    const std::vector<std::string> names = vehicle.massNames();
    return specimenModes(specimenMatrices(describeSpecimen(plant)), {},
                         [names](const std::vector<double>& s) {
                             return names[largestPoint(s, std::vector<double>(s.size(), 1.0))] + " bounce";
                         });
}

double publishedCarFrequencyHz(const std::string& label) {
    const auto starts = [&label](const char* p) { return label.rfind(p, 0) == 0; };
    if (starts("body bounce")) return 0.75;
    if (starts("body pitch")) return 0.84;
    if (starts("bogie bounce")) return 6.00;
    if (starts("bogie pitch")) return 7.10;
    return std::numeric_limits<double>::quiet_NaN();
}

int SpecimenDescription::numCoordinates() const { return bounceIndex(numBodies()); }

int SpecimenDescription::bounceIndex(int body) const {
    int n = 0;
    for (int b = 0; b < body; ++b) n += bodies[size_t(b)].pitches ? 2 : 1;
    return n;
}

int SpecimenDescription::pitchIndex(int body) const {
    return bodies[size_t(body)].pitches ? bounceIndex(body) + 1 : -1;
}

std::vector<int> SpecimenDescription::wheelsetsOnTable(int table) const {
    std::vector<int> on;
    for (int i = 0; i < numWheelsets(); ++i)
        if (wheelsets[size_t(i)].table == table) on.push_back(i);
    return on;
}

std::vector<double> SpecimenDescription::levers() const {
    std::vector<double> lever(size_t(numCoordinates()), 1.0);
    for (int b = 0; b < numBodies(); ++b) {
        const int p = pitchIndex(b);
        if (p < 0) continue;
        double arm = 0;
        for (const SpecimenElement& e : elements)
            for (const SpecimenPoint* pt : {&e.upper, &e.lower})
                if (pt->body == b) arm = std::max(arm, std::abs(pt->xi));
        lever[size_t(p)] = arm > 0 ? arm : 1.0;
    }
    return lever;
}

std::vector<std::string> SpecimenDescription::coordinateNames() const {
    std::vector<std::string> names;
    for (const SpecimenBody& b : bodies) {
        names.push_back("x_" + b.name);
        if (b.pitches) names.push_back("theta_" + b.name);
    }
    return names;
}

namespace {

SpecimenDescription describeQuarter(const VehicleParams& v) {
    SpecimenDescription d;
    d.kind = SpecimenKind::Quarter;
    d.tables = 1;
    const std::vector<std::string> names = v.massNames();
    double weight = v.wheelMass;
    for (size_t i = 0; i < v.masses.size(); ++i) {
        const int b = int(i);
        d.bodies.push_back({names[i], v.masses[i], 0.0, false, 0.0, b + 1});
        weight += v.masses[i];
        // suspension i between mass i-1 (the wheel set for i = 0) and mass i
        const SpecimenPoint below = i == 0 ? SpecimenPoint{-1, 0, 0.0} : SpecimenPoint{b - 1, -1, 0.0};
        d.elements.push_back(
            {"suspension_" + std::to_string(i + 1), {b, -1, 0.0}, below, v.stiffnesses[i], v.dampings[i]});
    }
    d.wheelsets.push_back({v.wheelMass, 0, 0.0, 0.0, weight});
    return d;
}

SpecimenDescription describeCar(const CarParams& car, int tables) {
    SpecimenDescription d;
    d.kind = SpecimenKind::Car;
    d.tables = tables;
    const double lc = car.halfBogieSpacing, lt = car.halfWheelbase;
    d.bodies.push_back({"carbody", car.bodyMass, car.bodyPitchInertia, true, 0.0, 2});
    d.bodies.push_back({"bogie_1", car.bogieMass, car.bogiePitchInertia, true, lc, 1});
    d.bodies.push_back({"bogie_2", car.bogieMass, car.bogiePitchInertia, true, -lc, 1});
    const std::vector<double> xi = carWheelsetPositions(car), offset = carAxleOffsets(car);
    for (int i = 0; i < 4; ++i)
        d.elements.push_back({"primary_" + std::to_string(i + 1),
                              {1 + i / 2, -1, i % 2 == 0 ? lt : -lt},
                              {-1, i, 0.0},
                              car.primaryStiffness,
                              car.primaryDamping});
    for (int j = 0; j < 2; ++j)
        d.elements.push_back({"secondary_" + std::to_string(j + 1),
                              {0, -1, j == 0 ? lc : -lc},
                              {1 + j, -1, 0.0},
                              car.secondaryStiffness,
                              car.secondaryDamping});
    // Wheel set i on table i * tables / 4: 4 tables one each, 2 one per bogie, 1 all four.
    const double weight = car.bodyMass / 4 + car.bogieMass / 2 + car.wheelsetMass;
    for (int i = 0; i < 4; ++i)
        d.wheelsets.push_back({car.wheelsetMass, i * tables / 4, offset[size_t(i)], xi[size_t(i)], weight});
    return d;
}

/// The RTHS benchmark's specimen: m_e rides the rod like a wheel set on its
/// platen, k_e and c_e hold that table to the ground.
SpecimenDescription describeSpring(const SpringParams& spring) {
    SpecimenDescription d;
    d.kind = SpecimenKind::Spring;
    d.tables = 1;
    d.wheelsets.push_back({spring.mass, 0, 0.0, 0.0, spring.mass});
    d.anchors.push_back({"spring", 0, spring.stiffness, spring.damping()});
    return d;
}

}  // namespace

SpecimenDescription describeSpecimen(const PlantParams& plant) {
    switch (plant.specimen) {
        case SpecimenKind::Quarter:
            return describeQuarter(plant.vehicle);
        case SpecimenKind::Car:
            return describeCar(plant.car, plant.tables);
        case SpecimenKind::Spring:
            return describeSpring(plant.spring);
        case SpecimenKind::Off:
            break;
    }
    return SpecimenDescription{};
}

SpecimenMatrices specimenMatrices(const SpecimenDescription& d) {
    const int n = d.numCoordinates(), w = d.numWheelsets();
    SpecimenMatrices m;
    m.M = Eigen::MatrixXd::Zero(n, n);
    for (int b = 0; b < d.numBodies(); ++b) {
        m.M(d.bounceIndex(b), d.bounceIndex(b)) = d.bodies[size_t(b)].mass;
        if (d.pitchIndex(b) >= 0) m.M(d.pitchIndex(b), d.pitchIndex(b)) = d.bodies[size_t(b)].pitchInertia;
    }
    // D = a^T q + g^T z_w for each element: a, g its rows of the maps.
    m.K = m.C = Eigen::MatrixXd::Zero(n, n);
    m.Kw = m.Cw = Eigen::MatrixXd::Zero(n, w);
    for (const SpecimenElement& e : d.elements) {
        Eigen::VectorXd a = Eigen::VectorXd::Zero(n), g = Eigen::VectorXd::Zero(w);
        const auto add = [&](const SpecimenPoint& p, double sign) {
            if (p.onWheelset()) {
                g[p.wheelset] += sign;
                return;
            }
            a[d.bounceIndex(p.body)] += sign;
            if (d.pitchIndex(p.body) >= 0) a[d.pitchIndex(p.body)] += sign * p.xi;
        };
        add(e.lower, 1.0);
        add(e.upper, -1.0);
        // Energy 1/2 k (a^T q + g^T z_w)^2: K += k a a^T, and the input term -k a g^T moves right.
        m.K += e.stiffness * a * a.transpose();
        m.C += e.damping * a * a.transpose();
        m.Kw -= e.stiffness * a * g.transpose();
        m.Cw -= e.damping * a * g.transpose();
    }
    m.coordinates = d.coordinateNames();
    m.lever = d.levers();
    return m;
}

}  // namespace vrths
