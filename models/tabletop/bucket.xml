<!--
  Tabletop water bucket: models/objects/bucket.xml at 0.14 scale. Describes only the bucket: the scene attaches
  it with the prefix "bucket/" at a cell centre. Frame: origin on the table under the middle of the box.
-->
<mujoco model="tabletop_bucket">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <material name="zinc" rgba="0.62 0.66 0.7 1" specular="0.7" shininess="0.6"/>
    <material name="rim" rgba="0.75 0.78 0.82 1" specular="0.8" shininess="0.7"/>
    <material name="water" rgba="0.2 0.45 0.85 1" specular="0.6"/>
  </asset>

  <default>
    <default class="bucket">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <default class="collision">
        <geom type="box" group="3" priority="1" condim="3" friction="0.5 0.005 0.0001"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="bucket">
      <freejoint name="root"/>
      <geom name="collision" class="collision" size="0.017 0.017 0.0155" pos="0 0 0.0155" mass="0.04"/>
      <geom name="pail_low" class="visual" type="cylinder" size="0.0135 0.005" pos="0 0 0.005" material="zinc"/>
      <geom name="pail_mid" class="visual" type="cylinder" size="0.015 0.005" pos="0 0 0.0152" material="zinc"/>
      <geom name="pail_high" class="visual" type="cylinder" size="0.0165 0.005" pos="0 0 0.0254" material="zinc"/>
      <geom name="rim" class="visual" type="cylinder" size="0.0169 0.0009" pos="0 0 0.0302" material="rim"/>
      <geom name="water" class="visual" type="cylinder" size="0.0155 0.0005" pos="0 0 0.0285" material="water"/>
      <geom name="handle" class="visual" type="capsule" size="0.0008" fromto="-0.016 0 0.03 0.016 0 0.03"
            euler="-30 0 0" material="rim"/>
    </body>
  </worldbody>
</mujoco>
