<!--
  Tabletop construction-site marker: a flat tile with yellow-and-black hazard stripes and an orange cone drawn
  on it (1-2 mm tall); visual only. Attached with the prefix "construction_site/" at the landmark's cell
  centre. Frame: origin on the table at the cell centre; sized for 0.07 m cells.
-->
<mujoco model="tabletop_construction_site">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <material name="gravel" rgba="0.62 0.58 0.52 1" specular="0"/>
    <material name="hazard_yellow" rgba="0.95 0.78 0.1 1" specular="0"/>
    <material name="hazard_black" rgba="0.1 0.1 0.1 1" specular="0"/>
    <material name="cone" rgba="0.95 0.45 0.1 1" specular="0"/>
  </asset>

  <default>
    <default class="construction_site">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="construction_site">
      <geom name="gravel" type="box" size="0.031 0.031 0.0004" pos="0 0 0.0004" material="gravel"/>
      <geom name="stripe_1" type="box" size="0.004 0.031 0.0003" pos="-0.021 0 0.0011" euler="0 0 0"
            material="hazard_yellow"/>
      <geom name="stripe_2" type="box" size="0.004 0.031 0.0003" pos="-0.013 0 0.0011" material="hazard_black"/>
      <geom name="stripe_3" type="box" size="0.004 0.031 0.0003" pos="-0.005 0 0.0011" material="hazard_yellow"/>
      <geom name="cone" type="cylinder" size="0.01 0.0004" pos="0.015 0.012 0.0012" material="cone"/>
      <geom name="cone_tip" type="cylinder" size="0.004 0.0004" pos="0.015 0.012 0.0018" material="hazard_black"/>
    </body>
  </worldbody>
</mujoco>
