#include "VbiParams.h"

#include <algorithm>

#include "QuarterVehicleChain.h"
#include "models/Specimen.h"

namespace vrths {

namespace {

constexpr NamedValue<LoadKind> kLoads[] = {{LoadKind::QuarterVehicle, "quarter-vehicle"},
                                           {LoadKind::MovingForce, "moving-force"}};
constexpr NamedValue<TrainKind> kTrains[] = {
    {TrainKind::Off, "off"}, {TrainKind::Constant, "constant"}, {TrainKind::Vehicles, "vehicles"}};

}  // namespace

const ParamList<VbiParams>& VbiParams::params() {
    // The fields' defaults are their initializers (VbiParams.h), written
    // once. Declared only, read by fromConfig: the speed (km/h in the key,
    // m/s in the field), the consist's geometry (it becomes the axle offsets),
    // the physical axle (1-based in the key) and the numerical vehicles.
    using V = VbiParams;
    using P = ParamSpec;
    constexpr auto positive = ParamCheck::Positive, nonNegative = ParamCheck::NonNegative;
    static const auto list =
        ParamList<V>()
            .declare(P::real("run.speed_kmh", kDefaultSpeedKmh, "km/h", "train speed (the paper: 350 km/h)",
                             positive))
            .real("gravity", &V::gravity, "m/s^2", "gravitational acceleration (enters F_I of Eq. 12 only)",
                  nonNegative)
            .real("run.approach", &V::approach, "m",
                  "the wheel starts this far before the first span, in static equilibrium (chosen)",
                  nonNegative)
            .real("run.lead_out", &V::leadOut, "s",
                  "run time after the wheel has left the last span (chosen)", nonNegative)
            .choice(
                "load", &V::load, kLoads,
                "load on the bridge: the quarter vehicle (Eq. 12) or a moving constant force (validation)")
            .real("load.force", &V::force, "N",
                  "moving constant force (chosen: the Tab. 1 vehicle's weight, 5370.75 kg x 9.81)",
                  nonNegative)
            .choice("train", &V::train, kTrains,
                    "the full train: off (the quarter vehicle alone, the paper), constant (other axles as "
                    "constant "
                    "moving loads), vehicles (numerical quarter vehicles under the other axles, see "
                    "train.vehicle)")
            .declare(P::integer("train.cars", 8, "-", "cars in the consist (CRH380A: 8)", positive))
            .declare(P::real("train.car_length", 25.0, "m",
                             "car length over couplers (CRH380A intermediate car)", positive))
            .declare(P::real("train.bogie_spacing", 17.5, "m", "bogie centre distance (CRH380A)", positive))
            .declare(P::real("train.wheelbase", 2.5, "m", "bogie wheelbase (CRH380A)", positive))
            .real(
                "train.axle_load", &V::axleLoad, "N",
                "every other axle's constant load (train = constant) or its numerical vehicle's static load "
                "(train = vehicles, train.vehicle = axle-load); 14.5 t x 9.81",
                nonNegative)
            .declare(P::integer("train.physical_axle", V{}.physicalAxle + 1, "-",
                                "the axle (1 = the first) that carries the physical quarter vehicle",
                                positive))
            .declare(P::choice("train.vehicle", "axle-load", {"axle-load", "copy"},
                               "train = vehicles: the numerical quarter vehicles: axle-load (the vehicle.* "
                               "chain with masses, "
                               "stiffnesses and dampings scaled to the static load train.axle_load: same "
                               "frequencies) or copy "
                               "(the vehicle.* chain itself)"));
    return list;
}

std::vector<double> trainAxleOffsets(int cars, double carLength, double bogieSpacing, double wheelbase) {
    std::vector<double> behindFront;  // distance of each axle behind the train's front end [m]
    for (int c = 0; c < cars; ++c) {
        const double front = c * carLength;
        for (double bogie : {0.5 * (carLength - bogieSpacing), 0.5 * (carLength + bogieSpacing)})
            for (double axle : {-0.5 * wheelbase, 0.5 * wheelbase})
                behindFront.push_back(front + bogie + axle);
    }
    std::sort(behindFront.begin(), behindFront.end());
    std::vector<double> d;
    for (double x : behindFront) d.push_back(x - behindFront.front());
    return d;
}

namespace {

/// train = vehicles: the numerical quarter vehicles' parameters (train.vehicle).
VbiParams vehiclesOfTrain(VbiParams p, const Config& cfg, const PlantParams& plant) {
    if (p.train == TrainKind::Vehicles) {
        const VehicleParams physical = plant.vehicle;
        if (cfg.getString("train.vehicle") == "copy") {
            p.trainVehicle = physical;
        } else {
            const double weight = vehicleTotalMass(physical) * p.gravity;
            if (!(weight > 0))
                throw ConfigError("train.vehicle", cfg.getString("train.vehicle"),
                                  "axle-load scaling needs gravity > 0 (use copy)");
            if (!(p.axleLoad > 0))
                throw ConfigError("train.axle_load", cfg.getString("train.axle_load"),
                                  "must be > 0 for train = vehicles with train.vehicle = axle-load");
            p.trainVehicle = scaledVehicle(physical, p.axleLoad / weight);
        }
    }
    return p;
}

}  // namespace

VbiParams VbiParams::fromConfig(const Config& cfg) {
    VbiParams p = params().read(cfg);
    p.speed = cfg.getReal("run.speed_kmh") / 3.6;
    const PlantParams plant = PlantParams::fromConfig(cfg);
    if (plant.specimen == SpecimenKind::Spring)
        throw ConfigError(
            "specimen", cfg.getString("specimen"),
            "the spring (the RTHS benchmark's specimen) is no vehicle on the bridge: quarter, car "
            "or off");
    if (plant.isCar()) {
        // The car's four axles lead the consist; the first is the run's x_v.
        p.axleOffsets = carAxleOffsets(plant.car);
        p.physicalAxle = 0;
        p.physicalAxles = int(p.axleOffsets.size());
    }
    if (p.train != TrainKind::Off) {
        const long cars = cfg.getInt("train.cars");
        if (cars > 100) throw ConfigError("train.cars", cfg.getString("train.cars"), "at most 100 cars");
        const double length = cfg.getReal("train.car_length"), bogies = cfg.getReal("train.bogie_spacing"),
                     wheelbase = cfg.getReal("train.wheelbase");
        if (!(bogies + wheelbase <= length))
            throw ConfigError("train.bogie_spacing", cfg.getString("train.bogie_spacing"),
                              "bogie_spacing + wheelbase must not exceed car_length");
        const std::vector<double> consist = trainAxleOffsets(int(cars), length, bogies, wheelbase);
        if (plant.isCar()) {
            // The car is the consist's first car: its own four axles, then
            // the other cars' (train.* geometry) behind it.
            for (size_t i = p.axleOffsets.size(); i < consist.size(); ++i)
                p.axleOffsets.push_back(consist[i]);
            if (consist.size() > 4 && !(consist[4] > p.axleOffsets[3]))
                throw ConfigError(
                    "train.car_length", cfg.getString("train.car_length"),
                    "the second car's first axle must be behind the car's last (car.* geometry)");
        } else {
            p.axleOffsets = consist;
            const long axle = cfg.getInt("train.physical_axle");
            if (axle > long(p.axleOffsets.size()))
                throw ConfigError("train.physical_axle", cfg.getString("train.physical_axle"),
                                  "the train has " + std::to_string(p.axleOffsets.size()) + " axles");
            p.physicalAxle = int(axle - 1);
        }
    }
    return vehiclesOfTrain(p, cfg, plant);
}

}  // namespace vrths
