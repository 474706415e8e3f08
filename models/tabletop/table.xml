<!--
  Tabletop arena: floor, a table, lights, cameras and the look of walls, rim and cell lines on the table.
  The grid depends on the layout, so socialmdp/physical/tabletop.py sizes the table top, adds the cell lines,
  wall blocks and the rim with the classes below, and aims the cameras `top` and `stage` by name. The poses
  written here frame a 10x10 grid of 0.07 m cells, so the file also views on its own.
  World frame: z up, floor at z = 0, table surface at z = 0.75, the grid centred over the origin.
-->
<mujoco model="table">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast"/>

  <visual>
    <global offwidth="1920" offheight="1080" azimuth="90" elevation="-45"/>
    <quality shadowsize="2048" offsamples="4" numslices="12" numstacks="8"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.15 0.15 0.15" specular="0.02 0.02 0.02"/>
    <map znear="0.01" zfar="20" haze="0.1" shadowclip="1.0"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.75 0.85 0.95" rgb2="0.95 0.97 1" width="256"
             height="256"/>
    <material name="floor" rgba="0.55 0.53 0.5 1" specular="0.05"/>
    <material name="table_top" rgba="0.86 0.82 0.74 1" specular="0.1"/>
    <material name="table_leg" rgba="0.35 0.3 0.26 1" specular="0.1"/>
    <material name="grid_line" rgba="0.45 0.43 0.4 1" specular="0"/>
    <material name="wall" rgba="0.34 0.38 0.45 1" specular="0.2"/>
    <material name="boundary" rgba="0.26 0.29 0.35 1" specular="0.2"/>
  </asset>

  <default>
    <default class="table">
      <default class="table_collision">
        <geom type="box" group="3" condim="3" friction="1 0.005 0.0001"/>
      </default>
      <default class="table_visual">
        <geom type="box" contype="0" conaffinity="0" group="2" density="0"/>
      </default>
      <!-- Walls and rim: one geom each, seen in the default groups and colliding with objects and pushers. -->
      <default class="wall">
        <geom type="box" group="0" material="wall" condim="3" friction="0.5 0.005 0.0001"/>
        <default class="boundary">
          <geom material="boundary"/>
        </default>
      </default>
      <default class="grid_line">
        <geom type="box" contype="0" conaffinity="0" group="2" density="0" material="grid_line"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="sun" directional="true" pos="1 -1.5 3" dir="-0.3 0.45 -1" diffuse="0.65 0.65 0.62"
           specular="0.2 0.2 0.2" castshadow="true"/>
    <light name="fill" directional="true" pos="-1 1 3" dir="0.3 -0.3 -1" diffuse="0.2 0.2 0.22"
           specular="0 0 0" castshadow="false"/>
    <geom name="floor" type="plane" size="3 3 0.5" material="floor" group="0" condim="3"/>
    <!-- The table: a 4 cm top whose surface is at z = 0.75 on four legs; the scene resizes both. -->
    <geom name="table_top" class="table_collision" size="0.7 0.45 0.02" pos="0 0 0.73"/>
    <geom name="table_top_visual" class="table_visual" size="0.7 0.45 0.02" pos="0 0 0.73" material="table_top"/>
    <geom name="table_leg_1" class="table_visual" size="0.025 0.025 0.355" pos="0.65 0.4 0.355" material="table_leg"/>
    <geom name="table_leg_2" class="table_visual" size="0.025 0.025 0.355" pos="-0.65 0.4 0.355" material="table_leg"/>
    <geom name="table_leg_3" class="table_visual" size="0.025 0.025 0.355" pos="0.65 -0.4 0.355" material="table_leg"/>
    <geom name="table_leg_4" class="table_visual" size="0.025 0.025 0.355" pos="-0.65 -0.4 0.355"
          material="table_leg"/>
    <camera name="top" pos="0 0 2.5" projection="orthographic" fovy="1.0"/>
    <camera name="stage" pos="0 -1.1 1.85" xyaxes="1 0 0 0 0.7 0.7" fovy="45"/>
  </worldbody>
</mujoco>
