// The Interbotix meshes (visual geoms, group 2) sit where the links are: the arm at Home rendered
// with the meshes and, by the same camera, with the collision primitives only (group 3) gives two
// silhouettes that overlap, and the projected end effector and elbow lie on both. A mesh placed
// with a wrong rotation or offset (models/vx300s/vx300s.xml) moves its silhouette away and fails.
// Silhouettes come from MuJoCo's segmentation rendering (mjRND_SEGMENT + mjRND_IDCOLOR: every
// scene geom drawn flat in the colour segid + 1, mjvisualize.h), so light and material play no
// part.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "app/model/source_tree.h"
#include "app/render/osmesa_context.h"
#include "app/sim/mujoco_handles.h"
#include "tests/support/mujoco_warning_guard.h"

namespace teleop::app {
namespace {

constexpr int kWidth = 640, kHeight = 480;

/// Which geoms of the arm are drawn: the visual meshes or the collision primitives.
enum class ArmGeometry { kMeshes, kPrimitives };

struct Pixel {
  double u, v;  ///< column and row, row 0 at the top
};

/// A binary image of the arm, rows top-down.
struct Mask {
  std::vector<unsigned char> on = std::vector<unsigned char>(kWidth * kHeight, 0);
  bool At(int u, int v) const {
    return u >= 0 && v >= 0 && u < kWidth && v < kHeight && on[v * kWidth + u] != 0;
  }
  int Count() const { return static_cast<int>(std::count(on.begin(), on.end(), 1)); }
  /// Distance in pixels from `p` to the nearest pixel of the mask (0 inside it).
  double DistanceTo(Pixel p) const {
    double best = std::numeric_limits<double>::infinity();
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        if (on[v * kWidth + u]) best = std::min(best, std::hypot(u + 0.5 - p.u, v + 0.5 - p.v));
      }
    }
    return best;
  }
  /// Columns and rows spanned: {min u, max u, min v, max v}.
  std::vector<int> Bounds() const {
    std::vector<int> b = {kWidth, -1, kHeight, -1};
    for (int v = 0; v < kHeight; ++v) {
      for (int u = 0; u < kWidth; ++u) {
        if (!on[v * kWidth + u]) continue;
        b[0] = std::min(b[0], u);
        b[1] = std::max(b[1], u);
        b[2] = std::min(b[2], v);
        b[3] = std::max(b[3], v);
      }
    }
    return b;
  }
};

double IntersectionOverUnion(const Mask& a, const Mask& b) {
  int both = 0, either = 0;
  for (std::size_t i = 0; i < a.on.size(); ++i) {
    both += a.on[i] && b.on[i];
    either += a.on[i] || b.on[i];
  }
  return either > 0 ? static_cast<double>(both) / either : 0.0;
}

class ArmSilhouetteTest : public ::testing::Test {
 protected:
  ArmSilhouetteTest() : model_(LoadMjcf(DefaultSceneModelPath())), data_(MakeData(*model_)) {
    // Home: every arm joint at zero; the fingers half open
    data_->qpos[mj_name2id(model_.get(), mjOBJ_JOINT, "left_finger")] = 0.035;
    data_->qpos[mj_name2id(model_.get(), mjOBJ_JOINT, "right_finger")] = -0.035;
    mj_forward(model_.get(), data_.get());
    mjModel settings = *model_;  // shallow: only the framebuffer settings change
    settings.vis.global.offwidth = kWidth;
    settings.vis.global.offheight = kHeight;
    settings.vis.quality.offsamples = 0;  // multisampling would blend the id colours at edges
    mjv_defaultScene(&scene_);
    mjr_defaultContext(&context_);
    mjv_makeScene(model_.get(), &scene_, 2000);
    mjr_makeContext(&settings, &context_, mjFONTSCALE_100);
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    scene_.flags[mjRND_SEGMENT] = 1;
    scene_.flags[mjRND_IDCOLOR] = 1;
    base_ = mj_name2id(model_.get(), mjOBJ_BODY, "base_link");
  }
  ~ArmSilhouetteTest() override {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
  }

  int Camera(const char* name) const { return mj_name2id(model_.get(), mjOBJ_CAMERA, name); }

  /// The pixels showing a geom of the arm (a body whose root is base_link).
  Mask Silhouette(int camera_id, ArmGeometry geometry) {
    mjvOption option;
    mjv_defaultOption(&option);
    option.geomgroup[2] = geometry == ArmGeometry::kMeshes;
    option.geomgroup[3] = geometry == ArmGeometry::kPrimitives;
    mjvCamera camera;
    mjv_defaultCamera(&camera);
    camera.type = mjCAMERA_FIXED;
    camera.fixedcamid = camera_id;
    mjv_updateScene(model_.get(), data_.get(), &option, nullptr, &camera, mjCAT_ALL, &scene_);
    const mjrRect viewport = {0, 0, kWidth, kHeight};
    mjr_render(viewport, &scene_, &context_);
    std::vector<unsigned char> rgb(kWidth * kHeight * 3);
    mjr_readPixels(rgb.data(), nullptr, viewport, &context_);
    Mask mask;
    for (int y = 0; y < kHeight; ++y) {
      for (int x = 0; x < kWidth; ++x) {
        const unsigned char* p = &rgb[3 * (y * kWidth + x)];
        const int id = p[0] | (p[1] << 8) | (p[2] << 16);
        if (id == 0 || id > scene_.ngeom) continue;  // background
        const mjvGeom& geom = scene_.geoms[id - 1];
        if (geom.objtype != mjOBJ_GEOM) continue;
        if (model_->body_rootid[model_->geom_bodyid[geom.objid]] != base_) continue;
        mask.on[(kHeight - 1 - y) * kWidth + x] = 1;  // GL rows run bottom-up
      }
    }
    return mask;
  }

