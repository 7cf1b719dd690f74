#pragma once
/// The viewer's stylus-force bar: how full it is and its colour, free of OpenGL so it can be
/// tested. Green while the rendered force is well within the device limit, shifting to red over
/// the last 40 % of it, so the operator sees saturation coming.

#include <algorithm>

namespace teleop::app {

struct ForceBarFill {
  double fraction{0.0};  ///< of the bar, 0 … 1
  float rgb[3]{0.2f, 0.8f, 0.2f};
};

/// The fill for `feedback_n` [N] against `max_force_n` [N] (≤ 0: an empty bar).
inline ForceBarFill ForceBar(double feedback_n, double max_force_n) {
  ForceBarFill fill;
  if (max_force_n <= 0.0) return fill;
  fill.fraction = std::clamp(feedback_n / max_force_n, 0.0, 1.0);
  constexpr double kRedFrom = 0.6;
  const float w =
      static_cast<float>(std::clamp((fill.fraction - kRedFrom) / (1.0 - kRedFrom), 0.0, 1.0));
  fill.rgb[0] = 0.2f + 0.75f * w;
  fill.rgb[1] = 0.8f - 0.65f * w;
  fill.rgb[2] = 0.2f - 0.1f * w;
  return fill;
}

}  // namespace teleop::app
