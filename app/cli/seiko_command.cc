#include "app/cli/seiko_command.h"

#include <cmath>
#include <cstdio>

#include "app/cli/cli.h"
#include "app/cli/report_exception.h"
#include "app/model/source_tree.h"
#include "app/model/urdf_chain_loader.h"
#include "core/ik/seiko_ik.h"

namespace teleop::app {
namespace {

constexpr double kDt = 0.001;
constexpr int kApproachTicks = 4000;  // 4 s of SEIKO ticks to reach the point
constexpr double kReachToleranceM = 1e-3;
constexpr double kForceToleranceN = 1e-3;

// a starting configuration with the tool pointing down over the workspace
const JointVector kToolDown = (JointVector() << 0, 0.137814, -0.174219, 0, 1.607202, 0).finished();

std::string Row(const char* name, const double* v, int n) {
  std::string line = name;
  char number[32];
  for (int i = 0; i < n; ++i) {
    std::snprintf(number, sizeof(number), " %.6f", v[i]);
    line += number;
  }
  return line + "\n";
}

std::string FormatResidual(double r) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", r);
  return text;
}

}  // namespace

CLI::App* AddSeikoCommand(CLI::App* root, SeikoOptions* options) {
  CLI::App* seiko = root->add_subcommand(
      "seiko",
      "Solve one static SEIKO problem: the tool pressing a horizontal surface at a contact point "
      "with a normal force; prints q [rad], tau [N m], lambda [N] (force on the robot, contact "
      "frame x y n) and the equilibrium residual [N m]");
  seiko->add_option("--contact", options->contact_m, "contact point x y z in base_link [m]")
      ->expected(3);
  seiko->add_option("--force", options->force_n, "target normal force [N]");
  seiko->add_option("--urdf", options->urdf_path, "URDF of the arm (default: the shipped model)");
  return seiko;
}

int RunSeiko(const SeikoOptions& options, std::ostream& out, std::ostream& err) {
  const Eigen::Vector3d p_contact(options.contact_m[0], options.contact_m[1], options.contact_m[2]);
  SeikoParams params;
  params.dt_s = kDt;
  params.posture_rad = kToolDown;
  if (!p_contact.allFinite() || p_contact.norm() > 1.0) {
    err << "teleop seiko: --contact: expected a finite point within 1 m of base_link\n";
    return kExitBadInput;
  }
  if (!std::isfinite(options.force_n) || options.force_n < 0.0 ||
      options.force_n > params.max_normal_force_n) {
    err << "teleop seiko: --force: expected a normal force in [0, " << params.max_normal_force_n
        << "] N, got " << options.force_n << "\n";
    return kExitBadInput;
  }
  try {
    const SerialChain chain =
        LoadUrdfChain(options.urdf_path.empty() ? DefaultUrdfPath() : options.urdf_path);
    SeikoIk seiko(chain, params);
    seiko.Reset(kToolDown);
    // the tool pointing straight down at the contact point
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
    target.translation() = p_contact;
    SeikoOutput state;
    for (int k = 0; k < kApproachTicks; ++k) seiko.Step(target, SeikoContact{}, &state);
    if ((chain.Forward(state.q_d).translation() - p_contact).norm() > kReachToleranceM) {
      err << "teleop seiko: the tool cannot reach the contact point within the joint limits\n";
      return kExitExpectationFailed;
    }
    // hold the point and ramp the force at SEIKO's rate limit, then let it settle
    SeikoContact contact;
    contact.enabled = true;
    contact.p_BC_target = p_contact;
    contact.target_normal_force_n = options.force_n;
    const int ramp_ticks =
        static_cast<int>(options.force_n / (params.force_rate_n_per_s * kDt)) + 1000;
    for (int k = 0; k < ramp_ticks; ++k) {
      const Status status = seiko.Step(target, contact, &state);
      if (!status.ok()) {
        err << "teleop seiko: the QP failed: " << status.detail << "\n";
        return kExitExpectationFailed;
      }
    }
    out << Row("q", state.q_d.data(), 6) << Row("tau", state.tau_d.data(), 6)
        << Row("lambda", state.lambda_C.data(), 3) << "residual "
        << FormatResidual(state.equilibrium_residual_n_m) << "\n";
    if (std::abs(state.lambda_C.z() - options.force_n) > kForceToleranceN) {
      err << "teleop seiko: the torque limits allow only " << state.lambda_C.z() << " N\n";
      return kExitExpectationFailed;
    }
    return kExitOk;
  } catch (...) {
    return ReportException("teleop seiko", err);
  }
}

}  // namespace teleop::app
