#include "legged_nmpc/sim/viewer.h"

#include <GLFW/glfw3.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>
#include <vector>

#include "legged_nmpc/model/robot_data.h"
#include "legged_nmpc/mpc/mpc.h"
#include "legged_nmpc/runner/plan_geometry.h"
#include "legged_nmpc/sim/mujoco_sim.h"

namespace legged_nmpc {

namespace {

using Clock = std::chrono::steady_clock;

// Low-pass time constant of the camera's look-at point (s of simulated time): hides the trot's
// ~2 Hz bounce and sway, keeps a 1 m/s robot in the picture (as legged_nmpc_record does).
constexpr double kCameraTimeConstant = 0.4;
// Sizes of the plan's geoms (m).
constexpr double kFootPathRadius = 0.009;
constexpr double kFootBallRadius = 0.03;
constexpr double kBasePathRadius = 0.006;
constexpr double kPolygonRadius = 0.006;
constexpr double kArrowWidth = 0.012;
// Emission makes the plan's colours read the same from every side (they are data, not
// material): shading would darken a red path on the robot's far side into the robot's red.
constexpr float kPlanEmission = 0.6f;

// Leg colours: LF red, RF green, LH blue, RH yellow.
constexpr float kLegRgba[4][4] = {
    {1.0f, 0.0f, 0.0f, 1.0f}, {0.0f, 1.0f, 0.0f, 1.0f},
    {0.0f, 0.0f, 1.0f, 1.0f}, {1.0f, 1.0f, 0.0f, 1.0f}};
constexpr float kBaseRgba[4] = {1.0f, 0.0f, 1.0f, 1.0f};     // magenta
constexpr float kPolygonRgba[4] = {0.0f, 1.0f, 1.0f, 1.0f};  // cyan

std::string& lastGlfwError() {
  static std::string error;
  return error;
}

// GLFW_KEY_* -> keyboard_map.h key (0: none).
int translateKey(int key) {
  if (key >= GLFW_KEY_A && key <= GLFW_KEY_Z) return 'a' + (key - GLFW_KEY_A);
  if (key >= GLFW_KEY_0 && key <= GLFW_KEY_9) return '0' + (key - GLFW_KEY_0);
  switch (key) {
    case GLFW_KEY_SPACE: return ' ';
    case GLFW_KEY_UP: return kKeyUp;
    case GLFW_KEY_DOWN: return kKeyDown;
    case GLFW_KEY_LEFT: return kKeyLeft;
    case GLFW_KEY_RIGHT: return kKeyRight;
    case GLFW_KEY_BACKSPACE: return kKeyBackspace;
    case GLFW_KEY_ESCAPE: return kKeyEscape;
    default: return 0;
  }
}

mjvGeom* nextGeom(mjvScene* scn, int type, const float rgba[4]) {
  if (scn->ngeom >= scn->maxgeom) return nullptr;
  mjvGeom* g = scn->geoms + scn->ngeom;
  mjv_initGeom(g, type, nullptr, nullptr, nullptr, rgba);
  g->category = mjCAT_DECOR;
  g->emission = kPlanEmission;
  g->specular = 0.0f;
  g->reflectance = 0.0f;
  return g;
}

void addConnector(mjvScene* scn, int type, double width, const Eigen::Vector3d& a,
                  const Eigen::Vector3d& b, const float rgba[4]) {
  if ((b - a).norm() < 1e-4) return;  // MuJoCo's connector needs a direction
  mjvGeom* g = nextGeom(scn, type, rgba);
  if (g == nullptr) return;
  mjv_makeConnector(g, type, width, a.x(), a.y(), a.z(), b.x(), b.y(), b.z());
  ++scn->ngeom;
}

void addSphere(mjvScene* scn, const Eigen::Vector3d& p, double radius, const float rgba[4]) {
  mjvGeom* g = nextGeom(scn, mjGEOM_SPHERE, rgba);
  if (g == nullptr) return;
  const mjtNum size[3] = {radius, radius, radius};
  const mjtNum pos[3] = {p.x(), p.y(), p.z()};
  mjv_initGeom(g, mjGEOM_SPHERE, size, pos, nullptr, rgba);
  g->category = mjCAT_DECOR;
  g->emission = kPlanEmission;
  g->specular = 0.0f;
  ++scn->ngeom;
}

bool writePpm(const std::string& path, int width, int height,
              const std::vector<unsigned char>& bottom_up_rgb) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return false;
  std::fprintf(f, "P6\n%d %d\n255\n", width, height);
  const std::size_t row = static_cast<std::size_t>(3 * width);
  bool ok = true;
  for (int y = height - 1; y >= 0 && ok; --y) {  // OpenGL's rows run bottom-up
    ok = std::fwrite(bottom_up_rgb.data() + row * static_cast<std::size_t>(y), 1, row, f) == row;
  }
  return std::fclose(f) == 0 && ok;
}

}  // namespace

