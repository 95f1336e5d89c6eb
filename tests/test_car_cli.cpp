// `vrths modes` and the car's keys on the command line: the JSON against
// the modes computed in process (models/Specimen.h), the published
// frequencies beside the default car's only, and bad input refused.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

#include "TestSupport.h"
#include "models/Json.h"
#include "models/Specimen.h"

namespace vrths {
namespace {

std::string tempPath(const std::string& name) {
    return (std::filesystem::temp_directory_path() /
            ("vrths_car_cli_" + std::to_string(::getpid()) + "_" + name))
        .string();
}

TEST(ModesCommand, JsonListsTheCarsModesBesideThePublishedOnes) {
    const std::string file = tempPath("modes.json");
    std::string out;
    ASSERT_EQ(test::runVrths("modes --specimen car --json " + file, nullptr, &out), 0);
    EXPECT_NE(out.find("body pitch"), std::string::npos) << out;
    const nlohmann::ordered_json j = readJsonFile(file);
    std::remove(file.c_str());
    EXPECT_EQ(j["specimen"], "car");
    ASSERT_EQ(j["modes"].size(), 6u);
    const std::vector<SpecimenMode> expected = carModes(CarParams());
    for (size_t i = 0; i < 6; ++i) {
        const auto& m = j["modes"][i];
        EXPECT_EQ(m["label"], expected[i].label);
        EXPECT_DOUBLE_EQ(m["frequency_hz"].get<double>(), expected[i].frequencyHz);
        EXPECT_DOUBLE_EQ(m["damping_ratio"].get<double>(), expected[i].dampingRatio);
        ASSERT_EQ(m["shape"].size(), 6u);
        EXPECT_DOUBLE_EQ(m["published_frequency_hz"].get<double>(),
                         publishedCarFrequencyHz(expected[i].label));
    }
    EXPECT_NE(j["source"].get<std::string>().find("10.1155/2014/304219"), std::string::npos);
}

TEST(ModesCommand, AnotherCarHasNoPublishedColumnAndOnIsTheQuarterVehicle) {
    const std::string file = tempPath("other.json");
    ASSERT_EQ(test::runVrths("modes --specimen car --car.body_mass 40000 --json " + file), 0);
    const nlohmann::ordered_json j = readJsonFile(file);
    std::remove(file.c_str());
    EXPECT_FALSE(j["modes"][0].contains("published_frequency_hz"));
    EXPECT_FALSE(j.contains("source"));
    std::string out;
    ASSERT_EQ(test::runVrths("modes --specimen on", nullptr, &out), 0);
    EXPECT_NE(out.find("carbody bounce"), std::string::npos) << out;
    EXPECT_NE(out.find("bogie bounce"), std::string::npos) << out;
}

TEST(ModesCommand, BadInputIsRefusedAndNothingIsWritten) {
    const std::string file = tempPath("bad.json");
    for (const std::string args : {"--specimen off", "--specimen train", "--specimen car --car.bogie_mass -1",
                                   "--specimen car --tables 3"}) {
        std::string err;
        EXPECT_EQ(test::runVrths("modes " + args + " --json " + file, &err), 2) << args;
        EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
        EXPECT_FALSE(std::filesystem::exists(file)) << args;
    }
}

}  // namespace
}  // namespace vrths
