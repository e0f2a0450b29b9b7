// Compiled once (for the sim-side library: it drives MujocoSim): ClosedLoop is not a template,
// and inlining it into its users recompiled the MPC, the WBC and the simulator in each of them.
#include "legged_nmpc/runner/closed_loop.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "legged_nmpc/mpc/mpc.h"
#include "legged_nmpc/ocp/locomotion_problem.h"
#include "legged_nmpc/runner/settings_check.h"
#include "legged_nmpc/sim/mujoco_sim.h"

namespace legged_nmpc {
namespace {

// 1 − ‖f_t‖ / (μ f_n), min over feet in contact (flat floor: n = e_z); NaN if none.
double frictionMargin(const SimContacts& contacts, double mu) {
  double margin = std::numeric_limits<double>::quiet_NaN();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const auto i = static_cast<std::size_t>(leg);
    const Eigen::Vector3d& f = contacts.f_W[i];
    if (!contacts.foot_in_contact[i] || !(f.z() > 0.0)) continue;
    const double m = 1.0 - f.head<2>().norm() / (mu * f.z());
    margin = std::isfinite(margin) ? std::min(margin, m) : m;
  }
  return margin;
}

// Policies the latency model may hold in flight: all solves within a fixed latency; with the
// measured solve time, up to 4 MPC periods of it.
int delaySlots(const ClosedLoopConfig& config, double dt) {
  const long period = config.mpc.periodSteps(dt);
  const long delay = config.mpc.latency_mode == LatencyMode::kMeasured
                         ? 4 * period
                         : PolicyDelay::steps(config.mpc.latency_ms * 1e-3, dt);
  return PolicyDelay::slotsFor(delay, period);
}

}  // namespace

ClosedLoopFiles ClosedLoopFiles::fromRoot(const std::string& root) {
  ClosedLoopFiles f;
  f.robot_yaml = root + "/config/anymal_c/robot.yaml";
  f.task_yaml = root + "/config/anymal_c/task.yaml";
  f.gaits_yaml = root + "/config/anymal_c/gaits.yaml";
  f.wbc_yaml = root + "/config/anymal_c/wbc.yaml";
  f.mpc_yaml = root + "/config/anymal_c/mpc.yaml";
  f.estimator_yaml = root + "/config/anymal_c/estimator.yaml";
  f.sensors_yaml = root + "/config/anymal_c/sensors.yaml";
  f.scene_xml = root + "/urdf/scene.xml";
  return f;
}

ClosedLoopConfig loadClosedLoopConfig(const ClosedLoopFiles& files,
                                      const std::string& scenario_yaml) {
  ClosedLoopConfig c{loadLegFrames(files.robot_yaml), loadTaskSettings(files.task_yaml),
                     loadGaitLibrary(files.gaits_yaml), loadWbcSettings(files.wbc_yaml),
                     loadMpcSettings(files.mpc_yaml), loadEstimatorSettings(files.estimator_yaml),
                     SimSettings{}, Scenario{}, 10};
  c.scenario = loadScenario(scenario_yaml, c.gaits.names());
  const Scenario& s = c.scenario;
  if (s.mpc.rate_hz) c.mpc.rate_hz = *s.mpc.rate_hz;
  if (s.mpc.sqp_iterations) c.mpc.sqp.max_iterations = *s.mpc.sqp_iterations;
  if (s.mpc.latency_ms) {
    c.mpc.latency_ms = *s.mpc.latency_ms;
    c.mpc.latency_mode = LatencyMode::kFixed;
  }
  if (s.mpc.dynamics) c.task.centroidal_model = parseCentroidalModelKind(*s.mpc.dynamics);
  if (s.mpc.friction_coefficient) {
    c.task.friction_cone.friction_coefficient = *s.mpc.friction_coefficient;
  }
  c.mpc.validate();
  checkSettingsFitTogether(c.mpc, c.wbc, c.gaits,
                           files.mpc_yaml + " (with the scenario's mpc overrides)", files.wbc_yaml,
                           files.gaits_yaml);
  c.sim.scene_path = files.scene_xml;
  if (s.floor_friction) c.sim.floor_friction = *s.floor_friction;
  c.sim.base_mass_add = s.base_mass_add;
  c.sim.sensor_noise = s.sensor_noise;
  c.sim.noise = loadSensorModel(files.sensors_yaml);
  c.sim.noise.scale = s.sensor_noise_scale;
  if (!s.estimator.empty()) c.estimator.kind = estimatorKindFromString(s.estimator);
  c.sim.noise_seed = static_cast<std::uint64_t>(s.seed);
  validateSimSettings(c.sim);
  return c;
}