struct LiveViewer::Impl {
  GLFWwindow* window = nullptr;
  bool glfw_initialised = false;
  mjModel* model = nullptr;  // the viewer's own copy of the scene
  mjData* data = nullptr;    // copied from the loop's data before each frame
  bool made = false;
  mjvCamera camera;
  mjvOption option;
  mjvScene scene;
  mjrContext context;

  RobotData robot_data;
  PlanGeometry plan;
  std::vector<int> keys;  // pressed since the last frame (keyboard_map.h codes)
  std::vector<unsigned char> pixels;

  // Mouse state for the camera.
  bool left_down = false, right_down = false;
  double mouse_x = 0.0, mouse_y = 0.0;

  Clock::time_point opened = Clock::now();
  Clock::time_point run_start = Clock::now();  // wall clock of the run's first step
  double sim_start = 0.0;                      // ... and its sim time
  double last_t = -1.0;
  Clock::time_point next_frame = Clock::now();
  Eigen::Vector3d lookat = Eigen::Vector3d::Zero();
  double frame_rate = 0.0;  // frames per wall second, smoothed
  Clock::time_point last_frame = Clock::now();

  explicit Impl(const RobotModel& robot) : robot_data(robot) {
    keys.reserve(64);
    for (auto& path : plan.foot_paths) path.reserve(256);
    plan.base_path.reserve(256);
    plan.support_polygon.reserve(4);
  }

  ~Impl() {
    if (made) {
      mjv_freeScene(&scene);
      mjr_freeContext(&context);
    }
    if (window != nullptr) glfwDestroyWindow(window);
    if (glfw_initialised) glfwTerminate();
    if (data != nullptr) mj_deleteData(data);
    if (model != nullptr) mj_deleteModel(model);
  }

  static Impl* of(GLFWwindow* w) { return static_cast<Impl*>(glfwGetWindowUserPointer(w)); }

  void installCallbacks() {
    glfwSetWindowUserPointer(window, this);
    glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int) {
      if (action != GLFW_PRESS && action != GLFW_REPEAT) return;
      const int k = translateKey(key);
      Impl* self = of(w);
      if (k != 0 && self->keys.size() < self->keys.capacity()) self->keys.push_back(k);
    });
    glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int) {
      Impl* self = of(w);
      const bool down = action == GLFW_PRESS;
      if (button == GLFW_MOUSE_BUTTON_LEFT) self->left_down = down;
      if (button == GLFW_MOUSE_BUTTON_RIGHT) self->right_down = down;
      glfwGetCursorPos(w, &self->mouse_x, &self->mouse_y);
    });
    glfwSetCursorPosCallback(window, [](GLFWwindow* w, double x, double y) {
      Impl* self = of(w);
      const double dx = x - self->mouse_x, dy = y - self->mouse_y;
      self->mouse_x = x;
      self->mouse_y = y;
      if (!self->left_down && !self->right_down) return;
      int width = 1, height = 1;
      glfwGetWindowSize(w, &width, &height);
      const int action = self->left_down ? mjMOUSE_ROTATE_H : mjMOUSE_ZOOM;
      mjv_moveCamera(self->model, action, dx / height, dy / height, &self->scene, &self->camera);
    });
    glfwSetScrollCallback(window, [](GLFWwindow* w, double, double dy) {
      Impl* self = of(w);
      mjv_moveCamera(self->model, mjMOUSE_ZOOM, 0.0, -0.05 * dy, &self->scene, &self->camera);
    });
  }
};

