#include "app/viewer/viewer_window.h"

#include <GLFW/glfw3.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "app/render/scene_decorations.h"
#include "app/run/wall_clock_pacer.h"
#include "app/viewer/camera_drag.h"
#include "app/viewer/force_bar.h"
#include "app/viewer/mouse_stylus.h"
#include "app/viewer/view_frame.h"

namespace teleop::app {
namespace {

constexpr int kMaxGeoms = 2000;
constexpr int kForceBarWidthPx = 220;
constexpr int kForceBarHeightPx = 14;
constexpr int kMarginPx = 10;

// GLFW reports errors through one process-wide callback without user data (glfw3.h,
// glfwSetErrorCallback), on the thread whose call failed: the window's, the main thread. It only
// records; the constructor puts the message into its ViewerError.
char last_glfw_error[512] = "";

void RecordGlfwError(int code, const char* description) {
  std::snprintf(last_glfw_error, sizeof(last_glfw_error), "%s (GLFW error 0x%x)",
                description != nullptr ? description : "no description", code);
}

std::string LastGlfwError() {
  return last_glfw_error[0] != '\0' ? last_glfw_error : "GLFW gave no reason";
}

bool KeyDown(GLFWwindow* window, int left, int right) {
  return glfwGetKey(window, left) == GLFW_PRESS || glfwGetKey(window, right) == GLFW_PRESS;
}

CameraEye EyeOf(const mjvGLCamera& c) {
  CameraEye eye;
  eye.pos = Eigen::Vector3d(c.pos[0], c.pos[1], c.pos[2]);
  eye.forward = Eigen::Vector3d(c.forward[0], c.forward[1], c.forward[2]);
  eye.up = Eigen::Vector3d(c.up[0], c.up[1], c.up[2]);
  eye.frustum_near = c.frustum_near;
  eye.frustum_top = c.frustum_top;
  eye.frustum_bottom = c.frustum_bottom;
  return eye;
}

Eigen::Vector3d Vec(const double v[3]) { return Eigen::Vector3d(v[0], v[1], v[2]); }

}  // namespace

struct ViewerWindow::Impl {
  Impl(const mjModel& m, const ViewerConfig& c, LiveView* l) : model(m), config(c), live(l) {}
  ~Impl();
  // everything the constructor promises; on a throw, ~Impl frees what was made
  void Open();
  bool Run(const std::atomic<int>* interrupts);

  void DrawFrame();
  void DrawOverlay(const mjrRect& viewport);
  void DrawForceBar(const mjrRect& viewport);
  // ends the run as Ctrl-C does: the loop stops at its next tick, a paused pacer lets it go
  void RequestStop();
  void ShowCamera(int index);

  void OnKey(int key, int action, int mods);
  void OnButton(int button, int action);
  void OnCursor(double x, double y);
  void OnScroll(double yoffset);
  static Impl* From(GLFWwindow* w) { return static_cast<Impl*>(glfwGetWindowUserPointer(w)); }

  const mjModel& model;
  ViewerConfig config;
  LiveView* live;

  bool glfw_up{false};
  GLFWwindow* window{nullptr};
  mjModel model_copy{};  // shallow copy for the render context's quality settings
  mjData* data{nullptr};
  bool scene_made{false};
  bool context_made{false};
  mjvScene scene{};
  mjvCamera camera{};
  mjvOption option{};
  mjrContext context{};
  int camera_index{-1};  // -1: the free camera, else a named camera's id (Tab cycles)

