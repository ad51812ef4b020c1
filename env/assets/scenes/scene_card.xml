<mujoco model="scene_card">
  <option timestep="0.002" cone="elliptic" impratio="10" integrator="implicitfast"/>
  <visual><global offwidth="640" offheight="480"/></visual>
  <include file="../hand/rh_hand.xml"/>
  <include file="../objects/card.xml"/>
  <worldbody>
    <light name="top" pos="0 0 1.5" dir="0 0 -1" directional="true"/>
    <camera name="front" pos="0.45 -0.45 0.35" xyaxes="0.707 0.707 0 -0.3 0.3 0.9"/>
    <camera name="grasp_right" mode="targetbodycom" target="rh_palm" pos="0.5 -0.25 0.25"/>
    <camera name="grasp_left" mode="targetbodycom" target="rh_palm" pos="0 -0.25 0.25"/>
    <geom name="table" type="box" pos="-0.025 0 -0.05" size="0.275 0.3 0.05" contype="1" conaffinity="1" friction="0.5 0.005 0.0001" rgba="0.6 0.5 0.4 1"/>
    <geom name="floor" type="plane" pos="0 0 -0.75" size="2 2 0.1" rgba="0.3 0.3 0.3 1"/>
  </worldbody>
  <equality>
    <weld name="object_fix" body1="object" active="false"/>
  </equality>
  <keyframe>
    <key name="lateral" qpos="0.3592708110293449 0.047328588242228284 -0.0626452935852852 -0.05076790884307713 0.040336117804988136 0.7813097539525722 0.6207662083350658 0 0 -0.0050973120717652375 -0.20350198205589803 0.6981317002771745 0.703338599069461 0 1.2217304763960306 1.3962634015954636 1.0471975511965976 0 1.3962634015954636 1.6580627893946132 1.2217304763960306 0 0 0 0 1.3962634015954636 1.6580627893946132 1.2217304763960306 0 1.3962634015954636 1.6580627893946132 1.2217304763960306 0.25 0 0 1 0 0 0" mpos="0.3592708110293449 0.047328588242228284 -0.0626452935852852" mquat="-0.05076790884307713 0.040336117804988136 0.7813097539525722 0.6207662083350658" ctrl="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.0050973120717652375 -0.20350198205589803 0 0 0 0 0"/>
  </keyframe>
</mujoco>
