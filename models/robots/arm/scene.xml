<!-- The arm alone on a floor, for viewing and the model smoke test (scenes of the project mount it on a table). -->
<mujoco model="arm_scene">
  <include file="arm.xml"/>
  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>
  <worldbody>
    <light name="light" pos="0 -1 3" dir="0 0.3 -1" directional="true"/>
    <geom name="floor" type="plane" size="2 2 0.1" rgba="0.8 0.8 0.78 1"/>
    <camera name="side" pos="0.4 -1.6 0.6" xyaxes="1 0 0 0 0.3 1"/>
    <camera name="top" pos="0.4 0 2.5" xyaxes="1 0 0 0 1 0"/>
  </worldbody>
</mujoco>
