// Compiled once in the core: parsing and naming modes builds strings and is not on a hot path;
// the constexpr bit queries stay in the header.
#include "legged_nmpc/ocp/gait/contact_flags.h"

#include <optional>
#include <stdexcept>
#include <string>

namespace legged_nmpc {

std::optional<ContactFlags> ContactFlags::tryParse(const std::string& name) {
  if (name == "STANCE") return stance();
  if (name == "FLY") return fly();
  ContactFlags flags;
  int next_leg = 0;  // legs must appear in leg order, which also rules out repetitions
  std::size_t begin = 0;
  while (begin <= name.size()) {
    std::size_t end = name.find('_', begin);
    if (end == std::string::npos) end = name.size();
    const std::string part = name.substr(begin, end - begin);
    int leg = next_leg;
    while (leg < kNumLegs && part != kLegNames[leg]) ++leg;
    if (leg == kNumLegs) return std::nullopt;
    flags.setContact(leg, true);
    next_leg = leg + 1;
    begin = end + 1;
  }
  if (flags == stance()) return std::nullopt;
  return flags;
}

ContactFlags ContactFlags::parse(const std::string& name) {
  const std::optional<ContactFlags> flags = tryParse(name);
  if (!flags) {
    throw std::invalid_argument(
        "unknown mode name '" + name +
        "'; hint: write the feet IN CONTACT in leg order LF, RF, LH, RH joined by '_' "
        "(e.g. LF_RH), STANCE for all four, FLY for none");
  }
  return *flags;
}

std::string ContactFlags::name() const {
  if (*this == stance()) return "STANCE";
  if (*this == fly()) return "FLY";
  std::string out;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    if (!inContact(leg)) continue;
    if (!out.empty()) out += '_';
    out += kLegNames[leg];
  }
  return out;
}

}  // namespace legged_nmpc
