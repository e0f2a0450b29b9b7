#include "legged_nmpc/ocp/gait/gait.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "legged_nmpc/common/config.h"

namespace legged_nmpc {
namespace {

const std::string kGaitsYaml = std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/gaits.yaml";

std::vector<std::string> modeNames(const Gait& gait) {
  std::vector<std::string> out;
  for (const ContactFlags& mode : gait.modes()) out.push_back(mode.name());
  return out;
}

// Writes @p text to a file in the build tree, loads it as a gait library and returns the
// ConfigError message (a failure if it loads).
std::string loadError(const std::string& file_name, const std::string& text) {
  const std::string path = std::string(LEGGED_NMPC_BINARY_DIR) + "/" + file_name;
  {
    std::ofstream out(path);
    out << text;
  }
  try {
    loadGaitLibrary(path);
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << "message does not name the file: " << msg;
    return msg;
  }
  ADD_FAILURE() << file_name << " loaded, expected a ConfigError";
  return "";
}

TEST(GaitLibrary, LoadsAllTwelveTemplatesInFileOrder) {
  const GaitLibrary library = loadGaitLibrary(kGaitsYaml);
  EXPECT_EQ(library.names(),
            (std::vector<std::string>{"stance", "trot", "standing_trot", "flying_trot", "pace",
                                      "standing_pace", "dynamic_walk", "static_walk", "amble",
                                      "lindyhop", "skipping", "pawup"}));
}

TEST(GaitLibrary, CycleDurationsMatchTheReference) {
  const GaitLibrary library = loadGaitLibrary(kGaitsYaml);
  const std::map<std::string, double> expected = {
      {"stance", 0.5},        {"trot", 0.7},        {"standing_trot", 0.7},
      {"flying_trot", 0.6},   {"pace", 0.6},        {"standing_pace", 0.7},
      {"dynamic_walk", 1.0},  {"static_walk", 1.2}, {"amble", 0.8},
      {"lindyhop", 2.7},      {"skipping", 1.2},    {"pawup", 2.0}};
  ASSERT_EQ(library.size(), static_cast<int>(expected.size()));
  for (const auto& [name, duration] : expected) {
    EXPECT_DOUBLE_EQ(library.at(name).duration(), duration) << name;
  }
  EXPECT_DOUBLE_EQ(library.maxDuration(), 2.7);
}

TEST(GaitLibrary, ModeSequencesAndTimesMatchTheReference) {
  const GaitLibrary library = loadGaitLibrary(kGaitsYaml);
  EXPECT_EQ(modeNames(library.at("stance")), (std::vector<std::string>{"STANCE"}));
  EXPECT_EQ(library.at("stance").switching_times(), (std::vector<double>{0.0, 0.5}));

  EXPECT_EQ(modeNames(library.at("trot")), (std::vector<std::string>{"LF_RH", "RF_LH"}));
  EXPECT_EQ(library.at("trot").switching_times(), (std::vector<double>{0.0, 0.35, 0.70}));

  EXPECT_EQ(modeNames(library.at("flying_trot")),
            (std::vector<std::string>{"LF_RH", "FLY", "RF_LH", "FLY"}));
  EXPECT_EQ(library.at("flying_trot").switching_times(),
            (std::vector<double>{0.0, 0.27, 0.30, 0.57, 0.60}));

  EXPECT_EQ(modeNames(library.at("pace")),
            (std::vector<std::string>{"LF_LH", "FLY", "RF_RH", "FLY"}));
  EXPECT_EQ(library.at("pace").switching_times(),
            (std::vector<double>{0.0, 0.28, 0.30, 0.58, 0.60}));

  EXPECT_EQ(modeNames(library.at("dynamic_walk")),
            (std::vector<std::string>{"LF_RF_RH", "RF_RH", "RF_LH_RH", "LF_RF_LH", "LF_LH",
                                      "LF_LH_RH"}));
  EXPECT_EQ(library.at("dynamic_walk").switching_times(),
            (std::vector<double>{0.0, 0.2, 0.3, 0.5, 0.7, 0.8, 1.0}));

  EXPECT_EQ(modeNames(library.at("static_walk")),
            (std::vector<std::string>{"LF_RF_RH", "RF_LH_RH", "LF_RF_LH", "LF_LH_RH"}));

  EXPECT_EQ(modeNames(library.at("amble")),
            (std::vector<std::string>{"RF_LH", "LF_LH", "LF_RH", "RF_RH"}));
  EXPECT_EQ(library.at("amble").switching_times(),
            (std::vector<double>{0.0, 0.15, 0.40, 0.55, 0.80}));

  EXPECT_EQ(modeNames(library.at("lindyhop")),
            (std::vector<std::string>{"LF_RH", "STANCE", "RF_LH", "STANCE", "LF_LH", "RF_RH",
                                      "LF_LH", "STANCE", "RF_RH", "LF_LH", "RF_RH", "STANCE"}));
  EXPECT_EQ(library.at("lindyhop").switching_times(),
            (std::vector<double>{0.00, 0.35, 0.45, 0.80, 0.90, 1.125, 1.35, 1.70, 1.80, 2.025,
                                 2.25, 2.60, 2.70}));

  EXPECT_EQ(modeNames(library.at("skipping")),
            (std::vector<std::string>{"LF_RH", "FLY", "LF_RH", "FLY", "RF_LH", "FLY", "RF_LH",
                                      "FLY"}));
  EXPECT_EQ(modeNames(library.at("standing_trot")),
            (std::vector<std::string>{"LF_RH", "STANCE", "RF_LH", "STANCE"}));
  EXPECT_EQ(modeNames(library.at("standing_pace")),
            (std::vector<std::string>{"LF_LH", "STANCE", "RF_RH", "STANCE"}));
  EXPECT_EQ(modeNames(library.at("pawup")), (std::vector<std::string>{"RF_LH_RH"}));
}

TEST(GaitLibrary, LegChangesTellConstantLegsApart) {
  const GaitLibrary library = loadGaitLibrary(kGaitsYaml);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_FALSE(library.at("stance").legChanges(leg));
    EXPECT_TRUE(library.at("trot").legChanges(leg));
    EXPECT_FALSE(library.at("pawup").legChanges(leg));
  }
}

TEST(GaitLibrary, ModeIndexAtPhaseIsRightContinuous) {
  const Gait& trot = loadGaitLibrary(kGaitsYaml).at("trot");
  EXPECT_EQ(trot.modeIndexAtPhase(0.0), 0);
  EXPECT_EQ(trot.modeIndexAtPhase(0.3499), 0);
  EXPECT_EQ(trot.modeIndexAtPhase(0.35), 1);
  EXPECT_EQ(trot.modeIndexAtPhase(0.69), 1);
}

TEST(GaitLibrary, UnknownGaitListsTheKnownOnes) {
  const GaitLibrary library = loadGaitLibrary(kGaitsYaml);
  try {
    library.at("gallop");
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("unknown gait 'gallop'"), std::string::npos) << msg;
    EXPECT_NE(msg.find("stance, trot, standing_trot"), std::string::npos) << msg;
    EXPECT_NE(msg.find("pawup"), std::string::npos) << msg;
  }
}

