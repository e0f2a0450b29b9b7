/// legged_nmpc_record — renders a closed-loop run offscreen with MuJoCo and encodes it to a
/// video with ffmpeg (scripts/record.sh runs the scenario, then this tool).
///
///   legged_nmpc_record --log DIR/log.csv --out OUT.mp4 [--root DIR] [--scene FILE.xml]
///                      [--fps 30] [--width 1280] [--height 720] [--distance 2.6]
///                      [--azimuth 135] [--elevation -18] [--start S] [--end S] [--no-overlay]
///
/// Replay, not re-simulation: the frames show the logged ground truth of the run
/// (legged_nmpc_run's log.csv, read by run_log.h: t, px py pz, yaw pitch roll, q_<leg>_<joint>),
/// so the video is exactly the run that produced the metrics, and the renderer needs none of
/// the controllers.
/// Every frame time t_k = start + k / fps is linearly interpolated between the two log rows
/// around it (the log is written at 100 Hz; yaw and roll on the shortest arc), put into qpos,
/// and mj_forward places the geoms. A free camera looks at the base from a fixed azimuth; its
/// look-at point follows the base through a first-order low-pass (time constant 0.4 s) so the
/// trot's bounce does not shake the picture.
///
/// Rendering needs an OpenGL context: an invisible GLFW window (GLFW_VISIBLE 0) whose context
/// renders into MuJoCo's offscreen buffer (urdf/scene.xml sets offwidth/offheight 1280x720).
/// Headless machines run it under Xvfb: `xvfb-run -a -s "-screen 0 1280x720x24" ...`.
/// Frames go to `ffmpeg -f rawvideo -pix_fmt rgb24` through a pipe (H.264, yuv420p).
///
/// Exit codes: 0 video written, 2 bad arguments, log or scene, 3 no OpenGL context (no
/// display?), 4 ffmpeg failed.

#include <GLFW/glfw3.h>
#include <mujoco/mujoco.h>
#include <sys/stat.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include "legged_nmpc/model/euler_zyx.h"
#include "run_log.h"

namespace {

using legged_nmpc::RunLogPose;

constexpr int kNumJoints = RunLogPose::kNumJoints;
// Low-pass time constant of the camera's look-at point (s): long enough to hide the trot's
// ~2 Hz bounce and sway, short enough to keep a 1 m/s robot in the picture.
constexpr double kCameraTimeConstant = 0.4;

/// ffmpeg could not be started or stopped taking frames (exit code 4).
struct FfmpegError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Where each logged coordinate goes in MuJoCo's qpos (found by name, like MujocoSim does).
struct QposMap {
  int base = -1;                         ///< qpos address of the base's free joint (pos, quat)
  std::array<int, kNumJoints> joints{};  ///< qpos address per joint, leg order
  int base_body = -1;                    ///< body id of "base"
};

QposMap mapQpos(const mjModel* m, const std::string& scene) {
  QposMap map;
  map.base_body = mj_name2id(m, mjOBJ_BODY, "base");
  if (map.base_body < 0) throw std::invalid_argument(scene + ": no body named 'base'");
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_bodyid[j] == map.base_body && m->jnt_type[j] == mjJNT_FREE) {
      map.base = m->jnt_qposadr[j];
    }
  }
  if (map.base < 0) throw std::invalid_argument(scene + ": body 'base' has no free joint");
  for (std::size_t i = 0; i < map.joints.size(); ++i) {
    const std::string name = legged_nmpc::runLogJointName(i);
    const int joint = mj_name2id(m, mjOBJ_JOINT, name.c_str());
    if (joint < 0) throw std::invalid_argument(scene + ": no joint named '" + name + "'");
    map.joints[i] = m->jnt_qposadr[joint];
  }
  return map;
}

