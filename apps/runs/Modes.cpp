#include "Modes.h"

namespace vrths {

namespace {

PlantParams specimenOf(const Config& cfg) {
    const PlantParams plant = PlantParams::fromConfig(cfg);
    if (!plant.hasSpecimen())
        throw ConfigError("specimen", cfg.getString("specimen"),
                          "a bare table has no modes (quarter or car)");
    if (plant.specimen == SpecimenKind::Spring)
        throw ConfigError("specimen", cfg.getString("specimen"),
                          "the spring's one mass rides the rod: no modes with it held (quarter or car)");
    return plant;
}

std::vector<std::string> specimenCoordinatesOf(const PlantParams& plant) {
    if (!plant.isCar()) return describeSpecimen(plant).coordinateNames();
    // The car's bounces are z (docs/MODEL.md 14.1), the chain's masses x.
    return {"z_carbody", "theta_carbody", "z_bogie_1", "theta_bogie_1", "z_bogie_2", "theta_bogie_2"};
}

bool carIsPublished(const CarParams& c) {
    const CarParams d;
    return c.bodyMass == d.bodyMass && c.bodyPitchInertia == d.bodyPitchInertia &&
           c.bogieMass == d.bogieMass && c.bogiePitchInertia == d.bogiePitchInertia &&
           c.wheelsetMass == d.wheelsetMass && c.primaryStiffness == d.primaryStiffness &&
           c.primaryDamping == d.primaryDamping && c.secondaryStiffness == d.secondaryStiffness &&
           c.secondaryDamping == d.secondaryDamping && c.halfBogieSpacing == d.halfBogieSpacing &&
           c.halfWheelbase == d.halfWheelbase;
}

}  // namespace

std::vector<SpecimenMode> specimenModesOf(const Config& cfg) {
    const PlantParams plant = specimenOf(cfg);
    return plant.isCar() ? carModes(plant.car) : quarterModes(plant.vehicle);
}

JsonObject modesJson(const Config& cfg) {
    const PlantParams plant = specimenOf(cfg);
    const bool published = plant.isCar() && carIsPublished(plant.car);
    JsonObject j;
    j.set("specimen", plant.isCar() ? "car" : "quarter");
    j.set("coordinates", nlohmann::ordered_json(specimenCoordinatesOf(plant)));
    nlohmann::ordered_json modes = nlohmann::ordered_json::array();
    for (const SpecimenMode& m : specimenModesOf(cfg)) {
        nlohmann::ordered_json o;
        o["frequency_hz"] = m.frequencyHz;
        o["damping_ratio"] = m.dampingRatio;
        o["overdamped"] = m.overdamped;
        o["label"] = m.label;
        o["shape"] = m.shape;
        if (published) o["published_frequency_hz"] = publishedCarFrequencyHz(m.label);
        modes.push_back(o);
    }
    j.set("modes", modes);
    if (published)
        j.set("source",
              "Zeng Z.-P., Yu Z.-W., Zhao Y.-G., Xu W.-T., Chen L.-K., Lou P., Shock and Vibration 2014, "
              "Article ID 304219, Table 1 (trailer car), https://doi.org/10.1155/2014/304219");
    return j;
}

}  // namespace vrths
