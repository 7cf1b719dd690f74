#include "core/mapping/frame_mapping.h"

#include <cmath>
#include <stdexcept>

namespace teleop {
namespace {

constexpr double kRotationTolerance = 1e-9;

bool IsRotation(const Eigen::Matrix3d& R) {
  return R.allFinite() &&
         (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <
             kRotationTolerance &&
         std::abs(R.determinant() - 1.0) < kRotationTolerance;
}

}  // namespace

Eigen::Matrix3d RotationPreset(RotationPresetKind kind) {
  switch (kind) {
    case RotationPresetKind::kTouchToRobot: {
      Eigen::Matrix3d R;
      R << 0, 0, -1,  //
          -1, 0, 0,   //
          0, 1, 0;
      return R;
    }
    case RotationPresetKind::kIdentity:
      break;
  }
  return Eigen::Matrix3d::Identity();
}

std::string FrameMappingParams::Validate() const {
  if (!(std::isfinite(scale) && scale > 0.0)) return "scale must be a finite number > 0";
  if (!IsRotation(R_BD)) return "rotation must be orthonormal with determinant +1";
  if (!p_BD_m.allFinite()) return "offset_m must be finite";
  if (!(std::isfinite(force_scale) && force_scale > 0.0)) {
    return "force_scale must be a finite number > 0";
  }
  if (!workspace_min_m.allFinite() || !workspace_max_m.allFinite() ||
      !(workspace_min_m.array() < workspace_max_m.array()).all()) {
    return "workspace_min_m must be below workspace_max_m on every axis";
  }
  return {};
}

FrameMapping::FrameMapping(const FrameMappingParams& params) : params_(params) {
  if (const std::string error = params_.Validate(); !error.empty()) {
    throw std::invalid_argument("FrameMappingParams: " + error);
  }
}

Eigen::Vector3d FrameMapping::Unclutched(const Eigen::Vector3d& p_DS) const noexcept {
  return params_.R_BD * (params_.scale * p_DS) + params_.p_BD_m + delta_B_;
}

void FrameMapping::Anchor(const Eigen::Vector3d& p_DS, const Eigen::Matrix3d& R_DS,
                          const Eigen::Isometry3d& X_BE) noexcept {
  delta_B_.setZero();  // Unclutched() includes Δ
  delta_B_ = X_BE.translation() - Unclutched(p_DS);
  R_DS_anchor_ = R_DS;
  R_BE_anchor_ = X_BE.linear();
  X_BE_last_ = X_BE;
  clutched_ = false;
}

Status FrameMapping::Map(const Eigen::Vector3d& p_DS, const Eigen::Matrix3d& R_DS, bool clutch_held,
                         Eigen::Isometry3d* X_BE_target) noexcept {
  if (!p_DS.allFinite() || !R_DS.allFinite()) {
    *X_BE_target = X_BE_out_;
    return {StatusCode::kNonFiniteInput, "stylus sample is not finite; target held"};
  }

  if (clutch_held) {
    // indexing: the target stays where it was while the stylus moves freely
    clutched_ = true;
  } else {
    if (clutched_ || !has_output_) {
      // (re-)engage: continue from the held target, no jump
      if (clutched_) delta_B_ += X_BE_last_.translation() - Unclutched(p_DS);
      R_DS_anchor_ = R_DS;
      R_BE_anchor_ = X_BE_last_.linear();
      clutched_ = false;
    }
    X_BE_last_.translation() = Unclutched(p_DS);
    if (params_.map_orientation) {
      // stylus rotation since engagement, in D, re-expressed in B and applied to the anchor
      const Eigen::Matrix3d R_rel_D = R_DS * R_DS_anchor_.transpose();
      X_BE_last_.linear() = params_.R_BD * R_rel_D * params_.R_BD.transpose() * R_BE_anchor_;
    } else {
      X_BE_last_.linear() = R_BE_anchor_;
    }
  }
  has_output_ = true;

  // the workspace clamp acts on the output only, so leaving the box and coming back is seamless
  X_BE_out_ = X_BE_last_;
  const Eigen::Vector3d p = X_BE_last_.translation();
  const Eigen::Vector3d clamped =
      p.cwiseMax(params_.workspace_min_m).cwiseMin(params_.workspace_max_m);
  X_BE_out_.translation() = clamped;
  *X_BE_target = X_BE_out_;
  if (clamped != p) return {StatusCode::kLimited, "target clamped to the workspace"};
  return Status::Ok();
}

Eigen::Vector3d FrameMapping::ForceToDevice(const Eigen::Vector3d& f_B) const noexcept {
  return params_.R_BD.transpose() * f_B / params_.force_scale;
}

Eigen::Vector3d FrameMapping::VelocityToRobot(const Eigen::Vector3d& v_D) const noexcept {
  return params_.R_BD * (params_.scale * v_D);
}

}  // namespace teleop
