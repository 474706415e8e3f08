<!--
  Tabletop log: models/objects/log.xml at 0.14 scale. Describes only the log: the scene attaches it with the
  prefix "log/" at a cell centre. Frame: origin on the table under the middle of the collision box.
-->
<mujoco model="tabletop_log">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <material name="bark" rgba="0.42 0.27 0.15 1" specular="0.1"/>
    <material name="band" rgba="0.3 0.19 0.1 1" specular="0.1"/>
    <material name="end_grain" rgba="0.85 0.7 0.48 1" specular="0.1"/>
  </asset>

  <default>
    <default class="log">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <geom type="box" group="3" priority="1" condim="3" friction="0.5 0.005 0.0001"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="log">
      <freejoint name="root"/>
      <!-- A box, not a cylinder: a cylinder rolls away sideways (models/objects/README.md). -->
      <geom name="collision" class="collision" size="0.028 0.0105 0.0105" pos="0 0 0.0105" mass="0.05"/>
      <geom name="bark" class="visual" type="cylinder" size="0.0105 0.027" pos="0 0 0.0105" euler="0 90 0"
            material="bark"/>
      <geom name="band_a" class="visual" type="cylinder" size="0.0108 0.002" pos="-0.012 0 0.0105"
            euler="0 90 0" material="band"/>
      <geom name="band_b" class="visual" type="cylinder" size="0.0108 0.002" pos="0.01 0 0.0105" euler="0 90 0"
            material="band"/>
      <geom name="end_a" class="visual" type="cylinder" size="0.0095 0.001" pos="0.027 0 0.0105" euler="0 90 0"
            material="end_grain"/>
      <geom name="end_b" class="visual" type="cylinder" size="0.0095 0.001" pos="-0.027 0 0.0105"
            euler="0 90 0" material="end_grain"/>
    </body>
  </worldbody>
</mujoco>
