#include "legged_nmpc/solver/sqp_settings.h"
#include "legged_nmpc/common/config.h"

#include <gtest/gtest.h>

#include <string>

namespace legged_nmpc {
namespace {

const char* kFull = R"(
sqp:
  max_iterations: 1
  delta_tol: 1.0e-3
  cost_tol: 1.0e-5
  line_search:
    g_max: 2.0e-2
    g_min: 2.0e-6
    armijo_factor: 2.0e-4
    gamma_c: 2.0e-6
    alpha_decay: 0.6
    alpha_min: 1.0e-3
  num_threads: 3
  use_feedback_policy: false
  verbose: true
)";

std::string errorOf(const std::string& text) {
  try {
    loadSqpSettings(ConfigNode::loadString(text, "sqp.yaml").child("sqp"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

std::string replace(std::string text, const std::string& from, const std::string& to) {
  text.replace(text.find(from), from.size(), to);
  return text;
}

TEST(SqpSettings, DefaultsAreThePapersAndTheReferenceToolboxs) {
  const SqpSettings s;
  EXPECT_EQ(s.max_iterations, 10);  // paper Table 3
  EXPECT_EQ(s.delta_tol, 1e-4);
  EXPECT_EQ(s.line_search.g_max, 1e-2);
  EXPECT_EQ(s.line_search.g_min, 1e-6);
  EXPECT_EQ(s.line_search.armijo_factor, 1e-4);
  EXPECT_EQ(s.line_search.gamma_c, 1e-6);
  EXPECT_EQ(s.line_search.alpha_decay, 0.5);
  EXPECT_EQ(s.line_search.alpha_min, 1e-4);
  EXPECT_TRUE(s.use_feedback_policy);
  EXPECT_NO_THROW(s.validate());
}

// kFull has a value other than the default for every key (checked first, so the test cannot
// pass by coincidence after a default changes): a loader that ignored a key fails.
TEST(SqpSettings, LoadsEveryField) {
  const SqpSettings s = loadSqpSettings(ConfigNode::loadString(kFull, "sqp.yaml").child("sqp"));
  const SqpSettings d;
  EXPECT_NE(d.max_iterations, 1);
  EXPECT_NE(d.delta_tol, 1e-3);
  EXPECT_NE(d.cost_tol, 1e-5);
  EXPECT_NE(d.line_search.g_max, 2e-2);
  EXPECT_NE(d.line_search.g_min, 2e-6);
  EXPECT_NE(d.line_search.armijo_factor, 2e-4);
  EXPECT_NE(d.line_search.gamma_c, 2e-6);
  EXPECT_NE(d.line_search.alpha_decay, 0.6);
  EXPECT_NE(d.line_search.alpha_min, 1e-3);
  EXPECT_NE(d.num_threads, 3);
  EXPECT_TRUE(d.use_feedback_policy);
  EXPECT_FALSE(d.verbose);
  EXPECT_EQ(s.max_iterations, 1);
  EXPECT_EQ(s.delta_tol, 1e-3);
  EXPECT_EQ(s.cost_tol, 1e-5);
  EXPECT_EQ(s.line_search.g_max, 2e-2);
  EXPECT_EQ(s.line_search.g_min, 2e-6);
  EXPECT_EQ(s.line_search.armijo_factor, 2e-4);
  EXPECT_EQ(s.line_search.gamma_c, 2e-6);
  EXPECT_EQ(s.line_search.alpha_decay, 0.6);
  EXPECT_EQ(s.line_search.alpha_min, 1e-3);
  EXPECT_EQ(s.num_threads, 3);
  EXPECT_FALSE(s.use_feedback_policy);
  EXPECT_TRUE(s.verbose);
}

TEST(SqpSettings, UnknownMissingMalformedAndOutOfRangeKeysNameFileAndKey) {
  EXPECT_NE(errorOf(replace(kFull, "verbose", "verbosity")).find("sqp.yaml: key 'sqp.verbosity'"),
            std::string::npos);
  EXPECT_NE(errorOf(replace(kFull, "    g_min: 2.0e-6\n", ""))
                .find("key 'sqp.line_search.g_min': missing"),
            std::string::npos);
  EXPECT_NE(errorOf(replace(kFull, "num_threads: 3", "num_threads: two"))
                .find("sqp.yaml: key 'sqp.num_threads'"),
            std::string::npos);
  const std::string range = errorOf(replace(kFull, "alpha_decay: 0.6", "alpha_decay: 1.5"));
  EXPECT_NE(range.find("sqp.yaml: key 'sqp.line_search.alpha_decay'"), std::string::npos) << range;
  EXPECT_NE(range.find("expected in (0, 1)"), std::string::npos) << range;
  EXPECT_NE(errorOf(replace(kFull, "g_min: 2.0e-6", "g_min: 1.0"))
                .find("key 'sqp.line_search.g_min'"),
            std::string::npos);
}

TEST(SqpSettings, ValidateNamesTheField) {
  SqpSettings s;
  s.max_iterations = 0;
  try {
    s.validate();
    ADD_FAILURE() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_iterations is 0"), std::string::npos) << e.what();
  }
  s = SqpSettings{};
  s.delta_tol = -1.0;
  EXPECT_THROW(s.validate(), std::invalid_argument);
}

}  // namespace
}  // namespace legged_nmpc
