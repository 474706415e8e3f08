<!--
  Water bucket: a tapered galvanised pail full of water, a rolled rim and a wire handle leaning back.
  Describes only the bucket: the scene attaches it with the prefix "bucket/" and places it at a cell centre.
  Frame: origin on the ground under the bucket's axis. The round body is visual only; the collision shape is
  a flat-bottomed box, so a flat or V bumper pushes it straight instead of glancing off. See README.md.
-->
<mujoco model="bucket">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <material name="zinc" rgba="0.62 0.66 0.7 1" specular="0.6" shininess="0.6"/>
    <material name="zinc_dark" rgba="0.46 0.5 0.55 1" specular="0.6" shininess="0.6"/>
    <material name="water" rgba="0.15 0.45 0.85 1" specular="0.9" shininess="0.9"/>
    <material name="wire" rgba="0.2 0.2 0.22 1" specular="0.5"/>
  </asset>

  <default>
    <default class="bucket">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0" type="cylinder" material="zinc"/>
        <default class="handle">
          <geom type="capsule" size="0.005" material="wire"/>
        </default>
      </default>
      <default class="collision">
        <geom type="box" group="3" priority="1" condim="3" friction="0.5 0.005 0.0001"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="bucket">
      <freejoint name="root"/>
      <geom name="collision" class="collision" size="0.12 0.12 0.11" pos="0 0 0.11" mass="1.0"/>

      <!-- Tapered body as three stacked bands, separated by darker ribs. -->
      <geom name="band_bottom" class="visual" size="0.1 0.035" pos="0 0 0.035"/>
      <geom name="rib_low" class="visual" size="0.106 0.004" pos="0 0 0.072" material="zinc_dark"/>
      <geom name="band_middle" class="visual" size="0.105 0.035" pos="0 0 0.105"/>
      <geom name="rib_high" class="visual" size="0.111 0.004" pos="0 0 0.142" material="zinc_dark"/>
      <geom name="band_top" class="visual" size="0.11 0.035" pos="0 0 0.175"/>
      <geom name="rim" class="visual" size="0.12 0.007" pos="0 0 0.213" material="zinc_dark"/>
      <geom name="water" class="visual" size="0.104 0.0075" pos="0 0 0.2135" material="water"/>
      <!-- Handle: lugs on the rim and a wire arc leaning 30 degrees back (-x). -->
      <geom name="lug_left" class="visual" type="box" size="0.012 0.006 0.016" pos="0 0.114 0.205"
            material="zinc_dark"/>
      <geom name="lug_right" class="visual" type="box" size="0.012 0.006 0.016" pos="0 -0.114 0.205"
            material="zinc_dark"/>
      <geom name="handle_0" class="handle" fromto="0 0.1197 0.215 -0.0229 0.1078 0.2546"/>
      <geom name="handle_1" class="handle" fromto="-0.0229 0.1078 0.2546 -0.0412 0.07459 0.2864"/>
      <geom name="handle_2" class="handle" fromto="-0.0412 0.07459 0.2864 -0.0514 0.02663 0.304"/>
      <geom name="handle_3" class="handle" fromto="-0.0514 0.02663 0.304 -0.0514 -0.02663 0.304"/>
      <geom name="handle_4" class="handle" fromto="-0.0514 -0.02663 0.304 -0.0412 -0.07459 0.2864"/>
      <geom name="handle_5" class="handle" fromto="-0.0412 -0.07459 0.2864 -0.0229 -0.1078 0.2546"/>
      <geom name="handle_6" class="handle" fromto="-0.0229 -0.1078 0.2546 0 -0.1197 0.215"/>
      <geom name="handle_grip" class="visual" type="capsule" size="0.011" fromto="-0.0514 0.022 0.304 -0.0514 -0.022 0.304"
            material="wire"/>
    </body>
  </worldbody>
</mujoco>
