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
    <key name="small_diameter" qpos="-0.033955 0.0989472 0.11 -0.5 -0.5 0.5 0.5 0 0 0.039166420636591794 0.10290551679323162 0.6973789731044273 1.2217304763960308 0 0.33891388032348385 0.3765709781372043 0.3012567825097634 0 0.35732164977811154 0.39702405530901286 0.3176192442472103 0.17453292519943295 0 0 0 0.2664332880958873 0.2960369867732081 0.2368295894185665 0 0.1097755001330662 0.1219727779256291 0.09757822234050328 0 0 0 1 0 0 0" mpos="-0.033955 0.0989472 0.11" mquat="-0.5 -0.5 0.5 0.5" ctrl="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0.039166420636591794 0.10290551679323162 0 0 0 0 0.17453292519943295"/>
    <key name="medium_wrap" qpos="-0.0314940731848552 0.0989472 0.08 -0.5 -0.5 0.5 0.5 0 0 -0.009675962186399822 0.09871646264705218 0.6981317007170238 1.2217304763947223 0 0.22367357363357507 0.24852619292619452 0.19882095434095562 0 0.2348908081449888 0.26098978682776536 0.20879182946221228 0.17453292519943295 0 0 0 0.14323545606882174 0.15915050674313527 0.12732040539450823 0 0 0 0 0 0 0 1 0 0 0" mpos="-0.0314940731848552 0.0989472 0.08" mquat="-0.5 -0.5 0.5 0.5" ctrl="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.009675962186399822 0.09871646264705218 0 0 0 0 0.17453292519943295"/>
  </keyframe>
</mujoco>
