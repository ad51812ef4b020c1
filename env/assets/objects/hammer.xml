<mujoco model="object_hammer">
  <worldbody>
    <body name="object" pos="0 0 0">
      <freejoint name="object_root"/>
      <geom name="object_0" mass="0.298666" friction="0.7 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="cylinder" pos="0 0 0.125" size="0.014 0.125"/>
      <geom name="object_1" mass="0.151334" friction="0.7 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="box" pos="0 0 0.265" size="0.05 0.013 0.015" euler="0 0 0"/>
      <site name="object_com" pos="0 0 0.172082" size="0.003" rgba="1 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
