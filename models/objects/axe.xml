<!--
  Axe lying flat on the ground: a wooden handle along x and a steel head at the +x end whose blade points +y.
  Describes only the axe: the scene attaches it with the prefix "axe/" and places it at a cell centre.
  Frame: origin on the ground under the middle of the collision box. See README.md for numbers.
-->
<mujoco model="axe">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <material name="wood" rgba="0.78 0.55 0.3 1" specular="0.15"/>
    <material name="grip" rgba="0.15 0.1 0.08 1" specular="0.1"/>
    <material name="steel" rgba="0.42 0.45 0.5 1" specular="0.7" shininess="0.7"/>
    <material name="edge" rgba="0.9 0.92 0.95 1" specular="0.9" shininess="0.9"/>
  </asset>

  <default>
    <default class="axe">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <!-- Object friction wins over the floor's (priority 1); the robot's bumper has priority 2. -->
      <default class="collision">
        <geom type="box" group="3" priority="1" condim="3" friction="0.5 0.005 0.0001"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="axe">
      <freejoint name="root"/>
      <!-- One flat-bottomed box around handle and head: slides, never rolls; 0.06 m tall meets the bumper. -->
      <geom name="collision" class="collision" size="0.2 0.085 0.03" pos="0 0 0.03" mass="0.8"/>

      <geom name="handle" class="visual" type="capsule" size="0.021" fromto="-0.165 0 0.022 0.15 0 0.022"
            material="wood"/>
      <geom name="grip" class="visual" type="capsule" size="0.024" fromto="-0.17 0 0.024 -0.1 0 0.024"
            material="grip"/>
      <geom name="handle_knob" class="visual" type="sphere" size="0.027" pos="-0.172 0 0.028" material="grip"/>
      <!-- Head: eye around the handle, cheek widening toward the blade (+y), bright cutting edge, poll (-y). -->
      <geom name="head_eye" class="visual" type="box" size="0.032 0.03 0.028" pos="0.155 0 0.03"
            material="steel"/>
      <geom name="head_cheek" class="visual" type="box" size="0.026 0.025 0.024" pos="0.155 0.05 0.03"
            material="steel"/>
      <geom name="head_bit" class="visual" type="box" size="0.04 0.006 0.02" pos="0.155 0.078 0.03"
            material="steel"/>
      <geom name="head_edge" class="visual" type="box" size="0.042 0.004 0.018" pos="0.155 0.084 0.03"
            material="edge"/>
      <geom name="head_poll" class="visual" type="box" size="0.026 0.014 0.024" pos="0.155 -0.04 0.03"
            material="steel"/>
    </body>
  </worldbody>
</mujoco>