std::unique_ptr<LiveViewer> LiveViewer::open(const ViewerSettings& settings,
                                             const ClosedLoop& loop, std::string* error) {
  if (settings.width < 16 || settings.height < 16) {
    throw std::invalid_argument("viewer: width and height must be at least 16, got " +
                                std::to_string(settings.width) + "x" +
                                std::to_string(settings.height));
  }
  if (!(settings.fps > 0.0 && settings.fps <= 240.0)) {
    throw std::invalid_argument("viewer: fps must be in (0, 240], got " +
                                std::to_string(settings.fps));
  }
  if (!(settings.speed >= 0.0 && std::isfinite(settings.speed))) {
    throw std::invalid_argument("viewer: speed must be >= 0 (0 = as fast as possible), got " +
                                std::to_string(settings.speed));
  }
  const char* hint =
      " (the viewer needs a desktop session; on a headless machine run it under "
      "xvfb-run -a -s \"-screen 0 1280x720x24\", or run without --viewer)";
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display == nullptr || *display == '\0') && (wayland == nullptr || *wayland == '\0')) {
    *error = std::string("no display: DISPLAY is not set") + hint;
    return nullptr;
  }
  auto impl = std::make_unique<Impl>(loop.model());
  glfwSetErrorCallback([](int code, const char* description) {
    lastGlfwError() = "GLFW error " + std::to_string(code) + ": " + description;
  });
  if (glfwInit() != GLFW_TRUE) {
    *error = "no display: GLFW could not initialise (" + lastGlfwError() + ")" + hint;
    return nullptr;
  }
  impl->glfw_initialised = true;
  impl->window =
      glfwCreateWindow(settings.width, settings.height, "legged_nmpc viewer", nullptr, nullptr);
  if (impl->window == nullptr) {
    *error = "no OpenGL context: GLFW could not create a window (" + lastGlfwError() + ")" + hint;
    return nullptr;
  }
  glfwMakeContextCurrent(impl->window);
  glfwSwapInterval(0);  // the loop paces itself; vsync would hold the simulation back

  impl->model = mj_copyModel(nullptr, loop.sim().mujocoModel());
  impl->data = mj_makeData(impl->model);
  if (impl->model == nullptr || impl->data == nullptr) {
    *error = "viewer: cannot copy the MuJoCo model";
    return nullptr;
  }
  mjv_defaultCamera(&impl->camera);
  mjv_defaultOption(&impl->option);
  mjv_defaultScene(&impl->scene);
  mjr_defaultContext(&impl->context);
  mjv_makeScene(impl->model, &impl->scene, 3000);
  mjr_makeContext(impl->model, &impl->context, mjFONTSCALE_150);
  impl->made = true;
  mjr_setBuffer(mjFB_WINDOW, &impl->context);
  // Software OpenGL (Mesa's llvmpipe under Xvfb) takes ~0.5 s for a 1280x720 frame with
  // shadows and reflections on a busy 2-core machine: turn them off there.
  using GetString = const unsigned char* (*)(unsigned int);
  const auto get_string = reinterpret_cast<GetString>(glfwGetProcAddress("glGetString"));
  const char* renderer =
      get_string != nullptr ? reinterpret_cast<const char*>(get_string(0x1F01)) : nullptr;
  const std::string name = renderer != nullptr ? renderer : "";
  if (name.find("llvmpipe") != std::string::npos || name.find("softpipe") != std::string::npos ||
      name.find("Software") != std::string::npos) {
    impl->scene.flags[mjRND_SHADOW] = 0;
    impl->scene.flags[mjRND_REFLECTION] = 0;
    std::printf("viewer: software OpenGL (%s): shadows and reflections off\n", name.c_str());
  }
  impl->camera.type = mjCAMERA_FREE;
  impl->camera.distance = 2.6;
  impl->camera.azimuth = 135.0;
  impl->camera.elevation = -18.0;
  impl->lookat = loop.sim().base().p_WB;
  impl->installCallbacks();
  return std::unique_ptr<LiveViewer>(new LiveViewer(std::move(impl), settings));
}

