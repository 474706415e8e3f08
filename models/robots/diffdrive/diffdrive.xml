<!--
  Differential-drive pushing robot. Describes only the robot: the scene attaches it once per agent with a
  prefix ("yellow/", "red/") and recolours the material `paint`. Frame: the robot faces +x; the origin of
  body `base` lies on the ground under the midpoint of the wheel axle. See README.md for numbers.
-->
<mujoco model="diffdrive">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.004" integrator="implicitfast"/>

  <asset>
    <material name="paint" rgba="0.8 0.8 0.8 1" specular="0.3" shininess="0.4"/>
    <material name="rubber" rgba="0.08 0.08 0.08 1" specular="0.05"/>
    <material name="metal" rgba="0.55 0.57 0.6 1" specular="0.6" shininess="0.6"/>
    <material name="sensor" rgba="0.15 0.15 0.18 1" specular="0.4"/>
    <!-- Heading marks: a black arrow on the head's top and a dark visor with white eyes on its front. -->
    <material name="arrow" rgba="0.05 0.05 0.05 1" specular="0.1"/>
    <material name="eye" rgba="0.97 0.97 0.97 1" specular="0.3"/>
  </asset>

  <default>
    <default class="diffdrive">
      <!-- solref: the stiffest contact MuJoCo keeps at the 4 ms step (time constant >= 2 steps) -->
      <geom condim="3" solref="0.008 1"/>
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <geom group="3"/>
        <default class="chassis">
          <geom type="cylinder" size="0.16 0.05" mass="4.0"/>
        </default>
        <default class="tyre">
          <geom type="cylinder" size="0.05 0.015" mass="0.3" friction="1.0 0.005 0.0001" euler="90 0 0"/>
        </default>
        <default class="caster">
          <geom type="sphere" size="0.02" mass="0.05" priority="1" friction="0.01 0.001 0.0001"/>
        </default>
        <default class="bumper">
          <geom type="box" size="0.006 0.0318 0.045" mass="0.1" priority="2" friction="0.05 0.001 0.0001"/>
        </default>
      </default>
      <default class="wheel">
        <joint type="hinge" axis="0 1 0" armature="0.005" damping="0.01" frictionloss="0.002"/>
        <velocity kv="1.0" ctrlrange="-12 12" forcelimited="true" forcerange="-0.6 0.6"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="diffdrive">
      <freejoint name="root"/>

      <!-- Collision: chassis (bottom 0.03 m above ground), two casters, and a concave bumper opening +x: a flat
           middle 0.18 m wide (a narrow face sits flush on it and stays square) between two wings at 45 degrees
           (they catch an object sliding sideways; a wide face rests on their tips, 0.27 m apart). -->
      <geom name="chassis" class="chassis" pos="0 0 0.08"/>
      <geom name="caster_front" class="caster" pos="0.11 0 0.021"/>
      <geom name="caster_rear" class="caster" pos="-0.11 0 0.021"/>
      <geom name="bumper_middle" class="bumper" size="0.006 0.09 0.045" pos="0.162 0 0.06"/>
      <geom name="bumper_left" class="bumper" pos="0.1845 0.1125 0.06" euler="0 0 -45"/>
      <geom name="bumper_right" class="bumper" pos="0.1845 -0.1125 0.06" euler="0 0 45"/>

      <!-- Visual only: painted shell, top plate and head (all inside the chassis' footprint, so the robot
           looks as wide as it collides, but stands 0.28 m tall and reads at a glance from the stage camera),
           heading marks, bumper. -->
      <geom name="shell" class="visual" type="cylinder" size="0.16 0.05" pos="0 0 0.08" material="paint"/>
      <geom name="top_plate" class="visual" type="cylinder" size="0.145 0.006" pos="0 0 0.136" material="paint"/>
      <geom name="head" class="visual" type="cylinder" size="0.115 0.07" pos="-0.01 0 0.21" material="paint"/>
      <geom name="visor" class="visual" type="box" size="0.012 0.075 0.028" pos="0.098 0 0.215"
            material="sensor"/>
      <geom name="eye_left" class="visual" type="sphere" size="0.02" pos="0.106 0.038 0.218" material="eye"/>
      <geom name="eye_right" class="visual" type="sphere" size="0.02" pos="0.106 -0.038 0.218" material="eye"/>
      <!-- Arrow on top of the head, pointing +x: a shaft and a head made of two slanted bars. -->
      <geom name="heading_shaft" class="visual" type="box" size="0.055 0.017 0.004" pos="-0.035 0 0.283"
            material="arrow"/>
      <geom name="heading_tip_left" class="visual" type="box" size="0.05 0.017 0.004" pos="0.035 0.026 0.283"
            euler="0 0 -40" material="arrow"/>
      <geom name="heading_tip_right" class="visual" type="box" size="0.05 0.017 0.004" pos="0.035 -0.026 0.283"
            euler="0 0 40" material="arrow"/>
      <geom name="bumper_middle_visual" class="visual" type="box" size="0.006 0.09 0.045" pos="0.162 0 0.06"
            material="metal"/>
      <geom name="bumper_left_visual" class="visual" type="box" size="0.006 0.0318 0.045"
            pos="0.1845 0.1125 0.06" euler="0 0 -45" material="metal"/>
      <geom name="bumper_right_visual" class="visual" type="box" size="0.006 0.0318 0.045"
            pos="0.1845 -0.1125 0.06" euler="0 0 45" material="metal"/>
      <geom name="caster_front_visual" class="visual" type="sphere" size="0.02" pos="0.11 0 0.021"
            material="metal"/>
      <geom name="caster_rear_visual" class="visual" type="sphere" size="0.02" pos="-0.11 0 0.021"
            material="metal"/>

      <!-- Middle of the bumper's flat face: where a narrow object's near face meets it. -->
      <site name="bumper" pos="0.168 0 0.06" size="0.01" rgba="1 0 0 0.5" group="4"/>
      <site name="centre" pos="0 0 0.08" size="0.01" rgba="0 1 0 0.5" group="4"/>

      <body name="left_wheel" pos="0 0.125 0.05">
        <joint name="left_wheel" class="wheel"/>
        <geom name="left_tyre" class="tyre"/>
        <geom name="left_tyre_visual" class="visual" type="cylinder" size="0.05 0.015" euler="90 0 0"
              material="rubber"/>
        <geom name="left_hub_visual" class="visual" type="cylinder" size="0.02 0.017" euler="90 0 0"
              material="metal"/>
      </body>
      <body name="right_wheel" pos="0 -0.125 0.05">
        <joint name="right_wheel" class="wheel"/>
        <geom name="right_tyre" class="tyre"/>
        <geom name="right_tyre_visual" class="visual" type="cylinder" size="0.05 0.015" euler="90 0 0"
              material="rubber"/>
        <geom name="right_hub_visual" class="visual" type="cylinder" size="0.02 0.017" euler="90 0 0"
              material="metal"/>
      </body>
    </body>
  </worldbody>

  <actuator>
    <velocity name="left_wheel" joint="left_wheel" class="wheel"/>
    <velocity name="right_wheel" joint="right_wheel" class="wheel"/>
  </actuator>

  <sensor>
    <jointvel name="left_wheel_vel" joint="left_wheel"/>
    <jointvel name="right_wheel_vel" joint="right_wheel"/>
  </sensor>
</mujoco>
