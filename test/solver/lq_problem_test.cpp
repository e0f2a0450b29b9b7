#include "legged_nmpc/solver/lq_problem.h"

#include <gtest/gtest.h>

#include "allocation_counter.h"
#include "legged_nmpc/solver/lq_solution.h"
#include "legged_nmpc/solver/qp_status.h"

namespace legged_nmpc {
namespace {

TEST(LqProblem, AllocatesPerStageSizes) {
  LqDimensions dims;
  dims.nx = {3, 4, 5};
  dims.nu = {2, 1};
  dims.nc_max = {1, 0};
  LqProblem problem(dims);
  EXPECT_EQ(problem.horizon(), 2);
  EXPECT_EQ(problem.stage(0).A.rows(), 4);
  EXPECT_EQ(problem.stage(0).A.cols(), 3);
  EXPECT_EQ(problem.stage(1).B.rows(), 5);
  EXPECT_EQ(problem.stage(1).B.cols(), 1);
  EXPECT_EQ(problem.stage(0).S.rows(), 2);
  EXPECT_EQ(problem.stage(0).S.cols(), 3);
  EXPECT_EQ(problem.terminal().Q.rows(), 5);
  EXPECT_EQ(problem.dx0().size(), 3);
  EXPECT_EQ(problem.stage(0).maxConstraints(), 1);
  LqSolution solution(dims);
  EXPECT_EQ(solution.K[1].rows(), 1);
  EXPECT_EQ(solution.K[1].cols(), 4);
  EXPECT_EQ(solution.P[2].rows(), 5);
  EXPECT_EQ(solution.nu[0].size(), 1);
}

TEST(LqProblem, RejectsInconsistentDimensions) {
  LqDimensions dims = LqDimensions::uniform(3, 2, 2, 1);
  dims.nx.pop_back();
  EXPECT_THROW(LqProblem{dims}, std::invalid_argument);
  EXPECT_THROW(LqProblem{LqDimensions{}}, std::invalid_argument);
  LqDimensions negative = LqDimensions::uniform(2, 2, 2, 1);
  negative.nc_max[1] = -1;
  EXPECT_THROW(LqProblem{negative}, std::invalid_argument);
}

TEST(LqStage, ConstraintRowsChangeWithoutAllocation) {
  LqProblem problem(LqDimensions::uniform(2, 4, 3, 5));
  LqStage& stage = problem.stage(0);
  long allocations = 0;
  {
    testing::AllocationCounter counter;
    stage.setNumConstraints(3);
    stage.D().setOnes();
    stage.C().setConstant(2.0);
    stage.e().setConstant(3.0);
    stage.setNumConstraints(5);
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(stage.D().rows(), 5);
  EXPECT_EQ(stage.D().cols(), 3);
  EXPECT_EQ(stage.C().cols(), 4);
  EXPECT_EQ(stage.D()(2, 1), 1.0);  // first rows kept
  EXPECT_THROW(stage.setNumConstraints(6), std::invalid_argument);
  EXPECT_THROW(stage.setNumConstraints(-1), std::invalid_argument);
}

TEST(QpStatus, EveryStatusHasAName) {
  EXPECT_STREQ(to_string(QpStatus::kSuccess), "success");
  EXPECT_STREQ(to_string(QpStatus::kRegularized), "regularized");
  EXPECT_STREQ(to_string(QpStatus::kNotPositiveDefinite), "not_positive_definite");
  EXPECT_STREQ(to_string(QpStatus::kRankDeficientConstraints), "rank_deficient_constraints");
  EXPECT_STREQ(to_string(QpStatus::kNumericalFailure), "numerical_failure");
  EXPECT_STREQ(to_string(QpStatus::kInvalidDimensions), "invalid_dimensions");
  EXPECT_TRUE(hasSolution(QpStatus::kRegularized));
  EXPECT_FALSE(hasSolution(QpStatus::kNumericalFailure));
}

}  // namespace
}  // namespace legged_nmpc

namespace legged_nmpc {
namespace {

// The equality rows in use are the first nc of nc_max preallocated rows: a view that is not a
// contiguous panel of the storage. Plain copies of it must read the right elements.
TEST(LqStageViews, CopiesOfPartialConstraintBlocksReadTheRightElements) {
  LqStage s(2, 2, 3, 4);
  s.setNumConstraints(2);
  s.C()(0, 1) = 3.0;
  s.C()(1, 0) = -2.0;
  s.D()(1, 2) = 5.0;
  const Eigen::MatrixXd C = -s.C();
  const Eigen::MatrixXd D = s.D();
  ASSERT_EQ(C.rows(), 2);
  EXPECT_EQ(C(0, 1), -3.0);
  EXPECT_EQ(C(1, 0), 2.0);
  EXPECT_EQ(D(1, 2), 5.0);
  EXPECT_EQ(D.cwiseAbs().sum(), 5.0);
}

}  // namespace
}  // namespace legged_nmpc
