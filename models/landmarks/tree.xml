<!--
  Tree landmark: a patch of grass filling the cell and a leafy tree standing in the cell's back-left corner,
  so that robots and objects can enter the cell centre. Every geom is visual only (no contact).
  Describes only the tree: the scene attaches it with the prefix "tree/" at the landmark's cell centre.
  Frame: origin on the ground at the cell centre; sized for 0.5 m cells. See README.md.
-->
<mujoco model="tree">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <material name="grass" rgba="0.45 0.72 0.3 1" specular="0"/>
    <material name="bark" rgba="0.4 0.25 0.13 1" specular="0.05"/>
    <material name="leaves" rgba="0.13 0.5 0.16 1" specular="0.1"/>
    <material name="leaves_light" rgba="0.22 0.62 0.2 1" specular="0.1"/>
  </asset>

  <default>
    <default class="tree">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
      <default class="crown">
        <geom type="sphere" material="leaves"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="tree">
      <!-- Grass: a rounded square just inside the cell lines, a hair above the floor. -->
      <geom name="grass" type="box" size="0.225 0.225 0.0015" pos="0 0 0.0015" material="grass"/>
      <!-- Trunk and roots in the -x,+y corner (top-left in the top view); the crown overhangs that corner. -->
      <geom name="trunk" type="cylinder" size="0.045 0.3" pos="-0.19 0.19 0.3" material="bark"/>
      <geom name="root_a" type="capsule" size="0.016" fromto="-0.19 0.19 0.03 -0.135 0.185 0.004" material="bark"/>
      <geom name="root_b" type="capsule" size="0.016" fromto="-0.19 0.19 0.03 -0.2 0.135 0.004" material="bark"/>
      <geom name="branch" type="capsule" size="0.016" fromto="-0.19 0.19 0.42 -0.1 0.12 0.56" material="bark"/>
      <!-- Crown: overlapping spheres around the top of the trunk. -->
      <geom name="crown_core" class="crown" size="0.17" pos="-0.2 0.2 0.74"/>
      <geom name="crown_front" class="crown" size="0.12" pos="-0.1 0.12 0.66" material="leaves_light"/>
      <geom name="crown_back" class="crown" size="0.13" pos="-0.28 0.28 0.68"/>
      <geom name="crown_left" class="crown" size="0.12" pos="-0.3 0.1 0.68" material="leaves_light"/>
      <geom name="crown_right" class="crown" size="0.12" pos="-0.1 0.3 0.7"/>
      <geom name="crown_top" class="crown" size="0.12" pos="-0.17 0.17 0.88" material="leaves_light"/>
    </body>
  </worldbody>
</mujoco>
