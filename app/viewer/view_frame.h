#pragma once
/// ViewFrame: what the viewer draws of one tick, copied whole from the tick loop to the viewer
/// through a LatestValue (app/hardware/latest_value.h), so the loop never waits for the window.
/// Plain arrays, not Eigen types: the frame must be trivially copyable. Frames: B is the robot
/// base (the world of the MuJoCo scene), D the stylus device.

namespace teleop::app {

struct ViewFrame {
  /// The most generalised coordinates a drawn scene may have (the arm, its fingers, the box).
  static constexpr int kMaxQpos = 64;

  double t_s{0.0};  ///< simulated time the frame shows [s]
  int nq{0};
  double qpos[kMaxQpos]{};  ///< mjData::qpos of the loop's world after the tick

  bool has_target{false};
  double p_target_B[3]{};  ///< the mapped target [m]
  double p_ee_B[3]{};      ///< the measured end effector [m]
  double f_contact_B[3]{};   ///< force of the box on the arm [N]
  double f_feedback_B[3]{};  ///< the rendered stylus force, in robot axes (R_BD·f_D) [N]
  double feedback_n{0.0};    ///< |f_D|, what the operator's hand feels [N]
  double max_force_n{0.0};   ///< the device's limit (the bar's full scale) [N]
  bool clutch{false};        ///< the stylus's clutch is held: the target stays put

  double real_time_factor{0.0};  ///< simulated over wall time, over the last half second
  long overruns{0};              ///< ticks the pacer found more than 1 ms late (the pacer's
                                 ///< overruns() is the loop thread's alone)
};

}  // namespace teleop::app
