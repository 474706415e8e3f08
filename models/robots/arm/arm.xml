<!--
  A 6-DoF capsule arm with a paddle pusher (UR-like layout: shoulder pan, shoulder lift, elbow, and a wrist of
  pitch, roll and tool rotation). Describes only the arm: a scene mounts it once per agent with a prefix
  ("yellow/", "red/") and recolours the material `paint`. Frame: the arm faces +x; the origin of body `base`
  lies on the mounting surface on the shoulder-pan axis. At q = 0 the upper arm stands up, the forearm and
  the first wrist link point +x and the tool points straight down. See README.md for numbers and sources.
-->
<mujoco model="arm">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast"/>

  <asset>
    <material name="paint" rgba="0.8 0.8 0.8 1" specular="0.4" shininess="0.5"/>
    <material name="housing" rgba="0.22 0.23 0.26 1" specular="0.3" shininess="0.3"/>
    <material name="metal" rgba="0.62 0.64 0.67 1" specular="0.7" shininess="0.7"/>
    <material name="pad" rgba="0.1 0.1 0.1 1" specular="0.1"/>
  </asset>

  <default>
    <default class="arm">
      <geom condim="3" solref="0.005 1"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <geom group="3" density="0"/>
        <!-- The paddle wins over the objects' priority 1 with a low friction: it slides along a face. -->
        <default class="paddle">
          <geom type="box" priority="2" friction="0.1 0.001 0.0001"/>
        </default>
      </default>
      <!-- Joints and their position servos: big drives (base, shoulder, elbow), small drives (wrist). -->
      <default class="big_drive">
        <joint type="hinge" armature="0.1" damping="2" frictionloss="0.2"/>
        <position kp="2000" kv="150" inheritrange="1" forcerange="-150 150"/>
      </default>
      <default class="small_drive">
        <joint type="hinge" armature="0.02" damping="0.5" frictionloss="0.05"/>
        <position kp="300" kv="15" inheritrange="1" forcerange="-28 28"/>
      </default>
    </default>
  </default>

  <worldbody>
    <!-- Mounted, not free: `base` is fixed to whatever the scene attaches it to. gravcomp = 1 on every moving
         body stands for the drives' gravity compensation, so the servos only track (README: Actuators). -->
    <body name="base" childclass="arm">
      <geom name="base_collision" class="collision" type="cylinder" size="0.07 0.05" pos="0 0 0.05"/>
      <geom name="base_visual" class="visual" type="cylinder" size="0.07 0.05" pos="0 0 0.05"
            material="housing"/>
      <geom name="base_flange_visual" class="visual" type="cylinder" size="0.08 0.006" pos="0 0 0.006"
            material="metal"/>

      <body name="shoulder" pos="0 0 0.1" gravcomp="1">
        <joint name="shoulder_pan" class="big_drive" axis="0 0 1" range="-170 170"/>
        <inertial pos="0 0 0.04" mass="3.76" diaginertia="0.0103 0.0103 0.0067"/>
        <geom name="shoulder_collision" class="collision" type="cylinder" size="0.06 0.04" pos="0 0 0.045"/>
        <geom name="shoulder_visual" class="visual" type="cylinder" size="0.06 0.05" pos="0 0 0.04"
              material="paint"/>
        <geom name="shoulder_cap_visual" class="visual" type="cylinder" size="0.062 0.06" pos="0 0 0.08"
              euler="90 0 0" material="housing"/>

        <body name="upper_arm" pos="0 0 0.08" gravcomp="1">
          <joint name="shoulder_lift" class="big_drive" axis="0 1 0" range="-100 100"/>
          <inertial pos="0 0 0.225" mass="8.06" diaginertia="0.151 0.151 0.0114"/>
          <geom name="upper_arm_collision" class="collision" type="capsule" size="0.027"
                fromto="0 0 0.05 0 0 0.40"/>
          <geom name="upper_arm_visual" class="visual" type="capsule" size="0.027" fromto="0 0 0.05 0 0 0.40"
                material="paint"/>
          <geom name="elbow_cap_visual" class="visual" type="cylinder" size="0.032 0.04" pos="0 0 0.45"
                euler="90 0 0" material="housing"/>

          <body name="forearm" pos="0 0 0.45" gravcomp="1">
            <joint name="elbow" class="big_drive" axis="0 1 0" range="-160 160"/>
            <inertial pos="0.2 0 0" mass="2.85" diaginertia="0.0034 0.042 0.042"/>
            <geom name="forearm_collision" class="collision" type="capsule" size="0.017"
                  fromto="0.06 0 0 0.36 0 0"/>
            <geom name="forearm_visual" class="visual" type="capsule" size="0.017" fromto="0.06 0 0 0.36 0 0"
                  material="paint"/>
            <geom name="wrist_cap_visual" class="visual" type="cylinder" size="0.02 0.025" pos="0.4 0 0"
                  euler="90 0 0" material="housing"/>

            <body name="wrist_1" pos="0.4 0 0" gravcomp="1">
              <joint name="wrist_pitch" class="small_drive" axis="0 1 0" range="-170 170"/>
              <inertial pos="0.04 0 0" mass="1.37" diaginertia="0.0021 0.0021 0.0021"/>
              <geom name="wrist_1_collision" class="collision" type="capsule" size="0.016"
                    fromto="0.02 0 0 0.08 0 0"/>
              <geom name="wrist_1_visual" class="visual" type="capsule" size="0.016" fromto="0.02 0 0 0.08 0 0"
                    material="housing"/>

              <body name="wrist_2" pos="0.08 0 0" gravcomp="1">
                <joint name="wrist_roll" class="small_drive" axis="1 0 0" range="-120 120"/>
                <inertial pos="0 0 -0.04" mass="1.3" diaginertia="0.002 0.002 0.002"/>
                <geom name="wrist_2_collision" class="collision" type="capsule" size="0.016"
                      fromto="0 0 -0.01 0 0 -0.06"/>
                <geom name="wrist_2_visual" class="visual" type="capsule" size="0.016" fromto="0 0 -0.01 0 0 -0.06"
                      material="paint"/>

                <body name="tool" pos="0 0 -0.08" gravcomp="1">
                  <joint name="tool_rotate" class="small_drive" axis="0 0 1" range="-180 180"/>
                  <inertial pos="0 0 -0.05" mass="0.37" diaginertia="0.0006 0.0006 0.0002"/>
                  <geom name="tool_collision" class="collision" type="capsule" size="0.012"
                        fromto="0 0 -0.01 0 0 -0.068"/>
                  <geom name="flange_visual" class="visual" type="cylinder" size="0.02 0.008" pos="0 0 -0.004"
                        material="metal"/>
                  <geom name="tool_visual" class="visual" type="capsule" size="0.012" fromto="0 0 -0.01 0 0 -0.068"
                        material="metal"/>

                  <!-- The end-effector: a paddle whose face normal is the body's x axis; origin at its centre. -->
                  <body name="pusher" pos="0 0 -0.1" gravcomp="1">
                    <inertial pos="0 0 0" mass="0.05" diaginertia="1e-5 1e-5 1e-5"/>
                    <geom name="paddle" class="paddle" size="0.004 0.014 0.019"/>
                    <geom name="paddle_visual" class="visual" type="box" size="0.004 0.014 0.019" material="pad"/>
                    <geom name="paddle_mount_visual" class="visual" type="box" size="0.006 0.006 0.006"
                          pos="0 0 0.023" material="metal"/>
                    <site name="pusher" size="0.005" rgba="1 0 0 0.5" group="4"/>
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
    <position name="shoulder_pan" joint="shoulder_pan" class="big_drive"/>
    <position name="shoulder_lift" joint="shoulder_lift" class="big_drive"/>
    <position name="elbow" joint="elbow" class="big_drive"/>
    <position name="wrist_pitch" joint="wrist_pitch" class="small_drive"/>
    <position name="wrist_roll" joint="wrist_roll" class="small_drive"/>
    <position name="tool_rotate" joint="tool_rotate" class="small_drive"/>
  </actuator>

  <sensor>
    <framepos name="pusher_pos" objtype="site" objname="pusher"/>
  </sensor>
</mujoco>