  /// Where a world point appears in the image of a fixed camera (MuJoCo cameras look along their
  /// -z axis, x to the right, y up; cam_fovy is the vertical field of view in degrees).
  Pixel Project(int camera_id, const mjtNum* p_W) const {
    const mjtNum* R = data_->cam_xmat + 9 * camera_id;  // columns: camera axes in world
    const mjtNum* c = data_->cam_xpos + 3 * camera_id;
    double p_C[3];
    for (int k = 0; k < 3; ++k) {
      p_C[k] = 0;
      for (int i = 0; i < 3; ++i) p_C[k] += R[3 * i + k] * (p_W[i] - c[i]);
    }
    const double f = 0.5 * kHeight / std::tan(0.5 * model_->cam_fovy[camera_id] * M_PI / 180.0);
    return {0.5 * kWidth + f * p_C[0] / -p_C[2], 0.5 * kHeight - f * p_C[1] / -p_C[2]};
  }

  const mjtNum* SitePosition(const char* name) const {
    return data_->site_xpos + 3 * mj_name2id(model_.get(), mjOBJ_SITE, name);
  }
  const mjtNum* BodyPosition(const char* name) const {
    return data_->xpos + 3 * mj_name2id(model_.get(), mjOBJ_BODY, name);
  }

  testing::MujocoWarningGuard guard_;
  OsMesaContext gl_;
  MjModelPtr model_;
  MjDataPtr data_;
  mjvScene scene_;
  mjrContext context_;
  int base_{-1};
};

TEST_F(ArmSilhouetteTest, MeshesAndPrimitivesCoverTheSameArm) {
  struct View {
    const char* camera;
    double min_iou;  // measured 0.61 (side) and 0.70 (front) with the shipped model
  };
  for (const View& view : {View{"side", 0.55}, View{"front", 0.65}}) {
    SCOPED_TRACE(view.camera);
    const int camera = Camera(view.camera);
    ASSERT_GE(camera, 0);
    const Mask meshes = Silhouette(camera, ArmGeometry::kMeshes);
    const Mask primitives = Silhouette(camera, ArmGeometry::kPrimitives);
    // the arm fills thousands of pixels in either picture: an empty mask would pass the rest
    EXPECT_GT(meshes.Count(), 5000);
    EXPECT_GT(primitives.Count(), 5000);
    // the primitives are a slimmer envelope of the real links (the meshed base reaches 7 cm
    // further back, the real fingers 2.5 cm further ahead): most pixels are still shared
    EXPECT_GT(IntersectionOverUnion(meshes, primitives), view.min_iou);

    // the end effector (between the fingertips) and the elbow are on both silhouettes
    const Pixel ee = Project(camera, SitePosition("ee_gripper"));
    const Pixel elbow = Project(camera, BodyPosition("upper_forearm_link"));
    EXPECT_LE(meshes.DistanceTo(ee), 1.0) << ee.u << " " << ee.v;
    EXPECT_LE(primitives.DistanceTo(ee), 1.0) << ee.u << " " << ee.v;
    EXPECT_LE(meshes.DistanceTo(elbow), 1.0) << elbow.u << " " << elbow.v;
    EXPECT_LE(primitives.DistanceTo(elbow), 1.0) << elbow.u << " " << elbow.v;

    // both pictures reach as high (the shoulder) and as low (the base on the floor)
    const std::vector<int> a = meshes.Bounds(), b = primitives.Bounds();
    EXPECT_NEAR(a[2], b[2], 4) << "top row";
    EXPECT_NEAR(a[3], b[3], 4) << "bottom row";
  }
  EXPECT_TRUE(guard_.Warnings(data_.get()).empty());
}

TEST_F(ArmSilhouetteTest, TheFingertipsEndWhereTheirGeometryDoesSeenFromTheSide) {
  // side camera: the arm at Home points along +x, the image's +u, so the fingertips are the
  // silhouette's rightmost pixels. The finger mesh (vx300s_10_gripper_finger.stl placed as in
  // models/vx300s/vx300s.xml) reaches 67.8 mm ahead of fingers_link, the pad boxes 43 mm;
  // ee_gripper is 38.5 mm ahead of it. The tip seen is the corner nearest the camera (the right
  // finger at -35 mm: its mesh's outer face 7 mm further out, its pad's 12 mm), which perspective
  // moves some 2 px further right than the tip's centre.
  const int camera = Camera("side");
  const int site = mj_name2id(model_.get(), mjOBJ_SITE, "ee_gripper");
  const mjtNum* p_ee = data_->site_xpos + 3 * site;
  const mjtNum* R_ee = data_->site_xmat + 9 * site;
  struct Tip {
    ArmGeometry geometry;
    double ahead_of_ee_m;
    double left_of_ee_m;
  };
  for (const Tip& tip : {Tip{ArmGeometry::kMeshes, 0.0678 - 0.0385, -0.035 - 0.007},
                         Tip{ArmGeometry::kPrimitives, 0.043 - 0.0385, -0.035 - 0.012}}) {
    mjtNum p_tip[3];
    for (int i = 0; i < 3; ++i) {
      p_tip[i] = p_ee[i] + tip.ahead_of_ee_m * R_ee[3 * i] + tip.left_of_ee_m * R_ee[3 * i + 1];
    }
    const Pixel expected = Project(camera, p_tip);
    const Mask mask = Silhouette(camera, tip.geometry);
    EXPECT_NEAR(mask.Bounds()[1] + 1, expected.u, 1.5)
        << (tip.geometry == ArmGeometry::kMeshes ? "meshes" : "primitives");
  }
}

}  // namespace
}  // namespace teleop::app
