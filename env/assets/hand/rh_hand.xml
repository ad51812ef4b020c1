<mujoco model="rh_hand">
  <default>
    <default class="rh_hand">
      <geom type="capsule" rgba="0.87 0.72 0.6 1" density="1100" contype="1" conaffinity="0" condim="3" friction="1 0.005 0.0001" solref="0.01 1" solimp="0.9 0.97 0.001" margin="0.001"/>
      <joint type="hinge" axis="0 1 0" stiffness="0.03" damping="0.02" armature="0.0002" limited="true"/>
      <site type="capsule" group="3" rgba="0.2 0.6 1 0.3"/>
      <default class="rh_pad">
        <geom type="box" rgba="0.8 0.55 0.5 1"/>
        <joint type="slide" axis="0 0 -1" stiffness="50" damping="2" armature="0.01"/>
        <site type="box"/>
      </default>
    </default>
  </default>
  <worldbody>
    <body name="rh_mount" mocap="true"/>
    <body gravcomp="1" name="rh_palm" childclass="rh_hand">
      <freejoint name="rh_root"/>
      <geom name="rh_palm_radial" type="box" pos="0.043092 0.02079 0" size="0.043092 0.02079 0.012285"/>
      <site name="rh_palm_center" pos="0.043092 0 -0.012285" size="0.004" rgba="1 1 0 1"/>
      <site name="rh_palm_radial_proximal_zone" type="box" pos="0.02177 0.02079 -0.007642" size="0.02477 0.02379 0.007642"/>
      <site name="rh_palm_radial_distal_zone" type="box" pos="0.067862 0.02079 -0.007642" size="0.021322 0.02379 0.007642"/>
      <body gravcomp="1" name="rh_palm_thenar" pos="0.025855 0.02079 -0.012285" childclass="rh_pad">
        <joint name="rh_palm_thenar_slide" range="-0.002835 0.002835"/>
        <geom name="rh_palm_thenar" size="0.017237 0.017464 0.002835" pos="0 0 -0.002835"/>
        <site name="rh_palm_thenar_site" size="0.019237 0.019464 0.005835" pos="0 0 -0.002835"/>
        <site name="rh_palm_thenar_zone" size="0.019237 0.019464 0.005835" pos="0 0 -0.002835"/>
      </body>
      <body gravcomp="1" name="rh_palm_distal_radial" pos="0.067224 0.02079 -0.012285" childclass="rh_pad">
        <joint name="rh_palm_distal_radial_slide" range="-0.002835 0.002835"/>
        <geom name="rh_palm_distal_radial" size="0.017237 0.017464 0.002835" pos="0 0 -0.002835"/>
        <site name="rh_palm_distal_radial_site" size="0.019237 0.019464 0.005835" pos="0 0 -0.002835"/>
        <site name="rh_palm_distal_radial_zone" size="0.019237 0.019464 0.005835" pos="0 0 -0.002835"/>
      </body>
      <body gravcomp="1" name="rh_thumb_mc" pos="0.027923 0.03603 -0.017879" quat="0.709327 -0.622547 0.041418 0.327988">
        <joint name="rh_thumb_cmc_abd" axis="-0.5335 -0.152906 0.831864" range="-44.69 40.11"/>
        <joint name="rh_thumb_cmc_flex" axis="-0.258213 0.945304 0.199313" range="-44.69 28.65"/>
        <geom name="rh_thumb_mc" fromto="0 0 0 0.047439 0 0" size="0.010811"/>
        <site name="rh_thumb_mc_zone" type="box" pos="0.02372 0 -0.006905" size="0.03753 0.013811 0.006905"/>
        <body gravcomp="1" name="rh_thumb_pp" pos="0.047439 0 0" quat="0.999836 0.001222 0.005928 -0.017059">
          <joint name="rh_thumb_mcp" axis="0.185111 0.982718 0" range="-40 45"/>
          <geom name="rh_thumb_pp" fromto="0 0 0 0.037044 0 0" size="0.009828"/>
          <site name="rh_thumb_pp_site" fromto="0 0 0 0.037044 0 0" size="0.012828"/>
          <site name="rh_thumb_pp_zone" type="box" pos="0.018522 0 -0.00666" size="0.03135 0.012828 0.00666"/>
          <body gravcomp="1" name="rh_thumb_dp" pos="0.037044 0 0" quat="0.998638 0.049514 0.016118 0.003126">
            <joint name="rh_thumb_ip" axis="-0.087714 0.996146 0" range="-25 75"/>
            <geom name="rh_thumb_dp" fromto="0 0 0 0.020525 0 0" size="0.009337"/>
            <geom name="rh_thumb_dp_pad" type="ellipsoid" pos="0.011289 0 -0.003268" size="0.014931 0.007469 0.006536"/>
            <site name="rh_thumb_dp_site" fromto="0.003583 0 0 0.020525 0 0" size="0.01592"/>
            <site name="rh_thumb_dp_zone" type="box" pos="0.010263 0 -0.006402" size="0.022599 0.012337 0.006402"/>
            <site name="rh_thumb_tip" pos="0.029862 0 0" size="0.002" type="sphere"/>
          </body>
        </body>
      </body>
      <body gravcomp="1" name="rh_index_pp" pos="0.086184 0.029106 -0.003071">
        <joint name="rh_index_mcp_abd" axis="0 0 1" range="-20 20"/>
        <joint name="rh_index_mcp" range="-10 90"/>
        <geom name="rh_index_pp" fromto="0 0 0 0.046305 0 0" size="0.008883"/>
        <site name="rh_index_pp_site" fromto="0 0 0 0.046305 0 0" size="0.011883"/>
        <site name="rh_index_pp_zone" type="box" pos="0.023152 0 -0.006164" size="0.035036 0.011883 0.006164"/>
        <site name="rh_index_pp_radial_zone" type="box" pos="0.023152 0.005942 0.005942" size="0.035036 0.005942 0.005942"/>
        <body gravcomp="1" name="rh_index_mp" pos="0.046305 0 0">
          <joint name="rh_index_pip" range="0 100"/>
          <geom name="rh_index_mp" fromto="0 0 0 0.027027 0 0" size="0.008439"/>
          <site name="rh_index_mp_site" fromto="0 0 0 0.027027 0 0" size="0.011439"/>
          <site name="rh_index_mp_zone" type="box" pos="0.013514 0 -0.00593" size="0.024952 0.011439 0.00593"/>
          <site name="rh_index_mp_radial_zone" type="box" pos="0.013514 0.005719 0.005719" size="0.024952 0.005719 0.005719"/>
          <body gravcomp="1" name="rh_index_dp" pos="0.027027 0 0" quat="0.906308 0.422618 0 0">
            <joint name="rh_index_dip" axis="0 0.642788 -0.766044" range="0 80"/>
            <geom name="rh_index_dp" fromto="0 0 0 0.010338 0 0" size="0.007995"/>
            <geom name="rh_index_dp_pad" type="ellipsoid" pos="0.005686 0 -0.002798" size="0.009167 0.006396 0.005596"/>
            <site name="rh_index_dp_site" fromto="0.0022 0 0 0.010338 0 0" size="0.013195"/>
            <site name="rh_index_dp_zone" type="box" pos="0.005169 0 -0.005697" size="0.016164 0.010995 0.005697"/>
            <site name="rh_index_dp_radial_zone" type="box" pos="0.005169 0.005497 0.005497" size="0.016164 0.005497 0.005497"/>
            <site name="rh_index_tip" pos="0.018333 0 0" size="0.002" type="sphere"/>
          </body>
        </body>
      </body>
      <body gravcomp="1" name="rh_middle_pp" pos="0.087908 0.009563 -0.003071">
        <joint name="rh_middle_mcp_abd" axis="0 0 1" range="-20 20"/>
        <joint name="rh_middle_mcp" range="-10 90"/>
        <geom name="rh_middle_pp" fromto="0 0 0 0.050274 0 0" size="0.009072"/>
        <site name="rh_middle_pp_site" fromto="0 0 0 0.050274 0 0" size="0.012072"/>
        <site name="rh_middle_pp_zone" type="box" pos="0.025137 0 -0.006263" size="0.037209 0.012072 0.006263"/>
        <body gravcomp="1" name="rh_middle_mp" pos="0.050274 0 0">
          <joint name="rh_middle_pip" range="0 100"/>
          <geom name="rh_middle_mp" fromto="0 0 0 0.03213 0 0" size="0.008618"/>
          <site name="rh_middle_mp_site" fromto="0 0 0 0.03213 0 0" size="0.011618"/>
          <site name="rh_middle_mp_zone" type="box" pos="0.016065 0 -0.006025" size="0.027683 0.011618 0.006025"/>
          <body gravcomp="1" name="rh_middle_dp" pos="0.03213 0 0">
            <joint name="rh_middle_dip" range="0 80"/>
            <geom name="rh_middle_dp" fromto="0 0 0 0.012247 0 0" size="0.008165"/>
            <geom name="rh_middle_dp_pad" type="ellipsoid" pos="0.006736 0 -0.002858" size="0.010206 0.006532 0.005715"/>
            <site name="rh_middle_dp_site" fromto="0.002449 0 0 0.012247 0 0" size="0.013614"/>
            <site name="rh_middle_dp_zone" type="box" pos="0.006124 0 -0.005787" size="0.017288 0.011165 0.005787"/>
            <site name="rh_middle_tip" pos="0.020412 0 0" size="0.002" type="sphere"/>
          </body>
        </body>
      </body>
      <body gravcomp="1" name="rh_palm_ulnar">
        <joint name="rh_palm_arch" axis="1 0 0" range="0 20"/>
        <geom name="rh_palm_ulnar" type="box" pos="0.041799 -0.02079 0" size="0.041799 0.02079 0.012285"/>
        <site name="rh_palm_ulnar_proximal_zone" type="box" pos="0.02177 -0.02079 -0.007642" size="0.02477 0.02379 0.007642"/>
        <site name="rh_palm_ulnar_distal_zone" type="box" pos="0.067862 -0.02079 -0.007642" size="0.021322 0.02379 0.007642"/>
      <body gravcomp="1" name="rh_palm_hypothenar" pos="0.025855 -0.02079 -0.012285" childclass="rh_pad">
        <joint name="rh_palm_hypothenar_slide" range="-0.002835 0.002835"/>
        <geom name="rh_palm_hypothenar" size="0.017237 0.017464 0.002835" pos="0 0 -0.002835"/>
        <site name="rh_palm_hypothenar_site" size="0.019237 0.019464 0.005835" pos="0 0 -0.002835"/>
        <site name="rh_palm_hypothenar_zone" size="0.019237 0.019464 0.005835" pos="0 0 -0.002835"/>
      </body>
      <body gravcomp="1" name="rh_palm_distal_ulnar" pos="0.0655 -0.02079 -0.012285" childclass="rh_pad">
        <joint name="rh_palm_distal_ulnar_slide" range="-0.002835 0.002835"/>
        <geom name="rh_palm_distal_ulnar" size="0.017237 0.017464 0.002835" pos="0 0 -0.002835"/>
        <site name="rh_palm_distal_ulnar_site" size="0.019237 0.019464 0.005835" pos="0 0 -0.002835"/>
        <site name="rh_palm_distal_ulnar_zone" size="0.019237 0.019464 0.005835" pos="0 0 -0.002835"/>
      </body>
        <body gravcomp="1" name="rh_ring_pp" pos="0.08446 -0.009563 -0.003071">
          <joint name="rh_ring_mcp_abd" axis="0 0 1" range="-20 20"/>
          <joint name="rh_ring_mcp" range="-10 90"/>
          <geom name="rh_ring_pp" fromto="0 0 0 0.046116 0 0" size="0.008505"/>
          <site name="rh_ring_pp_site" fromto="0 0 0 0.046116 0 0" size="0.011505"/>
          <site name="rh_ring_pp_zone" type="box" pos="0.023058 0 -0.005965" size="0.034563 0.011505 0.005965"/>
          <body gravcomp="1" name="rh_ring_mp" pos="0.046116 0 0">
            <joint name="rh_ring_pip" range="0 100"/>
            <geom name="rh_ring_mp" fromto="0 0 0 0.031185 0 0" size="0.00808"/>
            <site name="rh_ring_mp_site" fromto="0 0 0 0.031185 0 0" size="0.01108"/>
            <site name="rh_ring_mp_zone" type="box" pos="0.015593 0 -0.005742" size="0.026672 0.01108 0.005742"/>
            <body gravcomp="1" name="rh_ring_dp" pos="0.031185 0 0">
              <joint name="rh_ring_dip" range="0 80"/>
              <geom name="rh_ring_dp" fromto="0 0 0 0.012568 0 0" size="0.007655"/>
              <geom name="rh_ring_dp_pad" type="ellipsoid" pos="0.006913 0 -0.002679" size="0.010112 0.006124 0.005358"/>
              <site name="rh_ring_dp_site" fromto="0.002427 0 0 0.012568 0 0" size="0.013081"/>
              <site name="rh_ring_dp_zone" type="box" pos="0.006284 0 -0.005519" size="0.016939 0.010655 0.005519"/>
              <site name="rh_ring_tip" pos="0.020223 0 0" size="0.002" type="sphere"/>
            </body>
          </body>
        </body>
        <body gravcomp="1" name="rh_little_pp" pos="0.077566 -0.028274 -0.003071">
          <joint name="rh_little_mcp_abd" axis="0 0 1" range="-20 20"/>
          <joint name="rh_little_mcp" range="-10 90"/>
          <geom name="rh_little_pp" fromto="0 0 0 0.038556 0 0" size="0.00756"/>
          <site name="rh_little_pp_site" fromto="0 0 0 0.038556 0 0" size="0.01056"/>
          <site name="rh_little_pp_zone" type="box" pos="0.019278 0 -0.005469" size="0.029838 0.01056 0.005469"/>
          <body gravcomp="1" name="rh_little_mp" pos="0.038556 0 0">
            <joint name="rh_little_pip" range="0 100"/>
            <geom name="rh_little_mp" fromto="0 0 0 0.022113 0 0" size="0.007182"/>
            <site name="rh_little_mp_site" fromto="0 0 0 0.022113 0 0" size="0.010182"/>
            <site name="rh_little_mp_zone" type="box" pos="0.011057 0 -0.005271" size="0.021239 0.010182 0.005271"/>
            <body gravcomp="1" name="rh_little_dp" pos="0.022113 0 0">
              <joint name="rh_little_dip" range="0 80"/>
              <geom name="rh_little_dp" fromto="0 0 0 0.010773 0 0" size="0.006804"/>
              <geom name="rh_little_dp_pad" type="ellipsoid" pos="0.005925 0 -0.002381" size="0.008788 0.005443 0.004763"/>
              <site name="rh_little_dp_site" fromto="0.002109 0 0 0.010773 0 0" size="0.011913"/>
              <site name="rh_little_dp_zone" type="box" pos="0.005386 0 -0.005072" size="0.01519 0.009804 0.005072"/>
              <site name="rh_little_tip" pos="0.017577 0 0" size="0.002" type="sphere"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>
  <tendon>
    <fixed name="rh_T_thumb_dp">
      <joint joint="rh_thumb_cmc_flex" coef="0.010017"/>
      <joint joint="rh_thumb_mcp" coef="0.007938"/>
      <joint joint="rh_thumb_ip" coef="0.006048"/>
    </fixed>
    <fixed name="rh_T_thumb_pp">
      <joint joint="rh_thumb_cmc_flex" coef="0.010017"/>
      <joint joint="rh_thumb_mcp" coef="0.007938"/>
    </fixed>
    <fixed name="rh_T_index_dp">
      <joint joint="rh_index_mcp" coef="0.010017"/>
      <joint joint="rh_index_pip" coef="0.007938"/>
      <joint joint="rh_index_dip" coef="0.006048"/>
    </fixed>
    <fixed name="rh_T_index_mp">
      <joint joint="rh_index_mcp" coef="0.010017"/>
      <joint joint="rh_index_pip" coef="0.007938"/>
    </fixed>
    <fixed name="rh_T_index_pp">
      <joint joint="rh_index_mcp" coef="0.010017"/>
    </fixed>
    <fixed name="rh_T_middle_dp">
      <joint joint="rh_middle_mcp" coef="0.010017"/>
      <joint joint="rh_middle_pip" coef="0.007938"/>
      <joint joint="rh_middle_dip" coef="0.006048"/>
    </fixed>
    <fixed name="rh_T_middle_mp">
      <joint joint="rh_middle_mcp" coef="0.010017"/>
      <joint joint="rh_middle_pip" coef="0.007938"/>
    </fixed>
    <fixed name="rh_T_middle_pp">
      <joint joint="rh_middle_mcp" coef="0.010017"/>
    </fixed>
    <fixed name="rh_T_ring_dp">
      <joint joint="rh_ring_mcp" coef="0.010017"/>
      <joint joint="rh_ring_pip" coef="0.007938"/>
      <joint joint="rh_ring_dip" coef="0.006048"/>
    </fixed>
    <fixed name="rh_T_ring_mp">
      <joint joint="rh_ring_mcp" coef="0.010017"/>
      <joint joint="rh_ring_pip" coef="0.007938"/>
    </fixed>
    <fixed name="rh_T_ring_pp">
      <joint joint="rh_ring_mcp" coef="0.010017"/>
    </fixed>
    <fixed name="rh_T_little_dp">
      <joint joint="rh_little_mcp" coef="0.010017"/>
      <joint joint="rh_little_pip" coef="0.007938"/>
      <joint joint="rh_little_dip" coef="0.006048"/>
    </fixed>
    <fixed name="rh_T_little_mp">
      <joint joint="rh_little_mcp" coef="0.010017"/>
      <joint joint="rh_little_pip" coef="0.007938"/>
    </fixed>
    <fixed name="rh_T_little_pp">
      <joint joint="rh_little_mcp" coef="0.010017"/>
    </fixed>
    <fixed name="rh_T_palm_thenar">
      <joint joint="rh_palm_thenar_slide" coef="1"/>
    </fixed>
    <fixed name="rh_T_palm_hypothenar">
      <joint joint="rh_palm_hypothenar_slide" coef="1"/>
    </fixed>
    <fixed name="rh_T_palm_distal_radial">
      <joint joint="rh_palm_distal_radial_slide" coef="1"/>
    </fixed>
    <fixed name="rh_T_palm_distal_ulnar">
      <joint joint="rh_palm_distal_ulnar_slide" coef="1"/>
    </fixed>
  </tendon>
  <equality>
    <weld name="rh_mount_weld" body1="rh_mount" body2="rh_palm" solref="0.01 1"/>
  </equality>
  <actuator>
    <motor name="rh_A_thumb_dp" tendon="rh_T_thumb_dp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_thumb_pp" tendon="rh_T_thumb_pp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_index_dp" tendon="rh_T_index_dp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_index_mp" tendon="rh_T_index_mp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_index_pp" tendon="rh_T_index_pp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_middle_dp" tendon="rh_T_middle_dp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_middle_mp" tendon="rh_T_middle_mp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_middle_pp" tendon="rh_T_middle_pp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_ring_dp" tendon="rh_T_ring_dp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_ring_mp" tendon="rh_T_ring_mp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_ring_pp" tendon="rh_T_ring_pp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_little_dp" tendon="rh_T_little_dp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_little_mp" tendon="rh_T_little_mp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_little_pp" tendon="rh_T_little_pp" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_palm_thenar" tendon="rh_T_palm_thenar" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_palm_hypothenar" tendon="rh_T_palm_hypothenar" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_palm_distal_radial" tendon="rh_T_palm_distal_radial" ctrllimited="true" ctrlrange="-120 120"/>
    <motor name="rh_A_palm_distal_ulnar" tendon="rh_T_palm_distal_ulnar" ctrllimited="true" ctrlrange="-120 120"/>
    <position name="rh_P_thumb_cmc_abd" joint="rh_thumb_cmc_abd" kp="8" dampratio="1" inheritrange="1"/>
    <position name="rh_P_thumb_cmc_flex" joint="rh_thumb_cmc_flex" kp="8" dampratio="1" inheritrange="1"/>
    <position name="rh_P_index_mcp_abd" joint="rh_index_mcp_abd" kp="1" dampratio="1" inheritrange="1"/>
    <position name="rh_P_middle_mcp_abd" joint="rh_middle_mcp_abd" kp="1" dampratio="1" inheritrange="1"/>
    <position name="rh_P_ring_mcp_abd" joint="rh_ring_mcp_abd" kp="1" dampratio="1" inheritrange="1"/>
    <position name="rh_P_little_mcp_abd" joint="rh_little_mcp_abd" kp="1" dampratio="1" inheritrange="1"/>
    <position name="rh_P_palm_arch" joint="rh_palm_arch" kp="2" dampratio="1" inheritrange="1"/>
  </actuator>
  <sensor>
    <touch name="rh_thumb_dp_touch" site="rh_thumb_dp_zone"/>
    <touch name="rh_thumb_pp_touch" site="rh_thumb_pp_zone"/>
    <touch name="rh_index_dp_touch" site="rh_index_dp_zone"/>
    <touch name="rh_index_mp_touch" site="rh_index_mp_zone"/>
    <touch name="rh_index_pp_touch" site="rh_index_pp_zone"/>
    <touch name="rh_middle_dp_touch" site="rh_middle_dp_zone"/>
    <touch name="rh_middle_mp_touch" site="rh_middle_mp_zone"/>
    <touch name="rh_middle_pp_touch" site="rh_middle_pp_zone"/>
    <touch name="rh_ring_dp_touch" site="rh_ring_dp_zone"/>
    <touch name="rh_ring_mp_touch" site="rh_ring_mp_zone"/>
    <touch name="rh_ring_pp_touch" site="rh_ring_pp_zone"/>
    <touch name="rh_little_dp_touch" site="rh_little_dp_zone"/>
    <touch name="rh_little_mp_touch" site="rh_little_mp_zone"/>
    <touch name="rh_little_pp_touch" site="rh_little_pp_zone"/>
    <touch name="rh_palm_thenar_touch" site="rh_palm_thenar_zone"/>
    <touch name="rh_palm_hypothenar_touch" site="rh_palm_hypothenar_zone"/>
    <touch name="rh_palm_distal_radial_touch" site="rh_palm_distal_radial_zone"/>
    <touch name="rh_palm_distal_ulnar_touch" site="rh_palm_distal_ulnar_zone"/>
    <touch name="rh_index_pp_radial_touch" site="rh_index_pp_radial_zone"/>
    <touch name="rh_index_mp_radial_touch" site="rh_index_mp_radial_zone"/>
    <touch name="rh_index_dp_radial_touch" site="rh_index_dp_radial_zone"/>
    <touch name="rh_thumb_mc_touch" site="rh_thumb_mc_zone"/>
    <touch name="rh_palm_radial_proximal_touch" site="rh_palm_radial_proximal_zone"/>
    <touch name="rh_palm_radial_distal_touch" site="rh_palm_radial_distal_zone"/>
    <touch name="rh_palm_ulnar_proximal_touch" site="rh_palm_ulnar_proximal_zone"/>
    <touch name="rh_palm_ulnar_distal_touch" site="rh_palm_ulnar_distal_zone"/>
  </sensor>
</mujoco>
