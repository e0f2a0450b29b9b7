#include "legged_nmpc/solver/filter_line_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

namespace legged_nmpc {
namespace {

// Defaults: g_max 1e-2, g_min 1e-6, eta 1e-4, gamma_c 1e-6, decay 0.5, alpha_min 1e-4.
const FilterLineSearchSettings kSettings{};

FilterDecision judge(Merit baseline, Merit trial, double alpha = 1.0, double dphi = -1.0) {
  return filterAcceptStep(kSettings, baseline, trial, alpha, dphi);
}

TEST(FilterAcceptStep, DefaultsAreThoseOfAlgorithm1AndErrata6) {
  EXPECT_EQ(kSettings.g_max, 1e-2);
  EXPECT_EQ(kSettings.g_min, 1e-6);
  EXPECT_EQ(kSettings.armijo_factor, 1e-4);
  EXPECT_EQ(kSettings.gamma_c, 1e-6);
  EXPECT_EQ(kSettings.alpha_decay, 0.5);
  EXPECT_EQ(kSettings.alpha_min, 1e-4);
}

// Line 9-12: above θ_max only a sufficient constraint decrease is accepted, whatever the cost.
TEST(FilterAcceptStep, HighViolationAcceptsOnlyConstraintDecrease) {
  const Merit base{10.0, 1.0};
  const FilterDecision dec = judge(base, {1000.0, 0.5});
  EXPECT_TRUE(dec.accepted);
  EXPECT_EQ(dec.type, FilterStepType::kConstraint);

  const FilterDecision cheap_but_worse = judge(base, {-1000.0, 1.0});
  EXPECT_FALSE(cheap_but_worse.accepted);
  EXPECT_EQ(cheap_but_worse.type, FilterStepType::kConstraint);

  // (1 - γ_θ) θ_i is the threshold: a decrease smaller than γ_θ θ_i is not enough.
  EXPECT_FALSE(judge(base, {0.0, 1.0 - 0.5e-6}).accepted);
  EXPECT_TRUE(judge(base, {0.0, 1.0 - 2e-6}).accepted);
}

// Line 13-16: both violations below θ_min and a descent direction: Armijo on the cost.
TEST(FilterAcceptStep, LowViolationDescentRequiresArmijo) {
  const Merit base{5.0, 1e-8};
  const double dphi = -2.0, alpha = 0.5;
  const double armijo = 5.0 + 1e-4 * alpha * dphi;  // = 4.9999
  FilterDecision dec = judge(base, {armijo - 1e-9, 5e-7}, alpha, dphi);
  EXPECT_TRUE(dec.accepted);
  EXPECT_EQ(dec.type, FilterStepType::kCost);

  // Below the old cost but not by the Armijo margin: rejected (line 17 would have accepted it).
  dec = judge(base, {armijo + 1e-9, 5e-7}, alpha, dphi);
  EXPECT_FALSE(dec.accepted);
  EXPECT_EQ(dec.type, FilterStepType::kCost);

  // A constraint decrease does not help in this branch.
  EXPECT_FALSE(judge(base, {5.0, 1e-12}, alpha, dphi).accepted);
}

// Line 13's condition needs max(θ_{i+1}, θ_i) < θ_min AND ∇φᵀδx < 0; otherwise line 17 applies.
TEST(FilterAcceptStep, MixedBranchWhenNotLowOrNotDescent) {
  // Low violation but ascent direction.
  FilterDecision dec = judge({5.0, 1e-8}, {4.9999999, 1e-8}, 1.0, +1.0);
  EXPECT_EQ(dec.type, FilterStepType::kMixed);
  EXPECT_TRUE(dec.accepted);  // φ_{i+1} < φ_i − γ_φ θ_i
  // Old violation low, new one medium.
  dec = judge({5.0, 1e-8}, {4.0, 1e-5});
  EXPECT_EQ(dec.type, FilterStepType::kMixed);
  EXPECT_TRUE(dec.accepted);
  // Old violation medium, new one low.
  dec = judge({5.0, 1e-4}, {6.0, 1e-8});
  EXPECT_EQ(dec.type, FilterStepType::kMixed);
  EXPECT_TRUE(dec.accepted);  // constraint decrease
}

// Line 17-20: between θ_min and θ_max either decrease suffices, with the γ margins.
TEST(FilterAcceptStep, MediumViolationAcceptsCostOrConstraintDecrease) {
  const Merit base{5.0, 1e-3};
  // Cost decrease, constraints slightly worse.
  FilterDecision dec = judge(base, {4.0, 2e-3});
  EXPECT_TRUE(dec.accepted);
  EXPECT_EQ(dec.type, FilterStepType::kMixed);
  // Cost worse, constraints better.
  EXPECT_TRUE(judge(base, {6.0, 5e-4}).accepted);
  // Both worse.
  dec = judge(base, {6.0, 2e-3});
  EXPECT_FALSE(dec.accepted);
  EXPECT_EQ(dec.type, FilterStepType::kMixed);
  // Cost must drop by more than γ_φ θ_i = 1e-9.
  EXPECT_FALSE(judge(base, {5.0 - 0.5e-9, 1e-3}).accepted);
  EXPECT_TRUE(judge(base, {5.0 - 2e-9, 1e-3}).accepted);
}

TEST(FilterAcceptStep, NonFiniteTrialIsRejected) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(judge({5.0, 1e-3}, {4.0, nan}).accepted);
  EXPECT_FALSE(judge({5.0, 1e-3}, {nan, 1e-4}).accepted);
  EXPECT_FALSE(judge({5.0, 1e-3}, {-inf, 1e-4}).accepted);
  EXPECT_EQ(judge({5.0, 1e-3}, {4.0, nan}).type, FilterStepType::kNone);
}

// The loop: α = 1, 1/2, 1/4, ... until acceptance.
TEST(FilterLineSearch, BacktracksByAlphaDecayUntilAccepted) {
  std::vector<double> tried;
  // Constraint violation of the trial: only α <= 1/8 reduces it.
  auto evaluate = [&](double alpha, Merit* m) {
    tried.push_back(alpha);
    m->cost = 0.0;
    m->violation = alpha > 0.2 ? 2.0 : 0.5;
    return true;
  };
  const FilterLineSearchResult r =
      filterLineSearch(kSettings, {0.0, 1.0}, -1.0, 1.0, 0.0, evaluate);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.alpha, 0.125);
  EXPECT_EQ(r.type, FilterStepType::kConstraint);
  EXPECT_EQ(r.trials, 4);
  EXPECT_EQ(tried, (std::vector<double>{1.0, 0.5, 0.25, 0.125}));
  EXPECT_EQ(r.merit.violation, 0.5);
}

