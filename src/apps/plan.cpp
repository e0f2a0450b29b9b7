/// legged_nmpc_plan — solves one locomotion OCP (paper §2–4) for a named gait and velocity
/// command from the standing state, and prints the SQP iterations and a summary of the plan.
///
///   legged_nmpc_plan [--gait trot] [--vx 0.5] [--vy 0] [--wz 0] [--dynamics srbd|full]
///                    [--iterations 10] [--threads 2] [--csv FILE] [--study initial-guess]
///                    [--task FILE] [--robot FILE] [--gaits FILE]
///
/// --study initial-guess reproduces the paper's Table 2 / Fig. 9 study on the stance problem
/// (or the --gait given): iterations to convergence (or the failure status) for state guesses
/// {−10, 0, 1, 10, 20} × S_best with the ideal inputs, and input guesses {−1, 0, 0.5, 1, 2, 5} ×
/// the ideal inputs with S_best, S_best = the standing state.
/// Config files default to the installed share directory (or the source tree's).

#include <sys/stat.h>

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "legged_nmpc/model/model.h"
#include "legged_nmpc/ocp/gait/gait.h"
#include "legged_nmpc/ocp/gait/gait_schedule.h"
#include "legged_nmpc/ocp/locomotion_plan.h"
#include "legged_nmpc/ocp/locomotion_problem.h"
#include "legged_nmpc/ocp/task_settings.h"
#include "legged_nmpc/solver/sqp_solver.h"

namespace {

using namespace legged_nmpc;

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string defaultConfig(const std::string& name) {
  const std::string installed = std::string(LEGGED_NMPC_SHARE_DIR) + "/config/anymal_c/" + name;
  if (exists(installed)) return installed;
  return std::string(LEGGED_NMPC_SOURCE_DIR) + "/config/anymal_c/" + name;
}

void usage(std::FILE* out) {
  std::fprintf(out,
               "usage: legged_nmpc_plan [--gait NAME] [--vx M_S] [--vy M_S] [--wz RAD_S]\n"
               "                        [--dynamics srbd|full] [--iterations N] [--threads N]\n"
               "                        [--csv FILE] [--study initial-guess]\n"
               "                        [--task FILE] [--robot FILE] [--gaits FILE]\n");
}

struct Options {
  std::string gait = "trot";
  bool gait_given = false;
  VelocityCommand command{0.5, 0.0, 0.0};
  bool command_given = false;
  std::string dynamics;  // empty: task.yaml's
  int iterations = 10;
  int threads = 2;
  std::string csv;
  std::string study;
  std::string task = defaultConfig("task.yaml");
  std::string robot = defaultConfig("robot.yaml");
  std::string gaits = defaultConfig("gaits.yaml");
};

[[noreturn]] void badArgument(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  usage(stderr);
  std::exit(2);
}

double parseNumber(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || end == nullptr || *end != '\0' || !std::isfinite(value)) {
    badArgument(flag + " expects a number, got '" + text + "'");
  }
  return value;
}

int parseCount(const std::string& flag, const std::string& text) {
  const double value = parseNumber(flag, text);
  if (value < 1 || value != std::floor(value) || value > 100000) {
    badArgument(flag + " expects a positive integer, got '" + text + "'");
  }
  return static_cast<int>(value);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-h" || arg == "--help") {
      usage(stdout);
      std::exit(0);
    }
    if (i + 1 >= argc) badArgument("unexpected argument '" + arg + "' (or missing value)");
    const std::string value = argv[++i];
    if (arg == "--gait") {
      o.gait = value;
      o.gait_given = true;
    } else if (arg == "--vx") {
      o.command.forward = parseNumber(arg, value);
      o.command_given = true;
    } else if (arg == "--vy") {
      o.command.lateral = parseNumber(arg, value);
      o.command_given = true;
    } else if (arg == "--wz") {
      o.command.yaw_rate = parseNumber(arg, value);
      o.command_given = true;
    } else if (arg == "--dynamics") {
      if (value != "srbd" && value != "full") {
        badArgument("--dynamics expects 'srbd' or 'full', got '" + value + "'");
      }
      o.dynamics = value;
    } else if (arg == "--iterations") {
      o.iterations = parseCount(arg, value);
    } else if (arg == "--threads") {
      o.threads = parseCount(arg, value);
    } else if (arg == "--csv") {
      o.csv = value;
    } else if (arg == "--study") {
      if (value != "initial-guess") {
        badArgument("--study expects 'initial-guess', got '" + value + "'");
      }
      o.study = value;
    } else if (arg == "--task") {
      o.task = value;
    } else if (arg == "--robot") {
      o.robot = value;
    } else if (arg == "--gaits") {
      o.gaits = value;
    } else {
      badArgument("unknown option '" + arg + "'");
    }
  }
  return o;
}

void printIterations(const SqpResult& r) {
  std::printf("  iter        cost       theta        step      alpha      ms\n");
  for (std::size_t i = 0; i < r.statistics.size(); ++i) {
    const SqpIterationStats& s = r.statistics[i];
    std::printf("  %4zu  %10.4f  %10.3e  %10.3e  %9.3g  %6.2f\n", i + 1, s.cost,
                s.constraint_violation, s.step_rms, s.alpha, s.total_ms);
  }
  std::printf("  status %s after %d iterations: cost %.6f, theta %.3e, %.1f ms\n",
              to_string(r.status), r.iterations, r.cost, r.constraint_violation,
              r.total_ms);
}