void setPose(const QposMap& map, const RunLogPose& pose, mjData* d) {
  const Eigen::Quaterniond quat_WB(legged_nmpc::rotationMatrixZyx<double>(pose.theta_WB));
  mjtNum* qpos = d->qpos + map.base;
  for (int k = 0; k < 3; ++k) qpos[k] = pose.p_WB(k);
  qpos[3] = quat_WB.w();
  qpos[4] = quat_WB.x();
  qpos[5] = quat_WB.y();
  qpos[6] = quat_WB.z();
  for (std::size_t i = 0; i < map.joints.size(); ++i) d->qpos[map.joints[i]] = pose.q_joints(i);
}

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string defaultRoot() {
  const std::string installed = LEGGED_NMPC_SHARE_DIR;
  if (exists(installed + "/urdf/scene.xml")) return installed;
  return LEGGED_NMPC_SOURCE_DIR;
}

// Single-quoted for /bin/sh (popen), so any file name reaches ffmpeg unchanged.
std::string shellQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void usage() {
  std::printf(
      "usage: legged_nmpc_record --log DIR/log.csv --out OUT.mp4 [--root DIR] [--scene FILE]\n"
      "         [--fps 30] [--width 1280] [--height 720] [--distance 2.6] [--azimuth 135]\n"
      "         [--elevation -18] [--start S] [--end S] [--no-overlay]\n"
      "Renders the logged run offscreen (needs a display: run under xvfb-run on a headless\n"
      "machine) and encodes it with ffmpeg.\n");
}

struct Options {
  std::string log, out, root, scene;
  double fps = 30.0;
  int width = 1280, height = 720;
  double distance = 2.6, azimuth = 135.0, elevation = -18.0;
  double start = -1.0, end = -1.0;  ///< < 0 = the log's first / last time
  bool overlay = true;
};

double numberArgument(const std::string& flag, const char* text) {
  char* end = nullptr;
  const double value = std::strtod(text, &end);
  if (end == text || *end != '\0' || !std::isfinite(value)) {
    throw std::invalid_argument(flag + " expects a number, got '" + text + "'");
  }
  return value;
}

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "-h" || arg == "--help") {
      usage();
      std::exit(0);
    } else if (arg == "--no-overlay") {
      o.overlay = false;
    } else if (!has_value) {
      throw std::invalid_argument("unexpected argument '" + arg + "' (or a missing value)");
    } else if (arg == "--log") {
      o.log = argv[++i];
    } else if (arg == "--out") {
      o.out = argv[++i];
    } else if (arg == "--root") {
      o.root = argv[++i];
    } else if (arg == "--scene") {
      o.scene = argv[++i];
    } else if (arg == "--fps") {
      o.fps = numberArgument(arg, argv[++i]);
    } else if (arg == "--width") {
      o.width = static_cast<int>(numberArgument(arg, argv[++i]));
    } else if (arg == "--height") {
      o.height = static_cast<int>(numberArgument(arg, argv[++i]));
    } else if (arg == "--distance") {
      o.distance = numberArgument(arg, argv[++i]);
    } else if (arg == "--azimuth") {
      o.azimuth = numberArgument(arg, argv[++i]);
    } else if (arg == "--elevation") {
      o.elevation = numberArgument(arg, argv[++i]);
    } else if (arg == "--start") {
      o.start = numberArgument(arg, argv[++i]);
    } else if (arg == "--end") {
      o.end = numberArgument(arg, argv[++i]);
    } else {
      throw std::invalid_argument("unexpected argument '" + arg + "'");
    }
  }
  if (o.log.empty() || o.out.empty()) throw std::invalid_argument("--log and --out are required");
  if (!(o.fps > 0.0 && o.fps <= 240.0)) throw std::invalid_argument("--fps must be in (0, 240]");
  // yuv420p needs even dimensions.
  if (o.width < 16 || o.height < 16 || o.width % 2 != 0 || o.height % 2 != 0) {
    throw std::invalid_argument("--width and --height must be even and at least 16");
  }
  if (!(o.distance > 0.0)) throw std::invalid_argument("--distance must be > 0");
  if (o.root.empty()) o.root = defaultRoot();
  if (o.scene.empty()) o.scene = o.root + "/urdf/scene.xml";
  return o;
}

/// Owns the GLFW window and MuJoCo's visualisation/rendering state; frees them in reverse.
class OffscreenRenderer {
 public:
  OffscreenRenderer(const mjModel* m, int width, int height, const std::string& scene)
      : width_(width), height_(height) {
    try {
      open(m, scene);
    } catch (...) {
      close();  // a throwing constructor gets no destructor call
      throw;
    }
    rgb_.resize(static_cast<std::size_t>(3 * width * height));
    flipped_.resize(rgb_.size());
  }
  ~OffscreenRenderer() { close(); }
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  mjvCamera& camera() { return camera_; }

