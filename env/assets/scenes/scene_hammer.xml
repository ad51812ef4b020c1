<mujoco model="scene_hammer">
  <option timestep="0.002" cone="elliptic" impratio="10" integrator="implicitfast"/>
  <visual><global offwidth="640" offheight="480"/></visual>
  <include file="../hand/rh_hand.xml"/>
  <include file="../objects/hammer.xml"/>
  <worldbody>
    <light name="top" pos="0 0 1.5" dir="0 0 -1" directional="true"/>
    <camera name="front" pos="0.45 -0.45 0.35" xyaxes="0.707 0.707 0 -0.3 0.3 0.9"/>
    <camera name="grasp_right" mode="targetbodycom" target="rh_palm" pos="0.25 -0.25 0.25"/>
    <camera name="grasp_left" mode="targetbodycom" target="rh_palm" pos="-0.25 -0.25 0.25"/>
    <geom name="table" type="box" pos="-0.025 0 -0.05" size="0.275 0.3 0.05" contype="1" conaffinity="1" friction="0.5 0.005 0.0001" rgba="0.6 0.5 0.4 1"/>
    <geom name="floor" type="plane" pos="0 0 -0.75" size="2 2 0.1" rgba="0.3 0.3 0.3 1"/>
  </worldbody>
  <equality>
    <weld name="object_fix" body1="object" active="false"/>
  </equality>
  <keyframe>
    <key name="small_diameter" qpos="-0.043955 0.0539472 0.11 -0.5 -0.5 0.5 0.5 0 0 0 0.8726646259971648 0.3665191429188092 0.9250245035569946 0.47123889803846897 0 1.1758921477135869 1.3065468307928743 1.0452374646342995 0 1.198614238134143 1.3317935979268254 1.0654348783414604 0.17453292519943295 0 0 0 1.1443496677626883 1.2714996308474316 1.0171997046779453 0 1.058734365038821 1.176371516709801 0.9410972133678409 0 0 0 1 0 0 0" mpos="-0.043955 0.0539472 0.11" mquat="-0.5 -0.5 0.5 0.5" ctrl="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0.3665191429188092 0 0 0 0 0.17453292519943295"/>
    <key name="medium_wrap" qpos="-0.043955 0.0539472 0.09999999999999999 -0.5 -0.5 0.5 0.5 0 0 0 0.8726646259971648 0.3665191429188092 0.9250245035569946 0.47123889803846897 0 1.1758921477135869 1.3065468307928743 1.0452374646342995 0 1.198614238134143 1.3317935979268254 1.0654348783414604 0.17453292519943295 0 0 0 1.1443496677626883 1.2714996308474316 1.0171997046779453 0 1.058734365038821 1.176371516709801 0.9410972133678409 0 0 0 1 0 0 0" mpos="-0.043955 0.0539472 0.09999999999999999" mquat="-0.5 -0.5 0.5 0.5" ctrl="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0.3665191429188092 0 0 0 0 0.17453292519943295"/>
  </keyframe>
</mujoco>