TEST(GaitLibrary, DuplicateGaitIsRejected) {
  GaitLibrary library;
  library.add(Gait("trot", {ContactFlags::stance()}, {0.0, 1.0}));
  EXPECT_THROW(library.add(Gait("trot", {ContactFlags::stance()}, {0.0, 2.0})),
               std::invalid_argument);
}

TEST(GaitLibrary, BadFilesNameFileAndKey) {
  std::string msg = loadError("gaits_unknown_key.yaml", R"(
gaits:
  trot:
    modes: [LF_RH, RF_LH]
    switching_times: [0.0, 0.35, 0.70]
    period: 0.7
)");
  EXPECT_NE(msg.find("key 'gaits.trot.period': unknown key"), std::string::npos) << msg;

  msg = loadError("gaits_missing_key.yaml", R"(
gaits:
  trot:
    modes: [LF_RH, RF_LH]
)");
  EXPECT_NE(msg.find("key 'gaits.trot.switching_times': missing"), std::string::npos) << msg;

  msg = loadError("gaits_unknown_mode.yaml", R"(
gaits:
  trot:
    modes: [LF_RH, RH_LF]
    switching_times: [0.0, 0.35, 0.70]
)");
  EXPECT_NE(msg.find("key 'gaits.trot.modes[1]'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'RH_LF'"), std::string::npos) << msg;

  msg = loadError("gaits_non_increasing.yaml", R"(
gaits:
  trot:
    modes: [LF_RH, RF_LH]
    switching_times: [0.0, 0.35, 0.35]
)");
  EXPECT_NE(msg.find("key 'gaits.trot.switching_times'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("strictly increasing"), std::string::npos) << msg;

  msg = loadError("gaits_count_mismatch.yaml", R"(
gaits:
  trot:
    modes: [LF_RH, RF_LH]
    switching_times: [0.0, 0.70]
)");
  EXPECT_NE(msg.find("key 'gaits.trot.switching_times'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("2 modes need 3 switching times"), std::string::npos) << msg;

  msg = loadError("gaits_nonzero_start.yaml", R"(
gaits:
  trot:
    modes: [LF_RH, RF_LH]
    switching_times: [0.1, 0.35, 0.70]
)");
  EXPECT_NE(msg.find("key 'gaits.trot.switching_times'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("start at 0"), std::string::npos) << msg;

  msg = loadError("gaits_malformed_time.yaml", R"(
gaits:
  trot:
    modes: [LF_RH, RF_LH]
    switching_times: [0.0, fast, 0.70]
)");
  EXPECT_NE(msg.find("gaits.trot.switching_times"), std::string::npos) << msg;

  msg = loadError("gaits_top_level.yaml", R"(
gait:
  trot:
    modes: [LF_RH, RF_LH]
    switching_times: [0.0, 0.35, 0.70]
)");
  EXPECT_NE(msg.find("key 'gait': unknown key"), std::string::npos) << msg;

  msg = loadError("gaits_empty_modes.yaml", R"(
gaits:
  trot:
    modes: []
    switching_times: [0.0]
)");
  EXPECT_NE(msg.find("key 'gaits.trot.modes'"), std::string::npos) << msg;

  msg = loadError("gaits_not_a_map.yaml", R"(
gaits:
  trot: [LF_RH, RF_LH]
)");
  EXPECT_NE(msg.find("key 'gaits.trot'"), std::string::npos) << msg;
}

}  // namespace
}  // namespace legged_nmpc
