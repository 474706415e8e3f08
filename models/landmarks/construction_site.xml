<!--
  Construction-site landmark: a gravel pad framed by yellow-and-black hazard stripes and an orange traffic
  cone on each corner. Every geom is visual only (no contact), and the cones stand in the corners, so robots
  and objects can enter the cell centre.
  Describes only the site: the scene attaches it with the prefix "construction_site/" at the landmark's cell
  centre. Frame: origin on the ground at the cell centre; sized for 0.5 m cells. See README.md.
-->
<mujoco model="construction_site">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <material name="gravel" rgba="0.55 0.5 0.45 1" specular="0"/>
    <material name="hazard_yellow" rgba="0.98 0.78 0.05 1" specular="0.1"/>
    <material name="hazard_black" rgba="0.08 0.08 0.08 1" specular="0.1"/>
    <material name="cone_orange" rgba="1 0.42 0.05 1" specular="0.3"/>
    <material name="cone_white" rgba="0.97 0.97 0.97 1" specular="0.3"/>
  </asset>

  <default>
    <default class="construction_site">
      <geom contype="0" conaffinity="0" group="2" density="0"/>
      <!-- Stripes of the frame: 0.045 m squares, alternating yellow and black, 0.2 m from the centre. -->
      <default class="stripe">
        <geom type="box" size="0.0225 0.0225 0.002" material="hazard_yellow"/>
        <default class="stripe_black">
          <geom material="hazard_black"/>
        </default>
      </default>
      <default class="cone_base">
        <geom type="box" size="0.038 0.038 0.005" material="hazard_black"/>
      </default>
      <default class="cone">
        <geom type="cylinder" material="cone_orange"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="construction_site">
      <geom name="pad" type="box" size="0.18 0.18 0.0015" pos="0 0 0.0015" material="gravel"/>

      <!-- Hazard frame: 9 squares per side from -0.18 to +0.18 (centres), corners shared. -->
      <geom name="stripe_n0" class="stripe_black" pos="-0.18 0.2 0.002"/>
      <geom name="stripe_n1" class="stripe" pos="-0.135 0.2 0.002"/>
      <geom name="stripe_n2" class="stripe_black" pos="-0.09 0.2 0.002"/>
      <geom name="stripe_n3" class="stripe" pos="-0.045 0.2 0.002"/>
      <geom name="stripe_n4" class="stripe_black" pos="0 0.2 0.002"/>
      <geom name="stripe_n5" class="stripe" pos="0.045 0.2 0.002"/>
      <geom name="stripe_n6" class="stripe_black" pos="0.09 0.2 0.002"/>
      <geom name="stripe_n7" class="stripe" pos="0.135 0.2 0.002"/>
      <geom name="stripe_n8" class="stripe_black" pos="0.18 0.2 0.002"/>
      <geom name="stripe_s0" class="stripe_black" pos="-0.18 -0.2 0.002"/>
      <geom name="stripe_s1" class="stripe" pos="-0.135 -0.2 0.002"/>
      <geom name="stripe_s2" class="stripe_black" pos="-0.09 -0.2 0.002"/>
      <geom name="stripe_s3" class="stripe" pos="-0.045 -0.2 0.002"/>
      <geom name="stripe_s4" class="stripe_black" pos="0 -0.2 0.002"/>
      <geom name="stripe_s5" class="stripe" pos="0.045 -0.2 0.002"/>
      <geom name="stripe_s6" class="stripe_black" pos="0.09 -0.2 0.002"/>
      <geom name="stripe_s7" class="stripe" pos="0.135 -0.2 0.002"/>
      <geom name="stripe_s8" class="stripe_black" pos="0.18 -0.2 0.002"/>
      <geom name="stripe_w1" class="stripe" pos="-0.2 -0.135 0.002"/>
      <geom name="stripe_w2" class="stripe_black" pos="-0.2 -0.09 0.002"/>
      <geom name="stripe_w3" class="stripe" pos="-0.2 -0.045 0.002"/>
      <geom name="stripe_w4" class="stripe_black" pos="-0.2 0 0.002"/>
      <geom name="stripe_w5" class="stripe" pos="-0.2 0.045 0.002"/>
      <geom name="stripe_w6" class="stripe_black" pos="-0.2 0.09 0.002"/>
      <geom name="stripe_w7" class="stripe" pos="-0.2 0.135 0.002"/>
      <geom name="stripe_e1" class="stripe" pos="0.2 -0.135 0.002"/>
      <geom name="stripe_e2" class="stripe_black" pos="0.2 -0.09 0.002"/>
      <geom name="stripe_e3" class="stripe" pos="0.2 -0.045 0.002"/>
      <geom name="stripe_e4" class="stripe_black" pos="0.2 0 0.002"/>
      <geom name="stripe_e5" class="stripe" pos="0.2 0.045 0.002"/>
      <geom name="stripe_e6" class="stripe_black" pos="0.2 0.09 0.002"/>
      <geom name="stripe_e7" class="stripe" pos="0.2 0.135 0.002"/>

      <!-- Cones on the four corners: black foot, orange cone in four tapering steps, white band. -->
      <geom name="cone_ne_base" class="cone_base" pos="0.2 0.2 0.005"/>
      <geom name="cone_ne_0" class="cone" size="0.03 0.02" pos="0.2 0.2 0.03"/>
      <geom name="cone_ne_1" class="cone" size="0.024 0.02" pos="0.2 0.2 0.07"/>
      <geom name="cone_ne_band" class="cone" size="0.019 0.012" pos="0.2 0.2 0.1" material="cone_white"/>
      <geom name="cone_ne_2" class="cone" size="0.014 0.015" pos="0.2 0.2 0.125"/>
      <geom name="cone_nw_base" class="cone_base" pos="-0.2 0.2 0.005"/>
      <geom name="cone_nw_0" class="cone" size="0.03 0.02" pos="-0.2 0.2 0.03"/>
      <geom name="cone_nw_1" class="cone" size="0.024 0.02" pos="-0.2 0.2 0.07"/>
      <geom name="cone_nw_band" class="cone" size="0.019 0.012" pos="-0.2 0.2 0.1" material="cone_white"/>
      <geom name="cone_nw_2" class="cone" size="0.014 0.015" pos="-0.2 0.2 0.125"/>
      <geom name="cone_se_base" class="cone_base" pos="0.2 -0.2 0.005"/>
      <geom name="cone_se_0" class="cone" size="0.03 0.02" pos="0.2 -0.2 0.03"/>
      <geom name="cone_se_1" class="cone" size="0.024 0.02" pos="0.2 -0.2 0.07"/>
      <geom name="cone_se_band" class="cone" size="0.019 0.012" pos="0.2 -0.2 0.1" material="cone_white"/>
      <geom name="cone_se_2" class="cone" size="0.014 0.015" pos="0.2 -0.2 0.125"/>
      <geom name="cone_sw_base" class="cone_base" pos="-0.2 -0.2 0.005"/>
      <geom name="cone_sw_0" class="cone" size="0.03 0.02" pos="-0.2 -0.2 0.03"/>
      <geom name="cone_sw_1" class="cone" size="0.024 0.02" pos="-0.2 -0.2 0.07"/>
      <geom name="cone_sw_band" class="cone" size="0.019 0.012" pos="-0.2 -0.2 0.1" material="cone_white"/>
      <geom name="cone_sw_2" class="cone" size="0.014 0.015" pos="-0.2 -0.2 0.125"/>
    </body>
  </worldbody>
</mujoco>
