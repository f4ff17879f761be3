<!-- The exgrasp scene: a table, the bin, three depth cameras and the Panda
     mounted at the world origin, on the table top (z = 0). The box of an episode
     is the free body "box"; the sim sets its size, mass and pose at every reset.
     Bin: 0.45 x 0.54 x 0.107 m outside, 0.01 m walls and floor, centred at x = 0.5. -->
<mujoco model="exgrasp_scene">
  <include file="panda.xml"/>
  <option timestep="0.002" gravity="0 0 -9.81" cone="elliptic" impratio="10"/>
  <size njmax="2000" nconmax="500"/>
  <visual>
    <global offwidth="1280" offheight="960"/>
    <quality shadowsize="2048"/>
    <map znear="0.01" zfar="50"/>
  </visual>
  <statistic center="0.4 0 0.3" extent="1.2"/>

  <default>
    <default class="world">
      <geom contype="1" conaffinity="1" condim="3" friction="0.5 0.005 0.0001"/>
    </default>
  </default>

  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.35 0.3 0.25" rgb2="0.4 0.35 0.3" width="256" height="256"/>
    <material name="table" texture="grid" texrepeat="8 8"/>
    <material name="bin" rgba="0.25 0.45 0.75 1"/>
    <material name="box" rgba="0.85 0.55 0.2 1"/>
  </asset>

  <worldbody>
    <light pos="0.5 0 2.0" dir="0 0 -1" diffuse="0.8 0.8 0.8" directional="true"/>
    <light pos="1.5 1.0 1.5" dir="-1 -0.7 -1" diffuse="0.3 0.3 0.3"/>
    <geom name="table" class="world" type="box" size="1.0 0.8 0.02" pos="0.4 0 -0.02" material="table"/>

    <body name="bin" pos="0.5 0 0">
      <geom name="bin_floor" class="world" type="box" size="0.225 0.27 0.005" pos="0 0 0.005" material="bin"/>
      <geom name="bin_wall_px" class="world" type="box" size="0.005 0.27 0.0535" pos="0.22 0 0.0535" material="bin"/>
      <geom name="bin_wall_nx" class="world" type="box" size="0.005 0.27 0.0535" pos="-0.22 0 0.0535" material="bin"/>
      <geom name="bin_wall_py" class="world" type="box" size="0.215 0.005 0.0535" pos="0 0.265 0.0535" material="bin"/>
      <geom name="bin_wall_ny" class="world" type="box" size="0.215 0.005 0.0535" pos="0 -0.265 0.0535" material="bin"/>
    </body>

    <!-- Depth cameras around and above the bin, all aimed at its centre. -->
    <camera name="cam_front" pos="1.25 0 0.9" mode="targetbody" target="bin" fovy="55"/>
    <camera name="cam_left" pos="0.4 0.85 0.75" mode="targetbody" target="bin" fovy="55"/>
    <camera name="cam_right" pos="0.4 -0.85 0.75" mode="targetbody" target="bin" fovy="55"/>

    <body name="box" pos="0.5 0 0.1">
      <freejoint name="box_joint"/>
      <geom name="box_geom" type="box" size="0.075 0.06 0.025" contype="1" conaffinity="1" condim="4"
            friction="0.2 0.005 0.0001" density="100" material="box"/>
    </body>
  </worldbody>
</mujoco>
