<mujoco model="object_bottle">
  <worldbody>
    <body name="object" pos="0 0 0">
      <freejoint name="object_root"/>
      <geom name="object_0" mass="0.230477" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="cylinder" pos="0 0 0.085" size="0.035 0.085"/>
      <geom name="object_1" mass="0.019523" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="cylinder" pos="0 0 0.215" size="0.014 0.045"/>
      <site name="object_com" pos="0 0 0.095152" size="0.003" rgba="1 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
