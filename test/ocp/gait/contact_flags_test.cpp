#include "legged_nmpc/ocp/gait/contact_flags.h"

#include <gtest/gtest.h>

namespace legged_nmpc {
namespace {

TEST(ContactFlags, NamesRoundTripForAllSixteenModes) {
  for (int bits = 0; bits < 16; ++bits) {
    const ContactFlags flags = ContactFlags::fromBits(static_cast<std::uint8_t>(bits));
    EXPECT_EQ(ContactFlags::parse(flags.name()), flags) << flags.name();
  }
}

TEST(ContactFlags, ParsesTheReferenceNames) {
  const ContactFlags lf_rh = ContactFlags::parse("LF_RH");
  EXPECT_TRUE(lf_rh.inContact(0));
  EXPECT_FALSE(lf_rh.inContact(1));
  EXPECT_FALSE(lf_rh.inContact(2));
  EXPECT_TRUE(lf_rh.inContact(3));
  EXPECT_TRUE(lf_rh.inSwing(1));
  EXPECT_EQ(lf_rh.numStance(), 2);
  EXPECT_EQ(lf_rh.numSwing(), 2);

  const ContactFlags three = ContactFlags::parse("LF_RF_RH");
  EXPECT_EQ(three.toArray(), (std::array<bool, 4>{true, true, false, true}));
  EXPECT_EQ(three.numStance(), 3);
  EXPECT_EQ(ContactFlags::parse("STANCE"), ContactFlags::stance());
  EXPECT_EQ(ContactFlags::parse("FLY"), ContactFlags::fly());
  EXPECT_EQ(ContactFlags::stance().numStance(), 4);
  EXPECT_EQ(ContactFlags::fly().numStance(), 0);
  EXPECT_EQ(ContactFlags::stance().name(), "STANCE");
  EXPECT_EQ(ContactFlags::fly().name(), "FLY");
  EXPECT_EQ(ContactFlags(std::array<bool, 4>{false, true, true, false}).name(), "RF_LH");
}

TEST(ContactFlags, RejectsMalformedNames) {
  for (const char* bad : {"", "lf_rh", "RH_LF", "LF_LF", "LF_", "_LF", "LF__RH", "XX",
                          "LF_RF_LH_RH", "LF-RH"}) {
    EXPECT_FALSE(ContactFlags::tryParse(bad).has_value()) << "'" << bad << "'";
  }
  try {
    ContactFlags::parse("RH_LF");
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'RH_LF'"), std::string::npos) << e.what();
  }
}

TEST(ContactFlags, SetContactChangesOneLeg) {
  ContactFlags flags = ContactFlags::stance();
  flags.setContact(2, false);
  EXPECT_EQ(flags.name(), "LF_RF_RH");
  flags.setContact(2, true);
  EXPECT_EQ(flags, ContactFlags::stance());
  EXPECT_NE(flags, ContactFlags::fly());
}

}  // namespace
}  // namespace legged_nmpc