void printSummary(const LocomotionProblem& problem, const SqpResult& r) {
  const PlanSummary s = summarizePlan(problem, r);
  std::printf("\nplan summary (mg/4 = %.2f N)\n", problem.mass() * 9.81 / 4.0);
  std::printf("  mean force in stance [N]       f_x       f_y       f_z\n");
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Eigen::Vector3d& f = s.mean_stance_force[leg];
    std::printf("    %-2s                      %8.3f  %8.3f  %8.3f\n", kLegNames[leg], f.x(),
                f.y(), f.z());
  }
  std::printf("  normal force range (stance)   %.3f .. %.3f N\n", s.min_normal_force,
              s.max_normal_force);
  std::printf("  max tangential force (stance) %.3g N\n", s.max_tangential_force);
  std::printf("  max swing force               %.3g N\n", s.max_swing_force);
  std::printf("  max foot velocity in stance   %.3g m/s\n", s.max_stance_foot_speed);
  std::printf("  min friction margin           %.3f N (>= 0: inside the cone)\n",
              s.min_friction_margin);
  std::printf("  max joint velocity            %.3g rad/s\n", s.max_joint_velocity);
  std::printf("  v_com at the horizon end      [% .4f % .4f % .4f] m/s\n",
              s.final_com_velocity.x(), s.final_com_velocity.y(), s.final_com_velocity.z());
  std::printf("  base at the horizon end       [% .4f % .4f % .4f] m\n",
              s.final_base_position.x(), s.final_base_position.y(), s.final_base_position.z());
  if (s.num_apexes > 0) {
    std::printf("  swing apex error              %.4f m over %d swings\n", s.max_apex_error,
                s.num_apexes);
  }
}

std::string outcome(const SqpResult& r) {
  if (r.status == SqpStatus::kConverged) return std::to_string(r.iterations);
  return std::string(to_string(r.status)) + " (" + std::to_string(r.iterations) + ")";
}

void runStudy(LocomotionProblem& problem, SqpSolver& solver, const StateVector& s_best) {
  std::vector<Eigen::VectorXd> x_ideal, u_ideal;
  problem.idealGuess(s_best, &x_ideal, &u_ideal);
  std::printf("\ninitial-guess study (paper Table 2 and Fig. 9): iterations to convergence\n");
  std::printf("  state guess (inputs = ideal)       iterations\n");
  for (double c : {-10.0, 0.0, 1.0, 10.0, 20.0}) {
    std::vector<Eigen::VectorXd> x = x_ideal;
    for (auto& xk : x) xk *= c;
    const SqpResult& r = solver.solve(s_best, x, u_ideal);
    std::printf("  %6.1f x S_best                    %s\n", c, outcome(r).c_str());
  }
  std::printf("  input guess (states = S_best)      iterations\n");
  for (double c : {-1.0, 0.0, 0.5, 1.0, 2.0, 5.0}) {
    std::vector<Eigen::VectorXd> u = u_ideal;
    for (auto& uk : u) uk *= c;
    const SqpResult& r = solver.solve(s_best, x_ideal, u);
    std::printf("  %6.1f x u_best                    %s\n", c, outcome(r).c_str());
  }
}

}  // namespace

int main(int argc, char** argv) {
  const Options o = parse(argc, argv);
  try {
    const LegFrames legs = loadLegFrames(o.robot);
    const RobotModel model = loadRobotModel(legs);
    TaskSettings task = loadTaskSettings(o.task);
    if (!o.dynamics.empty()) task.centroidal_model = parseCentroidalModelKind(o.dynamics);
    const GaitLibrary library = loadGaitLibrary(o.gaits);
    // The study is the paper's stance study unless a gait is asked for.
    const std::string gait = !o.study.empty() && !o.gait_given ? "stance" : o.gait;
    const VelocityCommand command =
        !o.study.empty() && !o.command_given ? VelocityCommand{} : o.command;
    const GaitSchedule schedule(library, gait, 0.0);  // throws listing the known gaits

    LocomotionProblem problem(model, legs, task);
    const StateVector x0 = problem.standingState();
    problem.setup(0.0, x0, schedule.modeSchedule(0.0, task.horizon), command);
    SqpSettings sqp;
    sqp.max_iterations = o.iterations;
    sqp.num_threads = o.threads;
    SqpSolver solver(problem, sqp);

    const VelocityCommand& c = problem.referenceGenerator().command();
    std::printf("legged_nmpc_plan: gait %s, command v_x %.3f m/s, v_y %.3f m/s, w_z %.3f rad/s, "
                "%s dynamics\n",
                gait.c_str(), c.forward, c.lateral, c.yaw_rate,
                to_string(problem.centroidalModelKind()));
    std::printf("  horizon %.3f s, N = %d intervals, RK4, %d threads, from the standing state\n\n",
                task.horizon, problem.horizon(), solver.numThreads());

    if (!o.study.empty()) {
      runStudy(problem, solver, x0);
      return 0;
    }
    std::vector<Eigen::VectorXd> xg, ug;
    problem.standingGaitGuess(x0, &xg, &ug);
    const SqpResult& r = solver.solve(x0, xg, ug);
    printIterations(r);
    printSummary(problem, r);
    if (!o.csv.empty()) {
      std::ofstream out(o.csv);
      if (!out) throw std::runtime_error("cannot write " + o.csv);
      writePlanCsv(problem, r, out);
      std::printf("\nwrote %s (%d rows)\n", o.csv.c_str(), problem.horizon() + 1);
    }
    return isUsable(r.status) ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
