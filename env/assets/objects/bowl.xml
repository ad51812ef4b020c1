<mujoco model="object_bowl">
  <worldbody>
    <body name="object" pos="0 0 0">
      <freejoint name="object_root"/>
      <geom name="object_0" mass="0.076497" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="cylinder" pos="0 0 0.004" size="0.045 0.004"/>
      <geom name="object_1" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0.045 0 0.006 0.076 0 0.052" size="0.004"/>
      <geom name="object_2" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0.041575 0.017221 0.006 0.070215 0.029084 0.052" size="0.004"/>
      <geom name="object_3" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0.03182 0.03182 0.006 0.05374 0.05374 0.052" size="0.004"/>
      <geom name="object_4" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0.017221 0.041575 0.006 0.029084 0.070215 0.052" size="0.004"/>
      <geom name="object_5" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0 0.045 0.006 0 0.076 0.052" size="0.004"/>
      <geom name="object_6" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="-0.017221 0.041575 0.006 -0.029084 0.070215 0.052" size="0.004"/>
      <geom name="object_7" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="-0.03182 0.03182 0.006 -0.05374 0.05374 0.052" size="0.004"/>
      <geom name="object_8" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="-0.041575 0.017221 0.006 -0.070215 0.029084 0.052" size="0.004"/>
      <geom name="object_9" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="-0.045 0 0.006 -0.076 0 0.052" size="0.004"/>
      <geom name="object_10" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="-0.041575 -0.017221 0.006 -0.070215 -0.029084 0.052" size="0.004"/>
      <geom name="object_11" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="-0.03182 -0.03182 0.006 -0.05374 -0.05374 0.052" size="0.004"/>
      <geom name="object_12" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="-0.017221 -0.041575 0.006 -0.029084 -0.070215 0.052" size="0.004"/>
      <geom name="object_13" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0 -0.045 0.006 0 -0.076 0.052" size="0.004"/>
      <geom name="object_14" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0.017221 -0.041575 0.006 0.029084 -0.070215 0.052" size="0.004"/>
      <geom name="object_15" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0.03182 -0.03182 0.006 0.05374 -0.05374 0.052" size="0.004"/>
      <geom name="object_16" mass="0.004594" friction="0.5 0.01 0.0001" contype="1" conaffinity="1" condim="4" priority="1" rgba="0.3 0.5 0.8 1" solref="0.01 1" solimp="0.9 0.97 0.001" type="capsule" fromto="0.041575 -0.017221 0.006 0.070215 -0.029084 0.052" size="0.004"/>
      <site name="object_com" pos="0 0 0.01625" size="0.003" rgba="1 0 0 1"/>
    </body>
  </worldbody>
</mujoco>
