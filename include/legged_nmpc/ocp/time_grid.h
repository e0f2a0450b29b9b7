#pragma once
/// @file time_grid.h
/// The shooting grid of one MPC horizon with a FIXED number of intervals N and a node at every
/// mode switch (the "a node at each switch").
///
/// Why fixed N: the QP (LqProblem, Riccati, projection) is sized once; a grid that inserted a
/// node per switch would change its dimensions at every MPC update. Instead existing nodes move:
///
///  1. Start from the uniform grid τ_k = t0 + k·h, h = T / N, k = 0..N (so the horizon ends at
///     exactly t0 + T; with T = 1.0 s, dt = 0.015 s: N = 67, h = 14.93 ms).
///  2. For each switch time s inside (t0, t0 + T), in increasing order, take the interior node
///     nearest to s that is still free and later than the node given to the previous switch
///     (and early enough to leave a node for each remaining switch), and anchor it at s.
///     Switches closer than kMinInterval to t0, t0 + T or the previous anchored switch get no
///     node of their own (they would create a degenerate interval); the interval containing them
///     then takes the mode at its midpoint.
///  3. Re-space the free nodes between consecutive anchors (t0, the anchored switches, t0 + T)
///     uniformly.
///
/// The mode of interval k is the mode at its midpoint (t_k + t_{k+1}) / 2: with a node on every
/// switch each interval lies inside one mode. Nodes are strictly increasing; at most N − 1
/// switches can be anchored (further ones are skipped; never the case for the gait templates).
///
/// Allocation-free after construction (build() reuses the buffers).

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

namespace legged_nmpc {

/// A grid of N intervals over [t0, t0 + T] with nodes on mode switches (see the file comment).
class TimeGrid {
 public:
  /// Switches closer than this (s) to an anchor get no node of their own.
  static constexpr double kMinInterval = 1e-4;

  /// @p num_intervals N ≥ 1, @p horizon T > 0 (std::invalid_argument otherwise).
  TimeGrid(int num_intervals, double horizon) : n_(num_intervals), horizon_(horizon) {
    if (n_ < 1) throw std::invalid_argument("TimeGrid: the number of intervals must be >= 1");
    if (!(horizon_ > 0.0) || !std::isfinite(horizon_)) {
      throw std::invalid_argument("TimeGrid: the horizon must be a finite number > 0");
    }
    times_.resize(static_cast<std::size_t>(n_ + 1));
    anchored_.resize(static_cast<std::size_t>(n_ + 1));
    build(0.0, nullptr, 0);
  }

  /// Rebuilds the grid from @p t0 with the switch times @p switches[0..count) (increasing; those
  /// outside (t0, t0 + T) are ignored). Returns the number of switches that got a node.
  int build(double t0, const double* switches, int count) {
    const double h = horizon_ / n_;
    const double t_end = t0 + horizon_;
    std::fill(anchored_.begin(), anchored_.end(), 0);
    times_[0] = t0;
    times_[static_cast<std::size_t>(n_)] = t_end;
    anchored_[0] = anchored_[static_cast<std::size_t>(n_)] = 1;
    // Eligible switches (strictly inside, separated from t0, t_end and each other).
    int num_eligible = 0;
    double last_time = t0;
    for (int i = 0; i < count; ++i) {
      const double s = switches[i];
      if (s - last_time >= kMinInterval && t_end - s >= kMinInterval) {
        ++num_eligible;
        last_time = s;
      }
    }
    int anchored = 0;
    int last_node = 0;
    last_time = t0;
    int remaining = num_eligible;
    for (int i = 0; i < count && last_node < n_ - 1; ++i) {
      const double s = switches[i];
      if (!(s - last_time >= kMinInterval && t_end - s >= kMinInterval)) continue;
      --remaining;
      const int nearest = static_cast<int>(std::lround((s - t0) / h));
      const int latest = std::max(last_node + 1, n_ - 1 - remaining);
      const int node = std::clamp(nearest, last_node + 1, latest);
      times_[static_cast<std::size_t>(node)] = s;
      anchored_[static_cast<std::size_t>(node)] = 1;
      last_node = node;
      last_time = s;
      ++anchored;
    }
    // Re-space the free nodes between anchors uniformly.
    int a = 0;
    for (int k = 1; k <= n_; ++k) {
      if (!anchored_[static_cast<std::size_t>(k)]) continue;
      const double ta = times_[static_cast<std::size_t>(a)];
      const double tb = times_[static_cast<std::size_t>(k)];
      for (int j = a + 1; j < k; ++j) {
        times_[static_cast<std::size_t>(j)] = ta + (tb - ta) * (j - a) / (k - a);
      }
      a = k;
    }
    return anchored;
  }
  /// As above with a vector of switch times.
  int build(double t0, const std::vector<double>& switches) {
    return build(t0, switches.data(), static_cast<int>(switches.size()));
  }

  /// N.
  int numIntervals() const { return n_; }
  /// T (s).
  double horizon() const { return horizon_; }
  /// t_k, k = 0..N (s).
  double time(int k) const { return times_[static_cast<std::size_t>(k)]; }
  /// t_{k+1} − t_k > 0 (s), k = 0..N−1.
  double duration(int k) const {
    return times_[static_cast<std::size_t>(k + 1)] - times_[static_cast<std::size_t>(k)];
  }
  /// Midpoint of interval k, where its mode is read (s).
  double midpoint(int k) const {
    return 0.5 * (times_[static_cast<std::size_t>(k + 1)] + times_[static_cast<std::size_t>(k)]);
  }
  /// True if node k is t0, t0 + T or anchored on a switch.
  bool isAnchored(int k) const { return anchored_[static_cast<std::size_t>(k)] != 0; }
  /// All node times (N + 1).
  const std::vector<double>& times() const { return times_; }

 private:
  int n_;
  double horizon_;
  std::vector<double> times_;
  std::vector<char> anchored_;
};

}  // namespace legged_nmpc
