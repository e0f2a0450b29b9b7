/// @file sparse_kkt_solver.cpp
/// UMFPACK-based reference solver (see sparse_kkt_solver.h). SuiteSparse stays in this file.

#include "legged_nmpc/testing/sparse_kkt_solver.h"

#include <umfpack.h>

#include <Eigen/Sparse>
#include <stdexcept>
#include <string>
#include <vector>

namespace legged_nmpc {

namespace {

// The KKT system of the tail problem from node k0 (k0 = 0: the whole problem).
struct KktSystem {
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> matrix;
  Eigen::VectorXd rhs;            // -[h; g] with the initial-state rows for dx0 = 0
  std::vector<int> x_offset;      // per node k0..N (indexed k - k0)
  std::vector<int> u_offset;      // per stage k0..N-1
  std::vector<int> lambda_offset; // per node: row of the constraint that defines dx_k
  std::vector<int> nu_offset;     // per stage
  int num_variables = 0;
  int num_constraints = 0;
};

void assemble(const LqProblem& problem, int k0, KktSystem* sys) {
  const LqDimensions& dims = problem.dimensions();
  const int n_stages = dims.horizon();
  const int n_nodes = n_stages - k0 + 1;
  sys->x_offset.assign(static_cast<std::size_t>(n_nodes), 0);
  sys->u_offset.assign(static_cast<std::size_t>(n_nodes - 1), 0);
  sys->lambda_offset.assign(static_cast<std::size_t>(n_nodes), 0);
  sys->nu_offset.assign(static_cast<std::size_t>(n_nodes - 1), 0);
  int nv = 0;
  for (int k = k0; k <= n_stages; ++k) {
    sys->x_offset[k - k0] = nv;
    nv += dims.nx[k];
    if (k < n_stages) {
      sys->u_offset[k - k0] = nv;
      nv += dims.nu[k];
    }
  }
  int nr = 0;
  sys->lambda_offset[0] = nr;
  nr += dims.nx[k0];
  for (int k = k0; k < n_stages; ++k) {
    sys->lambda_offset[k + 1 - k0] = nr;
    nr += dims.nx[k + 1];
    sys->nu_offset[k - k0] = nr;
    nr += problem.stage(k).numConstraints();
  }
  sys->num_variables = nv;
  sys->num_constraints = nr;
  const int n = nv + nr;

  std::vector<Eigen::Triplet<double, int>> t;
  t.reserve(static_cast<std::size_t>(n) * 64);
  auto addBlock = [&t](int r0, int c0, const auto& block) {
    for (Eigen::Index j = 0; j < block.cols(); ++j) {
      for (Eigen::Index i = 0; i < block.rows(); ++i) {
        if (block(i, j) != 0.0) {
          t.emplace_back(r0 + static_cast<int>(i), c0 + static_cast<int>(j), block(i, j));
        }
      }
    }
  };
  // Constraint block G at (row, col) goes to (nv + row, col) and its transpose to (col, nv + row).
  auto addConstraint = [&](int row, int col, const auto& block) {
    addBlock(nv + row, col, block);
    addBlock(col, nv + row, block.transpose());
  };
  sys->rhs.setZero(n);

  // Initial state: dx0 - dx_0 = 0  ->  G = -I, g = dx0 (set by the caller via rhs rows).
  const int nx0 = dims.nx[k0];
  addConstraint(sys->lambda_offset[0], sys->x_offset[0],
                Eigen::MatrixXd(-Eigen::MatrixXd::Identity(nx0, nx0)));
  for (int k = k0; k < n_stages; ++k) {
    const LqStage& s = problem.stage(k);
    const int ix = sys->x_offset[k - k0], iu = sys->u_offset[k - k0];
    const int ix1 = sys->x_offset[k + 1 - k0];
    addBlock(ix, ix, s.Q);
    addBlock(iu, ix, s.S);
    addBlock(ix, iu, s.S.transpose());
    addBlock(iu, iu, s.R);
    sys->rhs.segment(ix, s.nx()) = -s.q;
    sys->rhs.segment(iu, s.nu()) = -s.r;
    const int il = sys->lambda_offset[k + 1 - k0];
    addConstraint(il, ix, s.A);
    addConstraint(il, iu, s.B);
    addConstraint(il, ix1, Eigen::MatrixXd(-Eigen::MatrixXd::Identity(s.nxNext(), s.nxNext())));
    sys->rhs.segment(nv + il, s.nxNext()) = -s.b;
    const int nc = s.numConstraints();
    if (nc > 0) {
      const int in = sys->nu_offset[k - k0];
      addConstraint(in, ix, s.C());
      addConstraint(in, iu, s.D());
      sys->rhs.segment(nv + in, nc) = -s.e();
    }
  }
  const int ixn = sys->x_offset.back();
  addBlock(ixn, ixn, problem.terminal().Q);
  sys->rhs.segment(ixn, dims.nx[n_stages]) = -problem.terminal().q;

  sys->matrix.resize(n, n);
  sys->matrix.setFromTriplets(t.begin(), t.end());
  sys->matrix.makeCompressed();
}

// RAII UMFPACK factorization of a KktSystem matrix.
class UmfpackLu {
 public:
  explicit UmfpackLu(const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& a) : a_(a) {
    umfpack_di_defaults(control_);
    const int n = static_cast<int>(a.rows());
    void* symbolic = nullptr;
    status_ = umfpack_di_symbolic(n, n, a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(),
                                  &symbolic, control_, info_);
    if (status_ != UMFPACK_OK) return;
    status_ = umfpack_di_numeric(a.outerIndexPtr(), a.innerIndexPtr(), a.valuePtr(), symbolic,
                                 &numeric_, control_, info_);
    umfpack_di_free_symbolic(&symbolic);
  }
  ~UmfpackLu() {
    if (numeric_ != nullptr) umfpack_di_free_numeric(&numeric_);
  }
  UmfpackLu(const UmfpackLu&) = delete;
  UmfpackLu& operator=(const UmfpackLu&) = delete;

