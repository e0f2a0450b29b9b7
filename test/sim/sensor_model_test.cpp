// Tests of the simulator's sensor model (SimNoiseSettings in legged_nmpc/sim/sim_settings.h,
// applied by MujocoSim) and of its strict loader (loadSensorModel, config/anymal_c/sensors.yaml).
// Oracles: the simulator's ground truth (the error is reading - truth), the configured
// densities and stds through their documented discretization (per-sample std = density /
// sqrt(T), random walk std = density sqrt(t)), sample statistics with their standard errors
// (a sample std of n normal draws has the relative standard error 1/sqrt(2n)), and twins.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "legged_nmpc/model/leg_frames.h"
#include "legged_nmpc/common/config.h"
#include "legged_nmpc/sim/mujoco_sim.h"
#include "legged_nmpc/sim/sim_settings.h"

namespace legged_nmpc {
namespace {

using Vector12 = MujocoSim::Vector12;
using Vector18 = MujocoSim::Vector18;

const std::string kSourceDir = LEGGED_NMPC_SOURCE_DIR;
const std::string kScenePath = kSourceDir + "/urdf/scene.xml";
const std::string kSensorsYaml = kSourceDir + "/config/anymal_c/sensors.yaml";

Vector12 defaultJoints() {
  static const Vector12 q = loadLegFrames(kSourceDir + "/config/anymal_c/robot.yaml")
                                .default_joint_positions;
  return q;
}

// Joint PD to the default posture on the CLEAN joint readout (so the trajectory does not
// depend on the sensor model).
Vector12 standingPd(const MujocoSim& sim) {
  return 300.0 * (defaultJoints() - sim.jointPositions()) - 10.0 * sim.jointVelocities();
}

// A model with every error off; tests switch on what they measure.
SimNoiseSettings noErrors() {
  SimNoiseSettings n;
  n.gyro = {0.0, 0.0, 0.0};
  n.accelerometer = {0.0, 0.0, 0.0};
  n.joint_position_resolution = 0.0;
  n.joint_position_noise = 0.0;
  n.joint_velocity_noise = 0.0;
  n.joint_torque_noise = 0.0;
  return n;
}

SimSettings withModel(const SimNoiseSettings& noise, std::uint64_t seed = 1) {
  SimSettings s;
  s.sensor_noise = true;
  s.noise = noise;
  s.noise_seed = seed;
  return s;
}

// The robot at rest in the air without gravity: nothing moves and a step is cheap (no
// contacts), for the statistics that need many steps but no motion.
void floatWithoutGravity(MujocoSim& sim) {
  sim.mutableMujocoModel()->opt.gravity[2] = 0.0;
  Vector18 q = Vector18::Zero();
  q(2) = 3.0;
  q.tail<12>() = defaultJoints();
  sim.reset(q, Vector18::Zero());
}

Eigen::Vector3d gyroError(const MujocoSim& sim) {
  return sim.sensors().imu.omega_I - sim.imuGroundTruth().omega_I;
}
Eigen::Vector3d accelError(const MujocoSim& sim) {
  return sim.sensors().imu.acc_I - sim.imuGroundTruth().acc_I;
}

// Sample mean, std and lag-1 autocorrelation of a pooled set of series (one per axis).
struct Stats {
  double mean = 0.0, std_dev = 0.0, lag1 = 0.0;
  double n = 0.0;
};
Stats statsOf(const std::vector<std::vector<double>>& series) {
  Stats st;
  double sum = 0.0, sq = 0.0;
  for (const auto& x : series) {
    for (double v : x) sum += v, sq += v * v, st.n += 1.0;
  }
  st.mean = sum / st.n;
  st.std_dev = std::sqrt(sq / st.n - st.mean * st.mean);
  double cross = 0.0, pairs = 0.0;
  for (const auto& x : series) {
    for (std::size_t k = 1; k < x.size(); ++k) {
      cross += (x[k] - st.mean) * (x[k - 1] - st.mean);
      pairs += 1.0;
    }
  }
  st.lag1 = cross / pairs / (st.std_dev * st.std_dev);
  return st;
}

// ------------------------------------------------------------------------------ IMU errors
// 20000 samples standing still (1 kHz): the white error of gyro and accelerometer has the
// per-sample std density / sqrt(dt) (defaults: 7.37e-4 rad/s, 0.0132 m/s^2), per axis and
// pooled, zero mean, and no correlation between successive samples.
TEST(SensorModel, ImuWhiteNoiseHasTheConfiguredPerSampleStd) {
  SimNoiseSettings noise = noErrors();
  noise.gyro.noise_density = SimNoiseSettings{}.gyro.noise_density;
  noise.accelerometer.noise_density = SimNoiseSettings{}.accelerometer.noise_density;
  MujocoSim sim(kScenePath, withModel(noise, 5));
  sim.resetStanding(defaultJoints());
  constexpr int kSamples = 20000;
  std::vector<std::vector<double>> gyro(3), accel(3);
  for (int k = 0; k < kSamples; ++k) {
    ASSERT_EQ(sim.step(standingPd(sim)), SimStatus::kOk);
    ASSERT_TRUE(sim.sensors().imu_new);
    for (int a = 0; a < 3; ++a) {
      gyro[a].push_back(gyroError(sim)(a));
      accel[a].push_back(accelError(sim)(a));
    }
  }
  const double dt = sim.timestep();
  const double sigma_g = noise.gyro.noise_density / std::sqrt(dt);
  const double sigma_a = noise.accelerometer.noise_density / std::sqrt(dt);
  EXPECT_NEAR(sigma_g, 7.37e-4, 1e-6);  // the documented per-sample value of sensors.yaml
  EXPECT_NEAR(sigma_a, 0.0132, 1e-4);
  for (const auto& [series, sigma] : {std::pair{&gyro, sigma_g}, std::pair{&accel, sigma_a}}) {
    // Pooled: 60000 draws, standard error of the std 0.29 %: 2 % is ~7 standard errors.
    const Stats all = statsOf(*series);
    EXPECT_NEAR(all.std_dev, sigma, 0.02 * sigma);
    EXPECT_LT(std::abs(all.mean), 5.0 * sigma / std::sqrt(all.n));
    EXPECT_LT(std::abs(all.lag1), 5.0 / std::sqrt(all.n));  // white: independent samples
    for (int a = 0; a < 3; ++a) {  // per axis: 20000 draws, standard error 0.5 %
      EXPECT_NEAR(statsOf({(*series)[a]}).std_dev, sigma, 0.03 * sigma) << "axis " << a;
    }
    std::printf("[ measured ] per-sample std %.4g (configured %.4g), lag-1 corr %.3g\n",
                all.std_dev, sigma, all.lag1);
  }
}

// The initial bias: across 2000 seeds its spread per axis is initial_bias_std (6000 draws per
// sensor, standard error of the std 0.9 %: 4 % is > 4 standard errors); within a run without
// random walk it stays exactly constant, and it is what the reading carries.
TEST(SensorModel, InitialBiasHasTheConfiguredSpreadAcrossSeedsAndIsConstantWithinARun) {
  SimNoiseSettings noise = noErrors();
  noise.gyro.initial_bias_std = SimNoiseSettings{}.gyro.initial_bias_std;
  noise.accelerometer.initial_bias_std = SimNoiseSettings{}.accelerometer.initial_bias_std;
  MujocoSim sim(kScenePath, withModel(noise));
  constexpr int kSeeds = 2000;
  std::vector<std::vector<double>> gyro(1), accel(1);
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sim.setNoiseSeed(static_cast<std::uint64_t>(seed));
    sim.resetStanding(defaultJoints());
    ASSERT_TRUE(sim.sensors().imu_new);
    ASSERT_EQ(sim.sensors().imu_sample, 0);
    for (int a = 0; a < 3; ++a) {
      // The reading at reset carries exactly the sim's bias (no white noise configured).
      ASSERT_NEAR(gyroError(sim)(a), sim.gyroBias()(a), 1e-15);
      ASSERT_NEAR(accelError(sim)(a), sim.accelBias()(a), 1e-14);
      gyro[0].push_back(sim.gyroBias()(a));
      accel[0].push_back(sim.accelBias()(a));
    }
  }
  const Stats g = statsOf(gyro), acc = statsOf(accel);
  EXPECT_NEAR(g.std_dev, noise.gyro.initial_bias_std, 0.04 * noise.gyro.initial_bias_std);
  EXPECT_NEAR(acc.std_dev, noise.accelerometer.initial_bias_std,
              0.04 * noise.accelerometer.initial_bias_std);
  EXPECT_LT(std::abs(g.mean), 5.0 * noise.gyro.initial_bias_std / std::sqrt(g.n));
  EXPECT_LT(std::abs(acc.mean), 5.0 * noise.accelerometer.initial_bias_std / std::sqrt(acc.n));
  std::printf("[ measured ] initial bias std over %d seeds: gyro %.4g (configured %.4g), "
              "accel %.4g (configured %.4g)\n",
              kSeeds, g.std_dev, noise.gyro.initial_bias_std, acc.std_dev,
              noise.accelerometer.initial_bias_std);