LiveViewer::LiveViewer(std::unique_ptr<Impl> impl, const ViewerSettings& settings)
    : impl_(std::move(impl)), settings_(settings) {}

LiveViewer::~LiveViewer() = default;

void LiveViewer::clearReset() { reset_requested_ = false; }

double LiveViewer::wallTime() const {
  return std::chrono::duration<double>(Clock::now() - impl_->opened).count();
}

void LiveViewer::afterStep(const ClosedLoop& loop, const RunSample& sample,
                           ClosedLoopRequest* request) {
  Impl& v = *impl_;
  const Clock::time_point now = Clock::now();
  const double dt = loop.sim().timestep();
  if (sample.t < v.last_t || v.last_t < 0.0) {  // a new run (the first, or after a reset)
    v.run_start = now;
    v.sim_start = sample.t - dt;
    v.lookat = sample.p_WB;
  }
  v.last_t = sample.t;
  // The camera follows the base through a low-pass in simulated time (file comment).
  v.lookat += (1.0 - std::exp(-dt / kCameraTimeConstant)) * (sample.p_WB - v.lookat);

  const bool screenshot_due = !settings_.screenshot_path.empty() && !screenshot_written_ &&
                              sample.t >= settings_.screenshot_time - 1e-9;
  if (now >= v.next_frame || screenshot_due) {
    const double since_last = std::chrono::duration<double>(now - v.last_frame).count();
    if (frames_ > 0 && since_last > 0.0) {
      v.frame_rate = v.frame_rate > 0.0 ? 0.9 * v.frame_rate + 0.1 / since_last : 1.0 / since_last;
    }
    v.last_frame = now;
    ++frames_;

    // The loop's data is read, never handed to MuJoCo's visualiser (which takes a mutable
    // mjData): the viewer renders its own copy.
    mj_copyData(v.data, v.model, loop.sim().mujocoData());
    for (int i = 0; i < 3; ++i) v.camera.lookat[i] = v.lookat(i);
    mjv_updateScene(v.model, v.data, &v.option, nullptr, &v.camera, mjCAT_ALL, &v.scene);
    if (settings_.draw_plan) {
      computePlanGeometry(loop.model(), loop.activePolicy(), &v.robot_data, &v.plan);
      if (v.plan.valid) {
        const PlanGeometry& p = v.plan;
        for (std::size_t k = 1; k < p.base_path.size(); ++k) {
          addConnector(&v.scene, mjGEOM_CAPSULE, kBasePathRadius, p.base_path[k - 1],
                       p.base_path[k], kBaseRgba);
        }
        for (int leg = 0; leg < kNumLegs; ++leg) {
          const auto& path = p.foot_paths[static_cast<std::size_t>(leg)];
          for (std::size_t k = 1; k < path.size(); ++k) {
            addConnector(&v.scene, mjGEOM_CAPSULE, kFootPathRadius, path[k - 1], path[k],
                         kLegRgba[leg]);
          }
          addSphere(&v.scene, path.front(), kFootBallRadius, kLegRgba[leg]);
          if (p.in_contact[static_cast<std::size_t>(leg)]) {
            const Eigen::Vector3d tip =
                path.front() + kForceScale * p.forces[static_cast<std::size_t>(leg)];
            addConnector(&v.scene, mjGEOM_ARROW, kArrowWidth, path.front(), tip, kLegRgba[leg]);
          }
        }
        const std::size_t n = p.support_polygon.size();
        const Eigen::Vector3d lift(0.0, 0.0, 0.005);
        for (std::size_t i = 0; n >= 2 && i < (n == 2 ? 1 : n); ++i) {
          addConnector(&v.scene, mjGEOM_CAPSULE, kPolygonRadius, p.support_polygon[i] + lift,
                       p.support_polygon[(i + 1) % n] + lift, kPolygonRgba);
        }
      }
    }
    int width = 0, height = 0;
    glfwGetFramebufferSize(v.window, &width, &height);
    const mjrRect viewport = {0, 0, width, height};
    mjr_render(viewport, &v.scene, &v.context);

    const double yaw = sample.theta_WB(0);
    const double c = std::cos(yaw), s = std::sin(yaw);
    const Eigen::Vector3d& cmd = sample.command;
    const Gait* gait = loop.mpc().gaitSchedule().gaitAt(sample.t);
    char values[512];
    std::snprintf(values, sizeof(values),
                  "%.2f s\n%s\nvx %+.2f  vy %+.2f  wz %+.2f\nvx %+.2f  vy %+.2f  wz %+.2f\n"
                  "%.2f ms\n%.0f fps",
                  sample.t, gait != nullptr ? gait->name().c_str() : "stand", cmd.x(), cmd.y(),
                  cmd.z(), c * sample.v_WB.x() + s * sample.v_WB.y(),
                  -s * sample.v_WB.x() + c * sample.v_WB.y(), sample.omega_W.z(),
                  loop.mpc().info().solve_ms, v.frame_rate);
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport,
                "time\ngait\ncommand\nvelocity\nMPC solve\nviewer", values, &v.context);
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport,
                "w/s a/d q/e, arrows: command   space: stop   1..9 0: gait   p: push   "
                "backspace: reset   esc: quit",
                nullptr, &v.context);
    if (screenshot_due) {
      v.pixels.resize(static_cast<std::size_t>(3 * width * height));
      mjr_readPixels(v.pixels.data(), nullptr, viewport, &v.context);
      if (!writePpm(settings_.screenshot_path, width, height, v.pixels)) {
        std::fprintf(stderr, "viewer: cannot write the screenshot %s\n",
                     settings_.screenshot_path.c_str());
      } else {
        std::printf("viewer: wrote %s (%dx%d, t = %.3f s)\n", settings_.screenshot_path.c_str(),
                    width, height, sample.t);
      }
      screenshot_written_ = true;
    }
    glfwSwapBuffers(v.window);
    glfwPollEvents();
    // The next frame 1/fps after this one ENDS: however slow the renderer, the loop gets
    // that much time to run between two frames.
    const Clock::time_point done = Clock::now();
    render_seconds_ += std::chrono::duration<double>(done - now).count();
    v.next_frame = done + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(1.0 / settings_.fps));

    // Keys -> request (keyboard_map.h). Nothing pressed: the request stays empty.
    for (int key : v.keys) {
      const TeleopAction action = teleopActionForKey(key);
      switch (action.kind) {
        case TeleopActionKind::kCommandStep:
        case TeleopActionKind::kStop: {
          TeleopCommand command(settings_.limits);
          if (request->command) {
            command.set(*request->command);
          } else {
            const VelocityCommand& now_cmd = loop.mpc().command();
            command.set(Eigen::Vector3d(now_cmd.forward, now_cmd.lateral, now_cmd.yaw_rate));
          }
          command.apply(action);
          request->command = command.command();
          break;
        }
        case TeleopActionKind::kGait: {
          const std::vector<std::string> names = loop.config().gaits.names();
          if (action.gait_index >= 0 && action.gait_index < static_cast<int>(names.size())) {
            request->gait = names[static_cast<std::size_t>(action.gait_index)];
          }
          break;
        }
        case TeleopActionKind::kPush:
          request->push_force = teleopPushForceWorld(yaw);
          request->push_duration = kPushDuration;
          break;
        case TeleopActionKind::kReset:
          reset_requested_ = true;
          request->stop = true;
          break;
        case TeleopActionKind::kQuit:
          quit_requested_ = true;
          request->stop = true;
          break;
        case TeleopActionKind::kNone:
          break;
      }
    }
    v.keys.clear();
    if (glfwWindowShouldClose(v.window)) {
      quit_requested_ = true;
      request->stop = true;
    }
  }

  // Hold the loop to `speed` simulated seconds per wall second.
  if (settings_.speed > 0.0) {
    const double target = (sample.t - v.sim_start) / settings_.speed;
    const double elapsed = std::chrono::duration<double>(Clock::now() - v.run_start).count();
    if (target > elapsed + 1e-3) {
      std::this_thread::sleep_for(std::chrono::duration<double>(target - elapsed));
    }
  }
}

}  // namespace legged_nmpc
