#include "VbiParams.h"

#include <algorithm>

#include "QuarterVehicleChain.h"

namespace vrths {

std::vector<ParamSpec> vbiParameterSpecs() {
    using T = ParamType;
    using C = ParamCheck;
    return {
        {"run.speed_kmh", T::Real, "350", "km/h", "train speed (the paper: 350 km/h)", C::Positive, {}},
        {"gravity",
         T::Real,
         "9.81",
         "m/s^2",
         "gravitational acceleration (enters F_I of Eq. 12 only)",
         C::NonNegative,
         {}},
        {"run.approach",
         T::Real,
         "10",
         "m",
         "the wheel starts this far before the first span, in static equilibrium (chosen)",
         C::NonNegative,
         {}},
        {"run.lead_out",
         T::Real,
         "1",
         "s",
         "run time after the wheel has left the last span (chosen)",
         C::NonNegative,
         {}},
        {"load",
         T::Choice,
         "quarter-vehicle",
         "-",
         "load on the bridge: the quarter vehicle (Eq. 12) or a moving constant force (validation)",
         C::None,
         {"quarter-vehicle", "moving-force"}},
        {"load.force",
         T::Real,
         "52687",
         "N",
         "moving constant force (chosen: the Tab. 1 vehicle's weight, 5370.75 kg x 9.81)",
         C::NonNegative,
         {}},
        {"train",
         T::Choice,
         "off",
         "-",
         "the full train: off (the quarter vehicle alone, the paper), constant (other axles as constant "
         "moving loads), vehicles (numerical quarter vehicles under the other axles, see train.vehicle)",
         C::None,
         {"off", "constant", "vehicles"}},
        {"train.cars", T::Int, "8", "-", "cars in the consist (CRH380A: 8)", C::Positive, {}},
        {"train.car_length",
         T::Real,
         "25",
         "m",
         "car length over couplers (CRH380A intermediate car)",
         C::Positive,
         {}},
        {"train.bogie_spacing", T::Real, "17.5", "m", "bogie centre distance (CRH380A)", C::Positive, {}},
        {"train.wheelbase", T::Real, "2.5", "m", "bogie wheelbase (CRH380A)", C::Positive, {}},
        {"train.axle_load",
         T::Real,
         "142245",
         "N",
         "every other axle's constant load (train = constant) or its numerical vehicle's static load "
         "(train = vehicles, train.vehicle = axle-load); 14.5 t x 9.81",
         C::NonNegative,
         {}},
        {"train.physical_axle",
         T::Int,
         "1",
         "-",
         "the axle (1 = the first) that carries the physical quarter vehicle",
         C::Positive,
         {}},
        {"train.vehicle",
         T::Choice,
         "axle-load",
         "-",
         "train = vehicles: the numerical quarter vehicles: axle-load (the vehicle.* chain with masses, "
         "stiffnesses and dampings scaled to the static load train.axle_load: same frequencies) or copy "
         "(the vehicle.* chain itself)",
         C::None,
         {"axle-load", "copy"}},
    };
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

VbiParams VbiParams::fromConfig(const Config& cfg) {
    VbiParams p;
    p.speed = cfg.getReal("run.speed_kmh") / 3.6;
    p.gravity = cfg.getReal("gravity");
    p.approach = cfg.getReal("run.approach");
    p.leadOut = cfg.getReal("run.lead_out");
    p.load = cfg.getString("load") == "moving-force" ? LoadKind::MovingForce : LoadKind::QuarterVehicle;
    p.force = cfg.getReal("load.force");
    const std::string train = cfg.getString("train");
    if (train == "constant" || train == "vehicles") {
        p.train = train == "constant" ? TrainKind::Constant : TrainKind::Vehicles;
        const long cars = cfg.getInt("train.cars");
        if (cars > 100) throw ConfigError("train.cars", cfg.getString("train.cars"), "at most 100 cars");
        const double length = cfg.getReal("train.car_length"), bogies = cfg.getReal("train.bogie_spacing"),
                     wheelbase = cfg.getReal("train.wheelbase");
        if (!(bogies + wheelbase <= length))
            throw ConfigError("train.bogie_spacing", cfg.getString("train.bogie_spacing"),
                              "bogie_spacing + wheelbase must not exceed car_length");
        p.axleOffsets = trainAxleOffsets(int(cars), length, bogies, wheelbase);
        const long axle = cfg.getInt("train.physical_axle");
        if (axle > long(p.axleOffsets.size()))
            throw ConfigError("train.physical_axle", cfg.getString("train.physical_axle"),
                              "the train has " + std::to_string(p.axleOffsets.size()) + " axles");
        p.physicalAxle = int(axle - 1);
        p.axleLoad = cfg.getReal("train.axle_load");
        if (p.train == TrainKind::Vehicles) {
            const VehicleParams physical = PlantParams::fromConfig(cfg).vehicle;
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
    }
    return p;
}

}  // namespace vrths
