<!--
  Traffic cone: the paper's obstacle, drawn for every "#" cell of a layout. A black square foot filling most
  of the cell, a blue cone 0.5 m tall with two white reflective bands. The look is visual only; one
  collision box fills the cell (as the old wall box did), so robots and objects cannot enter it.
  Describes only the cone: the scene attaches it with the prefix "cone_r<row>_c<col>/" at the cell centre.
  Frame: origin on the ground at the cell centre; sized for 0.5 m cells. See README.md.
-->
<mujoco model="cone">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <!-- Deep blue, not the usual safety orange: orange sits 7-11 CIELAB units from the red robot's
         vermillion after H.264 (the palette asks 20); blue is 30+ from every entity for every kind of
         colour vision (palette: models/README.md). The shape and the white bands say "traffic cone". -->
    <material name="shell" rgba="0.1 0.25 0.75 1" specular="0.3" shininess="0.4"/>
    <material name="reflective" rgba="0.97 0.97 0.97 1" specular="0.6" shininess="0.6"/>
    <material name="rubber" rgba="0.1 0.1 0.1 1" specular="0.05"/>
    <!-- Convex hulls of two rings of 20 points: a frustum each. -->
    <mesh name="cone_body" vertex="
            0.1600 0.0000 0.0300  0.1522 0.0494 0.0300  0.1294 0.0940 0.0300  0.0940 0.1294 0.0300
            0.0494 0.1522 0.0300  0.0000 0.1600 0.0300  -0.0494 0.1522 0.0300  -0.0940 0.1294 0.0300
            -0.1294 0.0940 0.0300  -0.1522 0.0494 0.0300  -0.1600 0.0000 0.0300  -0.1522 -0.0494
            0.0300  -0.1294 -0.0940 0.0300  -0.0940 -0.1294 0.0300  -0.0494 -0.1522 0.0300  -0.0000
            -0.1600 0.0300  0.0494 -0.1522 0.0300  0.0940 -0.1294 0.0300  0.1294 -0.0940 0.0300
            0.1522 -0.0494 0.0300  0.0300 0.0000 0.5000  0.0285 0.0093 0.5000  0.0243 0.0176 0.5000
            0.0176 0.0243 0.5000  0.0093 0.0285 0.5000  0.0000 0.0300 0.5000  -0.0093 0.0285 0.5000
            -0.0176 0.0243 0.5000  -0.0243 0.0176 0.5000  -0.0285 0.0093 0.5000  -0.0300 0.0000
            0.5000  -0.0285 -0.0093 0.5000  -0.0243 -0.0176 0.5000  -0.0176 -0.0243 0.5000  -0.0093
            -0.0285 0.5000  -0.0000 -0.0300 0.5000  0.0093 -0.0285 0.5000  0.0176 -0.0243 0.5000
            0.0243 -0.0176 0.5000  0.0285 -0.0093 0.5000"/>
    <mesh name="cone_band_low" vertex="
            0.1170 0.0000 0.2000  0.1113 0.0361 0.2000  0.0946 0.0688 0.2000  0.0688 0.0946 0.2000
            0.0361 0.1113 0.2000  0.0000 0.1170 0.2000  -0.0361 0.1113 0.2000  -0.0688 0.0946 0.2000
            -0.0946 0.0688 0.2000  -0.1113 0.0361 0.2000  -0.1170 0.0000 0.2000  -0.1113 -0.0361
            0.2000  -0.0946 -0.0688 0.2000  -0.0688 -0.0946 0.2000  -0.0361 -0.1113 0.2000  -0.0000
            -0.1170 0.2000  0.0361 -0.1113 0.2000  0.0688 -0.0946 0.2000  0.0946 -0.0688 0.2000
            0.1113 -0.0361 0.2000  0.0976 0.0000 0.2700  0.0928 0.0302 0.2700  0.0790 0.0574 0.2700
            0.0574 0.0790 0.2700  0.0302 0.0928 0.2700  0.0000 0.0976 0.2700  -0.0302 0.0928 0.2700
            -0.0574 0.0790 0.2700  -0.0790 0.0574 0.2700  -0.0928 0.0302 0.2700  -0.0976 0.0000
            0.2700  -0.0928 -0.0302 0.2700  -0.0790 -0.0574 0.2700  -0.0574 -0.0790 0.2700  -0.0302
            -0.0928 0.2700  -0.0000 -0.0976 0.2700  0.0302 -0.0928 0.2700  0.0574 -0.0790 0.2700
            0.0790 -0.0574 0.2700  0.0928 -0.0302 0.2700"/>
    <mesh name="cone_band_high" vertex="
            0.0783 0.0000 0.3400  0.0744 0.0242 0.3400  0.0633 0.0460 0.3400  0.0460 0.0633 0.3400
            0.0242 0.0744 0.3400  0.0000 0.0783 0.3400  -0.0242 0.0744 0.3400  -0.0460 0.0633 0.3400
            -0.0633 0.0460 0.3400  -0.0744 0.0242 0.3400  -0.0783 0.0000 0.3400  -0.0744 -0.0242
            0.3400  -0.0633 -0.0460 0.3400  -0.0460 -0.0633 0.3400  -0.0242 -0.0744 0.3400  -0.0000
            -0.0783 0.3400  0.0242 -0.0744 0.3400  0.0460 -0.0633 0.3400  0.0633 -0.0460 0.3400
            0.0744 -0.0242 0.3400  0.0644 0.0000 0.3900  0.0613 0.0199 0.3900  0.0521 0.0379 0.3900
            0.0379 0.0521 0.3900  0.0199 0.0613 0.3900  0.0000 0.0644 0.3900  -0.0199 0.0613 0.3900
            -0.0379 0.0521 0.3900  -0.0521 0.0379 0.3900  -0.0613 0.0199 0.3900  -0.0644 0.0000
            0.3900  -0.0613 -0.0199 0.3900  -0.0521 -0.0379 0.3900  -0.0379 -0.0521 0.3900  -0.0199
            -0.0613 0.3900  -0.0000 -0.0644 0.3900  0.0199 -0.0613 0.3900  0.0379 -0.0521 0.3900
            0.0521 -0.0379 0.3900  0.0613 -0.0199 0.3900"/>
  </asset>

  <default>
    <default class="cone">
      <default class="visual">
        <geom type="mesh" contype="0" conaffinity="0" group="2" density="0" material="shell"/>
      </default>
      <default class="collision">
        <geom type="box" group="3" condim="3" friction="0.5 0.005 0.0001"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="cone">
      <geom name="collision" class="collision" size="0.25 0.25 0.1" pos="0 0 0.1"/>
      <geom name="foot" class="visual" type="box" size="0.23 0.23 0.015" pos="0 0 0.015" material="rubber"/>
      <geom name="body" class="visual" mesh="cone_body"/>
      <geom name="band_low" class="visual" mesh="cone_band_low" material="reflective"/>
      <geom name="band_high" class="visual" mesh="cone_band_high" material="reflective"/>
    </body>
  </worldbody>
</mujoco>
