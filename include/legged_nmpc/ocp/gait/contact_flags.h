#pragma once
/// @file contact_flags.h
/// Contact flags: which of the four feet are IN CONTACT (paper §2.3, the set C_j of a mode).
///
/// A mode of the switched system is identified with its contact flags. Leg index 0..3 =
/// LF, RF, LH, RH (docs/method_notes.md note 5, README.md "Conventions"). Names follow the reference toolbox's convention
/// (docs/method_notes.md, reference defaults): the feet in contact joined by '_' in leg order ("LF_RH", "LF_RF_RH"),
/// "STANCE" for all four, "FLY" for none.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "legged_nmpc/ocp/dynamics/state_input_layout.h"

namespace legged_nmpc {

/// Leg names in leg order (index 0..3).
inline constexpr std::array<const char*, kNumLegs> kLegNames = {"LF", "RF", "LH", "RH"};

/// The set of feet in contact, as a 4-bit mask (bit i = leg i in contact). Trivially
/// copyable, comparable, no allocation.
class ContactFlags {
 public:
  /// No foot in contact (FLY).
  constexpr ContactFlags() = default;
  /// From per-leg booleans in leg order (true = in contact).
  constexpr explicit ContactFlags(const std::array<bool, kNumLegs>& in_contact) {
    for (int leg = 0; leg < kNumLegs; ++leg) setContact(leg, in_contact[leg]);
  }

  /// All four feet in contact.
  static constexpr ContactFlags stance() { return fromBits(kAllBits); }
  /// No foot in contact.
  static constexpr ContactFlags fly() { return ContactFlags(); }
  /// From a bit mask (bit i = leg i in contact); bits above 3 are ignored.
  static constexpr ContactFlags fromBits(std::uint8_t bits) {
    ContactFlags flags;
    flags.bits_ = static_cast<std::uint8_t>(bits & kAllBits);
    return flags;
  }

  /// Parses a mode name ("STANCE", "FLY", or leg names in leg order joined by '_', e.g.
  /// "LF_RF_RH"). Returns nullopt for anything else: an unknown leg, a repeated leg, legs out
  /// of order, an empty part, or all four legs spelled out (write STANCE).
  static std::optional<ContactFlags> tryParse(const std::string& name);
  /// As tryParse, but throws std::invalid_argument naming the bad name.
  static ContactFlags parse(const std::string& name);

  /// Canonical name ("STANCE", "FLY", "LF_RH", ...); parse(name()) == *this.
  std::string name() const;

  /// True if foot @p leg (0..3) is in contact. No range check (hot path).
  constexpr bool inContact(int leg) const { return (bits_ >> leg) & 1u; }
  /// True if foot @p leg is in swing.
  constexpr bool inSwing(int leg) const { return !inContact(leg); }
  /// Sets foot @p leg (0..3) in contact or in swing.
  constexpr void setContact(int leg, bool in_contact) {
    const auto bit = static_cast<std::uint8_t>(1u << leg);
    bits_ = static_cast<std::uint8_t>(in_contact ? (bits_ | bit) : (bits_ & ~bit));
  }
  /// Number of feet in contact (n_stance, e.g. for the input reference m·g / n_stance).
  constexpr int numStance() const {
    int n = 0;
    for (int leg = 0; leg < kNumLegs; ++leg) n += inContact(leg) ? 1 : 0;
    return n;
  }
  /// Number of feet in swing.
  constexpr int numSwing() const { return kNumLegs - numStance(); }
  /// Per-leg booleans in leg order (true = in contact).
  constexpr std::array<bool, kNumLegs> toArray() const {
    std::array<bool, kNumLegs> out{};
    for (int leg = 0; leg < kNumLegs; ++leg) out[leg] = inContact(leg);
    return out;
  }
  /// The bit mask (bit i = leg i in contact).
  constexpr std::uint8_t bits() const { return bits_; }

  friend constexpr bool operator==(ContactFlags a, ContactFlags b) { return a.bits_ == b.bits_; }
  friend constexpr bool operator!=(ContactFlags a, ContactFlags b) { return a.bits_ != b.bits_; }

 private:
  static constexpr std::uint8_t kAllBits = (1u << kNumLegs) - 1u;
  std::uint8_t bits_ = 0;
};

}  // namespace legged_nmpc
