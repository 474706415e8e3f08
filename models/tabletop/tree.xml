<!--
  Tabletop tree marker: a flat grass tile with a flat crown and trunk drawn on it (1-2 mm tall), so the arms'
  pushers and the objects pass over it. Every geom is visual only. Attached with the prefix "tree/" at the
  landmark's cell centre. Frame: origin on the table at the cell centre; sized for 0.07 m cells.
-->
<mujoco model="tabletop_tree">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <material name="grass" rgba="0.45 0.72 0.3 1" specular="0"/>
    <material name="bark" rgba="0.4 0.25 0.13 1" specular="0"/>
    <material name="leaves" rgba="0.13 0.5 0.16 1" specular="0"/>
    <material name="leaves_light" rgba="0.22 0.62 0.2 1" specular="0"/>
  </asset>

  <default>
    <default class="tree">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="tree">
      <geom name="grass" type="box" size="0.031 0.031 0.0004" pos="0 0 0.0004" material="grass"/>
      <geom name="trunk" type="box" size="0.003 0.012 0.0003" pos="-0.012 0.006 0.0011" material="bark"/>
      <geom name="crown" type="cylinder" size="0.014 0.0003" pos="-0.012 0.016 0.0014" material="leaves"/>
      <geom name="crown_light" type="cylinder" size="0.008 0.0003" pos="-0.016 0.019 0.0017"
            material="leaves_light"/>
    </body>
  </worldbody>
</mujoco>
