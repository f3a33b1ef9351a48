<!-- One DJI-Guidance-like stereo + ultrasonic unit (DJI spec): a 170 x 20 x 16.5 mm, 43 g body carrying two grey cameras
     0.150 m apart. The unit frame is the MuJoCo camera frame: x = image right (along the baseline, left camera at -x),
     y = image up, and the cameras look down -z. sim/rig.py sets the cameras' fovy from the focal length and the baseline
     from the rig configuration, and attaches one copy per unit under the unit's name. -->
<mujoco model="guidance_unit">
  <worldbody>
    <body name="unit">
      <geom name="shell" type="box" size="0.085 0.00825 0.01" mass="0.043" rgba="0.15 0.15 0.17 1"
            contype="0" conaffinity="0" group="2"/>
      <camera name="left" pos="-0.075 0 -0.0101" fovy="51.8"/>
      <camera name="right" pos="0.075 0 -0.0101" fovy="51.8"/>
      <!-- Ultrasonic range sensor: the site's +z looks where the cameras look. -->
      <site name="sonar" pos="0 0 -0.0101" euler="180 0 0" size="0.004" group="5" rgba="0 0 0 0"/>
    </body>
  </worldbody>
</mujoco>
