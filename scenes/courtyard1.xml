<?xml version="1.0" encoding="utf-8"?>
<!--
  rigbench courtyard 1 (paper 002, 3.3.1.1 "First courtyard", Figs. 6 - 9): a 20 x 15 m paved courtyard (x in
  [-10, 10], y in [-7.5, 7.5], inner facade faces) enclosed by a 9 m north, west and east wing and a 6 m south wing.
  Brick paths cross it east-west and north-south; a lawn with a tree in the north-west and the south-east quarters;
  the area of interest, a patch of dark granite setts, in the north-east quarter; three backless benches (seat top
  0.45 m); four lamps; a tree in the south-west corner. Static environment only: nothing moves.
  Ground patches are decor boxes on the floor plane: paths top at 1.5 mm, lawns and the area of interest at 2 mm,
  markers at 4 mm. The numbers (area of interest, markers, mounts) are in scenes/README.md.
  Sites: cam_mount_1 .. cam_mount_3 (rooftop camera mounts, +x looking down into the courtyard), door_1 .. door_4,
  spawn. Cameras cam_1 .. cam_3 at the mounts. Geoms a program reads: area_of_interest, marker_0 .. marker_7,
  bench_1 .. bench_3 (seats).
-->
<mujoco model="courtyard1">
  <!-- No top-level defaults: a robot attached with dm_control.mjcf inherits nothing from the scene. -->
  <default>
    <default class="static">
      <!-- collidable, group 0: what the occupancy grid rasterises -->
      <geom group="0"/>
    </default>
    <default class="decor">
      <!-- ground patches, markers, crowns, lamp heads, doors: visible, never collide, not obstacles -->
      <geom group="1" contype="0" conaffinity="0"/>
    </default>
    <default class="marker">
      <site group="5" type="sphere" size="0.01" rgba="0 0 0 0"/>
    </default>
  </default>

  <asset>
    <texture name="paving" type="2d" file="textures/paving.png"/>
    <texture name="grass" type="2d" file="textures/grass.png"/>
    <texture name="brick_paving" type="2d" file="textures/brick_paving.png"/>
    <texture name="setts" type="2d" file="textures/setts.png"/>
    <texture name="gravel" type="2d" file="textures/gravel.png"/>
    <texture name="ground_marker" type="cube" file="textures/ground_marker.png"/>
    <texture name="facade_plaster" type="cube" file="textures/facade_plaster.png"/>
    <texture name="facade_brick" type="cube" file="textures/facade_brick.png"/>
    <texture name="concrete" type="cube" file="textures/concrete.png"/>
    <texture name="wood" type="cube" file="textures/wood.png"/>
    <texture name="metal" type="cube" file="textures/metal.png"/>
    <texture name="plant" type="cube" file="textures/plant.png"/>
    <texture name="bark" type="cube" file="textures/bark.png"/>
    <texture name="door" type="cube" file="textures/door.png"/>
    <!-- Ground materials have no specular term, so that their brightness is exactly the lights' diffuse sum (the
         lighting step of sim/lighting.py scales it predictably). texrepeat is per metre (texuniform). -->
    <material name="paving" texture="paving" rgba="0.95 0.94 0.9 1" specular="0" shininess="0" texrepeat="0.416667 0.416667" texuniform="true"/>
    <material name="lawn" texture="grass" rgba="1 1 1 1" specular="0" shininess="0" texrepeat="1 1" texuniform="true"/>
    <material name="path_brick" texture="brick_paving" rgba="1 1 1 1" specular="0" shininess="0" texrepeat="1.25 1.25" texuniform="true"/>
    <material name="path_gravel" texture="gravel" rgba="0.95 0.87 0.72 1" specular="0" shininess="0" texrepeat="1 1" texuniform="true"/>
    <material name="aoi_setts" texture="setts" rgba="0.55 0.6 0.72 1" specular="0" shininess="0" texrepeat="1 1" texuniform="true"/>
    <material name="marker" texture="ground_marker" rgba="1 1 1 1" specular="0" shininess="0"/>
    <material name="facade_a" texture="facade_plaster" rgba="1 1 1 1" specular="0.05" shininess="0.1"/>
    <material name="facade_b" texture="facade_brick" rgba="1 1 1 1" specular="0.05" shininess="0.1"/>
    <material name="roof" texture="concrete" rgba="0.6 0.6 0.62 1" specular="0.05" shininess="0.1"/>
    <material name="door" texture="door" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="bench_wood" texture="wood" rgba="0.85 0.7 0.55 1" specular="0.1" shininess="0.1"/>
    <material name="bench_leg" texture="concrete" rgba="0.75 0.75 0.75 1" specular="0.05" shininess="0.1"/>
    <material name="lamp_post" texture="metal" rgba="0.25 0.27 0.3 1" specular="0.2" shininess="0.2"/>
    <material name="lamp_head" rgba="0.95 0.92 0.75 1" emission="0.8" specular="0.2" shininess="0.2"/>
    <material name="bark" texture="bark" rgba="0.55 0.42 0.3 1" specular="0.05" shininess="0.1"/>
    <material name="foliage" texture="plant" rgba="0.85 1 0.85 1" specular="0.05" shininess="0.1"/>
  </asset>

  <worldbody>
    <!-- Daylight: a slanted sun and two weak sky lights, all directional (the scene's lighting does not depend on
         the camera or on tessellation); castshadow left unset (sim/visual.py turns shadows off). `sun` is the light
         a lighting step (sim/lighting.py) dims or brightens: a cloud passing. -->
    <light name="sun" directional="true" pos="0 0 20" dir="0.5 0.35 -1" diffuse="0.5 0.49 0.46" specular="0.05 0.05 0.05"/>
    <light name="sky_1" directional="true" pos="0 0 20" dir="-0.4 0.2 -1" diffuse="0.14 0.15 0.17" specular="0 0 0"/>
    <light name="sky_2" directional="true" pos="0 0 20" dir="0.1 -0.5 -1" diffuse="0.14 0.15 0.17" specular="0 0 0"/>
    <!-- floor: z = 0, exactly the courtyard, paved in 0.6 m slabs -->
    <geom name="floor" class="static" type="plane" pos="0 0 0" size="10 7.5 0.1" material="paving"/>
    <!-- wings: 5 m bays of 3 m storeys; each face shows its facade once (cube mapping), local -y faces the courtyard -->
    <geom name="wall_n_0_0" class="static" type="box" pos="-7.725 7.65 1.5" size="2.575 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_0_1" class="static" type="box" pos="-7.725 7.65 4.5" size="2.575 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_0_2" class="static" type="box" pos="-7.725 7.65 7.5" size="2.575 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_1_0" class="static" type="box" pos="-2.575 7.65 1.5" size="2.575 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_1_1" class="static" type="box" pos="-2.575 7.65 4.5" size="2.575 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_1_2" class="static" type="box" pos="-2.575 7.65 7.5" size="2.575 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_2_0" class="static" type="box" pos="2.575 7.65 1.5" size="2.575 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_2_1" class="static" type="box" pos="2.575 7.65 4.5" size="2.575 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_2_2" class="static" type="box" pos="2.575 7.65 7.5" size="2.575 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_3_0" class="static" type="box" pos="7.725 7.65 1.5" size="2.575 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_3_1" class="static" type="box" pos="7.725 7.65 4.5" size="2.575 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_3_2" class="static" type="box" pos="7.725 7.65 7.5" size="2.575 0.15 1.5" material="facade_a"/>
    <geom name="wall_s_0_0" class="static" type="box" pos="-7.5 -7.65 1.5" size="2.5 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_0_1" class="static" type="box" pos="-7.5 -7.65 4.5" size="2.5 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_1_0" class="static" type="box" pos="-2.5 -7.65 1.5" size="2.5 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_1_1" class="static" type="box" pos="-2.5 -7.65 4.5" size="2.5 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_2_0" class="static" type="box" pos="2.5 -7.65 1.5" size="2.5 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_2_1" class="static" type="box" pos="2.5 -7.65 4.5" size="2.5 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_3_0" class="static" type="box" pos="7.5 -7.65 1.5" size="2.5 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_3_1" class="static" type="box" pos="7.5 -7.65 4.5" size="2.5 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_w_0_0" class="static" type="box" pos="-10.15 -5 1.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_0_1" class="static" type="box" pos="-10.15 -5 4.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_0_2" class="static" type="box" pos="-10.15 -5 7.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_1_0" class="static" type="box" pos="-10.15 0 1.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_1_1" class="static" type="box" pos="-10.15 0 4.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_1_2" class="static" type="box" pos="-10.15 0 7.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_2_0" class="static" type="box" pos="-10.15 5 1.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_2_1" class="static" type="box" pos="-10.15 5 4.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_2_2" class="static" type="box" pos="-10.15 5 7.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_we_0_2" class="static" type="box" pos="-10.15 -10.5 7.5" size="3 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_e_0_0" class="static" type="box" pos="10.15 -5 1.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="wall_e_0_1" class="static" type="box" pos="10.15 -5 4.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="wall_e_0_2" class="static" type="box" pos="10.15 -5 7.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="wall_e_1_0" class="static" type="box" pos="10.15 0 1.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="wall_e_1_1" class="static" type="box" pos="10.15 0 4.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="wall_e_1_2" class="static" type="box" pos="10.15 0 7.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="wall_e_2_0" class="static" type="box" pos="10.15 5 1.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="wall_e_2_1" class="static" type="box" pos="10.15 5 4.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="wall_e_2_2" class="static" type="box" pos="10.15 5 7.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="wall_ee_0_2" class="static" type="box" pos="10.15 -10.5 7.5" size="3 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <!-- flat roofs behind the facades -->
    <geom name="roof_n" class="static" type="box" pos="0 10.65 8.85" size="10.3 2.85 0.15" material="roof"/>
    <geom name="roof_s" class="static" type="box" pos="0 -10.65 5.85" size="10 2.85 0.15" material="roof"/>
    <geom name="roof_w" class="static" type="box" pos="-13.15 0 8.85" size="2.85 13.5 0.15" material="roof"/>
    <geom name="roof_e" class="static" type="box" pos="13.15 0 8.85" size="2.85 13.5 0.15" material="roof"/>
    <!-- doors on the ground storey; a site 0.6 m in front of each, facing into the courtyard -->
    <geom name="door_1" class="decor" type="box" pos="-5 7.48 1.05" size="0.55 0.02 1.05" material="door"/>
    <site name="door_1" class="marker" pos="-5 6.9 0" euler="0 0 -90"/>
    <geom name="door_2" class="decor" type="box" pos="5 -7.48 1.05" size="0.55 0.02 1.05" euler="0 0 180" material="door"/>
    <site name="door_2" class="marker" pos="5 -6.9 0" euler="0 0 90"/>
    <geom name="door_3" class="decor" type="box" pos="-9.98 -2.5 1.05" size="0.55 0.02 1.05" euler="0 0 90" material="door"/>
    <site name="door_3" class="marker" pos="-9.4 -2.5 0" euler="0 0 0"/>
    <geom name="door_4" class="decor" type="box" pos="9.98 2.5 1.05" size="0.55 0.02 1.05" euler="0 0 -90" material="door"/>
    <site name="door_4" class="marker" pos="9.4 2.5 0" euler="0 0 180"/>
    <!-- paths (brick) and lawns; the crossing is one piece of the east-west path -->
    <geom name="path_ew" class="decor" type="box" pos="0 0 0.00075" size="10 0.75 0.00075" material="path_brick"/>
    <geom name="path_ns_s" class="decor" type="box" pos="0 -4.125 0.00075" size="0.75 3.375 0.00075" material="path_brick"/>
    <geom name="path_ns_n" class="decor" type="box" pos="0 4.125 0.00075" size="0.75 3.375 0.00075" material="path_brick"/>
    <geom name="lawn_nw" class="decor" type="box" pos="-5.375 4.125 0.001" size="3.625 2.375 0.001" material="lawn"/>
    <geom name="lawn_se" class="decor" type="box" pos="5.375 -4.125 0.001" size="3.625 2.375 0.001" material="lawn"/>
    <!-- the area of interest (paper 002, 3.2.3): x in [3, 8], y in [2, 6] -->
    <geom name="area_of_interest" class="decor" type="box" pos="5.5 4 0.001" size="2.5 2 0.001" material="aoi_setts"/>
    <!-- trees: trunk (static), crown 2.6 - 5.4 m up (decor: it hides what is under it from above) -->
    <geom name="tree_1_trunk" class="static" type="cylinder" pos="-6 4.2 1.4" size="0.15 1.4" material="bark"/>
    <geom name="tree_1_crown" class="decor" type="ellipsoid" pos="-6 4.2 4" size="1.8 1.8 1.4" material="foliage"/>
    <geom name="tree_2_trunk" class="static" type="cylinder" pos="6 -4.2 1.4" size="0.15 1.4" material="bark"/>
    <geom name="tree_2_crown" class="decor" type="ellipsoid" pos="6 -4.2 4" size="1.8 1.8 1.4" material="foliage"/>
    <geom name="tree_3_trunk" class="static" type="cylinder" pos="-8.3 -5.6 1.4" size="0.15 1.4" material="bark"/>
    <geom name="tree_3_crown" class="decor" type="ellipsoid" pos="-8.3 -5.6 4" size="1.8 1.8 1.4" material="foliage"/>
    <!-- lamps: 4 m posts -->
    <geom name="lamp_1_post" class="static" type="cylinder" pos="-1.3 1.3 2" size="0.06 2" material="lamp_post"/>
    <geom name="lamp_1_head" class="decor" type="box" pos="-1.3 1.3 4.12" size="0.16 0.16 0.12" material="lamp_head"/>
    <geom name="lamp_2_post" class="static" type="cylinder" pos="1.3 -1.3 2" size="0.06 2" material="lamp_post"/>
    <geom name="lamp_2_head" class="decor" type="box" pos="1.3 -1.3 4.12" size="0.16 0.16 0.12" material="lamp_head"/>
    <geom name="lamp_3_post" class="static" type="cylinder" pos="-8 -1.3 2" size="0.06 2" material="lamp_post"/>
    <geom name="lamp_3_head" class="decor" type="box" pos="-8 -1.3 4.12" size="0.16 0.16 0.12" material="lamp_head"/>
    <geom name="lamp_4_post" class="static" type="cylinder" pos="8.5 1.3 2" size="0.06 2" material="lamp_post"/>
    <geom name="lamp_4_head" class="decor" type="box" pos="8.5 1.3 4.12" size="0.16 0.16 0.12" material="lamp_head"/>
    <!-- benches: seat top 0.45 m, 2.0 x 0.5 m -->
    <geom name="bench_1" class="static" type="box" pos="-4.5 -1.6 0.42" size="1 0.25 0.03" material="bench_wood"/>
    <geom name="bench_1_leg_0" class="static" type="box" pos="-5.3 -1.6 0.195" size="0.06 0.22 0.195" material="bench_leg"/>
    <geom name="bench_1_leg_1" class="static" type="box" pos="-3.7 -1.6 0.195" size="0.06 0.22 0.195" material="bench_leg"/>
    <geom name="bench_2" class="static" type="box" pos="4.5 1.3 0.42" size="1 0.25 0.03" material="bench_wood"/>
    <geom name="bench_2_leg_0" class="static" type="box" pos="3.7 1.3 0.195" size="0.06 0.22 0.195" material="bench_leg"/>
    <geom name="bench_2_leg_1" class="static" type="box" pos="5.3 1.3 0.195" size="0.06 0.22 0.195" material="bench_leg"/>
    <geom name="bench_3" class="static" type="box" pos="-1.6 -4.5 0.42" size="1 0.25 0.03" euler="0 0 90" material="bench_wood"/>
    <geom name="bench_3_leg_0" class="static" type="box" pos="-1.6 -5.3 0.195" size="0.06 0.22 0.195" euler="0 0 90" material="bench_leg"/>
    <geom name="bench_3_leg_1" class="static" type="box" pos="-1.6 -3.7 0.195" size="0.06 0.22 0.195" euler="0 0 90" material="bench_leg"/>
    <!-- calibration markers (paper 002, 3.2.1): 0.6 m squares, a 2 x 2 checker whose centre is the point -->
    <geom name="marker_0" class="decor" type="box" pos="-3.2 -3 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_1" class="decor" type="box" pos="0 -1 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_2" class="decor" type="box" pos="4 -2.8 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_3" class="decor" type="box" pos="3.8 0 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_4" class="decor" type="box" pos="-5 1 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_5" class="decor" type="box" pos="1.3 1.8 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_6" class="decor" type="box" pos="-0.9 3.6 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_7" class="decor" type="box" pos="-3.5 5.5 0.002" size="0.3 0.3 0.002" material="marker"/>
    <!-- rooftop camera mounts -->
    <site name="cam_mount_1" class="marker" pos="0 -7.2 6.5" xyaxes="0 0.764139 -0.645052 -1 0 0"/>
    <camera name="cam_1" pos="0 -7.2 6.5" xyaxes="1 0 0 0 0.645052 0.764139" fovy="50"/>
    <site name="cam_mount_2" class="marker" pos="4 7.2 9.5" xyaxes="-0.361844 -0.629609 -0.687504 0.867014 -0.498284 0"/>
    <camera name="cam_2" pos="4 7.2 9.5" xyaxes="-0.867014 0.498284 0 -0.342572 -0.596075 0.726181" fovy="50"/>
    <site name="cam_mount_3" class="marker" pos="-9.7 -4 9.5" xyaxes="0.729151 0.292962 -0.618476 -0.372819 0.927904 0"/>
    <camera name="cam_3" pos="-9.7 -4 9.5" xyaxes="0.372819 -0.927904 0 0.573886 0.230579 0.785804" fovy="50"/>
    <!-- a robot's spawn (placement experiments) -->
    <site name="spawn" class="marker" pos="-6 -3 0" euler="0 0 30"/>
  </worldbody>
</mujoco>
