#pragma once
/// @file qp_status.h
/// Outcome of a structured LQ/QP solve (RiccatiSolver, SparseKktSolver).

#include <string>

namespace legged_nmpc {

/// Result of a QP solve. Everything except kSuccess and kRegularized means "no solution";
/// the solution outputs are then zeroed (finite), never NaN.
enum class QpStatus {
  kSuccess,                   ///< Solved; the KKT conditions hold to round-off.
  kRegularized,               ///< Solved after adding rho*I to non-positive-definite input
                              ///< Hessians (see RiccatiInfo); the step is a descent step of a
                              ///< convexified QP, not the exact QP solution.
  kNotPositiveDefinite,       ///< An input Hessian stayed indefinite up to the regularization cap.
  kRankDeficientConstraints,  ///< A stage's D_k is (numerically) rank deficient or nc_k > nu_k.
  kNumericalFailure,          ///< Non-finite data (NaN/Inf) or a non-finite result.
  kInvalidDimensions,         ///< Problem/solution dimensions do not match the solver's.
};

/// Name for logs and diagnostics ("success", "regularized", ...; snake case, as every status
/// enum of the library).
inline const char* to_string(QpStatus status) {
  switch (status) {
    case QpStatus::kSuccess:
      return "success";
    case QpStatus::kRegularized:
      return "regularized";
    case QpStatus::kNotPositiveDefinite:
      return "not_positive_definite";
    case QpStatus::kRankDeficientConstraints:
      return "rank_deficient_constraints";
    case QpStatus::kNumericalFailure:
      return "numerical_failure";
    case QpStatus::kInvalidDimensions:
      return "invalid_dimensions";
  }
  return "unknown";
}

/// True for the statuses that come with a usable solution (kSuccess, kRegularized).
inline bool hasSolution(QpStatus status) {
  return status == QpStatus::kSuccess || status == QpStatus::kRegularized;
}

}  // namespace legged_nmpc
