<!-- Canon VC-C50i class pan/tilt/zoom head (ARIA ArVCC4): pan +-98 deg at up to 90 deg/s,
     tilt -30 to +88 deg at up to 70 deg/s (positive tilt looks up), HFOV 45 deg wide to 1.97 deg tele.

     sim/world.py attaches this model at a robot's "ptz_mount" site under the sensor's name and sets the camera's fovy.
     The head frame is the mount frame: x forward, z up. With pan = tilt = 0 the camera looks along +x with image up
     along +z (MuJoCo cameras look down their -z: xyaxes "0 -1 0 0 0 1").

     Pan and tilt are position servos (radians; ctrlrange inherited from the joint ranges). The speed limits are not in
     the model: sim/ptz.py's PtzController slews the set-points at 90 and 70 deg/s and the servos follow. Each servo
     filters its set-point (timeconst 0.02 s, one 50 Hz control period) so set-points updated in 20 ms steps give a
     smooth motion whose peak speed stays within 3 % of the limit; the servo is about critically damped (kp 100,
     joint damping 2, armature 0.01) and lags a full-speed slew by about 0.04 s. Zoom is a run-time change of
     model.cam_fovy (sim/ptz.py ptz_set_zoom). Size about 100 x 100 x 90 mm, 0.34 kg (est.); no collisions. -->
<mujoco model="ptz">
  <worldbody>
    <body name="head">
      <geom name="foot" type="box" pos="0 0 0.012" size="0.05 0.05 0.012" mass="0.14" rgba="0.85 0.85 0.85 1"
            group="1" contype="0" conaffinity="0"/>
      <body name="pan" pos="0 0 0.024">
        <joint name="pan" type="hinge" axis="0 0 1" range="-98 98" limited="true" armature="0.01" damping="2"/>
        <geom name="yoke" type="box" pos="0 0 0.02" size="0.035 0.045 0.02" mass="0.1" rgba="0.85 0.85 0.85 1"
              group="1" contype="0" conaffinity="0"/>
        <body name="tilt" pos="0 0 0.05">
          <!-- Axis -y: a positive angle turns the look direction (+x) towards +z, i.e. up. -->
          <joint name="tilt" type="hinge" axis="0 -1 0" range="-30 88" limited="true" armature="0.01" damping="2"/>
          <geom name="camera_body" type="box" size="0.03 0.03 0.02" mass="0.1" rgba="0.15 0.15 0.15 1"
                group="1" contype="0" conaffinity="0"/>
          <camera name="camera" pos="0.031 0 0" xyaxes="0 -1 0 0 0 1" fovy="34.6"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="pan" joint="pan" kp="100" inheritrange="1" timeconst="0.02"/>
    <position name="tilt" joint="tilt" kp="100" inheritrange="1" timeconst="0.02"/>
  </actuator>
</mujoco>