  /// False if the analysis or factorization failed or the matrix is singular.
  bool ok() const { return status_ == UMFPACK_OK && numeric_ != nullptr; }

  /// x = A^-1 b.
  bool solve(const Eigen::VectorXd& b, Eigen::VectorXd* x) {
    x->resize(b.size());
    const int s = umfpack_di_solve(UMFPACK_A, a_.outerIndexPtr(), a_.innerIndexPtr(),
                                   a_.valuePtr(), x->data(), b.data(), numeric_, control_, info_);
    return s == UMFPACK_OK && x->allFinite();
  }

 private:
  const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& a_;
  double control_[UMFPACK_CONTROL];
  double info_[UMFPACK_INFO];
  void* numeric_ = nullptr;
  int status_ = UMFPACK_OK;
};

bool allFinite(const LqProblem& problem) {
  for (int k = 0; k < problem.horizon(); ++k) {
    const LqStage& s = problem.stage(k);
    if (!(s.A.allFinite() && s.B.allFinite() && s.b.allFinite() && s.Q.allFinite() &&
          s.S.allFinite() && s.R.allFinite() && s.q.allFinite() && s.r.allFinite() &&
          s.C().allFinite() && s.D().allFinite() && s.e().allFinite())) {
      return false;
    }
  }
  return problem.terminal().Q.allFinite() && problem.terminal().q.allFinite() &&
         problem.dx0().allFinite();
}

// Tail cost from node k0 of the primal solution z.
double tailCost(const LqProblem& problem, int k0, const KktSystem& sys, const Eigen::VectorXd& z) {
  double cost = 0.0;
  for (int k = k0; k < problem.horizon(); ++k) {
    const LqStage& s = problem.stage(k);
    const auto x = z.segment(sys.x_offset[k - k0], s.nx());
    const auto u = z.segment(sys.u_offset[k - k0], s.nu());
    cost += 0.5 * x.dot(s.Q * x) + u.dot(s.S * x) + 0.5 * u.dot(s.R * u) + s.q.dot(x) +
            s.r.dot(u);
  }
  const auto xn = z.segment(sys.x_offset.back(), problem.terminal().q.size());
  cost += 0.5 * xn.dot(problem.terminal().Q * xn) + problem.terminal().q.dot(xn);
  return cost;
}

}  // namespace

struct SparseKktSolver::Impl {
  LqDimensions dims;
  KktSystem sys;
  Eigen::VectorXd rhs, z;
};

SparseKktSolver::SparseKktSolver(const LqDimensions& dims) : impl_(std::make_unique<Impl>()) {
  dims.validate();
  impl_->dims = dims;
}

SparseKktSolver::~SparseKktSolver() = default;

QpStatus SparseKktSolver::solve(const LqProblem& problem, LqSolution* solution) {
  const LqDimensions& dims = impl_->dims;
  if (solution == nullptr) return QpStatus::kInvalidDimensions;
  if (problem.dimensions() != dims || solution->dimensions() != dims) {
    solution->setZero();
    return QpStatus::kInvalidDimensions;
  }
  auto fail = [solution](QpStatus s) {
    solution->setZero();
    return s;
  };
  for (int k = 0; k < problem.horizon(); ++k) {
    if (problem.stage(k).numConstraints() > dims.nu[k]) {
      return fail(QpStatus::kRankDeficientConstraints);
    }
  }
  if (!allFinite(problem)) return fail(QpStatus::kNumericalFailure);

  KktSystem& sys = impl_->sys;
  assemble(problem, 0, &sys);
  info_.num_variables = sys.num_variables;
  info_.num_constraints = sys.num_constraints;
  info_.nonzeros = sys.matrix.nonZeros();
  impl_->rhs = sys.rhs;
  impl_->rhs.segment(sys.num_variables + sys.lambda_offset[0], dims.nx[0]) = -problem.dx0();
  UmfpackLu lu(sys.matrix);
  if (!lu.ok() || !lu.solve(impl_->rhs, &impl_->z)) return fail(QpStatus::kNumericalFailure);

  const Eigen::VectorXd& z = impl_->z;
  const int nv = sys.num_variables;
  for (int k = 0; k <= dims.horizon(); ++k) {
    solution->dx[k] = z.segment(sys.x_offset[k], dims.nx[k]);
    solution->lambda[k] = z.segment(nv + sys.lambda_offset[k], dims.nx[k]);
  }
  for (int k = 0; k < dims.horizon(); ++k) {
    const int nc = problem.stage(k).numConstraints();
    solution->du[k] = z.segment(sys.u_offset[k], dims.nu[k]);
    solution->nc[k] = nc;
    solution->nu[k].setZero();
    solution->nu[k].head(nc) = z.segment(nv + sys.nu_offset[k], nc);
  }
  return QpStatus::kSuccess;
}

QpStatus SparseKktSolver::solveWithGains(const LqProblem& problem, LqSolution* solution,
                                         const std::vector<int>& stages) {
  const QpStatus status = solve(problem, solution);
  if (status != QpStatus::kSuccess) return status;
  const LqDimensions& dims = impl_->dims;
  const int n_stages = dims.horizon();
  for (int k : stages) {
    if (k < 0 || k >= n_stages) {
      throw std::invalid_argument("SparseKktSolver::solveWithGains: stage " + std::to_string(k) +
                                  " outside [0, N = " + std::to_string(n_stages) + ")");
    }
  }
  std::vector<int> all_stages;
  if (stages.empty()) {
    for (int k = 0; k < n_stages; ++k) all_stages.push_back(k);
  }
  const std::vector<int>& todo = stages.empty() ? all_stages : stages;
  solution->P[n_stages] = problem.terminal().Q;
  solution->p[n_stages] = problem.terminal().q;
  solution->value_constant[n_stages] = 0.0;
  KktSystem tail;
  Eigen::VectorXd rhs, z0, zi;
  for (int k : todo) {
    assemble(problem, k, &tail);
    UmfpackLu lu(tail.matrix);
    const int nv = tail.num_variables;
    const int nx = dims.nx[k], nu = dims.nu[k];
    const int init_row = nv + tail.lambda_offset[0];
    if (!lu.ok() || !lu.solve(tail.rhs, &z0)) {
      solution->setZero();
      return QpStatus::kNumericalFailure;
    }
    solution->k_ff[k] = z0.segment(tail.u_offset[0], nu);
    solution->p[k] = z0.segment(init_row, nx);
    solution->value_constant[k] = tailCost(problem, k, tail, z0);
    for (int i = 0; i < nx; ++i) {
      rhs = tail.rhs;
      rhs(init_row + i) = -1.0;  // dx0 = e_i  (rhs of the initial rows is -dx0)
      if (!lu.solve(rhs, &zi)) {
        solution->setZero();
        return QpStatus::kNumericalFailure;
      }
      solution->K[k].col(i) = zi.segment(tail.u_offset[0], nu) - solution->k_ff[k];
      solution->P[k].col(i) = zi.segment(init_row, nx) - solution->p[k];
    }
  }
  return QpStatus::kSuccess;
}

}  // namespace legged_nmpc
