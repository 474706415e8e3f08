<!--
  Tree landmark: a leafy tree in a wooden planter box filling the cell. Landmark cells are impassable (no
  robot or object ever enters one; an object is delivered beside its landmark), so one collision box fills
  the cell, as a wall would, and the planter's kerb shows where it stands. The look is visual only.
  Describes only the tree: the scene attaches it with the prefix "tree/" at the landmark's cell centre.
  Frame: origin on the ground at the cell centre; sized for 0.5 m cells. See README.md.
-->
<mujoco model="tree">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <material name="grass" rgba="0.45 0.72 0.3 1" specular="0"/>
    <material name="planter" rgba="0.62 0.45 0.28 1" specular="0.05"/>
    <material name="bark" rgba="0.4 0.25 0.13 1" specular="0.05"/>
    <material name="leaves" rgba="0.13 0.5 0.16 1" specular="0.1"/>
    <material name="leaves_light" rgba="0.22 0.62 0.2 1" specular="0.1"/>
  </asset>

  <default>
    <default class="tree">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
        <default class="crown">
          <geom type="sphere" material="leaves"/>
        </default>
        <default class="kerb">
          <geom type="box" material="planter"/>
        </default>
      </default>
      <default class="collision">
        <geom type="box" group="3" condim="3" friction="0.5 0.005 0.0001"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="tree">
      <geom name="collision" class="collision" size="0.25 0.25 0.1" pos="0 0 0.1"/>
      <!-- Planter: grass inside a wooden kerb 0.08 m tall along the cell's edge. -->
      <geom name="grass" class="visual" type="box" size="0.21 0.21 0.03" pos="0 0 0.03" material="grass"/>
      <geom name="kerb_n" class="kerb" size="0.24 0.025 0.04" pos="0 0.215 0.04"/>
      <geom name="kerb_s" class="kerb" size="0.24 0.025 0.04" pos="0 -0.215 0.04"/>
      <geom name="kerb_e" class="kerb" size="0.025 0.19 0.04" pos="0.215 0 0.04"/>
      <geom name="kerb_w" class="kerb" size="0.025 0.19 0.04" pos="-0.215 0 0.04"/>
      <!-- Trunk and roots at the centre; the crown stays within the cell, so it hides nothing beside it
           in the top view. -->
      <geom name="trunk" class="visual" type="cylinder" size="0.05 0.3" pos="0 0 0.3" material="bark"/>
      <geom name="root_a" class="visual" type="capsule" size="0.018" fromto="0 0 0.09 0.09 0.02 0.062"
            material="bark"/>
      <geom name="root_b" class="visual" type="capsule" size="0.018" fromto="0 0 0.09 -0.05 -0.08 0.062"
            material="bark"/>
      <geom name="branch" class="visual" type="capsule" size="0.018" fromto="0 0 0.42 0.1 -0.06 0.56"
            material="bark"/>
      <!-- Crown: overlapping spheres around the top of the trunk. -->
      <geom name="crown_core" class="crown" size="0.17" pos="0 0 0.74"/>
      <geom name="crown_front" class="crown" size="0.12" pos="0.04 -0.09 0.64" material="leaves_light"/>
      <geom name="crown_back" class="crown" size="0.13" pos="-0.05 0.09 0.68"/>
      <geom name="crown_left" class="crown" size="0.12" pos="-0.1 -0.03 0.68" material="leaves_light"/>
      <geom name="crown_right" class="crown" size="0.12" pos="0.1 0.03 0.7"/>
      <geom name="crown_top" class="crown" size="0.12" pos="0 0 0.9" material="leaves_light"/>
    </body>
  </worldbody>
</mujoco>
