<mujoco model="object_pitcher">
  <worldbody>
    <body name="object" pos="0 0 0">
      <freejoint name="object_root"/>
      <geom name="object_0" mass="0.288059" friction="0.6 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="cylinder" pos="0 0 0.09" size="0.06 0.09"/>
      <geom name="object_1" mass="0.002887" friction="0.6 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0.056 0 0.05 0.095 0 0.05" size="0.011"/>
      <geom name="object_2" mass="0.006168" friction="0.6 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0.095 0 0.05 0.095 0 0.15" size="0.011"/>
      <geom name="object_3" mass="0.002887" friction="0.6 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0.056 0 0.15 0.095 0 0.15" size="0.011"/>
      <site name="object_com" pos="0.003406 0 0.090398" size="0.003" rgba="1 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
