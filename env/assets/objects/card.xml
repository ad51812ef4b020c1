<mujoco model="object_card">
  <worldbody>
    <body name="object" pos="0.25 0 0">
      <freejoint name="object_root"/>
      <geom name="object_0" mass="0.012" friction="0.6 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="box" pos="0 0 0.002" size="0.043 0.027 0.002" euler="0 0 0"/>
      <site name="object_com" pos="0 0 0.002" size="0.003" rgba="1 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
