<mujoco model="myoelbow elbow-crossing segments (from elbow-paths.csv / elbow-wrap.csv, MyoElbow_2dof6muscles)">
  <compiler angle="radian" eulerseq="xyz"/>
  <worldbody>
    <body name="r_humerus">
      <site name="BIC_P8" pos="0.0228 -0.1754 -0.0063"/>
      <site name="BRA_P1" pos="0.0068 -0.1739 -0.0036"/>
      <site name="TRIlong_P4" pos="-0.0174 -0.2676 -0.0121"/>
      <site name="TRI_side_long" pos="-0.0256308 -0.273692 0.0165713"/>
      <site name="TRI_side_med" pos="-0.0289353 -0.297467 -0.0136312"/>
      <site name="BRA_side" pos="0.0188814 -0.25991 0.0179386"/>
      <geom name="TRI_wrap" type="cylinder" size="0.016 0.025" pos="0.0028 -0.2919 -0.0069" euler="-0.14015 -0.00628319 0.154985" contype="0" conaffinity="0"/>
      <body name="r_ulna_radius_hand" pos="0.0061 -0.2904 -0.0123">
        <joint name="r_elbow_flex" type="hinge" axis="0.0494 0.0366 0.998108"/>
        <geom type="sphere" size="0.01" contype="0" conaffinity="0" mass="1"/>
        <site name="BIC_P9" pos="0.0075 -0.0484 0.0218"/>
        <site name="BRA_P2" pos="-0.0032 -0.0239 0.0009"/>
        <site name="TRI_P5" pos="-0.0219 0.0105 -0.0008"/>
      </body>
    </body>
  </worldbody>
  <tendon>
    <spatial name="BIC"><site site="BIC_P8"/><site site="BIC_P9"/></spatial>
    <spatial name="BRA"><site site="BRA_P1"/><geom geom="TRI_wrap" sidesite="BRA_side"/><site site="BRA_P2"/></spatial>
    <spatial name="TRIlong_lat"><site site="TRIlong_P4"/><geom geom="TRI_wrap" sidesite="TRI_side_long"/><site site="TRI_P5"/></spatial>
    <spatial name="TRImed"><site site="TRIlong_P4"/><geom geom="TRI_wrap" sidesite="TRI_side_med"/><site site="TRI_P5"/></spatial>
  </tendon>
</mujoco>