  /// Renders @p d (after mj_forward), with the two columns @p overlay_labels and
  /// @p overlay_values in the top-left corner unless the labels are empty; returns the frame
  /// as top-down rows of RGB bytes (width * height * 3).
  const std::vector<unsigned char>& render(const mjModel* m, mjData* d,
                                           const std::string& overlay_labels,
                                           const std::string& overlay_values) {
    const mjrRect viewport = {0, 0, width_, height_};
    mjv_updateScene(m, d, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
    mjr_render(viewport, &scene_, &context_);
    if (!overlay_labels.empty()) {
      mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, overlay_labels.c_str(),
                  overlay_values.c_str(), &context_);
    }
    mjr_readPixels(rgb_.data(), nullptr, viewport, &context_);
    // OpenGL's rows run bottom-up; video rows top-down.
    const std::ptrdiff_t row = 3 * width_;
    for (std::ptrdiff_t y = 0; y < height_; ++y) {
      std::copy_n(rgb_.begin() + row * y, row, flipped_.begin() + row * (height_ - 1 - y));
    }
    return flipped_;
  }

 private:
  void open(const mjModel* m, const std::string& scene) {
    glfwSetErrorCallback([](int code, const char* description) {
      std::fprintf(stderr, "GLFW error %d: %s\n", code, description);
    });
    if (glfwInit() != GLFW_TRUE) {
      throw std::runtime_error("GLFW could not initialise (no display? run under xvfb-run -a -s "
                               "\"-screen 0 1280x720x24\")");
    }
    glfw_initialised_ = true;
    glfwWindowHint(GLFW_VISIBLE, GLFW_FALSE);
    glfwWindowHint(GLFW_DOUBLEBUFFER, GLFW_FALSE);
    window_ = glfwCreateWindow(width_, height_, "legged_nmpc_record", nullptr, nullptr);
    if (window_ == nullptr) throw std::runtime_error("GLFW could not create an OpenGL context");
    glfwMakeContextCurrent(window_);
    mjv_defaultCamera(&camera_);
    mjv_defaultOption(&option_);
    mjv_defaultScene(&scene_);
    mjr_defaultContext(&context_);
    mjv_makeScene(m, &scene_, 2000);
    mjr_makeContext(m, &context_, mjFONTSCALE_150);
    made_ = true;
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    if (context_.currentBuffer != mjFB_OFFSCREEN) {
      throw std::runtime_error("this OpenGL context has no offscreen framebuffer");
    }
    if (context_.offWidth < width_ || context_.offHeight < height_) {
      throw std::invalid_argument(scene + ": offscreen buffer " +
                                  std::to_string(context_.offWidth) + "x" +
                                  std::to_string(context_.offHeight) + " is smaller than " +
                                  std::to_string(width_) + "x" + std::to_string(height_) +
                                  " (raise <visual><global offwidth/offheight>)");
    }
  }

  void close() {
    if (made_) {
      mjv_freeScene(&scene_);
      mjr_freeContext(&context_);
      made_ = false;
    }
    if (window_ != nullptr) glfwDestroyWindow(window_);
    window_ = nullptr;
    if (glfw_initialised_) glfwTerminate();
    glfw_initialised_ = false;
  }

  int width_, height_;
  bool glfw_initialised_ = false;
  bool made_ = false;
  GLFWwindow* window_ = nullptr;
  mjvCamera camera_;
  mjvOption option_;
  mjvScene scene_;
  mjrContext context_;
  std::vector<unsigned char> rgb_, flipped_;
};

// Overlay of every frame: labels (left column) and the logged values at the frame (right).
constexpr const char* kOverlayLabels = "t\ngait\ncommand\nvelocity";

