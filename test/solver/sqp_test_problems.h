#pragma once
/// @file sqp_test_problems.h
/// Small ShootingProblem implementations for the SQP tests: an LQ problem in absolute
/// coordinates (the SQP must solve it with one full QP step) and a nonlinear unicycle "reach"
/// problem with RK4 dynamics and a bilinear state-input equality.

#include <Eigen/Core>
#include <atomic>
#include <cmath>
#include <memory>

#include "legged_nmpc/solver/lq_problem.h"
#include "legged_nmpc/solver/rk4.h"
#include "legged_nmpc/solver/shooting_problem.h"

namespace legged_nmpc::testing {

/// The NLP whose data are those of an LqProblem @p truth read in absolute coordinates:
///   min Σ_k ½[x;u]ᵀ[Q Sᵀ; S R][x;u] + qᵀx + rᵀu + ½x_NᵀQ_N x_N + q_Nᵀx_N
///   s.t. x_{k+1} = A x_k + B u_k + b,  C x_k + D u_k + e = 0.
/// Its LQ approximation at (0, 0) is @p truth itself (with dx0 = x̂), so its solution is the
/// QP solution of truth with dx0 = x̂.
class LinearProblem : public ShootingProblem {
 public:
  struct Workspace : ShootingWorkspace {
    Workspace(int nx, int nu, int nc_max)
        : Qx(nx), Sx(nu), Ru(nu), gx(nx), gu(nu), defect(nx), eq(nc_max) {}
    Eigen::VectorXd Qx, Sx, Ru, gx, gu, defect, eq;
  };

  LinearProblem(const LqProblem& truth, double dt) : truth_(truth), dt_(dt) {}

  int stateDim() const override { return truth_.dimensions().nx[0]; }
  int inputDim() const override { return truth_.dimensions().nu[0]; }
  int horizon() const override { return truth_.horizon(); }
  int maxEqualityConstraints() const override { return truth_.dimensions().nc_max[0]; }
  double nodeTime(int k) const override { return 0.3 + dt_ * k; }
  std::unique_ptr<ShootingWorkspace> makeWorkspace() const override {
    return std::make_unique<Workspace>(stateDim(), inputDim(), maxEqualityConstraints());
  }

  bool approximateStage(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                        const Eigen::VectorXd& x_next, ShootingWorkspace& workspace,
                        LqStage* stage, StageEvaluation* value) const override {
    auto& w = static_cast<Workspace&>(workspace);
    const LqStage& t = truth_.stage(k);
    evaluate(k, x, u, x_next, w, value);
    stage->A = t.A;
    stage->B = t.B;
    stage->b = w.defect;
    stage->Q = t.Q;
    stage->S = t.S;
    stage->R = t.R;
    stage->q = w.gx;
    stage->r = w.gu;
    stage->setNumConstraints(t.numConstraints());
    stage->C() = t.C();
    stage->D() = t.D();
    stage->e() = w.eq.head(t.numConstraints());
    return true;
  }

  bool evaluateStage(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                     const Eigen::VectorXd& x_next, ShootingWorkspace& workspace,
                     StageEvaluation* value) const override {
    evaluate(k, x, u, x_next, static_cast<Workspace&>(workspace), value);
    return true;
  }

  bool approximateTerminal(const Eigen::VectorXd& x, ShootingWorkspace& workspace,
                           LqTerminal* terminal, StageEvaluation* value) const override {
    auto& w = static_cast<Workspace&>(workspace);
    evaluateTerminal(x, workspace, value);
    terminal->Q = truth_.terminal().Q;
    terminal->q = truth_.terminal().q;
    terminal->q.noalias() += truth_.terminal().Q * x;
    (void)w;
    return true;
  }

  bool evaluateTerminal(const Eigen::VectorXd& x, ShootingWorkspace& workspace,
                        StageEvaluation* value) const override {
    auto& w = static_cast<Workspace&>(workspace);
    w.Qx.noalias() = truth_.terminal().Q * x;
    value->cost = 0.5 * x.dot(w.Qx) + truth_.terminal().q.dot(x);
    value->dynamics_defect_sq = 0.0;
    value->equality_sq = 0.0;
    return true;
  }