ClosedLoop::ClosedLoop(const ClosedLoopConfig& config)
    : config_(checkedConfig(config)),
      model_(loadRobotModel(config.legs)),
      mpc_(std::make_unique<Mpc>(model_, config.legs, config.task, config.gaits, config.mpc)),
      wbc_(model_, config.legs, config.wbc),
      sim_(std::make_unique<MujocoSim>(config.sim)),
      delay_(mpc_->problem().horizon(), delaySlots(config_, sim_->timestep())) {
  q_ = Eigen::VectorXd::Zero(model_.nq());
  v_ = Eigen::VectorXd::Zero(model_.nv());
  if (config.estimator.kind != EstimatorKind::kGroundTruth) {
    estimator_ = std::make_unique<StateEstimator>(model_, config.estimator);
  }
}

ClosedLoop::~ClosedLoop() = default;

const ClosedLoopConfig& ClosedLoop::checkedConfig(const ClosedLoopConfig& config) {
  if (config.wbc.use_feedback_gains && !config.mpc.sqp.use_feedback_policy) {
    throw std::invalid_argument(
        "ClosedLoop: wbc.yaml use_feedback_gains is true but mpc.yaml sqp.use_feedback_policy "
        "is false: the policy would carry no gains; set sqp.use_feedback_policy: true");
  }
  return config;
}