std::string overlayValues(const RunLogPose& pose) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer), "%.2f s\n%s\nvx %.2f  vy %.2f  wz %.2f\nvx %.2f  vy %.2f",
                pose.t, pose.gait.c_str(), pose.command.x(), pose.command.y(), pose.command.z(),
                pose.v_heading.x(), pose.v_heading.y());
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  std::vector<RunLogPose> poses;
  try {
    options = parseOptions(argc, argv);
    poses = legged_nmpc::readRunLog(options.log);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    usage();
    return 2;
  }
  const double t_begin = options.start >= 0.0 ? std::max(options.start, poses.front().t)
                                              : poses.front().t;
  const double t_end =
      options.end >= 0.0 ? std::min(options.end, poses.back().t) : poses.back().t;
  if (!(t_end > t_begin)) {
    std::fprintf(stderr, "error: empty time window [%.3f, %.3f] s (log spans %.3f..%.3f s)\n",
                 t_begin, t_end, poses.front().t, poses.back().t);
    return 2;
  }
  const long frames = static_cast<long>(std::floor((t_end - t_begin) * options.fps)) + 1;

  char error[1000] = "";
  mjModel* m = mj_loadXML(options.scene.c_str(), nullptr, error, sizeof(error));
  if (m == nullptr) {
    std::fprintf(stderr, "error: %s: %s\n", options.scene.c_str(), error);
    return 2;
  }
  mjData* d = mj_makeData(m);
  int rc = 0;
  std::FILE* pipe = nullptr;
  try {
    const QposMap map = mapQpos(m, options.scene);
    OffscreenRenderer renderer(m, options.width, options.height, options.scene);
    mjvCamera& camera = renderer.camera();
    camera.type = mjCAMERA_FREE;
    camera.distance = options.distance;
    camera.azimuth = options.azimuth;
    camera.elevation = options.elevation;

    const std::string command =
        "ffmpeg -hide_banner -loglevel error -y -f rawvideo -pix_fmt rgb24 -s " +
        std::to_string(options.width) + "x" + std::to_string(options.height) + " -r " +
        std::to_string(options.fps) + " -i - -c:v libx264 -preset medium -crf 20 " +
        "-pix_fmt yuv420p -movflags +faststart " + shellQuote(options.out);
    // A dying ffmpeg must surface as a failed fwrite (exit code 4), not kill us by SIGPIPE.
    std::signal(SIGPIPE, SIG_IGN);
    pipe = ::popen(command.c_str(), "w");
    if (pipe == nullptr) throw FfmpegError("cannot start ffmpeg: " + command);

    Eigen::Vector3d lookat = poses.front().p_WB;
    const double alpha = 1.0 - std::exp(-1.0 / (options.fps * kCameraTimeConstant));
    for (long k = 0; k < frames; ++k) {
      const double t = t_begin + static_cast<double>(k) / options.fps;
      const RunLogPose pose = legged_nmpc::runLogPoseAt(poses, t);
      setPose(map, pose, d);
      mj_forward(m, d);
      lookat = k == 0 ? pose.p_WB : Eigen::Vector3d(lookat + alpha * (pose.p_WB - lookat));
      for (int i = 0; i < 3; ++i) camera.lookat[i] = lookat(i);
      const std::vector<unsigned char>& rgb =
          renderer.render(m, d, options.overlay ? kOverlayLabels : "",
                          options.overlay ? overlayValues(pose) : std::string());
      if (std::fwrite(rgb.data(), 1, rgb.size(), pipe) != rgb.size()) {
        throw FfmpegError("ffmpeg stopped reading frames (see its message above)");
      }
    }
    const int status = ::pclose(pipe);
    pipe = nullptr;
    if (status != 0) {
      std::fprintf(stderr, "error: ffmpeg failed (status %d) writing %s\n", status,
                   options.out.c_str());
      rc = 4;
    } else {
      std::printf("wrote %s: %ld frames, %dx%d at %g fps, t = %.2f..%.2f s of %s\n",
                  options.out.c_str(), frames, options.width, options.height, options.fps,
                  t_begin, t_end, options.log.c_str());
    }
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    rc = 2;
  } catch (const FfmpegError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    rc = 4;
  } catch (const std::exception& e) {  // the OpenGL context
    std::fprintf(stderr, "error: %s\n", e.what());
    rc = 3;
  }
  if (pipe != nullptr) ::pclose(pipe);
  mj_deleteData(d);
  mj_deleteModel(m);
  return rc;
}
