<!--
  Axe lying flat on the ground: a dark handle along x and a broad purple head at the +x end whose blade points
  +y, so that from above and from the stage camera it reads as a "T" with one heavy arm (the log is a plain
  bar, the bucket a disc). Describes only the axe: the scene attaches it with the prefix "axe/" and places it
  at a cell centre. Frame: origin on the ground under the middle of the collision box. See README.md.
-->
<mujoco model="axe">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <!-- Palette (models/README.md): the head reddish purple #B3599A (Okabe-Ito #CC79A7, darker). -->
    <material name="head" rgba="0.7 0.35 0.6 1" specular="0.3" shininess="0.4"/>
    <material name="edge" rgba="0.88 0.92 0.96 1" specular="0.6" shininess="0.7"/>
    <material name="handle" rgba="0.3 0.22 0.15 1" specular="0.1"/>
    <material name="grip" rgba="0.1 0.08 0.07 1" specular="0.1"/>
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
      <!-- One flat-bottomed box around handle and head: slides, never rolls; 0.10 m tall meets the bumper. -->
      <geom name="collision" class="collision" size="0.22 0.15 0.05" pos="0 0 0.05" mass="0.8"/>

      <geom name="handle" class="visual" type="capsule" size="0.03" fromto="-0.18 0 0.03 0.12 0 0.03"
            material="handle"/>
      <geom name="grip" class="visual" type="capsule" size="0.034" fromto="-0.185 0 0.034 -0.11 0 0.034"
            material="grip"/>
      <geom name="handle_knob" class="visual" type="sphere" size="0.036" pos="-0.183 0 0.036" material="grip"/>
      <!-- Head: eye around the handle, cheek widening toward the blade (+y), a flared bit, a bright cutting
           edge, and a short poll (-y). -->
      <geom name="head_eye" class="visual" type="box" size="0.045 0.042 0.05" pos="0.155 0 0.05"
            material="head"/>
      <geom name="head_cheek" class="visual" type="box" size="0.04 0.04 0.045" pos="0.155 0.075 0.045"
            material="head"/>
      <geom name="head_bit" class="visual" type="box" size="0.062 0.018 0.04" pos="0.155 0.122 0.04"
            material="head"/>
      <geom name="head_edge" class="visual" type="box" size="0.062 0.007 0.038" pos="0.155 0.143 0.04"
            material="edge"/>
      <geom name="head_poll" class="visual" type="box" size="0.04 0.045 0.045" pos="0.155 -0.085 0.045"
            material="head"/>
    </body>
  </worldbody>
</mujoco>
