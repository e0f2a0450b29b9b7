#pragma once
/// @file gait.h
/// A gait template: one cycle of a periodic mode sequence (docs/method_notes.md, reference defaults: Gaits).
///
/// Mode k (the feet in contact) is active on the phase interval
/// [switching_times[k], switching_times[k+1]) of a cycle; switching_times[0] = 0 and the cycle
/// duration is switching_times.back(). Repeating the cycle gives the gait.

#include <array>
#include <string>
#include <vector>

#include "legged_nmpc/ocp/gait/contact_flags.h"

namespace legged_nmpc {

class ConfigNode;

/// One cycle of a periodic contact sequence. Immutable after construction.
class Gait {
 public:
  /// Validates and stores the cycle. Throws std::invalid_argument unless: @p modes is not
  /// empty, @p switching_times has modes.size() + 1 entries, switching_times[0] == 0 and the
  /// times are finite and strictly increasing.
  Gait(std::string name, std::vector<ContactFlags> modes, std::vector<double> switching_times);

  /// Name in the library ("trot", ...).
  const std::string& name() const { return name_; }
  /// Modes of one cycle (n).
  const std::vector<ContactFlags>& modes() const { return modes_; }
  /// Switching times of one cycle (n + 1), from 0 to duration() (s).
  const std::vector<double>& switching_times() const { return switching_times_; }
  /// Number of modes in a cycle (n).
  int numModes() const { return static_cast<int>(modes_.size()); }
  /// Cycle duration (s).
  double duration() const { return switching_times_.back(); }
  /// True if foot @p leg changes between contact and swing inside a cycle (false for a leg
  /// that stays in contact or in swing for the whole cycle, e.g. every leg in "stance").
  bool legChanges(int leg) const { return leg_changes_[leg]; }

  /// Index k of the mode active at @p phase ∈ [0, duration()) (right-continuous: at a
  /// switching time the new mode is active). Phases outside the range are clamped.
  int modeIndexAtPhase(double phase) const {
    int k = 0;
    while (k + 1 < numModes() && phase >= switching_times_[k + 1]) ++k;
    return k;
  }

 private:
  std::string name_;
  std::vector<ContactFlags> modes_;
  std::vector<double> switching_times_;
  std::array<bool, kNumLegs> leg_changes_{};
};

/// Named gaits, in the order they were added (file order).
class GaitLibrary {
 public:
  GaitLibrary() = default;

  /// Adds @p gait; throws std::invalid_argument if a gait of that name exists.
  void add(Gait gait);
  /// True if a gait called @p name exists.
  bool contains(const std::string& name) const { return indexOf(name) >= 0; }
  /// Index of gait @p name in gaits(), or -1.
  int indexOf(const std::string& name) const;
  /// The gait called @p name; throws std::invalid_argument listing the known gaits otherwise.
  const Gait& at(const std::string& name) const;
  /// All gaits, in file order.
  const std::vector<Gait>& gaits() const { return gaits_; }
  /// Names of all gaits, in file order.
  std::vector<std::string> names() const;
  /// The names, comma-separated (for error messages).
  std::string joinedNames() const;
  /// Number of gaits.
  int size() const { return static_cast<int>(gaits_.size()); }
  /// Longest cycle duration of all gaits (s); 0 for an empty library.
  double maxDuration() const;

 private:
  std::vector<Gait> gaits_;
};

/// Reads a gait library strictly from @p path. Format:
///
///     gaits:
///       trot:
///         modes: [LF_RH, RF_LH]               # feet IN CONTACT, see ContactFlags
///         switching_times: [0.0, 0.35, 0.70]  # one cycle, from 0; duration = last
///
/// Throws ConfigError (a std::invalid_argument) naming the file and the key for a missing,
/// unknown or malformed key, an unknown mode name, times that do not start at 0 or are not
/// strictly increasing, a count mismatch between modes and times, or an empty library.
GaitLibrary loadGaitLibrary(const std::string& path);

/// The same from an already parsed document (the root node holding `gaits`).
GaitLibrary loadGaitLibrary(const ConfigNode& root);

}  // namespace legged_nmpc