  ViewFrame frame{};  // the newest frame read, kept while none is newer
  CameraEye eye;      // the last drawn frame's camera, for stylus drags
  bool left{false}, right{false}, middle{false};
  double last_x{0.0}, last_y{0.0};
};

ViewerWindow::Impl::~Impl() {
  if (context_made) {
    glfwMakeContextCurrent(window);  // mjr_freeContext deletes GL objects of this context
    mjr_freeContext(&context);
  }
  if (scene_made) mjv_freeScene(&scene);
  if (data != nullptr) mj_deleteData(data);
  if (window != nullptr) glfwDestroyWindow(window);
  if (glfw_up) glfwTerminate();
}

void ViewerWindow::Impl::Open() {
  if (config.width <= 0 || config.height <= 0 || !(config.max_fps > 0.0) ||
      config.multisamples < 0) {
    throw ViewerError(
        "viewer: width and height must be > 0 pixels, max_fps > 0, multisamples >= 0");
  }
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || display[0] == '\0') {
    throw ViewerError(
        "--view needs a display: DISPLAY is not set (run under a desktop session or xvfb-run)");
  }
  last_glfw_error[0] = '\0';
  glfwSetErrorCallback(RecordGlfwError);
  if (glfwInit() != GLFW_TRUE) {
    throw ViewerError("--view could not connect to the display DISPLAY=" + std::string(display) +
                      ": " + LastGlfwError());
  }
  glfw_up = true;
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_SAMPLES, config.multisamples);
  window = glfwCreateWindow(config.width, config.height, config.title.c_str(), nullptr, nullptr);
  if (window == nullptr) {
    throw ViewerError("--view could not open an OpenGL window on DISPLAY=" + std::string(display) +
                      ": " + LastGlfwError());
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(1);

  // the window's framebuffer is drawn into; MuJoCo's off-screen one is never used here, so the
  // context's copy of the model asks for no multisampled off-screen buffer
  model_copy = model;
  model_copy.vis.quality.offsamples = 0;
  data = mj_makeData(&model);
  mjv_defaultScene(&scene);
  mjv_defaultCamera(&camera);
  mjv_defaultOption(&option);
  mjr_defaultContext(&context);
  mjv_makeScene(&model, &scene, kMaxGeoms);
  scene_made = true;
  mjr_makeContext(&model_copy, &context, mjFONTSCALE_100);
  context_made = true;
  mjr_setBuffer(mjFB_WINDOW, &context);
  if (context.currentBuffer != mjFB_WINDOW) {
    throw ViewerError("--view: MuJoCo cannot draw into the window on DISPLAY=" +
                      std::string(display) + " (no window framebuffer in the OpenGL context)");
  }
  scene.flags[mjRND_SHADOW] = config.shadows ? 1 : 0;
  scene.flags[mjRND_REFLECTION] = config.reflections ? 1 : 0;

  // the free camera starts where the video's does; a named start camera is one Tab stop
  camera.type = mjCAMERA_FREE;
  camera.azimuth = config.camera.azimuth_deg;
  camera.elevation = config.camera.elevation_deg;
  camera.distance = config.camera.distance_m;
  for (int i = 0; i < 3; ++i) camera.lookat[i] = config.camera.lookat_m[i];
  if (!config.camera.name.empty()) {
    const int id = mj_name2id(&model, mjOBJ_CAMERA, config.camera.name.c_str());
    if (id < 0) throw ViewerError("the model has no camera named '" + config.camera.name + "'");
    ShowCamera(id);
  }

  glfwGetCursorPos(window, &last_x, &last_y);
  glfwSetWindowUserPointer(window, this);
  glfwSetKeyCallback(window, [](GLFWwindow* w, int key, int, int action, int mods) {
    From(w)->OnKey(key, action, mods);
  });
  glfwSetMouseButtonCallback(window, [](GLFWwindow* w, int button, int action, int) {
    From(w)->OnButton(button, action);
  });
  glfwSetCursorPosCallback(window,
                           [](GLFWwindow* w, double x, double y) { From(w)->OnCursor(x, y); });
  glfwSetScrollCallback(window,
                        [](GLFWwindow* w, double, double yoffset) { From(w)->OnScroll(yoffset); });
}

bool ViewerWindow::Impl::Run(const std::atomic<int>* interrupts) {
  using Clock = std::chrono::steady_clock;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(1.0 / config.max_fps));
  auto next = Clock::now();
  while (true) {
    if (live->loop_finished.load()) return false;
    if (interrupts != nullptr && *interrupts > 0) {
      RequestStop();
      return false;
    }
    if (glfwWindowShouldClose(window) != 0) {
      RequestStop();
      return true;
    }
    DrawFrame();
    glfwSwapBuffers(window);
    live->frames_drawn.fetch_add(1);
    glfwPollEvents();
    // Xvfb does not pace the swaps: cap the rate on the steady clock, never catching up
    next = std::max(next + period, Clock::now() - period);
    std::this_thread::sleep_until(next);
  }
}

void ViewerWindow::Impl::RequestStop() {
  live->stop_requested.store(true);
  if (live->pacer != nullptr) live->pacer->Release();
}

