<!--
  Log lying along x: brown bark, pale end-grain with growth rings at both ends, a branch stub on top; a fat
  bar from every side (the axe is a "T", the bucket a disc). Describes only the log: the scene attaches it with
  the prefix "log/" and places it at a cell centre. Frame: origin on the ground under the log's middle. The
  cylinder is visual only; the collision shape is a flat-bottomed box, so a push along either grid axis slides
  the log instead of rolling it. See README.md.
-->
<mujoco model="log">
  <compiler angle="degree" autolimits="true"/>

  <asset>
    <material name="bark" rgba="0.3 0.18 0.09 1" specular="0.05"/>
    <material name="bark_dark" rgba="0.2 0.12 0.06 1" specular="0.05"/>
    <material name="sapwood" rgba="0.9 0.76 0.52 1" specular="0.1"/>
    <material name="ring" rgba="0.68 0.49 0.29 1" specular="0.1"/>
  </asset>

  <default>
    <default class="log">
      <default class="visual">
        <geom contype="0" conaffinity="0" group="2" density="0"/>
        <!-- Cylinders lying along x. -->
        <default class="along_x">
          <geom type="cylinder" euler="0 90 0"/>
        </default>
      </default>
      <default class="collision">
        <geom type="box" group="3" priority="1" condim="3" friction="0.5 0.005 0.0001"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="base" childclass="log">
      <freejoint name="root"/>
      <geom name="collision" class="collision" size="0.22 0.09 0.09" pos="0 0 0.09" mass="1.2"/>

      <geom name="bark" class="along_x" size="0.088 0.2" pos="0 0 0.09" material="bark"/>
      <geom name="bark_band_left" class="along_x" size="0.09 0.014" pos="-0.1 0 0.09" material="bark_dark"/>
      <geom name="bark_band_right" class="along_x" size="0.09 0.012" pos="0.08 0 0.09" material="bark_dark"/>
      <!-- A branch stub standing up from the top: a log, not a pipe, and a taller silhouette. -->
      <geom name="branch_stub" class="visual" type="cylinder" size="0.03 0.055" pos="0.03 0.02 0.215"
            euler="-20 0 0" material="bark"/>
      <geom name="branch_cut" class="visual" type="cylinder" size="0.024 0.004" pos="0.03 0.04 0.267"
            euler="-20 0 0" material="sapwood"/>
      <!-- End grain, +x end: sapwood disc, then alternating rings toward the pith. -->
      <geom name="end_pos_sapwood" class="along_x" size="0.081 0.008" pos="0.206 0 0.09" material="sapwood"/>
      <geom name="end_pos_ring_outer" class="along_x" size="0.060 0.0085" pos="0.206 0 0.09" material="ring"/>
      <geom name="end_pos_ring_mid" class="along_x" size="0.050 0.009" pos="0.206 0 0.09" material="sapwood"/>
      <geom name="end_pos_ring_inner" class="along_x" size="0.032 0.0095" pos="0.206 0 0.09" material="ring"/>
      <geom name="end_pos_pith" class="along_x" size="0.021 0.01" pos="0.206 0 0.09" material="sapwood"/>
      <!-- End grain, -x end. -->
      <geom name="end_neg_sapwood" class="along_x" size="0.081 0.008" pos="-0.206 0 0.09" material="sapwood"/>
      <geom name="end_neg_ring_outer" class="along_x" size="0.060 0.0085" pos="-0.206 0 0.09" material="ring"/>
      <geom name="end_neg_ring_mid" class="along_x" size="0.050 0.009" pos="-0.206 0 0.09" material="sapwood"/>
      <geom name="end_neg_ring_inner" class="along_x" size="0.032 0.0095" pos="-0.206 0 0.09" material="ring"/>
      <geom name="end_neg_pith" class="along_x" size="0.021 0.01" pos="-0.206 0 0.09" material="sapwood"/>
    </body>
  </worldbody>
</mujoco>
