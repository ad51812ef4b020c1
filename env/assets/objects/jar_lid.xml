<mujoco model="object_jar_lid">
  <worldbody>
    <body name="object" pos="0 0 0.09">
      <freejoint name="object_root"/>
      <geom name="object_0" mass="0.08" friction="0.7 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="cylinder" pos="0 0 0.0125" size="0.05 0.0125"/>
      <site name="object_com" pos="0 0 0.0125" size="0.003" rgba="1 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
