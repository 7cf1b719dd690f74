<!--
  The testbed scene: the ViperX 300s on the floor (base_link at the world origin, +X forward,
  +Y left, +Z up), a fixed 10 cm box in front of it whose top face (z = 0.10 m) the gripper can
  press, lights, named cameras and the off-screen framebuffer size used for video.
  Collision groups: robot geoms have contype 2 / conaffinity 1, environment geoms contype 1 /
  conaffinity 3, so the robot touches the environment but never itself.
  A scenario's world.box (app/sim/world_config.h) moves, resizes and re-tunes the box in the
  compiled model (app/sim/scene_model.h); its defaults are the box written here, and the body,
  geom and site names box / box / box_top are what it looks for.
-->
<mujoco model="vx300s_box">
  <include file="vx300s/vx300s.xml"/>
  <!-- MuJoCo resolves mesh files against the main file's directory, not the included file's -->
  <compiler meshdir="vx300s/meshes"/>

  <option timestep="0.001" integrator="Euler" cone="elliptic" impratio="10"/>

  <visual>
    <global offwidth="1280" offheight="720" azimuth="-140" elevation="-20"/>
    <quality shadowsize="2048" offsamples="4"/>
    <headlight ambient="0.35 0.35 0.35" diffuse="0.4 0.4 0.4" specular="0.1 0.1 0.1"/>
  </visual>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.82 0.80" rgb2="0.70 0.70 0.68"
             width="512" height="512"/>
    <material name="floor" texture="grid" texrepeat="8 8" reflectance="0.05"/>
    <material name="box" rgba="0.85 0.45 0.15 1"/>
  </asset>

  <default>
    <default class="environment">
      <geom contype="1" conaffinity="3" condim="3" friction="1 0.005 0.0001"/>
    </default>
  </default>

  <worldbody>
    <light name="key" pos="0.6 -0.8 1.6" dir="-0.3 0.5 -1" diffuse="0.6 0.6 0.6" castshadow="true"/>
    <light name="fill" pos="-0.6 0.8 1.4" dir="0.4 -0.5 -1" diffuse="0.3 0.3 0.3" castshadow="false"/>
    <geom name="floor" class="environment" type="plane" size="0 0 0.05" material="floor"/>
    <body name="box" pos="0.40 0 0.05">
      <geom name="box" class="environment" type="box" size="0.05 0.05 0.05" material="box"/>
      <site name="box_top" pos="0 0 0.05" size="0.004" group="4"/>
    </body>
    <camera name="front" pos="1.2 -0.9 0.7" xyaxes="0.7071 0.7071 0 -0.2585 0.2585 0.9308"/>
    <camera name="side" pos="0.4 -1.3 0.35" xyaxes="1 0 0 0 0.1146 0.9934"/>
    <camera name="facing" pos="1.35 0 0.45" xyaxes="0 1 0 -0.1871 0 0.9823"/>
  </worldbody>
</mujoco>
