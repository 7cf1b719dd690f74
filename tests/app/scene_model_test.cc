// world: applied to the compiled scene: the box moves and resizes with its top site, the default
// leaves the shipped scene's contacts as they were, and the spring mapping holds at rest: a weight
// on the box sinks m·g/k per contact point (scene_model.h).
#include "app/sim/scene_model.h"

#include <gtest/gtest.h>

#include <cmath>

#include "app/model/source_tree.h"
#include "tests/support/mujoco_warning_guard.h"
#include "tests/support/temp_file.h"

namespace teleop::app {
namespace {

constexpr double kGravity = 9.81;

// the scene's box (as models/scene_box.xml names it) and a free weight above its top
std::string WeightOnBox(const std::string& weight_geom) {
  return R"(
    <mujoco>
      <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="10"/>
      <worldbody>
        <geom name="floor" type="plane" size="0 0 0.05"/>
        <body name="box" pos="0.40 0 0.05">
          <geom name="box" type="box" size="0.05 0.05 0.05"/>
          <site name="box_top" pos="0 0 0.05"/>
        </body>
        <body name="weight" pos="0.40 0 0.13">
          <freejoint/>
          )" +
         weight_geom + R"(
        </body>
      </worldbody>
    </mujoco>)";
}

// a spring box, its penetration critically damped for a weight of `mass_kg` on `points` points:
// with MuJoCo's impedance d0 the penetration responds as a spring S = k·(1 − d0)/m per point
// with damping D = b·(1 − d0)/m (scene_model.h), so ζ = 1 at b = 2·√(k·m/(1 − d0))
WorldConfig Spring(double stiffness_n_per_m, double mass_kg, int points) {
  WorldConfig world;
  world.box.contact = BoxContact::kSpring;
  world.box.stiffness_n_per_m = stiffness_n_per_m;
  world.box.damping_ns_per_m =
      2.0 * std::sqrt(stiffness_n_per_m * mass_kg / points / (1.0 - kSpringImpedance));
  return world;
}

// steps `seconds` and returns the data; every contact is then between the box and the weight
MjDataPtr Settle(const mjModel& model, double seconds) {
  MjDataPtr data = MakeData(model);
  const int steps = static_cast<int>(std::lround(seconds / model.opt.timestep));
  for (int k = 0; k < steps; ++k) mj_step(&model, data.get());
  mj_forward(&model, data.get());
  return data;
}

TEST(SceneModelTest, DefaultWorldIsTheShippedBoxAndKeepsEveryContactParameter) {
  testing::MujocoWarningGuard guard;
  const MjModelPtr mjcf = LoadMjcf(DefaultSceneModelPath());
  const MjModelPtr scene = LoadSceneModel(DefaultSceneModelPath(), WorldConfig{});
  const int body = mj_name2id(scene.get(), mjOBJ_BODY, "box");
  const int box = mj_name2id(scene.get(), mjOBJ_GEOM, "box");
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(scene->body_pos[3 * body + k], mjcf->body_pos[3 * body + k]);
    EXPECT_EQ(scene->geom_size[3 * box + k], mjcf->geom_size[3 * box + k]);
  }
  EXPECT_NEAR(scene->geom_rbound[box], mjcf->geom_rbound[box], 1e-15);
  // priorities change, but every geom of the shipped scene has the same parameters, so no
  // contact's resolved parameters do
  for (int g = 0; g < scene->ngeom; ++g) {
    SCOPED_TRACE(mj_id2name(scene.get(), mjOBJ_GEOM, g));
    EXPECT_EQ(scene->geom_condim[g], mjcf->geom_condim[g]);
    for (int k = 0; k < mjNREF; ++k) {
      EXPECT_EQ(scene->geom_solref[mjNREF * g + k], mjcf->geom_solref[mjNREF * g + k]);
    }
    for (int k = 0; k < mjNIMP; ++k) {
      EXPECT_EQ(scene->geom_solimp[mjNIMP * g + k], mjcf->geom_solimp[mjNIMP * g + k]);
    }
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(scene->geom_friction[3 * g + k], mjcf->geom_friction[3 * g + k]);
    }
  }
  EXPECT_TRUE(guard.Warnings().empty());
}

