<!-- Franka Emika Panda arm with its parallel-jaw hand, built from the Panda's
     modified Denavit-Hartenberg parameters (Craig convention):
       i   a_{i-1}   d_i     alpha_{i-1}
       1   0         0.333   0
       2   0         0       -pi/2
       3   0         0.316   pi/2
       4   0.0825    0       pi/2
       5   -0.0825   0.384   -pi/2
       6   0         0       pi/2
       7   0.088     0       pi/2
       F   0         0.107   0          (flange)
     Body i sits at pos = (a, -d sin(alpha), d cos(alpha)) with quat = Rx(alpha) in
     body i-1, and joint i turns about its own z axis. Masses are Franka's; the
     inertias are the diagonal of Franka's identified tensors. Collision geoms are
     primitives (capsules and boxes) in class "robot", which collides with the world
     but not with itself. This file is read by the sim and by planners/ alike. -->
<mujoco model="panda">
  <compiler angle="radian" autolimits="true"/>

  <default>
    <default class="panda">
      <joint damping="1" armature="0.1" frictionloss="0"/>
      <geom contype="2" conaffinity="1" rgba="0.92 0.92 0.95 1" condim="3"/>
      <motor ctrllimited="true"/>
      <default class="wrist">
        <joint damping="0.5" armature="0.05"/>
      </default>
      <default class="finger">
        <!-- The sim sets each finger's range (half the stroke) and the pads' friction from
             bringup/params/gripper.yaml when it loads the model; these are the Panda's own. -->
        <joint type="slide" range="0 0.04" damping="5" armature="0.01"/>
        <geom type="box" rgba="0.15 0.15 0.15 1" friction="1.5 0.005 0.0001" condim="4" solref="0.004 1" solimp="0.95 0.99 0.001"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="link0" childclass="panda">
      <inertial pos="-0.041 0 0.05" mass="2.9" diaginertia="0.012 0.015 0.015"/>
      <geom name="link0_col" type="cylinder" size="0.07 0.07" pos="0 0 0.07"/>
      <body name="link1" pos="0 0 0.333">
        <inertial pos="0.003875 0.002081 -0.04762" mass="4.97" diaginertia="0.70337 0.70661 0.009117"/>
        <joint name="joint1" axis="0 0 1" range="-2.8973 2.8973"/>
        <geom name="link1_col" type="capsule" fromto="0 0 -0.19 0 0 -0.03" size="0.06"/>
        <body name="link2" quat="0.70710678 -0.70710678 0 0">
          <inertial pos="-0.003141 -0.02872 0.003495" mass="0.65" diaginertia="0.007962 0.02811 0.025995"/>
          <joint name="joint2" axis="0 0 1" range="-1.7628 1.7628"/>
          <geom name="link2_col" type="capsule" fromto="0 0 -0.05 0 -0.2 0" size="0.06"/>
          <body name="link3" pos="0 -0.316 0" quat="0.70710678 0.70710678 0 0">
            <inertial pos="0.027518 0.039252 -0.066502" mass="3.23" diaginertia="0.037242 0.036155 0.01083"/>
            <joint name="joint3" axis="0 0 1" range="-2.8973 2.8973"/>
            <geom name="link3_col" type="capsule" fromto="0 0 -0.12 0.0825 0 -0.01" size="0.06"/>
            <body name="link4" pos="0.0825 0 0" quat="0.70710678 0.70710678 0 0">
              <inertial pos="-0.05317 0.104419 0.027454" mass="3.59" diaginertia="0.025853 0.019552 0.028323"/>
              <joint name="joint4" axis="0 0 1" range="-3.0718 -0.0698"/>
              <geom name="link4_col" type="capsule" fromto="0 0 0 -0.0825 0.12 0" size="0.06"/>
              <body name="link5" pos="-0.0825 0.384 0" quat="0.70710678 -0.70710678 0 0">
                <inertial pos="-0.011953 0.041065 -0.038437" mass="1.23" diaginertia="0.035549 0.029474 0.008627"/>
                <joint name="joint5" axis="0 0 1" range="-2.8973 2.8973" class="wrist"/>
                <geom name="link5_col" type="capsule" fromto="0 0.03 -0.26 0 0.06 -0.05" size="0.055"/>
                <body name="link6" quat="0.70710678 0.70710678 0 0">
                  <inertial pos="0.060149 -0.014117 -0.010517" mass="1.67" diaginertia="0.001964 0.004354 0.005433"/>
                  <joint name="joint6" axis="0 0 1" range="-0.0175 3.7525" class="wrist"/>
                  <geom name="link6_col" type="capsule" fromto="0 0 -0.03 0.088 0 0" size="0.05"/>
                  <body name="link7" pos="0.088 0 0" quat="0.70710678 0.70710678 0 0">
                    <inertial pos="0.010517 -0.004252 0.061597" mass="0.74" diaginertia="0.012516 0.010027 0.004815"/>
                    <joint name="joint7" axis="0 0 1" range="-2.8973 2.8973" class="wrist"/>
                    <geom name="link7_col" type="capsule" fromto="0 0 -0.02 0 0 0.08" size="0.045"/>
                    <!-- Flange at d = 0.107; the hand is mounted turned -45 deg about z. -->
                    <body name="hand" pos="0 0 0.107" quat="0.92387953 0 0 -0.38268343">
                      <inertial pos="0 0 0.04" mass="0.73" diaginertia="0.001 0.0025 0.0017"/>
                      <geom name="hand_col" type="box" size="0.025 0.1 0.03" pos="0 0 0.03"/>
                      <site name="tcp" pos="0 0 0.1034" size="0.005" rgba="1 0 0 1"/>
                      <body name="left_finger" pos="0 0 0.0584">
                        <inertial pos="0 0.01 0.027" mass="0.015" diaginertia="2.4e-6 2.4e-6 1e-6"/>
                        <joint name="finger_left" axis="0 1 0" class="finger"/>
                        <geom name="left_pad" class="finger" size="0.01 0.008 0.027" pos="0 0.008 0.027"/>
                      </body>
                      <body name="right_finger" pos="0 0 0.0584">
                        <inertial pos="0 -0.01 0.027" mass="0.015" diaginertia="2.4e-6 2.4e-6 1e-6"/>
                        <joint name="finger_right" axis="0 -1 0" class="finger"/>
                        <geom name="right_pad" class="finger" size="0.01 0.008 0.027" pos="0 -0.008 0.027"/>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <!-- Joint torques; the sim's controllers compute them (PD + bias compensation). -->
    <motor name="act1" joint="joint1" ctrlrange="-87 87" class="panda"/>
    <motor name="act2" joint="joint2" ctrlrange="-87 87" class="panda"/>
    <motor name="act3" joint="joint3" ctrlrange="-87 87" class="panda"/>
    <motor name="act4" joint="joint4" ctrlrange="-87 87" class="panda"/>
    <motor name="act5" joint="joint5" ctrlrange="-12 12" class="panda"/>
    <motor name="act6" joint="joint6" ctrlrange="-12 12" class="panda"/>
    <motor name="act7" joint="joint7" ctrlrange="-12 12" class="panda"/>
    <!-- Finger forces; the sim limits them to the grip force parameter. -->
    <motor name="act_finger_left" joint="finger_left" ctrlrange="-100 100" class="panda"/>
    <motor name="act_finger_right" joint="finger_right" ctrlrange="-100 100" class="panda"/>
  </actuator>
</mujoco>
