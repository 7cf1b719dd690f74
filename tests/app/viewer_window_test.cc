// The viewer's pieces that need no display: the pointer drag that keeps the target under the
// pointer (camera_drag.h), Tab's camera order, the stylus-force bar (force_bar.h), the shared
// scene decorations (scene_decorations.h).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <vector>

#include "app/render/scene_decorations.h"
#include "app/viewer/camera_drag.h"
#include "app/viewer/force_bar.h"

namespace teleop::app {
namespace {

// a camera at the origin looking along +x with +z up, a 90° vertical field of view (frustum
// half-height = near); 500 px high: at depth 2 m a pixel is 2·2/500 = 8 mm
CameraEye LookingAlongX() {
  CameraEye eye;
  eye.pos = Eigen::Vector3d::Zero();
  eye.forward = Eigen::Vector3d::UnitX();
  eye.up = Eigen::Vector3d::UnitZ();
  eye.frustum_near = 0.1;
  eye.frustum_top = 0.1;
  eye.frustum_bottom = -0.1;
  return eye;
}

void ExpectNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected) {
  EXPECT_NEAR((actual - expected).norm(), 0.0, 1e-12) << actual.transpose();
}

TEST(CameraDragTest, ADragRightMovesAlongTheCamerasRightWhichIsMinusYLookingAlongX) {
  const CameraEye eye = LookingAlongX();
  const Eigen::Vector3d target(2.0, 0.0, 0.0);
  ExpectNear(ImagePlaneDrag(eye, target, 10.0, 0.0, 500.0), Eigen::Vector3d(0.0, -0.08, 0.0));
  // screen y grows downwards: a drag down moves −z
  ExpectNear(ImagePlaneDrag(eye, target, 0.0, 10.0, 500.0), Eigen::Vector3d(0.0, 0.0, -0.08));
  ExpectNear(ImagePlaneDrag(eye, target, -5.0, -5.0, 500.0), Eigen::Vector3d(0.0, 0.04, 0.04));
}

TEST(CameraDragTest, TheScaleIsTheTargetsDepthAlongTheViewNotItsDistance) {
  const CameraEye eye = LookingAlongX();
  // off the axis but at the same depth: the same 8 mm per pixel
  ExpectNear(ImagePlaneDrag(eye, Eigen::Vector3d(2.0, 1.5, -0.7), 10.0, 0.0, 500.0),
             Eigen::Vector3d(0.0, -0.08, 0.0));
  // twice as deep: twice as far per pixel
  ExpectNear(ImagePlaneDrag(eye, Eigen::Vector3d(4.0, 0.0, 0.0), 10.0, 0.0, 500.0),
             Eigen::Vector3d(0.0, -0.16, 0.0));
  // behind the eye: taken at the near plane (0.1 m: 0.4 mm per pixel)
  ExpectNear(ImagePlaneDrag(eye, Eigen::Vector3d(-1.0, 0.0, 0.0), 10.0, 0.0, 500.0),
             Eigen::Vector3d(0.0, -0.004, 0.0));
}

// where a point appears, in pixels from the viewport's centre (x right, y down)
Eigen::Vector2d Project(const CameraEye& eye, const Eigen::Vector3d& p, double height_px) {
  const Eigen::Vector3d r = p - eye.pos;
  const double depth = r.dot(eye.forward);
  const double px_per_m =
      height_px * eye.frustum_near / ((eye.frustum_top - eye.frustum_bottom) * depth);
  const Eigen::Vector3d right = eye.forward.cross(eye.up);
  return Eigen::Vector2d(r.dot(right) * px_per_m, -r.dot(eye.up) * px_per_m);
}

TEST(CameraDragTest, AnObliqueCameraKeepsTheTargetUnderThePointer) {
  // looking down at the scene from the front left, as the free camera does
  CameraEye eye;
  eye.pos = Eigen::Vector3d(1.2, -0.9, 0.7);
  eye.forward = Eigen::Vector3d(-0.6, 0.7, -0.4).normalized();
  eye.up = (Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ().dot(eye.forward) * eye.forward)
               .normalized();
  eye.frustum_near = 0.01;
  eye.frustum_top = 0.0041;
  eye.frustum_bottom = -0.0041;
  const double height = 540.0;
  const Eigen::Vector3d target(0.4, 0.05, 0.12);
  const Eigen::Vector3d moved = target + ImagePlaneDrag(eye, target, 37.0, -12.0, height);
  const Eigen::Vector2d shift = Project(eye, moved, height) - Project(eye, target, height);
  EXPECT_NEAR(shift.x(), 37.0, 1e-9);
  EXPECT_NEAR(shift.y(), -12.0, 1e-9);
  // in the image plane: the depth is unchanged
  EXPECT_NEAR((moved - target).dot(eye.forward), 0.0, 1e-12);
}

TEST(CameraDragTest, NoSceneDrawnYetMovesNothing) {
  CameraEye eye = LookingAlongX();
  eye.frustum_near = 0.0;
  ExpectNear(ImagePlaneDrag(eye, Eigen::Vector3d(2, 0, 0), 10, 10, 500), Eigen::Vector3d::Zero());
  ExpectNear(ImagePlaneDrag(LookingAlongX(), Eigen::Vector3d(2, 0, 0), 10, 10, 0),
             Eigen::Vector3d::Zero());
}

TEST(CameraDragTest, AWheelNotchIsOneCentimetreIntoTheScene) {
  const CameraEye eye = LookingAlongX();
  ExpectNear(DepthDrag(eye, 3.0), Eigen::Vector3d(0.03, 0.0, 0.0));
  ExpectNear(DepthDrag(eye, -1.0), Eigen::Vector3d(-0.01, 0.0, 0.0));
}

TEST(CameraDragTest, TabCyclesFreeThenNamedCamerasAndShiftTabGoesBack) {
  // three named cameras: free (-1) → 0 → 1 → 2 → free
  std::vector<int> forward;
  int c = -1;
  for (int i = 0; i < 5; ++i) forward.push_back(c = NextCamera(c, 3, 1));
  EXPECT_EQ(forward, (std::vector<int>{0, 1, 2, -1, 0}));
  std::vector<int> backward;
  c = -1;
  for (int i = 0; i < 5; ++i) backward.push_back(c = NextCamera(c, 3, -1));
  EXPECT_EQ(backward, (std::vector<int>{2, 1, 0, -1, 2}));
  // a model without cameras: always the free one
  EXPECT_EQ(NextCamera(-1, 0, 1), -1);
  EXPECT_EQ(NextCamera(-1, 0, -1), -1);
}

TEST(ForceBarTest, FillsInProportionGreenUntilSixtyPercentThenTowardRed) {
  const ForceBarFill half = ForceBar(1.65, 3.3);
  EXPECT_DOUBLE_EQ(half.fraction, 0.5);
  EXPECT_FLOAT_EQ(half.rgb[0], 0.2f);
  EXPECT_FLOAT_EQ(half.rgb[1], 0.8f);
  const ForceBarFill eighty = ForceBar(0.8, 1.0);
  EXPECT_DOUBLE_EQ(eighty.fraction, 0.8);
  EXPECT_NEAR(eighty.rgb[0], 0.575f, 1e-6);  // halfway from green to red
  EXPECT_NEAR(eighty.rgb[1], 0.475f, 1e-6);
  const ForceBarFill full = ForceBar(5.0, 3.3);  // past the limit: full, red
  EXPECT_DOUBLE_EQ(full.fraction, 1.0);
  EXPECT_FLOAT_EQ(full.rgb[0], 0.95f);
  EXPECT_FLOAT_EQ(full.rgb[1], 0.15f);
  EXPECT_DOUBLE_EQ(ForceBar(2.0, 0.0).fraction, 0.0);  // no device limit: an empty bar
  EXPECT_DOUBLE_EQ(ForceBar(-1.0, 3.3).fraction, 0.0);
}

// an abstract scene with room for `capacity` geoms, without a model (AddDecorations only appends)
struct SceneBuffer {
  explicit SceneBuffer(int capacity) : geoms(capacity) {
    mjv_defaultScene(&scene);
    scene.geoms = geoms.data();
    scene.maxgeom = capacity;
  }
  std::vector<mjvGeom> geoms;
  mjvScene scene;
};

// an arrow's length and direction, from its frame (mjv_makeConnector: z axis along the arrow,
// size[2] its length, pos its start)
void ExpectArrow(const mjvGeom& g, const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  EXPECT_EQ(g.type, mjGEOM_ARROW);
  EXPECT_EQ(g.category, mjCAT_DECOR);
  EXPECT_NEAR(g.size[2], (to - from).norm(), 1e-6);
  EXPECT_NEAR((Eigen::Vector3d(g.pos[0], g.pos[1], g.pos[2]) - from).norm(), 0.0, 1e-6);
  const Eigen::Vector3d z(g.mat[2], g.mat[5], g.mat[8]);
  EXPECT_NEAR((z - (to - from).normalized()).norm(), 0.0, 1e-6);
}

TEST(SceneDecorationsTest, TargetContactAndFeedbackArrowsFromTheEndEffector) {
  SceneBuffer buffer(8);
  FrameDecorations d;
  d.show_target = true;
  d.p_target_B = Eigen::Vector3d(0.4, 0.1, 0.2);
  d.show_contact = true;
  d.p_contact_B = Eigen::Vector3d(0.4, 0.0, 0.15);
  d.f_contact_B = Eigen::Vector3d(0.0, 0.0, 10.0);  // 10 N: 0.15 m of arrow
  d.show_feedback = true;
  d.f_feedback_B = Eigen::Vector3d(-2.0, 0.0, 0.0);  // 2 N: 0.1 m of arrow
  AddDecorations(d, &buffer.scene);
  ASSERT_EQ(buffer.scene.ngeom, 3);

  const mjvGeom& target = buffer.geoms[0];
  EXPECT_EQ(target.type, mjGEOM_SPHERE);
  EXPECT_FLOAT_EQ(target.pos[0], 0.4f);
  EXPECT_FLOAT_EQ(target.pos[1], 0.1f);
  EXPECT_FLOAT_EQ(target.pos[2], 0.2f);
  EXPECT_FLOAT_EQ(target.size[0], 0.012f);
  EXPECT_LT(target.rgba[3], 1.0f);  // translucent

  ExpectArrow(buffer.geoms[1], d.p_contact_B, d.p_contact_B + Eigen::Vector3d(0, 0, 0.15));
  ExpectArrow(buffer.geoms[2], d.p_contact_B, d.p_contact_B + Eigen::Vector3d(-0.1, 0, 0));
  // told apart by colour and width
  EXPECT_GT(buffer.geoms[1].rgba[0], 0.9f);
  EXPECT_LT(buffer.geoms[1].rgba[1], 0.2f);
  EXPECT_GT(buffer.geoms[2].rgba[1], 0.5f);
  EXPECT_LT(buffer.geoms[2].size[0], buffer.geoms[1].size[0]);
}

TEST(SceneDecorationsTest, LongArrowsStopAtThirtyCentimetresAndNoForceDrawsNone) {
  SceneBuffer buffer(8);
  FrameDecorations d;
  d.show_contact = true;
  d.f_contact_B = Eigen::Vector3d(0.0, 100.0, 0.0);
  d.show_feedback = true;  // f_feedback_B zero: no arrow
  AddDecorations(d, &buffer.scene);
  ASSERT_EQ(buffer.scene.ngeom, 1);
  ExpectArrow(buffer.geoms[0], Eigen::Vector3d::Zero(), Eigen::Vector3d(0.0, 0.3, 0.0));
}

TEST(SceneDecorationsTest, WhatIsNotShownOrDoesNotFitIsLeftOut) {
  FrameDecorations d;
  d.f_contact_B = Eigen::Vector3d(0.0, 0.0, 5.0);
  d.f_feedback_B = Eigen::Vector3d(0.0, 0.0, 1.0);
  SceneBuffer hidden(8);
  AddDecorations(d, &hidden.scene);  // every show_ flag off (the defaults)
  EXPECT_EQ(hidden.scene.ngeom, 0);

  d.show_target = d.show_contact = d.show_feedback = true;
  SceneBuffer full(2);
  AddDecorations(d, &full.scene);
  EXPECT_EQ(full.scene.ngeom, 2);  // the target and the contact arrow; no room for the third
  EXPECT_EQ(full.geoms[1].type, mjGEOM_ARROW);
}

}  // namespace
}  // namespace teleop::app