TEST(SceneModelTest, MovesAndResizesTheBoxWithItsTopSite) {
  WorldConfig world;
  world.box.center_m = {0.45, 0.10, 0.04};
  world.box.size_m = {0.20, 0.06, 0.08};
  const MjModelPtr scene = LoadSceneModel(DefaultSceneModelPath(), world);
  MjDataPtr data = MakeData(*scene);
  mj_forward(scene.get(), data.get());
  const int box = mj_name2id(scene.get(), mjOBJ_GEOM, "box");
  const int top = mj_name2id(scene.get(), mjOBJ_SITE, "box_top");
  const Eigen::Map<const Eigen::Vector3d> p_box(data->geom_xpos + 3 * box);
  const Eigen::Map<const Eigen::Vector3d> p_top(data->site_xpos + 3 * top);
  EXPECT_LT((p_box - Eigen::Vector3d(0.45, 0.10, 0.04)).norm(), 1e-15);
  EXPECT_LT((p_top - Eigen::Vector3d(0.45, 0.10, 0.08)).norm(), 1e-15);
  EXPECT_EQ(Eigen::Map<const Eigen::Vector3d>(scene->geom_size + 3 * box),
            Eigen::Vector3d(0.10, 0.03, 0.04));
  EXPECT_NEAR(scene->geom_rbound[box], std::sqrt(0.01 + 0.0009 + 0.0016), 1e-15);
}