  // Constant within a run (random walk 0) while the robot moves, and redrawn identically by a
  // reset with the same seed.
  sim.setNoiseSeed(77);
  sim.resetStanding(defaultJoints());
  const Eigen::Vector3d b_g = sim.gyroBias(), b_a = sim.accelBias();
  EXPECT_GT(b_g.norm(), 0.0);
  for (int k = 0; k < 1000; ++k) {
    if (k == 200) sim.applyPush(Eigen::Vector3d(80.0, 40.0, 0.0), Eigen::Vector3d::Zero(), 0.1);
    ASSERT_EQ(sim.step(standingPd(sim)), SimStatus::kOk);
    ASSERT_EQ(sim.gyroBias(), b_g);
    ASSERT_EQ(sim.accelBias(), b_a);
    ASSERT_LT((gyroError(sim) - b_g).cwiseAbs().maxCoeff(), 1e-14) << k;
    ASSERT_LT((accelError(sim) - b_a).cwiseAbs().maxCoeff(), 1e-13) << k;
  }
  sim.resetStanding(defaultJoints());
  EXPECT_EQ(sim.gyroBias(), b_g);
  EXPECT_EQ(sim.accelBias(), b_a);
  sim.setNoiseSeed(78);
  sim.resetStanding(defaultJoints());
  EXPECT_NE(sim.gyroBias(), b_g);
  EXPECT_NE(sim.accelBias(), b_a);
}

// The bias random walk: over 200 seeds, b(t) - b(0) has the std K sqrt(t) at t = 16, 64 and
// 256 ms (it doubles when t quadruples), for gyro and accelerometer. Each std comes from 600
// draws (standard error 2.9 %: 12 % is > 4 standard errors); the two sensors' draws pooled,
// each divided by its K sqrt(t), give 1200 (2.0 %: 8 %). The reading carries the bias.
TEST(SensorModel, BiasRandomWalkGrowsLikeTheSquareRootOfTime) {
  SimNoiseSettings noise = noErrors();
  noise.gyro.bias_random_walk = 1e-4;          // rad/s/sqrt(s)
  noise.accelerometer.bias_random_walk = 2e-3;  // m/s^2/sqrt(s)
  noise.gyro.initial_bias_std = 1e-3;           // the walk is measured from the initial bias
  MujocoSim sim(kScenePath, withModel(noise));
  const std::array<int, 3> kChecks = {16, 64, 256};  // steps = ms
  constexpr int kSeeds = 200;
  std::array<std::vector<std::vector<double>>, 3> gyro, accel, pooled;
  for (int c = 0; c < 3; ++c) gyro[c].resize(1), accel[c].resize(1), pooled[c].resize(1);
  for (int seed = 1; seed <= kSeeds; ++seed) {
    sim.setNoiseSeed(static_cast<std::uint64_t>(seed));
    floatWithoutGravity(sim);
    const Eigen::Vector3d b0_g = sim.gyroBias(), b0_a = sim.accelBias();
    int c = 0;
    for (int k = 1; k <= kChecks.back(); ++k) {
      ASSERT_EQ(sim.step(Vector12::Zero()), SimStatus::kOk);
      if (k != kChecks[c]) continue;
      ASSERT_LT((gyroError(sim) - sim.gyroBias()).cwiseAbs().maxCoeff(), 1e-15);
      ASSERT_LT((accelError(sim) - sim.accelBias()).cwiseAbs().maxCoeff(), 1e-15);
      const double sqrt_t = std::sqrt(k * sim.timestep());
      for (int a = 0; a < 3; ++a) {
        gyro[c][0].push_back(sim.gyroBias()(a) - b0_g(a));
        accel[c][0].push_back(sim.accelBias()(a) - b0_a(a));
        pooled[c][0].push_back(gyro[c][0].back() / (noise.gyro.bias_random_walk * sqrt_t));
        pooled[c][0].push_back(accel[c][0].back() /
                               (noise.accelerometer.bias_random_walk * sqrt_t));
      }
      ++c;
    }
  }
  for (int c = 0; c < 3; ++c) {
    const double t = kChecks[c] * sim.timestep();
    const double expected_g = noise.gyro.bias_random_walk * std::sqrt(t);
    const double expected_a = noise.accelerometer.bias_random_walk * std::sqrt(t);
    const double measured_g = statsOf(gyro[c]).std_dev, measured_a = statsOf(accel[c]).std_dev;
    EXPECT_NEAR(measured_g, expected_g, 0.12 * expected_g) << "t = " << t;
    EXPECT_NEAR(measured_a, expected_a, 0.12 * expected_a) << "t = " << t;
    EXPECT_NEAR(statsOf(pooled[c]).std_dev, 1.0, 0.08) << "t = " << t;
    std::printf("[ measured ] random walk at t = %.3f s: gyro %.4g (K sqrt(t) = %.4g), "
                "accel %.4g (%.4g), pooled std / (K sqrt(t)) %.4f\n",
                t, measured_g, expected_g, measured_a, expected_a, statsOf(pooled[c]).std_dev);
  }
}

// ------------------------------------------------------------------------------ IMU rate
// imu_rate_divider 4: a new sample at the steps 0, 4, 8, ... (imu_new, imu_sample, imu_time),
// the reading held in between; the white noise per sample is density / sqrt(4 ms) (5000
// samples x 3 axes, standard error 0.6 %: 3 % is 5 standard errors). With the model off the
// samples are exact and still held (a rate, not an error).
TEST(SensorModel, ImuRateDividerHoldsTheReadingBetweenSamples) {
  SimNoiseSettings noise = noErrors();
  noise.imu_rate_divider = 4;
  noise.gyro.noise_density = 1e-4;
  noise.accelerometer.noise_density = 1e-3;
  for (const bool model_on : {true, false}) {
    SimSettings settings = withModel(noise, 9);
    settings.sensor_noise = model_on;
    MujocoSim sim(kScenePath, settings);
    sim.resetStanding(defaultJoints());
    ASSERT_TRUE(sim.sensors().imu_new);
    ASSERT_EQ(sim.sensors().imu_sample, 0);
    SimSensors last = sim.sensors();
    std::vector<std::vector<double>> gyro(3), accel(3);
    for (int k = 1; k <= 20000; ++k) {
      ASSERT_EQ(sim.step(standingPd(sim)), SimStatus::kOk);
      const SimSensors& y = sim.sensors();
      ASSERT_EQ(y.imu_new, k % 4 == 0) << k;
      ASSERT_EQ(y.imu_sample, k / 4) << k;
      ASSERT_EQ(y.imu.quat_WI.coeffs(), sim.imuGroundTruth().quat_WI.coeffs());  // truth, now
      ASSERT_EQ(y.time, sim.time());
      if (!y.imu_new) {
        ASSERT_EQ(y.imu.omega_I, last.imu.omega_I) << k;
        ASSERT_EQ(y.imu.acc_I, last.imu.acc_I) << k;
        ASSERT_EQ(y.imu_time, last.imu_time) << k;
        continue;
      }
      ASSERT_EQ(y.imu_time, sim.time());
      if (!model_on) {
        ASSERT_EQ(y.imu.omega_I, sim.imuGroundTruth().omega_I);
        ASSERT_EQ(y.imu.acc_I, sim.imuGroundTruth().acc_I);
      }
      for (int a = 0; a < 3; ++a) {
        gyro[a].push_back(gyroError(sim)(a));
        accel[a].push_back(accelError(sim)(a));
      }
      last = y;
    }
    if (!model_on) continue;
    const double period = 4.0 * sim.timestep();
    const double sigma_g = noise.gyro.noise_density / std::sqrt(period);
    const double sigma_a = noise.accelerometer.noise_density / std::sqrt(period);
    EXPECT_NEAR(statsOf(gyro).std_dev, sigma_g, 0.03 * sigma_g);
    EXPECT_NEAR(statsOf(accel).std_dev, sigma_a, 0.03 * sigma_a);
  }
}

// ------------------------------------------------------------------------------ encoders
// Quantization: with a coarse 1 mrad resolution and no noise, every position reading is a
// multiple of the resolution and within half of it from the truth; with the joints sweeping
// many steps of it, the error is uniform (std = resolution / sqrt(12) within 5 %, mean ~0).
// The shipped 18-bit resolution puts the readings on its grid too.
TEST(SensorModel, EncoderErrorIsQuantizedToTheResolution) {
  for (const double resolution : {1e-3, SimNoiseSettings{}.joint_position_resolution}) {
    SimNoiseSettings noise = noErrors();
    noise.joint_position_resolution = resolution;
    MujocoSim sim(kScenePath, withModel(noise));
    floatWithoutGravity(sim);
    std::vector<std::vector<double>> err(12);
    for (int k = 0; k < 2000; ++k) {
      Vector12 target = defaultJoints();
      for (int i = 0; i < 12; ++i) target(i) += 0.3 * std::sin(2.0 * M_PI * 1.3 * k * 1e-3 + i);
      sim.step(300.0 * (target - sim.jointPositions()) - 10.0 * sim.jointVelocities());
      for (int i = 0; i < 12; ++i) {
        const double q = sim.sensors().q_joints(i);
        const double cells = q / resolution;
        ASSERT_LT(std::abs(cells - std::nearbyint(cells)), 1e-6) << "joint " << i;
        ASSERT_LE(std::abs(q - sim.jointPositions()(i)), 0.5 * resolution * (1.0 + 1e-9));
        err[i].push_back(q - sim.jointPositions()(i));
      }
      // Velocities and torques carry no error here.
      ASSERT_EQ(sim.sensors().v_joints, sim.jointVelocities());
      ASSERT_EQ(sim.sensors().tau_joints, sim.appliedTorques());
    }
    const Stats st = statsOf(err);
    const double expected = resolution / std::sqrt(12.0);
    EXPECT_NEAR(st.std_dev, expected, 0.05 * expected) << resolution;
    EXPECT_LT(std::abs(st.mean), 0.05 * resolution) << resolution;
  }
}

// ------------------------------------------------------------------------------ scale
// The scale factor multiplies every error: twins with scale 1 and 2.5 (same seed, same
// trajectory) have errors in the ratio 2.5 in every channel (IMU white noise, biases and
// their walk, encoder noise, drive torques); the resolution scales too (readings on the
// 2.5x grid); scale 0 reports the truth exactly.
TEST(SensorModel, ScaleMultipliesEveryError) {
  SimNoiseSettings noise;  // the shipped model, with larger random walks to see them
  noise.gyro.bias_random_walk = 1e-4;
  noise.accelerometer.bias_random_walk = 1e-3;
  noise.joint_position_resolution = 0.0;
  SimNoiseSettings scaled = noise;
  scaled.scale = 2.5;
  SimNoiseSettings off = noise;
  off.scale = 0.0;
  MujocoSim a(kScenePath, withModel(noise, 3)), b(kScenePath, withModel(scaled, 3)),
      z(kScenePath, withModel(off, 3));
  for (MujocoSim* sim : {&a, &b, &z}) sim->resetStanding(defaultJoints());
  const auto errors = [](const MujocoSim& sim) {
    Eigen::Matrix<double, 48, 1> e;
    e << gyroError(sim), accelError(sim), sim.sensors().q_joints - sim.jointPositions(),
        sim.sensors().v_joints - sim.jointVelocities(),
        sim.sensors().tau_joints - sim.appliedTorques(), sim.gyroBias(), sim.accelBias();
    return e;
  };
  for (int k = 0; k < 1000; ++k) {
    for (MujocoSim* sim : {&a, &b, &z}) sim->step(standingPd(*sim));
    const Eigen::Matrix<double, 48, 1> e1 = errors(a), e2 = errors(b);
    for (int i = 0; i < e1.size(); ++i) {
      ASSERT_GT(std::abs(e1(i)), 0.0) << i;  // every channel has an error
      ASSERT_NEAR(e2(i), 2.5 * e1(i), 1e-9 * std::abs(e1(i)) + 1e-13) << "entry " << i;
    }
    // Scale 0: perfect sensors.
    ASSERT_EQ(z.sensors().imu.omega_I, z.imuGroundTruth().omega_I);
    ASSERT_EQ(z.sensors().imu.acc_I, z.imuGroundTruth().acc_I);
    ASSERT_EQ(z.sensors().q_joints, z.jointPositions());
    ASSERT_EQ(z.sensors().v_joints, z.jointVelocities());
    ASSERT_EQ(z.sensors().tau_joints, z.appliedTorques());
  }
  // The resolution scales with the errors.
  SimNoiseSettings coarse = noErrors();
  coarse.joint_position_resolution = 1e-3;
  coarse.scale = 2.5;
  MujocoSim c(kScenePath, withModel(coarse));
  c.resetStanding(defaultJoints());
  c.step(standingPd(c));
  bool off_the_1mrad_grid = false;
  for (int i = 0; i < 12; ++i) {
    const double cells = c.sensors().q_joints(i) / 2.5e-3;
    EXPECT_LT(std::abs(cells - std::nearbyint(cells)), 1e-9);
    const double fine = c.sensors().q_joints(i) / 1e-3;
    off_the_1mrad_grid |= std::abs(fine - std::nearbyint(fine)) > 0.1;
  }
  EXPECT_TRUE(off_the_1mrad_grid);
}

// Sensor model off: every reading is the ground truth, bit for bit, and the IMU samples every
// step (default rate).
TEST(SensorModel, OffMeansCleanReadings) {
  SimSettings settings;  // the shipped model, switched off
  ASSERT_FALSE(settings.sensor_noise);
  MujocoSim sim(kScenePath, settings);
  sim.resetStanding(defaultJoints());
  for (int k = 0; k < 500; ++k) {
    if (k == 100) sim.applyPush(Eigen::Vector3d(60.0, 0.0, 0.0), Eigen::Vector3d::Zero(), 0.1);
    sim.step(standingPd(sim));
    const SimSensors& y = sim.sensors();
    ASSERT_EQ(y.imu.omega_I, sim.imuGroundTruth().omega_I);
    ASSERT_EQ(y.imu.acc_I, sim.imuGroundTruth().acc_I);
    ASSERT_EQ(y.imu.quat_WI.coeffs(), sim.imuGroundTruth().quat_WI.coeffs());
    ASSERT_EQ(y.q_joints, sim.jointPositions());
    ASSERT_EQ(y.v_joints, sim.jointVelocities());
    ASSERT_EQ(y.tau_joints, sim.appliedTorques());
    ASSERT_TRUE(y.imu_new);
    ASSERT_EQ(y.imu_sample, k + 1);
    ASSERT_EQ(y.imu_time, sim.time());
  }
  EXPECT_GT(sim.appliedTorques().cwiseAbs().maxCoeff(), 1.0);  // torques were reported
}

// Bad model values are refused at construction, naming the field.
TEST(SensorModel, OutOfRangeValuesAreRefusedNamingTheField) {
  const auto message = [](const SimNoiseSettings& noise) {
    try {
      MujocoSim sim(kScenePath, withModel(noise));
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  SimNoiseSettings n;
  n.gyro.noise_density = -1e-5;
  EXPECT_NE(message(n).find("noise.gyro.noise_density"), std::string::npos) << message(n);
  n = SimNoiseSettings{};
  n.accelerometer.bias_random_walk = NAN;
  EXPECT_NE(message(n).find("noise.accelerometer.bias_random_walk"), std::string::npos);
  n = SimNoiseSettings{};
  n.scale = -2.0;
  EXPECT_NE(message(n).find("noise.scale"), std::string::npos);
  n = SimNoiseSettings{};
  n.imu_rate_divider = 0;
  EXPECT_NE(message(n).find("noise.imu_rate_divider"), std::string::npos);
  n = SimNoiseSettings{};
  n.joint_position_resolution = INFINITY;
  EXPECT_NE(message(n).find("noise.joint_position_resolution"), std::string::npos);
}

// ------------------------------------------------------------------------------ loader
// The shipped file holds exactly the documented defaults of SimNoiseSettings.
TEST(SensorModelFile, ShippedFileEqualsTheDefaults) {
  const SimNoiseSettings file = loadSensorModel(kSensorsYaml);
  const SimNoiseSettings d;
  EXPECT_EQ(file.imu_rate_divider, d.imu_rate_divider);
  EXPECT_EQ(file.gyro.noise_density, d.gyro.noise_density);
  EXPECT_EQ(file.gyro.bias_random_walk, d.gyro.bias_random_walk);
  EXPECT_EQ(file.gyro.initial_bias_std, d.gyro.initial_bias_std);
  EXPECT_EQ(file.accelerometer.noise_density, d.accelerometer.noise_density);
  EXPECT_EQ(file.accelerometer.bias_random_walk, d.accelerometer.bias_random_walk);
  EXPECT_EQ(file.accelerometer.initial_bias_std, d.accelerometer.initial_bias_std);
  EXPECT_EQ(file.joint_position_resolution, d.joint_position_resolution);
  EXPECT_EQ(file.joint_position_noise, d.joint_position_noise);
  EXPECT_EQ(file.joint_velocity_noise, d.joint_velocity_noise);
  EXPECT_EQ(file.joint_torque_noise, d.joint_torque_noise);
  EXPECT_EQ(file.scale, 1.0);
  // 18 bits over a turn.
  EXPECT_NEAR(file.joint_position_resolution, 2.0 * M_PI / (1 << 18), 1e-9);
}

const char* const kValid = R"(
imu:
  rate_divider: 2
  gyro: {noise_density: 1.0e-5, bias_random_walk: 2.0e-7, initial_bias_std: 3.0e-5}
  accelerometer: {noise_density: 4.0e-4, bias_random_walk: 5.0e-6, initial_bias_std: 6.0e-3}
joint_encoders: {position_resolution: 1.0e-5, position_noise: 2.0e-5, velocity_noise: 0.02}
joint_torques: {noise: 0.3}
)";

std::string errorOf(const std::string& text) {
  try {
    loadSensorModel(ConfigNode::loadString(text, "/robot/sensors.yaml"));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}

// Replaces the first occurrence of @p from in kValid by @p to.
std::string variant(const std::string& from, const std::string& to) {
  std::string text = kValid;
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(SensorModelFile, ReadsEveryKey) {
  const SimNoiseSettings n = loadSensorModel(ConfigNode::loadString(kValid, "sensors.yaml"));
  EXPECT_EQ(n.imu_rate_divider, 2);
  EXPECT_EQ(n.gyro.noise_density, 1.0e-5);
  EXPECT_EQ(n.gyro.bias_random_walk, 2.0e-7);
  EXPECT_EQ(n.gyro.initial_bias_std, 3.0e-5);
  EXPECT_EQ(n.accelerometer.noise_density, 4.0e-4);
  EXPECT_EQ(n.accelerometer.bias_random_walk, 5.0e-6);
  EXPECT_EQ(n.accelerometer.initial_bias_std, 6.0e-3);
  EXPECT_EQ(n.joint_position_resolution, 1.0e-5);
  EXPECT_EQ(n.joint_position_noise, 2.0e-5);
  EXPECT_EQ(n.joint_velocity_noise, 0.02);
  EXPECT_EQ(n.joint_torque_noise, 0.3);
  EXPECT_EQ(n.scale, 1.0);
}

TEST(SensorModelFile, UnknownMissingAndMalformedKeysAreErrorsNamingFileAndKey) {
  struct Case {
    std::string text;
    std::string expected;  // part of the message
  };
  const std::vector<Case> cases = {
      // unknown
      {variant("joint_torques: {noise: 0.3}", "joint_torques: {noise: 0.3}\nscale: 2"),
       "key 'scale': unknown key"},
      {variant("initial_bias_std: 3.0e-5", "initial_bias_std: 3.0e-5, bias_instability: 1e-6"),
       "key 'imu.gyro.bias_instability': unknown key"},
      {variant("velocity_noise: 0.02", "velocity_noise: 0.02, torque_noise: 0.1"),
       "key 'joint_encoders.torque_noise': unknown key"},
      // missing
      {variant("joint_torques: {noise: 0.3}", ""), "key 'joint_torques': missing"},
      {variant("rate_divider: 2", ""), "key 'imu.rate_divider': missing"},
      {variant(", initial_bias_std: 6.0e-3", ""),
       "key 'imu.accelerometer.initial_bias_std': missing"},
      {variant("position_resolution: 1.0e-5, ", ""),
       "key 'joint_encoders.position_resolution': missing"},
      // malformed
      {variant("noise_density: 1.0e-5", "noise_density: low"), "key 'imu.gyro.noise_density'"},
      {variant("noise_density: 1.0e-5", "noise_density: .nan"), "key 'imu.gyro.noise_density'"},
      {variant("noise_density: 1.0e-5", "noise_density: -1.0e-5"),
       "key 'imu.gyro.noise_density': expected a value >= 0"},
      {variant("rate_divider: 2", "rate_divider: 1.5"), "key 'imu.rate_divider'"},
      {variant("rate_divider: 2", "rate_divider: 0"), "key 'imu.rate_divider': expected 1"},
      {variant("joint_torques: {noise: 0.3}", "joint_torques: 0.3"), "key 'joint_torques'"},
      {variant("velocity_noise: 0.02", "velocity_noise: [0.02]"),
       "key 'joint_encoders.velocity_noise'"},
      {"- 1\n", "/robot/sensors.yaml"},
  };
  for (const Case& c : cases) {
    const std::string message = errorOf(c.text);
    EXPECT_NE(message.find(c.expected), std::string::npos)
        << "input:\n" << c.text << "\nmessage: " << message;
    EXPECT_NE(message.find("/robot/sensors.yaml"), std::string::npos) << message;
  }
  try {
    loadSensorModel("/nonexistent/sensors.yaml");
    ADD_FAILURE() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/sensors.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace legged_nmpc
