<mujoco model="object_mug">
  <worldbody>
    <body name="object" pos="0 0 0">
      <freejoint name="object_root"/>
      <geom name="object_0" mass="0.286515" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="cylinder" pos="0 0 0.0475" size="0.04 0.0475"/>
      <geom name="object_1" mass="0.004002" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0.036 0 0.025 0.07 0 0.025" size="0.007"/>
      <geom name="object_2" mass="0.00548" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0.07 0 0.025 0.07 0 0.075" size="0.007"/>
      <geom name="object_3" mass="0.004002" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0.036 0 0.075 0.07 0 0.075" size="0.007"/>
      <site name="object_com" pos="0.002693 0 0.047612" size="0.003" rgba="1 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