TEST(FilterLineSearch, StopsBelowAlphaMinAndKeepsTheBaseline) {
  int trials = 0;
  double smallest = 1.0;
  auto never = [&](double alpha, Merit* m) {
    ++trials;
    smallest = alpha;
    *m = {1.0, 1.0};
    return true;
  };
  const Merit base{0.0, 0.5};
  const FilterLineSearchResult r = filterLineSearch(kSettings, base, -1.0, 1.0, 0.0, never);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.alpha, 0.0);
  EXPECT_EQ(r.type, FilterStepType::kNone);
  EXPECT_EQ(r.merit.cost, base.cost);
  EXPECT_EQ(r.merit.violation, base.violation);
  // 1, 1/2, ..., 2^-13 = 1.22e-4 >= alpha_min; 2^-14 < 1e-4 is not tried.
  EXPECT_EQ(trials, 14);
  EXPECT_EQ(smallest, std::ldexp(1.0, -13));
}

TEST(FilterLineSearch, StopsEarlyWhenTheStepBecomesNegligible) {
  int trials = 0;
  auto never = [&](double, Merit* m) {
    ++trials;
    *m = {1.0, 1.0};
    return true;
  };
  // Full step RMS 1e-3, delta_tol 1e-4: after 1, 1/2, 1/4, 1/8 the next step 6.25e-5 < 1e-4.
  const FilterLineSearchResult r = filterLineSearch(kSettings, {0.0, 0.5}, -1.0, 1e-3, 1e-4, never);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(trials, 4);
}

TEST(FilterLineSearch, FailedEvaluationRejectsThatStepLength) {
  auto evaluate = [](double alpha, Merit* m) {
    if (alpha > 0.3) return false;  // e.g. the dynamics overflow for long steps
    *m = {-1.0, 0.0};
    return true;
  };
  const FilterLineSearchResult r =
      filterLineSearch(kSettings, {0.0, 1e-3}, -1.0, 1.0, 0.0, evaluate);
  EXPECT_TRUE(r.accepted);
  EXPECT_EQ(r.alpha, 0.25);
  EXPECT_EQ(r.trials, 3);
}

}  // namespace
}  // namespace legged_nmpc
