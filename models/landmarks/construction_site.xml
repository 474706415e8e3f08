<!--
  Construction-site landmark: a gravel yard fenced by a yellow-and-black hazard barrier on posts, with a
  small yellow tower crane, a stack of concrete blocks, a sand heap with a shovel in it and a yellow hard
  hat. Landmark cells are impassable (no robot or object ever enters one; an object is delivered beside
  its landmark), so one collision box fills the cell, as a wall would, and the barrier shows where it
  stands. The look is visual only; there are no traffic cones here (a cone is the paper's obstacle,
  models/obstacles/cone.xml).
  Describes only the site: the scene attaches it with the prefix "construction_site/" at the landmark's cell
  centre. Frame: origin on the ground at the cell centre; sized for 0.5 m cells. See README.md.
-->
<mujoco model="construction_site">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <material name="gravel" rgba="0.55 0.5 0.45 1" specular="0"/>
    <material name="hazard_yellow" rgba="0.98 0.78 0.05 1" specular="0.1"/>
    <material name="hazard_black" rgba="0.08 0.08 0.08 1" specular="0.1"/>
    <material name="concrete" rgba="0.68 0.68 0.7 1" specular="0.05"/>
    <material name="sand" rgba="0.86 0.72 0.47 1" specular="0"/>
    <material name="steel" rgba="0.45 0.47 0.5 1" specular="0.5"/>
    <material name="wood" rgba="0.55 0.38 0.2 1" specular="0.05"/>
  </asset>

  <default>
    <default class="construction_site">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
        <!-- The barrier's rail: 0.05 m blocks, alternating yellow and black, 0.13 m above the ground. -->
        <default class="stripe">
          <geom type="box" size="0.025 0.025 0.02" material="hazard_yellow"/>
          <default class="stripe_black">
            <geom material="hazard_black"/>
          </default>
        </default>
        <default class="post">
          <geom type="cylinder" size="0.014 0.055" material="hazard_black"/>
        </default>
        <default class="block">
          <geom type="box" size="0.05 0.025 0.025" material="concrete"/>
        </default>
      </default>
      <default class="collision">
        <geom type="box" group="3" condim="3" friction="0.5 0.005 0.0001"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="construction_site">
      <geom name="collision" class="collision" size="0.25 0.25 0.1" pos="0 0 0.1"/>
      <geom name="pad" class="visual" type="box" size="0.235 0.235 0.0015" pos="0 0 0.0015" material="gravel"/>

      <!-- Barrier: posts at the corners and the middle of each side, a striped rail round the cell. -->
      <geom name="post_ne" class="post" pos="0.21 0.21 0.055"/>
      <geom name="post_nw" class="post" pos="-0.21 0.21 0.055"/>
      <geom name="post_se" class="post" pos="0.21 -0.21 0.055"/>
      <geom name="post_sw" class="post" pos="-0.21 -0.21 0.055"/>
      <geom name="post_n" class="post" pos="0 0.21 0.055"/>
      <geom name="post_s" class="post" pos="0 -0.21 0.055"/>
      <geom name="post_e" class="post" pos="0.21 0 0.055"/>
      <geom name="post_w" class="post" pos="-0.21 0 0.055"/>
      <geom name="rail_n0" class="stripe_black" pos="-0.2 0.21 0.13"/>
      <geom name="rail_n1" class="stripe" pos="-0.15 0.21 0.13"/>
      <geom name="rail_n2" class="stripe_black" pos="-0.1 0.21 0.13"/>
      <geom name="rail_n3" class="stripe" pos="-0.05 0.21 0.13"/>
      <geom name="rail_n4" class="stripe_black" pos="0.0 0.21 0.13"/>
      <geom name="rail_n5" class="stripe" pos="0.05 0.21 0.13"/>
      <geom name="rail_n6" class="stripe_black" pos="0.1 0.21 0.13"/>
      <geom name="rail_n7" class="stripe" pos="0.15 0.21 0.13"/>
      <geom name="rail_n8" class="stripe_black" pos="0.2 0.21 0.13"/>
      <geom name="rail_s0" class="stripe_black" pos="-0.2 -0.21 0.13"/>
      <geom name="rail_s1" class="stripe" pos="-0.15 -0.21 0.13"/>
      <geom name="rail_s2" class="stripe_black" pos="-0.1 -0.21 0.13"/>
      <geom name="rail_s3" class="stripe" pos="-0.05 -0.21 0.13"/>
      <geom name="rail_s4" class="stripe_black" pos="0.0 -0.21 0.13"/>
      <geom name="rail_s5" class="stripe" pos="0.05 -0.21 0.13"/>
      <geom name="rail_s6" class="stripe_black" pos="0.1 -0.21 0.13"/>
      <geom name="rail_s7" class="stripe" pos="0.15 -0.21 0.13"/>
      <geom name="rail_s8" class="stripe_black" pos="0.2 -0.21 0.13"/>
      <geom name="rail_w1" class="stripe" pos="-0.21 -0.15 0.13"/>
      <geom name="rail_w2" class="stripe_black" pos="-0.21 -0.1 0.13"/>
      <geom name="rail_w3" class="stripe" pos="-0.21 -0.05 0.13"/>
      <geom name="rail_w4" class="stripe_black" pos="-0.21 0.0 0.13"/>
      <geom name="rail_w5" class="stripe" pos="-0.21 0.05 0.13"/>
      <geom name="rail_w6" class="stripe_black" pos="-0.21 0.1 0.13"/>
      <geom name="rail_w7" class="stripe" pos="-0.21 0.15 0.13"/>
      <geom name="rail_e1" class="stripe" pos="0.21 -0.15 0.13"/>
      <geom name="rail_e2" class="stripe_black" pos="0.21 -0.1 0.13"/>
      <geom name="rail_e3" class="stripe" pos="0.21 -0.05 0.13"/>
      <geom name="rail_e4" class="stripe_black" pos="0.21 0.0 0.13"/>
      <geom name="rail_e5" class="stripe" pos="0.21 0.05 0.13"/>
      <geom name="rail_e6" class="stripe_black" pos="0.21 0.1 0.13"/>
      <geom name="rail_e7" class="stripe" pos="0.21 0.15 0.13"/>

      <!-- Concrete blocks, two layers, in the back-left of the yard. -->
      <geom name="block_0" class="block" pos="-0.09 0.09 0.025"/>
      <geom name="block_1" class="block" pos="-0.09 0.04 0.025"/>
      <geom name="block_2" class="block" pos="-0.09 0.065 0.075"/>
      <!-- Sand heap with a shovel stuck in it, front-right. -->
      <geom name="sand" class="visual" type="ellipsoid" size="0.11 0.1 0.07" pos="0.07 -0.06 0"
            material="sand"/>
      <geom name="shovel_blade" class="visual" type="box" size="0.035 0.005 0.045" pos="0.09 -0.05 0.09"
            euler="0 20 0" material="steel"/>
      <geom name="shovel_handle" class="visual" type="capsule" size="0.009"
            fromto="0.105 -0.05 0.13 0.17 -0.05 0.3" material="wood"/>
      <!-- A small tower crane in the back-left corner, its jib along the diagonal over the yard (all within
           the cell): the mark that reads as a building site from far away, as the tree's crown does. -->
      <geom name="crane_foot" class="visual" type="box" size="0.035 0.035 0.01" pos="-0.17 0.17 0.01"
            material="hazard_black"/>
      <geom name="crane_mast" class="visual" type="box" size="0.018 0.018 0.4" pos="-0.17 0.17 0.42"
            material="hazard_yellow"/>
      <geom name="crane_cab" class="visual" type="box" size="0.03 0.03 0.025" pos="-0.17 0.17 0.845"
            material="hazard_black"/>
      <geom name="crane_jib" class="visual" type="capsule" size="0.014"
            fromto="-0.215 0.215 0.885 0.19 -0.19 0.885" material="hazard_yellow"/>
      <geom name="crane_counterweight" class="visual" type="box" size="0.025 0.025 0.02"
            pos="-0.205 0.205 0.86" material="concrete"/>
      <geom name="crane_cable" class="visual" type="capsule" size="0.003"
            fromto="0.12 -0.12 0.88 0.12 -0.12 0.5" material="hazard_black"/>
      <geom name="crane_load" class="visual" type="box" size="0.035 0.02 0.02" pos="0.12 -0.12 0.48"
            material="wood"/>
      <!-- Yellow hard hat on the blocks: a dome with a brim. -->
      <geom name="hat_dome" class="visual" type="ellipsoid" size="0.045 0.045 0.04" pos="-0.09 0.065 0.1"
            material="hazard_yellow"/>
      <geom name="hat_brim" class="visual" type="cylinder" size="0.058 0.004" pos="-0.09 0.065 0.104"
            material="hazard_yellow"/>
    </body>
  </worldbody>
</mujoco>