TEST(SceneModelTest, ASphereRestingOnTheBoxSinksItsWeightOverTheStiffness) {
  // one contact point: the penetration is F/k (F = m·g), for stiffnesses over two decades
  for (const double k : {2e3, 2e4, 2e5}) {
    SCOPED_TRACE(k);
    testing::MujocoWarningGuard guard;
    const double mass_kg = 2.0;
    const MjModelPtr model = LoadSceneModel(
        testing::WriteTempFile("sphere.xml", WeightOnBox(R"(<geom type="sphere" size="0.02"
                                                         mass="2.0"/>)")),
        Spring(k, mass_kg, 1));
    const MjDataPtr data = Settle(*model, 3.0);
    ASSERT_EQ(data->ncon, 1);
    const double penetration_m = -data->contact[0].dist;
    const double weight_n = mass_kg * kGravity;
    EXPECT_NEAR(penetration_m, weight_n / k, 0.10 * weight_n / k);
    EXPECT_NEAR(penetration_m, weight_n / k, 1e-3 * weight_n / k);  // in fact exact at rest
    mjtNum f[6];
    mj_contactForce(model.get(), data.get(), 0, f);
    EXPECT_NEAR(f[0], weight_n, 1e-6);
    // the mapping's Ã is what MuJoCo uses: the weight's translational inverse weight, 1/m
    const int weight = mj_name2id(model.get(), mjOBJ_BODY, "weight");
    EXPECT_NEAR(data->efc_diagApprox[data->contact[0].efc_address],
                model->body_invweight0[2 * weight], 1e-12);
    EXPECT_NEAR(model->body_invweight0[2 * weight], 1.0 / mass_kg, 1e-12);
    EXPECT_TRUE(guard.Warnings(data.get()).empty());
  }
}

TEST(SceneModelTest, AFlatWeightSharesItsLoadOverItsContactPoints) {
  // a cube face down touches at four corners, each a spring of k: it sinks m·g/(4k)
  testing::MujocoWarningGuard guard;
  const double k = 2e4, weight_n = 1.0 * kGravity;
  const MjModelPtr model = LoadSceneModel(
      testing::WriteTempFile("cube.xml", WeightOnBox(R"(<geom type="box" size="0.02 0.02 0.02"
                                                     mass="1.0"/>)")),
      Spring(k, 1.0, 4));
  const MjDataPtr data = Settle(*model, 3.0);
  ASSERT_EQ(data->ncon, 4);
  double total_n = 0.0;
  for (int i = 0; i < data->ncon; ++i) {
    mjtNum f[6];
    mj_contactForce(model.get(), data.get(), i, f);
    total_n += f[0];
    EXPECT_NEAR(-data->contact[i].dist, f[0] / k, 0.01 * f[0] / k);  // per point: f = k·p
    EXPECT_NEAR(-data->contact[i].dist, weight_n / (4 * k), 0.10 * weight_n / (4 * k));
  }
  EXPECT_NEAR(total_n, weight_n, 1e-6);
  EXPECT_TRUE(guard.Warnings(data.get()).empty());
}

TEST(SceneModelTest, FrictionIsTheBoxsOwnEvenBelowTheTouchingGeoms) {
  // the weight's geom says 1 (MuJoCo would take the larger); the box's 0.3 decides
  WorldConfig world;
  world.box.friction = 0.3;
  const MjModelPtr model = LoadSceneModel(
      testing::WriteTempFile("sphere.xml",
                             WeightOnBox(R"(<geom type="sphere" size="0.02" friction="1 0.1 0.1"
                                                  mass="1"/>)")),
      world);
  const MjDataPtr data = Settle(*model, 0.5);
  ASSERT_EQ(data->ncon, 1);
  EXPECT_EQ(data->contact[0].friction[0], 0.3);
  EXPECT_EQ(data->contact[0].dim, 3);
}

TEST(SceneModelTest, ASceneWithoutAFixedBoxIsAClearError) {
  const std::string no_box = testing::WriteTempFile("no_box.xml", R"(
    <mujoco><worldbody><geom name="floor" type="plane" size="0 0 0.05"/></worldbody></mujoco>)");
  const std::string free_box = testing::WriteTempFile("free_box.xml", R"(
    <mujoco><worldbody>
      <body name="box" pos="0.4 0 0.05"><freejoint/><geom name="box" type="box" size="0.05 0.05 0.05"/></body>
    </worldbody></mujoco>)");
  for (const auto& [path, expected] :
       {std::pair{no_box, "no body named 'box'"}, std::pair{free_box, "must be fixed"}}) {
    try {
      LoadSceneModel(path, WorldConfig{});
      ADD_FAILURE() << path;
    } catch (const MujocoLoadError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

TEST(SceneModelTest, SpringSolrefIsTheDirectFormScaledByTheBodysInverseWeight) {
  double solref[2];
  SpringSolref(4000.0, 100.0, 10.0, solref);
  EXPECT_NEAR(solref[0], -4000.0 * 0.05 * 10.0, 1e-9);
  EXPECT_NEAR(solref[1], -100.0 * 0.05 * 10.0, 1e-9);
}

TEST(SceneModelTest, ThePhysicsPartsAreTheSceneWithoutItsVisualGeomsAndMoveTheSame) {
  const std::string scene = DefaultSceneModelPath();
  const MjModelPtr all = LoadSceneModel(scene, WorldConfig{});
  const MjModelPtr physics = LoadSceneModel(scene, WorldConfig{}, MjcfParts::kPhysics);
  int visual = 0;
  for (int g = 0; g < all->ngeom; ++g) {
    if (all->geom_contype[g] == 0 && all->geom_conaffinity[g] == 0) ++visual;
  }
  EXPECT_EQ(visual, 11);  // the arm's meshes (the finger's twice)
  EXPECT_EQ(physics->ngeom, all->ngeom - visual);
  for (int g = 0; g < physics->ngeom; ++g) {
    EXPECT_TRUE(physics->geom_contype[g] != 0 || physics->geom_conaffinity[g] != 0) << g;
  }
  // the same bodies, joints, controls, sites, cameras and lights
  EXPECT_EQ(physics->nbody, all->nbody);
  EXPECT_EQ(physics->njnt, all->njnt);
  EXPECT_EQ(physics->nq, all->nq);
  EXPECT_EQ(physics->nu, all->nu);
  EXPECT_EQ(physics->nsite, all->nsite);
  EXPECT_EQ(physics->ncam, all->ncam);
  EXPECT_EQ(physics->nlight, all->nlight);
  for (int b = 0; b < all->nbody; ++b) {
    EXPECT_STREQ(mj_id2name(physics.get(), mjOBJ_BODY, b), mj_id2name(all.get(), mjOBJ_BODY, b));
  }
  // the visual geoms have no say in the physics: a second of the arm falling onto the box moves
  // both to the same bits
  MjDataPtr a = MakeData(*all);
  MjDataPtr p = MakeData(*physics);
  for (mjData* d : {a.get(), p.get()}) {
    d->qpos[1] = 0.9;  // shoulder forward, down toward the box
    d->qpos[2] = 0.6;
  }
  for (int k = 0; k < 1000; ++k) {
    mj_step(all.get(), a.get());
    mj_step(physics.get(), p.get());
  }
  EXPECT_GT(a->ncon, 0);
  for (int i = 0; i < all->nq; ++i) EXPECT_EQ(a->qpos[i], p->qpos[i]) << i;
}

TEST(SceneModelTest, APhysicsLoadNamesTheFileAndTheLineOfAnError) {
  const std::string bad = testing::WriteTempFile("bad_scene.xml", R"(<mujoco>
  <worldbody>
    <geom name="floor" type="plane" size="0 0 0.05" bogus="1"/>
  </worldbody>
</mujoco>)");
  for (const MjcfParts parts : {MjcfParts::kAll, MjcfParts::kPhysics}) {
    try {
      LoadMjcf(bad, parts);
      ADD_FAILURE() << "loaded";
    } catch (const MujocoLoadError& e) {
      const std::string what = e.what();
      EXPECT_EQ(what.rfind(bad + ": ", 0), 0u) << what;
      EXPECT_NE(what.find("bogus"), std::string::npos) << what;
      EXPECT_NE(what.find("line 3"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace teleop::app