ClosedLoopResult ClosedLoop::run(const std::string& out_dir, ClosedLoopObserver* observer) {
  const Scenario& sc = config_.scenario;
  const double dt = sim_->timestep();
  const long total_steps = std::lround(sc.duration / dt);
  const long mpc_period = config_.mpc.periodSteps(dt);
  const long fixed_delay = PolicyDelay::steps(config_.mpc.latency_ms * 1e-3, dt);
  const bool measured_latency = config_.mpc.latency_mode == LatencyMode::kMeasured;

  sim_->resetStanding(config_.legs.default_joint_positions);
  if (sc.floor_friction) sim_->setFloorFriction(*sc.floor_friction);
  const double mu = sim_->floorFriction();
  if (estimator_) {
    // The odometry frame is the start pose (a robot defines its world where it starts); the
    // first sample, at t = 0, then propagates over one step from there.
    const SimBaseState& b0 = sim_->base();
    estimator_->reset(sim_->time() - dt, b0.quat_WB.toRotationMatrix(), b0.p_WB, b0.v_WB);
  }

  std::FILE* csv = nullptr;
  if (!out_dir.empty()) {
    csv = std::fopen((out_dir + "/log.csv").c_str(), "w");
    if (csv == nullptr) throw std::runtime_error("cannot write " + out_dir + "/log.csv");
    writeCsvHeader(csv);
  }

  ClosedLoopResult result;
  result.samples.reserve(static_cast<std::size_t>(total_steps) + 1);
  std::size_t next_command = 0, next_push = 0;
  Eigen::Vector3d command = Eigen::Vector3d::Zero();
  double command_start = 0.0;
  std::string gait = config_.mpc.initial_gait;
  JointTorques tau = JointTorques::Zero();
  const auto wall_start = std::chrono::steady_clock::now();
  for (long step = 0; step < total_steps; ++step) {
    const double t = static_cast<double>(step) * dt;
    // 1. scenario events
    while (next_command < sc.commands.size() && sc.commands[next_command].t <= t + 1e-9) {
      const ScenarioCommand& c = sc.commands[next_command++];
      mpc_->setCommand({c.vx, c.vy, c.wz});
      const VelocityCommand& used = mpc_->command();
      command = Eigen::Vector3d(used.forward, used.lateral, used.yaw_rate);
      command_start = t;
      if (!c.gait.empty()) {
        if (mpc_->requestGait(c.gait, t) != MpcStatus::kOk) {
          throw std::runtime_error("scenario " + sc.source + ": " + mpc_->lastError());
        }
        gait = c.gait;
      }
    }
    while (next_push < sc.pushes.size() && sc.pushes[next_push].t <= t + 1e-9) {
      const ScenarioPush& p = sc.pushes[next_push++];
      sim_->applyPush(p.force, Eigen::Vector3d::Zero(), p.duration);
    }
    // 3. latency model (the estimator reads the active plan's contacts)
    delay_.advance(step);
    // 2. state estimate
    const bool estimate_ok = estimateState(t);
    // 4. MPC
    bool updated = false;
    if (step % mpc_period == 0 && estimate_ok) {
      const StateVector& s = wbc_.measuredState(q_, v_);
      mpc_->update(t, s);
      updated = true;
      const MpcUpdateInfo& info = mpc_->info();
      if (info.status == MpcStatus::kOk) {
        const long delay = step == 0 ? 0
                           : measured_latency
                               ? PolicyDelay::steps(info.solve_ms * 1e-3, dt, true)
                               : fixed_delay;
        delay_.submit(mpc_->policy(), step, delay);
      }
    }
    // 5. WBC (an unusable estimate: safe mode, as for a policy it cannot use)
    const WbcStatus wbc_status = wbc_.compute(estimate_ok ? delay_.active() : no_policy_, t, q_,
                                              v_, measured_contacts_, &tau);
    // 6. simulate, log, check
    const SimStatus sim_status = sim_->step(tau);
    RunSample sample;
    const SimBaseState& base = sim_->base();
    // After an unstable step MuJoCo has reset its clock and state (to one step from qpos0 at
    // t = 0): the sample keeps the run's time.
    sample.t = sim_status == SimStatus::kUnstable ? t + dt : sim_->time();
    sample.sim_unstable = sim_status == SimStatus::kUnstable;
    sample.non_finite_torque = sim_status == SimStatus::kNonFiniteTorque;
    sample.p_WB = base.p_WB;
    sample.theta_WB = base.theta_WB;
    sample.v_WB = base.v_WB;
    sample.omega_W = base.omega_WB_W;
    if (sample.sim_unstable && !result.samples.empty()) {
      // The reset state is not the robot's: the metrics keep its last real pose.
      const RunSample& last = result.samples.back();
      sample.p_WB = last.p_WB;
      sample.theta_WB = last.theta_WB;
      sample.v_WB = last.v_WB;
      sample.omega_W = last.omega_W;
    }
    sample.command = command;
    sample.command_start = command_start;
    sample.non_foot_contacts = sim_->contacts().non_foot_contacts;
    sample.friction_margin = frictionMargin(sim_->contacts(), mu);
    sample.saturated_joints = sim_->saturatedJoints();
    sample.contacts_true = ContactFlags(sim_->contacts().foot_in_contact).bits();
    if (estimator_) {
      sample.has_estimate = true;
      sample.p_est = q_.head<3>();
      sample.theta_est = q_.segment<3>(3);
      sample.v_est = v_.head<3>();
      sample.contacts_est = measured_contacts_.bits();
      sample.estimate_valid = estimate_ok;
    }
    sample.mpc_updated = updated;
    sample.wbc_safe_mode = isSafeMode(wbc_status);
    if (updated) {
      sample.solve_ms = mpc_->info().solve_ms;
      sample.sqp_failed = mpc_->info().status != MpcStatus::kOk;
    }
    result.samples.push_back(sample);
    if (csv != nullptr && step % config_.log_every_steps == 0) {
      writeCsvRow(csv, sample, gait, wbc_status);
    }
    if (!fallReason(sample, FallCriteria{}).empty()) break;
    if (observer != nullptr) {
      ClosedLoopRequest request;
      observer->afterStep(*this, result.samples.back(), &request);
      if (request.stop) break;
      if (request.command) {
        mpc_->setCommand({request.command->x(), request.command->y(), request.command->z()});
        const VelocityCommand& used = mpc_->command();
        command = Eigen::Vector3d(used.forward, used.lateral, used.yaw_rate);
        command_start = t + dt;
      }
      if (!request.gait.empty() && mpc_->requestGait(request.gait, t + dt) == MpcStatus::kOk) {
        gait = request.gait;
      }
      if (request.push_force) {
        sim_->applyPush(*request.push_force, Eigen::Vector3d::Zero(), request.push_duration);
      }
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (csv != nullptr) std::fclose(csv);
  result.metrics = computeMetrics(result.samples, wall);
  if (estimator_) {
    result.metrics.estimation =
        computeEstimationMetrics(result.samples, to_string(config_.estimator.kind),
                                 result.metrics.distance_travelled);
  }
  if (!out_dir.empty()) {
    const std::string path = out_dir + "/metrics.json";
    std::FILE* f = std::fopen(path.c_str(), "w");
    if (f == nullptr) throw std::runtime_error("cannot write " + path);
    const std::string json = metricsToJson(result.metrics);
    std::fputs(json.c_str(), f);
    std::fclose(f);
  }
  return result;
}

// q_, v_ and measured_contacts_ at time t (see the file comment, step 2). False if the
// estimate may not be used.
bool ClosedLoop::estimateState(double t) {
  const SimSensors& sensors = sim_->sensors();
  if (!estimator_) {
    const SimState& truth = sim_->state();
    q_ = truth.q;
    v_ = truth.v;
    measured_contacts_ = ContactFlags(sim_->contacts().foot_in_contact);
    return true;
  }
  sensor_sample_.t = t;
  sensor_sample_.imu_valid = sensors.imu_new;
  sensor_sample_.gyro_B = sensors.imu.omega_I;
  sensor_sample_.accel_B = sensors.imu.acc_I;
  sensor_sample_.encoders_valid = true;
  sensor_sample_.q_joints = sensors.q_joints;
  sensor_sample_.v_joints = sensors.v_joints;
  sensor_sample_.tau_joints = sensors.tau_joints;
  // The prior of the contact detector: the plan the WBC is tracking, at t.
  const Policy& plan = delay_.active();
  ContactFlags planned = ContactFlags::stance();
  if (plan.valid) planned = plan.contacts[static_cast<std::size_t>(plan.intervalAt(t))];
  const EstimatorStatus status = estimator_->update(sensor_sample_, planned);
  const StateEstimate& e = estimator_->estimate();
  q_ = e.q;
  v_ = e.v;
  measured_contacts_ = e.contacts;
  return estimateUsable(status);
}

void ClosedLoop::writeCsvHeader(std::FILE* f) const {
  std::fputs("t,gait,cmd_vx,cmd_vy,cmd_wz,px,py,pz,yaw,pitch,roll,vx,vy,vz,wx,wy,wz,"
             "vx_heading,vy_heading",
             f);
  const char* legs[] = {"LF", "RF", "LH", "RH"};
  const char* joints[] = {"HAA", "HFE", "KFE"};
  for (const char* prefix : {"q", "v", "tau"}) {
    for (const char* leg : legs) {
      for (const char* joint : joints) std::fprintf(f, ",%s_%s_%s", prefix, leg, joint);
    }
  }
  for (const char* prefix : {"contact_plan", "contact_sim"}) {
    for (const char* leg : legs) std::fprintf(f, ",%s_%s", prefix, leg);
  }
  for (const char* prefix : {"f_plan", "f_sim"}) {
    for (const char* leg : legs) {
      for (const char* axis : {"x", "y", "z"}) std::fprintf(f, ",%s_%s_%s", prefix, leg, axis);
    }
  }
  for (const char* leg : legs) std::fprintf(f, ",foot_z_%s", leg);
  std::fputs(",plan_pz,plan_vcom_x,plan_vcom_y,solve_ms,sqp_status,mpc_status,wbc_status", f);
  // What the controllers ran on (the estimate; the truth itself for ground_truth).
  std::fputs(",px_est,py_est,pz_est,yaw_est,pitch_est,roll_est,vx_est,vy_est,vz_est", f);
  for (const char* leg : legs) std::fprintf(f, ",contact_est_%s", leg);
  for (const char* leg : legs) std::fprintf(f, ",contact_probability_%s", leg);
  for (const char* leg : legs) std::fprintf(f, ",f_est_%s_z", leg);
  std::fputs(",estimator_status\n", f);
}

void ClosedLoop::writeCsvRow(std::FILE* f, const RunSample& s, const std::string& gait,
                             WbcStatus wbc_status) const {
  const double c = std::cos(s.theta_WB(0)), sn = std::sin(s.theta_WB(0));
  std::fprintf(f, "%.4f,%s,%.4g,%.4g,%.4g,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f,%.4f,"
               "%.4f,%.4f,%.4f,%.4f",
               s.t, gait.c_str(), s.command.x(), s.command.y(), s.command.z(), s.p_WB.x(),
               s.p_WB.y(), s.p_WB.z(), s.theta_WB(0), s.theta_WB(1), s.theta_WB(2), s.v_WB.x(),
               s.v_WB.y(), s.v_WB.z(), s.omega_W.x(), s.omega_W.y(), s.omega_W.z(),
               c * s.v_WB.x() + sn * s.v_WB.y(), -sn * s.v_WB.x() + c * s.v_WB.y());
  const auto& qj = sim_->jointPositions();
  const auto& vj = sim_->jointVelocities();
  const auto& tau = sim_->appliedTorques();
  for (int j = 0; j < kNumJoints; ++j) std::fprintf(f, ",%.4f", qj(j));
  for (int j = 0; j < kNumJoints; ++j) std::fprintf(f, ",%.4f", vj(j));
  for (int j = 0; j < kNumJoints; ++j) std::fprintf(f, ",%.3f", tau(j));
  const WbcInfo& info = wbc_.info();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    std::fprintf(f, ",%d", info.planned_contacts.inContact(leg) ? 1 : 0);
  }
  const SimContacts& contacts = sim_->contacts();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    std::fprintf(f, ",%d", contacts.foot_in_contact[static_cast<std::size_t>(leg)] ? 1 : 0);
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const auto fp = info.u.segment<3>(input_index::contactForce(leg));
    std::fprintf(f, ",%.2f,%.2f,%.2f", fp.x(), fp.y(), fp.z());
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Eigen::Vector3d& fs = contacts.f_W[static_cast<std::size_t>(leg)];
    std::fprintf(f, ",%.2f,%.2f,%.2f", fs.x(), fs.y(), fs.z());
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    std::fprintf(f, ",%.4f", sim_->footPositions()[static_cast<std::size_t>(leg)].z());
  }
  const StateVector& x_plan = info.sample.x;
  std::fprintf(f, ",%.4f,%.4f,%.4f", x_plan(state_index::kBasePosition + 2),
               x_plan(state_index::kComVelocity), x_plan(state_index::kComVelocity + 1));
  const MpcUpdateInfo& mpc = mpc_->info();
  std::fprintf(f, ",%.3f,%s,%s,%s", mpc.solve_ms, to_string(mpc.sqp_status),
               to_string(mpc.status), to_string(wbc_status));
  std::fprintf(f, ",%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.4f,%.4f,%.4f", q_(0), q_(1), q_(2), q_(3),
               q_(4), q_(5), v_(0), v_(1), v_(2));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    std::fprintf(f, ",%d", measured_contacts_.inContact(leg) ? 1 : 0);
  }
  // The contact detector's evidence (ground truth: the measured contact, the true force).
  for (int leg = 0; leg < kNumLegs; ++leg) {
    std::fprintf(f, ",%.3f", estimator_ ? estimator_->estimate().contact_probability[leg]
                                        : (measured_contacts_.inContact(leg) ? 1.0 : 0.0));
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    std::fprintf(f, ",%.2f", estimator_ ? estimator_->estimate().foot_force_W[leg].z()
                                        : contacts.f_W[static_cast<std::size_t>(leg)].z());
  }
  std::fprintf(f, ",%s\n",
               estimator_ ? to_string(estimator_->estimate().status) : "ground_truth");
}

}  // namespace legged_nmpc