  const LqProblem& truth() const { return truth_; }

 private:
  void evaluate(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                const Eigen::VectorXd& x_next, Workspace& w, StageEvaluation* value) const {
    const LqStage& t = truth_.stage(k);
    w.Qx.noalias() = t.Q * x;
    w.Sx.noalias() = t.S * x;
    w.Ru.noalias() = t.R * u;
    value->cost = 0.5 * x.dot(w.Qx) + u.dot(w.Sx) + 0.5 * u.dot(w.Ru) + t.q.dot(x) + t.r.dot(u);
    w.gx = w.Qx + t.q;
    w.gx.noalias() += t.S.transpose() * u;
    w.gu = w.Sx + w.Ru + t.r;
    w.defect = t.b - x_next;
    w.defect.noalias() += t.A * x;
    w.defect.noalias() += t.B * u;
    const int nc = t.numConstraints();
    auto eq = w.eq.head(nc);
    eq = t.e();
    eq.noalias() += t.C() * x;
    eq.noalias() += t.D() * u;
    value->dynamics_defect_sq = w.defect.squaredNorm();
    value->equality_sq = eq.squaredNorm();
  }

  LqProblem truth_;
  double dt_;
};

/// Unicycle dynamics, s = (p_x, p_y, heading, v), u = (a, ω, a_lat):
/// ṗ = v (cos ψ, sin ψ), ψ̇ = ω, v̇ = a. (a_lat only enters the equality and the cost.)
struct UnicycleDynamics {
  using State = Eigen::Matrix<double, 4, 1>;
  using Input = Eigen::Matrix<double, 3, 1>;
  void flowMap(const State& s, const Input& u, State* f) const {
    *f << s(3) * std::cos(s(2)), s(3) * std::sin(s(2)), u(1), u(0);
  }
  void linearize(const State& s, const Input& u, State* f, Eigen::Matrix<double, 4, 4>* A,
                 Eigen::Matrix<double, 4, 3>* B) const {
    flowMap(s, u, f);
    A->setZero();
    (*A)(0, 2) = -s(3) * std::sin(s(2));
    (*A)(0, 3) = std::cos(s(2));
    (*A)(1, 2) = s(3) * std::cos(s(2));
    (*A)(1, 3) = std::sin(s(2));
    B->setZero();
    (*B)(2, 1) = 1.0;
    (*B)(3, 0) = 1.0;
  }
};

/// Drive a unicycle from x̂ to a goal pose at rest in T = N dt, RK4 per interval, with the
/// nonlinear equality h = a_lat − v ω = 0 (a_lat is the lateral acceleration, penalized in the
/// cost), i.e. C = [0 0 0 −ω], D = [0 −v 1] (full row rank).
///   l_k = dt (½ (s − g)ᵀ W_s (s − g) + ½ uᵀ W_u u),   l_N = ½ (s − g)ᵀ W_N (s − g).
/// The cost is quadratic in (s, u), so its Hessian is exact; Gauss-Newton drops only the
/// curvature of the dynamics and of h.
class UnicycleProblem : public ShootingProblem {
 public:
  using State = UnicycleDynamics::State;
  using Input = UnicycleDynamics::Input;

  struct Workspace : ShootingWorkspace {
    Rk4Integrator<4, 3> rk4;
    State s_next;
    Eigen::Matrix<double, 4, 4> A;
    Eigen::Matrix<double, 4, 3> B;
  };

  explicit UnicycleProblem(int horizon = 30, double dt = 0.05) : n_(horizon), dt_(dt) {
    goal_ << 1.5, 1.0, 0.0, 0.0;
    w_state_ << 0.1, 0.1, 0.01, 0.1;
    w_input_ << 1.0, 1.0, 0.5;
    w_terminal_ << 100.0, 100.0, 10.0, 10.0;
  }