void ViewerWindow::Impl::DrawFrame() {
  live->frames.Read(&frame);  // false until the first tick: frame keeps its defaults
  const int nq = std::min(frame.nq, model.nq);
  for (int i = 0; i < nq; ++i) data->qpos[i] = frame.qpos[i];
  // what mjv_updateScene reads: poses (mj_kinematics), subtree centres for the tracking lights
  // and cameras (mj_comPos), camera and light poses (mj_camlight); mujoco.h
  mj_kinematics(&model, data);
  mj_comPos(&model, data);
  mj_camlight(&model, data);
  mjv_updateScene(&model, data, &option, nullptr, &camera, mjCAT_ALL, &scene);
  eye = EyeOf(scene.camera[0]);

  FrameDecorations d;
  d.t_s = frame.t_s;
  d.show_target = frame.has_target;
  d.p_target_B = Vec(frame.p_target_B);
  d.show_contact = true;  // a zero force draws no arrow
  d.p_contact_B = Vec(frame.p_ee_B);
  d.f_contact_B = Vec(frame.f_contact_B);
  d.feedback_n = frame.feedback_n;
  d.show_feedback = true;
  d.f_feedback_B = Vec(frame.f_feedback_B);
  AddDecorations(d, &scene);

  mjrRect viewport{0, 0, 0, 0};
  glfwGetFramebufferSize(window, &viewport.width, &viewport.height);
  mjr_render(viewport, &scene, &context);
  DrawOverlay(viewport);
  DrawForceBar(viewport);
}

void ViewerWindow::Impl::DrawOverlay(const mjrRect& viewport) {
  // the pace is the pacer's own (a viewed run always has one)
  const WallClockPacer* pacer = live->pacer;
  const bool paused = pacer != nullptr && pacer->paused();
  char speed[32];
  if (pacer == nullptr) {
    std::snprintf(speed, sizeof(speed), "-");
  } else if (std::isinf(pacer->speed())) {
    std::snprintf(speed, sizeof(speed), "max");
  } else {
    std::snprintf(speed, sizeof(speed), "%gx", pacer->speed());
  }
  char labels[160];
  char values[160];
  std::snprintf(labels, sizeof(labels),
                "time\ncontact\nfeedback\nreal time\noverruns\nspeed\nclutch%s",
                paused ? "\nPAUSED" : "");
  // the clutch as the loop saw it (the mouse's C key, the Touch's button 1)
  const double f_contact_n = Vec(frame.f_contact_B).norm();
  std::snprintf(values, sizeof(values), "%.3f s\n%.2f N\n%.2f N\n%.2fx\n%ld\n%s\n%s", frame.t_s,
                f_contact_n, frame.feedback_n, frame.real_time_factor, frame.overruns, speed,
                frame.clutch ? "on" : "off");
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, labels, values, &context);

  const char* help =
      live->mouse != nullptr
          ? "Ctrl+drag: stylus  Ctrl+wheel: depth  C: clutch  |  drag: orbit  right: pan  "
            "wheel: zoom  Tab: camera  Space: pause  Right: step  Esc: quit"
          : "drag: orbit  right drag: pan  wheel: zoom  Tab: camera  Space: pause  "
            "Right: step  Esc: quit";
  mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, help, "", &context);
}

void ViewerWindow::Impl::DrawForceBar(const mjrRect& viewport) {
  char value[64];
  std::snprintf(value, sizeof(value), "%.2f / %.2f N", frame.feedback_n, frame.max_force_n);
  mjr_overlay(mjFONT_NORMAL, mjGRID_TOPRIGHT, viewport, "stylus force", value, &context);
  // under the text: an outline, a dark track and the fill (mjr_rectangle: pixels, origin at the
  // bottom left)
  const int x = viewport.width - kMarginPx - kForceBarWidthPx;
  const int y = viewport.height - 2 * context.charHeight - kMarginPx - kForceBarHeightPx;
  mjr_rectangle({x - 1, y - 1, kForceBarWidthPx + 2, kForceBarHeightPx + 2}, 0.9f, 0.9f, 0.9f,
                1.0f);
  mjr_rectangle({x, y, kForceBarWidthPx, kForceBarHeightPx}, 0.1f, 0.1f, 0.1f, 1.0f);
  const ForceBarFill fill = ForceBar(frame.feedback_n, frame.max_force_n);
  const int filled = static_cast<int>(std::lround(fill.fraction * kForceBarWidthPx));
  if (filled > 0) {
    mjr_rectangle({x, y, filled, kForceBarHeightPx}, fill.rgb[0], fill.rgb[1], fill.rgb[2], 1.0f);
  }
}

