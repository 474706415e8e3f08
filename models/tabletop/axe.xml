<!--
  Tabletop axe: models/objects/axe.xml at 0.14 scale in plan (0.07 m cells for 0.5 m ones), 12 mm tall so the
  arm's paddle meets it. Describes only the axe: the scene attaches it with the prefix "axe/" at a cell centre.
  Frame: origin on the table under the middle of the collision box. See README.md for numbers.
-->
<mujoco model="tabletop_axe">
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
      <default class="collision">
        <geom type="box" group="3" priority="1" condim="3" friction="0.5 0.005 0.0001"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="axe">
      <freejoint name="root"/>
      <geom name="collision" class="collision" size="0.028 0.012 0.006" pos="0 0 0.006" mass="0.04"/>
      <geom name="handle" class="visual" type="capsule" size="0.0035" fromto="-0.023 0 0.0045 0.021 0 0.0045"
            material="wood"/>
      <geom name="grip" class="visual" type="capsule" size="0.004" fromto="-0.024 0 0.0045 -0.014 0 0.0045"
            material="grip"/>
      <geom name="head_eye" class="visual" type="box" size="0.0045 0.0042 0.0055" pos="0.0217 0 0.006"
            material="steel"/>
      <geom name="head_cheek" class="visual" type="box" size="0.0037 0.0035 0.005" pos="0.0217 0.007 0.006"
            material="steel"/>
      <geom name="head_edge" class="visual" type="box" size="0.0058 0.0007 0.0045" pos="0.0217 0.0112 0.006"
            material="edge"/>
      <geom name="head_poll" class="visual" type="box" size="0.0037 0.002 0.005" pos="0.0217 -0.0056 0.006"
            material="steel"/>
    </body>
  </worldbody>
</mujoco>
