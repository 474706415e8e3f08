<!--
  Water bucket: a tapered green pail full of water, a rolled rim and a wire handle leaning back; a disc from
  above and a squat drum from the stage camera (the axe is a "T", the log a bar). Describes only the bucket:
  the scene attaches it with the prefix "bucket/" and places it at a cell centre. Frame: origin on the ground
  under the bucket's axis. The round body is visual only; the collision shape is a flat-bottomed box, so a
  flat or V bumper pushes it straight instead of glancing off. See README.md.
-->
<mujoco model="bucket">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <!-- Palette (models/README.md): the pail bluish green #1ABF8C (Okabe-Ito #009E73, lighter), the water
         blue #0072B2. -->
    <material name="pail" rgba="0.1 0.75 0.55 1" specular="0.4" shininess="0.5"/>
    <material name="pail_dark" rgba="0 0.45 0.33 1" specular="0.4" shininess="0.5"/>
    <material name="water" rgba="0 0.447 0.698 1" specular="0.9" shininess="0.9"/>
    <material name="wire" rgba="0.2 0.2 0.22 1" specular="0.5"/>
  </asset>

  <default>
    <default class="bucket">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0" type="cylinder" material="pail"/>
        <default class="handle">
          <geom type="capsule" size="0.007" material="wire"/>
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
      <geom name="collision" class="collision" size="0.16 0.16 0.15" pos="0 0 0.15" mass="1.0"/>

      <!-- Tapered body as three stacked bands, separated by darker ribs. -->
      <geom name="band_bottom" class="visual" size="0.13 0.048" pos="0 0 0.048"/>
      <geom name="rib_low" class="visual" size="0.137 0.005" pos="0 0 0.098" material="pail_dark"/>
      <geom name="band_middle" class="visual" size="0.137 0.048" pos="0 0 0.145"/>
      <geom name="rib_high" class="visual" size="0.144 0.005" pos="0 0 0.194" material="pail_dark"/>
      <geom name="band_top" class="visual" size="0.144 0.046" pos="0 0 0.24"/>
      <geom name="rim" class="visual" size="0.155 0.009" pos="0 0 0.288" material="pail_dark"/>
      <geom name="water" class="visual" size="0.138 0.009" pos="0 0 0.29" material="water"/>
      <!-- Handle: lugs on the rim and a wire arc leaning 30 degrees back (-x). -->
      <geom name="lug_left" class="visual" type="box" size="0.015 0.006 0.02" pos="0 0.149 0.28"
            material="pail_dark"/>
      <geom name="lug_right" class="visual" type="box" size="0.015 0.006 0.02" pos="0 -0.149 0.28"
            material="pail_dark"/>
      <geom name="handle_0" class="handle" fromto="0 0.152 0.29 -0.0239 0.1369 0.3313"/>
      <geom name="handle_1" class="handle" fromto="-0.0239 0.1369 0.3313 -0.043 0.0948 0.3645"/>
      <geom name="handle_2" class="handle" fromto="-0.043 0.0948 0.3645 -0.0536 0.0338 0.3829"/>
      <geom name="handle_3" class="handle" fromto="-0.0536 0.0338 0.3829 -0.0536 -0.0338 0.3829"/>
      <geom name="handle_4" class="handle" fromto="-0.0536 -0.0338 0.3829 -0.043 -0.0948 0.3645"/>
      <geom name="handle_5" class="handle" fromto="-0.043 -0.0948 0.3645 -0.0239 -0.1369 0.3313"/>
      <geom name="handle_6" class="handle" fromto="-0.0239 -0.1369 0.3313 0 -0.152 0.29"/>
      <geom name="handle_grip" class="visual" type="capsule" size="0.014"
            fromto="-0.0536 0.028 0.3829 -0.0536 -0.028 0.3829" material="wire"/>
    </body>
  </worldbody>
</mujoco>
