<mujoco model="scene_card">
  <option timestep="0.002" cone="elliptic" impratio="10" integrator="implicitfast"/>
  <visual><global offwidth="640" offheight="480"/></visual>
  <include file="../hand/rh_hand.xml"/>
  <include file="../objects/card.xml"/>
  <worldbody>
    <light name="top" pos="0 0 1.5" dir="0 0 -1" directional="true"/>
    <camera name="front" pos="0.45 -0.45 0.35" xyaxes="0.707 0.707 0 -0.3 0.3 0.9"/>
    <geom name="table" type="box" pos="-0.025 0 -0.05" size="0.275 0.3 0.05" contype="1" conaffinity="1" friction="0.5 0.005 0.0001" rgba="0.6 0.5 0.4 1"/>
    <geom name="floor" type="plane" pos="0 0 -0.75" size="2 2 0.1" rgba="0.3 0.3 0.3 1"/>
  </worldbody>
  <equality>
    <weld name="object_fix" body1="object" active="false"/>
  </equality>
  <keyframe>
    <key name="lateral" qpos="0.36118975092884653 0.038249323364559634 -0.07112377333953558 -0.05076790884307713 0.040336117804988136 0.7813097539525722 0.6207662083350658 0 0 -0.10162324716575213 0.8313636054956544 0.5512956804602428 -0.0773914608479015 0.31179703704274336 0 1.2217304763960306 1.3962634015954636 1.0471975511965976 0 1.3962634015954636 1.6580627893946132 1.2217304763960306 0 0 0 0 1.3962634015954636 1.6580627893946132 1.2217304763960306 0 1.3962634015954636 1.6580627893946132 1.2217304763960306 0.25 0 0 1 0 0 0" mpos="0.36118975092884653 0.038249323364559634 -0.07112377333953558" mquat="-0.05076790884307713 0.040336117804988136 0.7813097539525722 0.6207662083350658" ctrl="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0.8313636054956544 0.5512956804602428 0 0 0 0 0"/>
  </keyframe>
</mujoco>