  int stateDim() const override { return 4; }
  int inputDim() const override { return 3; }
  int horizon() const override { return n_; }
  int maxEqualityConstraints() const override { return 1; }
  double nodeTime(int k) const override { return dt_ * k; }
  std::unique_ptr<ShootingWorkspace> makeWorkspace() const override {
    return std::make_unique<Workspace>();
  }

  bool approximateStage(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                        const Eigen::VectorXd& x_next, ShootingWorkspace& workspace,
                        LqStage* stage, StageEvaluation* value) const override {
    auto& w = static_cast<Workspace&>(workspace);
    const State s = x;
    const Input in = u;
    w.rk4.stepWithSensitivities(dynamics_, s, in, dt_, &w.s_next, &w.A, &w.B);
    stage->A = w.A;
    stage->B = w.B;
    stage->b = w.s_next - x_next;
    stage->Q = (dt_ * w_state_).asDiagonal();
    stage->S.setZero();
    stage->R = (dt_ * w_input_).asDiagonal();
    stage->q = dt_ * w_state_.cwiseProduct(s - goal_);
    stage->r = dt_ * w_input_.cwiseProduct(in);
    stage->setNumConstraints(1);
    stage->C() << 0.0, 0.0, 0.0, -in(1);
    stage->D() << 0.0, -s(3), 1.0;
    stage->e()(0) = equality(s, in);
    value->cost = stageCost(s, in);
    value->dynamics_defect_sq = stage->b.squaredNorm();
    value->equality_sq = stage->e().squaredNorm();
    return stage->A.allFinite() && stage->b.allFinite() && std::isfinite(value->cost);
  }

  bool evaluateStage(int k, const Eigen::VectorXd& x, const Eigen::VectorXd& u,
                     const Eigen::VectorXd& x_next, ShootingWorkspace& workspace,
                     StageEvaluation* value) const override {
    auto& w = static_cast<Workspace&>(workspace);
    const State s = x;
    const Input in = u;
    w.rk4.step(dynamics_, s, in, dt_, &w.s_next);
    value->cost = stageCost(s, in);
    value->dynamics_defect_sq = (w.s_next - x_next).squaredNorm();
    const double h = equality(s, in);
    value->equality_sq = h * h;
    return std::isfinite(value->cost) && std::isfinite(value->dynamics_defect_sq);
  }

  bool approximateTerminal(const Eigen::VectorXd& x, ShootingWorkspace& workspace,
                           LqTerminal* terminal, StageEvaluation* value) const override {
    const State s = x;
    terminal->Q = w_terminal_.asDiagonal();
    terminal->q = w_terminal_.cwiseProduct(s - goal_);
    value->cost = terminalCost(s);
    return std::isfinite(value->cost);
  }

  bool evaluateTerminal(const Eigen::VectorXd& x, ShootingWorkspace& workspace,
                        StageEvaluation* value) const override {
    value->cost = terminalCost(x);
    return std::isfinite(value->cost);
  }

  // The NLP functions, for checks in the tests.
  State flow(const State& s, const Input& u) const {
    Rk4Integrator<4, 3> rk4;
    State next;
    rk4.step(dynamics_, s, u, dt_, &next);
    return next;
  }
  double stageCost(const State& s, const Input& u) const {
    return dt_ * (0.5 * (s - goal_).cwiseAbs2().dot(w_state_) + 0.5 * u.cwiseAbs2().dot(w_input_));
  }
  double terminalCost(const State& s) const {
    return 0.5 * (s - goal_).cwiseAbs2().dot(w_terminal_);
  }
  static double equality(const State& s, const Input& u) { return u(2) - s(3) * u(1); }
  const State& goal() const { return goal_; }

 private:
  int n_;
  double dt_;
  UnicycleDynamics dynamics_;
  State goal_, w_state_, w_terminal_;
  Input w_input_;
};

}  // namespace legged_nmpc::testing
