<!--
  Arena: floor, lights, cameras and the shared look of walls and cell lines. The grid itself depends on the
  layout, so socialmdp/physical/scene.py adds the cell lines and the boundary wall with the
  classes below, sizes the floor and aims the cameras `top` and `stage` at the grid by name. The poses
  written here frame a 10x10 grid of 0.5 m cells centred at the origin, so the file also views on its own.
  World frame: z up, the grid centred at the origin, grid row 0 toward +y, column 0 toward -x. See README.md.
-->
<mujoco model="arena">
  <compiler angle="degree" autolimits="true"/>
  <option timestep="0.004" integrator="implicitfast"/>

  <visual>
    <global offwidth="1920" offheight="1080" azimuth="90" elevation="-60"/>
    <!-- 12 slices / 8 stacks for round geoms: the robots and props stay round at 1280x720 and
         the CPU renderer draws far fewer triangles (with the floor grid: 36 -> 79 fps, fast 640x480). -->
    <quality shadowsize="2048" offsamples="4" numslices="12" numstacks="8"/>
    <headlight ambient="0.3 0.3 0.3" diffuse="0.4 0.4 0.4" specular="0.02 0.02 0.02"/>
    <map znear="0.01" zfar="50" haze="0.1" shadowclip="1.5"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.75 0.85 0.95" rgb2="0.95 0.97 1" width="256"
             height="256"/>
    <texture name="ground" type="2d" builtin="flat" rgb1="0.9 0.9 0.88" width="64" height="64"/>
    <material name="floor" texture="ground" rgba="1 1 1 1" specular="0.05" reflectance="0"/>
    <material name="grid_line" rgba="0.38 0.37 0.35 1" specular="0"/>
    <material name="wall" rgba="0.34 0.38 0.45 1" specular="0.2"/>
    <material name="boundary" rgba="0.26 0.29 0.35 1" specular="0.2"/>
  </asset>

  <default>
    <default class="arena">
      <!-- Walls are one geom each: seen in the default groups and colliding with robots and objects. -->
      <default class="wall">
        <geom type="box" group="0" material="wall" condim="3" friction="0.5 0.005 0.0001"/>
        <default class="boundary">
          <geom material="boundary"/>
        </default>
      </default>
      <!-- Cell lines: thin visual-only strips a hair above the floor. -->
      <default class="grid_line">
        <geom type="box" contype="0" conaffinity="0" group="2" density="0" material="grid_line"/>
      </default>
    </default>
  </default>

  <worldbody>
    <light name="sun" directional="true" pos="2 -3 6" dir="-0.3 0.45 -1" diffuse="0.5 0.5 0.48"
           specular="0.2 0.2 0.2" castshadow="true"/>
    <light name="fill" directional="true" pos="-2 2 5" dir="0.3 -0.3 -1" diffuse="0.2 0.2 0.22"
           specular="0 0 0" castshadow="false"/>
    <!-- size[2] is the rendering grid spacing: 0.5 m draws ~100 quads instead of ~50,000 at 0.05 m
         (fast preset 36 -> 50 fps at 640x480, measured), with no visible difference on a flat floor. -->
    <geom name="floor" type="plane" size="4 4 0.5" material="floor" group="0" condim="3"/>
    <!-- Orthographic, straight down: image up is +y (grid row 0), image right is +x (column 0 on the left). -->
    <camera name="top" pos="0 0 6" projection="orthographic" fovy="5.2"/>
    <!-- Perspective from the front (-y), looking down at the grid's centre. -->
    <camera name="stage" pos="0 -4.225 5.408" xyaxes="1 0 0 0 0.788 0.616" fovy="45"/>
  </worldbody>
</mujoco>
