<!-- Minimal test scene for the robot, drive, odometry and range tests: a floor plane, a spawn site at the origin
     facing +x, a directional light, and one wall box whose near face is the plane x = 2.95 m (|y| <= 1 m). -->
<mujoco model="flat">
  <option timestep="0.002"/>
  <worldbody>
    <light name="sun" directional="true" pos="0 0 5" dir="0 0 -1"/>
    <geom name="floor" type="plane" size="20 20 0.1" rgba="0.6 0.6 0.6 1"/>
    <site name="spawn" pos="0 0 0" euler="0 0 0" size="0.01" group="5" rgba="0 0 0 0"/>
    <geom name="wall" type="box" pos="3.0 0 0.5" size="0.05 1.0 0.5" rgba="0.8 0.8 0.7 1"/>
  </worldbody>
</mujoco>