void ViewerWindow::Impl::ShowCamera(int index) {
  camera_index = index;
  if (index < 0) {
    camera.type = mjCAMERA_FREE;  // azimuth, elevation, distance and lookat are as left
  } else {
    camera.type = mjCAMERA_FIXED;
    camera.fixedcamid = index;
  }
}

void ViewerWindow::Impl::OnKey(int key, int action, int mods) {
  if (action == GLFW_RELEASE) return;
  const bool press = action == GLFW_PRESS;
  WallClockPacer* pacer = live->pacer;
  switch (key) {
    case GLFW_KEY_ESCAPE:
      if (press) glfwSetWindowShouldClose(window, GLFW_TRUE);
      break;
    case GLFW_KEY_SPACE:
      if (press && pacer != nullptr) pacer->SetPaused(!pacer->paused());
      break;
    case GLFW_KEY_RIGHT:  // press and auto-repeat: one tick each
      if (pacer != nullptr && pacer->paused()) pacer->Step();
      break;
    case GLFW_KEY_TAB:
      ShowCamera(NextCamera(camera_index, model.ncam, (mods & GLFW_MOD_SHIFT) != 0 ? -1 : 1));
      break;
    case GLFW_KEY_C:
      if (press && live->mouse != nullptr) live->mouse->ToggleClutch();
      break;
    default:
      break;
  }
}

void ViewerWindow::Impl::OnButton(int button, int action) {
  const bool down = action == GLFW_PRESS;
  if (button == GLFW_MOUSE_BUTTON_LEFT) left = down;
  if (button == GLFW_MOUSE_BUTTON_RIGHT) right = down;
  if (button == GLFW_MOUSE_BUTTON_MIDDLE) middle = down;
  // the drag starts where the last motion event left the pointer, not where it is by now
  // (glfwGetCursorPos): a press and a quick move may already have both happened when this frame
  // polls the events, and the move must then still count
}

void ViewerWindow::Impl::OnCursor(double x, double y) {
  const double dx = x - last_x;
  const double dy = y - last_y;
  last_x = x;
  last_y = y;
  if (!left && !right && !middle) return;
  // window (screen) coordinates, as the cursor's: the framebuffer may be larger on HiDPI
  int width = 0;
  int height = 0;
  glfwGetWindowSize(window, &width, &height);
  if (height <= 0) return;
  const bool shift = KeyDown(window, GLFW_KEY_LEFT_SHIFT, GLFW_KEY_RIGHT_SHIFT);
  const bool ctrl = KeyDown(window, GLFW_KEY_LEFT_CONTROL, GLFW_KEY_RIGHT_CONTROL);
  if (ctrl && left && live->mouse != nullptr) {
    // keep the target under the pointer (app/viewer/camera_drag.h); before the first tick the
    // end effector stands in for it
    const Eigen::Vector3d p_B = frame.has_target ? Vec(frame.p_target_B) : Vec(frame.p_ee_B);
    live->mouse->MoveInRobotFrame(ImagePlaneDrag(eye, p_B, dx, dy, height));
    return;
  }
  int action = mjMOUSE_ZOOM;
  if (right) {
    action = shift ? mjMOUSE_MOVE_H : mjMOUSE_MOVE_V;
  } else if (left) {
    action = shift ? mjMOUSE_ROTATE_H : mjMOUSE_ROTATE_V;
  }
  mjv_moveCamera(&model, action, dx / height, dy / height, &scene, &camera);
}

void ViewerWindow::Impl::OnScroll(double yoffset) {
  const bool ctrl = KeyDown(window, GLFW_KEY_LEFT_CONTROL, GLFW_KEY_RIGHT_CONTROL);
  if (ctrl && live->mouse != nullptr) {
    if (eye.frustum_near > 0.0) live->mouse->MoveInRobotFrame(DepthDrag(eye, yoffset));
    return;
  }
  mjv_moveCamera(&model, mjMOUSE_ZOOM, 0.0, -0.05 * yoffset, &scene, &camera);
}

bool ViewerAvailable() { return true; }

ViewerWindow::ViewerWindow(const mjModel& model, const ViewerConfig& config, LiveView* live)
    : impl_(std::make_unique<Impl>(model, config, live)) {
  impl_->Open();  // a throw destroys impl_, which frees whatever Open made
}

ViewerWindow::~ViewerWindow() = default;

bool ViewerWindow::Run(const std::atomic<int>* interrupts) {
  return impl_->Run(interrupts);
}

}  // namespace teleop::app
