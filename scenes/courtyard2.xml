<?xml version="1.0" encoding="utf-8"?>
<!--
  rigbench courtyard 2 (paper 002, 3.3.1.2 "Second courtyard", Figs. 10 - 15, and the dual camera of section 6): a
  25 x 20 m paved courtyard (x in [-12.5, 12.5], y in [-10, 10], inner facade faces) between a 12 m north wing, a 9 m
  south wing and 6 m west and east wings. A round brick plaza (radius 4 m) with a lawn and a tree at its centre;
  gravel paths from the four corners to the plaza; a gravel bench area in the west with three benches, and a fourth
  bench south of the plaza (seat tops 0.45 m); the area of interest, dark granite setts, along the north wing (the top
  of the south cameras' image, as in sequence 4); lawns east and south; trees on the east lawn and in the
  north-west and south-east corners; five lamps.
  Ground patches are decor boxes and discs on the floor plane: paths top at 1.5 mm, plaza, lawns and the area of
  interest at 2 mm, the plaza's lawn at 3 mm, markers at 4 mm. The numbers are in scenes/README.md.
  Sites: cam_mount_1 .. cam_mount_3 and cam_mount_ptz (beside cam_mount_1, the same view: the wide + PTZ pair),
  door_1 .. door_4, spawn. Cameras cam_1 .. cam_3 at the mounts. Geoms a program reads: area_of_interest,
  marker_0 .. marker_7, bench_1 .. bench_4 (seats).
-->
<mujoco model="courtyard2">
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
    <geom name="floor" class="static" type="plane" pos="0 0 0" size="12.5 10 0.1" material="paving"/>
    <!-- wings: bays of about 5 m, 3 m storeys; local -y faces the courtyard. The north and south wings run on over the lower west and east wings' roofs -->
    <geom name="wall_n_0_0" class="static" type="box" pos="-15.8571 10.15 1.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_0_1" class="static" type="box" pos="-15.8571 10.15 4.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_0_2" class="static" type="box" pos="-15.8571 10.15 7.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_0_3" class="static" type="box" pos="-15.8571 10.15 10.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_1_0" class="static" type="box" pos="-10.5714 10.15 1.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_1_1" class="static" type="box" pos="-10.5714 10.15 4.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_1_2" class="static" type="box" pos="-10.5714 10.15 7.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_1_3" class="static" type="box" pos="-10.5714 10.15 10.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_2_0" class="static" type="box" pos="-5.28571 10.15 1.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_2_1" class="static" type="box" pos="-5.28571 10.15 4.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_2_2" class="static" type="box" pos="-5.28571 10.15 7.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_2_3" class="static" type="box" pos="-5.28571 10.15 10.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_3_0" class="static" type="box" pos="0 10.15 1.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_3_1" class="static" type="box" pos="0 10.15 4.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_3_2" class="static" type="box" pos="0 10.15 7.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_3_3" class="static" type="box" pos="0 10.15 10.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_4_0" class="static" type="box" pos="5.28571 10.15 1.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_4_1" class="static" type="box" pos="5.28571 10.15 4.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_4_2" class="static" type="box" pos="5.28571 10.15 7.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_4_3" class="static" type="box" pos="5.28571 10.15 10.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_5_0" class="static" type="box" pos="10.5714 10.15 1.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_5_1" class="static" type="box" pos="10.5714 10.15 4.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_5_2" class="static" type="box" pos="10.5714 10.15 7.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_5_3" class="static" type="box" pos="10.5714 10.15 10.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_6_0" class="static" type="box" pos="15.8571 10.15 1.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_6_1" class="static" type="box" pos="15.8571 10.15 4.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_6_2" class="static" type="box" pos="15.8571 10.15 7.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_n_6_3" class="static" type="box" pos="15.8571 10.15 10.5" size="2.64286 0.15 1.5" material="facade_a"/>
    <geom name="wall_s_0_0" class="static" type="box" pos="-15.8571 -10.15 1.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_0_1" class="static" type="box" pos="-15.8571 -10.15 4.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_0_2" class="static" type="box" pos="-15.8571 -10.15 7.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_1_0" class="static" type="box" pos="-10.5714 -10.15 1.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_1_1" class="static" type="box" pos="-10.5714 -10.15 4.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_1_2" class="static" type="box" pos="-10.5714 -10.15 7.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_2_0" class="static" type="box" pos="-5.28571 -10.15 1.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_2_1" class="static" type="box" pos="-5.28571 -10.15 4.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_2_2" class="static" type="box" pos="-5.28571 -10.15 7.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_3_0" class="static" type="box" pos="0 -10.15 1.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_3_1" class="static" type="box" pos="0 -10.15 4.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_3_2" class="static" type="box" pos="0 -10.15 7.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_4_0" class="static" type="box" pos="5.28571 -10.15 1.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_4_1" class="static" type="box" pos="5.28571 -10.15 4.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_4_2" class="static" type="box" pos="5.28571 -10.15 7.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_5_0" class="static" type="box" pos="10.5714 -10.15 1.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_5_1" class="static" type="box" pos="10.5714 -10.15 4.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_5_2" class="static" type="box" pos="10.5714 -10.15 7.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_6_0" class="static" type="box" pos="15.8571 -10.15 1.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_6_1" class="static" type="box" pos="15.8571 -10.15 4.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_s_6_2" class="static" type="box" pos="15.8571 -10.15 7.5" size="2.64286 0.15 1.5" euler="0 0 180" material="facade_b"/>
    <geom name="wall_w_0_0" class="static" type="box" pos="-12.65 -7.5 1.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_0_1" class="static" type="box" pos="-12.65 -7.5 4.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_1_0" class="static" type="box" pos="-12.65 -2.5 1.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_1_1" class="static" type="box" pos="-12.65 -2.5 4.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_2_0" class="static" type="box" pos="-12.65 2.5 1.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_2_1" class="static" type="box" pos="-12.65 2.5 4.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_3_0" class="static" type="box" pos="-12.65 7.5 1.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_w_3_1" class="static" type="box" pos="-12.65 7.5 4.5" size="2.5 0.15 1.5" euler="0 0 90" material="facade_a"/>
    <geom name="wall_e_0_0" class="static" type="box" pos="12.65 -7.5 1.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_b"/>
    <geom name="wall_e_0_1" class="static" type="box" pos="12.65 -7.5 4.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_b"/>
    <geom name="wall_e_1_0" class="static" type="box" pos="12.65 -2.5 1.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_b"/>
    <geom name="wall_e_1_1" class="static" type="box" pos="12.65 -2.5 4.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_b"/>
    <geom name="wall_e_2_0" class="static" type="box" pos="12.65 2.5 1.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_b"/>
    <geom name="wall_e_2_1" class="static" type="box" pos="12.65 2.5 4.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_b"/>
    <geom name="wall_e_3_0" class="static" type="box" pos="12.65 7.5 1.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_b"/>
    <geom name="wall_e_3_1" class="static" type="box" pos="12.65 7.5 4.5" size="2.5 0.15 1.5" euler="0 0 -90" material="facade_b"/>
    <!-- flat roofs behind the facades -->
    <geom name="roof_n" class="static" type="box" pos="0 13.15 11.85" size="18.5 2.85 0.15" material="roof"/>
    <geom name="roof_s" class="static" type="box" pos="0 -13.15 8.85" size="18.5 2.85 0.15" material="roof"/>
    <geom name="roof_w" class="static" type="box" pos="-15.65 0 5.85" size="2.85 10 0.15" material="roof"/>
    <geom name="roof_e" class="static" type="box" pos="15.65 0 5.85" size="2.85 10 0.15" material="roof"/>
    <!-- taller blocks behind the west and east wings (what a camera sees above their roofs) -->
    <geom name="block_w_0_2" class="static" type="box" pos="-18.65 -7.725 7.5" size="2.575 0.15 1.5" euler="0 0 90" material="facade_b"/>
    <geom name="block_w_0_3" class="static" type="box" pos="-18.65 -7.725 10.5" size="2.575 0.15 1.5" euler="0 0 90" material="facade_b"/>
    <geom name="block_w_1_2" class="static" type="box" pos="-18.65 -2.575 7.5" size="2.575 0.15 1.5" euler="0 0 90" material="facade_b"/>
    <geom name="block_w_1_3" class="static" type="box" pos="-18.65 -2.575 10.5" size="2.575 0.15 1.5" euler="0 0 90" material="facade_b"/>
    <geom name="block_w_2_2" class="static" type="box" pos="-18.65 2.575 7.5" size="2.575 0.15 1.5" euler="0 0 90" material="facade_b"/>
    <geom name="block_w_2_3" class="static" type="box" pos="-18.65 2.575 10.5" size="2.575 0.15 1.5" euler="0 0 90" material="facade_b"/>
    <geom name="block_w_3_2" class="static" type="box" pos="-18.65 7.725 7.5" size="2.575 0.15 1.5" euler="0 0 90" material="facade_b"/>
    <geom name="block_w_3_3" class="static" type="box" pos="-18.65 7.725 10.5" size="2.575 0.15 1.5" euler="0 0 90" material="facade_b"/>
    <geom name="block_e_0_2" class="static" type="box" pos="18.65 -7.725 7.5" size="2.575 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="block_e_0_3" class="static" type="box" pos="18.65 -7.725 10.5" size="2.575 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="block_e_1_2" class="static" type="box" pos="18.65 -2.575 7.5" size="2.575 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="block_e_1_3" class="static" type="box" pos="18.65 -2.575 10.5" size="2.575 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="block_e_2_2" class="static" type="box" pos="18.65 2.575 7.5" size="2.575 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="block_e_2_3" class="static" type="box" pos="18.65 2.575 10.5" size="2.575 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="block_e_3_2" class="static" type="box" pos="18.65 7.725 7.5" size="2.575 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <geom name="block_e_3_3" class="static" type="box" pos="18.65 7.725 10.5" size="2.575 0.15 1.5" euler="0 0 -90" material="facade_a"/>
    <!-- doors on the ground storey; a site 0.6 m in front of each, facing into the courtyard -->
    <geom name="door_1" class="decor" type="box" pos="-7 9.98 1.05" size="0.55 0.02 1.05" material="door"/>
    <site name="door_1" class="marker" pos="-7 9.4 0" euler="0 0 -90"/>
    <geom name="door_2" class="decor" type="box" pos="6 -9.98 1.05" size="0.55 0.02 1.05" euler="0 0 180" material="door"/>
    <site name="door_2" class="marker" pos="6 -9.4 0" euler="0 0 90"/>
    <geom name="door_3" class="decor" type="box" pos="-12.48 6 1.05" size="0.55 0.02 1.05" euler="0 0 90" material="door"/>
    <site name="door_3" class="marker" pos="-11.9 6 0" euler="0 0 0"/>
    <geom name="door_4" class="decor" type="box" pos="12.48 -2 1.05" size="0.55 0.02 1.05" euler="0 0 -90" material="door"/>
    <site name="door_4" class="marker" pos="11.9 -2 0" euler="0 0 180"/>
    <!-- gravel paths from the corners to the plaza (under its edge), the plaza, its lawn -->
    <geom name="path_0" class="decor" type="box" pos="7.57748 6.06198 0.00075" size="6.30391 1 0.00075" euler="0 0 38.6598" material="path_gravel"/>
    <geom name="path_1" class="decor" type="box" pos="-7.57748 6.06198 0.00075" size="6.30391 1 0.00075" euler="0 0 141.34" material="path_gravel"/>
    <geom name="path_2" class="decor" type="box" pos="-7.57748 -6.06198 0.00075" size="6.30391 1 0.00075" euler="0 0 -141.34" material="path_gravel"/>
    <geom name="path_3" class="decor" type="box" pos="7.57748 -6.06198 0.00075" size="6.30391 1 0.00075" euler="0 0 -38.6598" material="path_gravel"/>
    <geom name="plaza" class="decor" type="cylinder" pos="0 0 0.001" size="4 0.001" material="path_brick"/>
    <geom name="plaza_lawn" class="decor" type="cylinder" pos="0 0 0.0015" size="1.6 0.0015" material="lawn"/>
    <!-- the bench area: gravel, x in [-11.5, -6.5], y in [-2.5, 2.5] -->
    <geom name="seating_area" class="decor" type="box" pos="-9 0 0.001" size="2.5 2.5 0.001" material="path_gravel"/>
    <geom name="lawn_e" class="decor" type="box" pos="9.5 0 0.001" size="2 3.5 0.001" material="lawn"/>
    <geom name="lawn_s" class="decor" type="box" pos="0 -7.3 0.001" size="4 1.7 0.001" material="lawn"/>
    <!-- the area of interest (paper 002, 3.2.3): x in [-4, 4], y in [6, 9] -->
    <geom name="area_of_interest" class="decor" type="box" pos="0 7.5 0.001" size="4 1.5 0.001" material="aoi_setts"/>
    <!-- trees: trunk (static), crown (decor) -->
    <geom name="tree_1_trunk" class="static" type="cylinder" pos="0 0 1.5" size="0.15 1.5" material="bark"/>
    <geom name="tree_1_crown" class="decor" type="ellipsoid" pos="0 0 4.2" size="1.8 1.8 1.4" material="foliage"/>
    <geom name="tree_2_trunk" class="static" type="cylinder" pos="9.8 2.2 1.4" size="0.15 1.4" material="bark"/>
    <geom name="tree_2_crown" class="decor" type="ellipsoid" pos="9.8 2.2 4" size="1.8 1.8 1.4" material="foliage"/>
    <geom name="tree_3_trunk" class="static" type="cylinder" pos="10.3 -7.8 1.4" size="0.15 1.4" material="bark"/>
    <geom name="tree_3_crown" class="decor" type="ellipsoid" pos="10.3 -7.8 4" size="1.8 1.8 1.4" material="foliage"/>
    <geom name="tree_4_trunk" class="static" type="cylinder" pos="-10.8 7.6 1.4" size="0.15 1.4" material="bark"/>
    <geom name="tree_4_crown" class="decor" type="ellipsoid" pos="-10.8 7.6 4" size="1.8 1.8 1.4" material="foliage"/>
    <!-- lamps: 4 m posts -->
    <geom name="lamp_1_post" class="static" type="cylinder" pos="4.6 0 2" size="0.06 2" material="lamp_post"/>
    <geom name="lamp_1_head" class="decor" type="box" pos="4.6 0 4.12" size="0.16 0.16 0.12" material="lamp_head"/>
    <geom name="lamp_2_post" class="static" type="cylinder" pos="0 4.6 2" size="0.06 2" material="lamp_post"/>
    <geom name="lamp_2_head" class="decor" type="box" pos="0 4.6 4.12" size="0.16 0.16 0.12" material="lamp_head"/>
    <geom name="lamp_3_post" class="static" type="cylinder" pos="-4.6 0 2" size="0.06 2" material="lamp_post"/>
    <geom name="lamp_3_head" class="decor" type="box" pos="-4.6 0 4.12" size="0.16 0.16 0.12" material="lamp_head"/>
    <geom name="lamp_4_post" class="static" type="cylinder" pos="-9 -3 2" size="0.06 2" material="lamp_post"/>
    <geom name="lamp_4_head" class="decor" type="box" pos="-9 -3 4.12" size="0.16 0.16 0.12" material="lamp_head"/>
    <geom name="lamp_5_post" class="static" type="cylinder" pos="5 -6.5 2" size="0.06 2" material="lamp_post"/>
    <geom name="lamp_5_head" class="decor" type="box" pos="5 -6.5 4.12" size="0.16 0.16 0.12" material="lamp_head"/>
    <!-- benches: seat top 0.45 m, 2.0 x 0.5 m; 1 - 3 in the bench area, 4 south of the plaza -->
    <geom name="bench_1" class="static" type="box" pos="-10.9 0 0.42" size="1 0.25 0.03" euler="0 0 90" material="bench_wood"/>
    <geom name="bench_1_leg_0" class="static" type="box" pos="-10.9 -0.8 0.195" size="0.06 0.22 0.195" euler="0 0 90" material="bench_leg"/>
    <geom name="bench_1_leg_1" class="static" type="box" pos="-10.9 0.8 0.195" size="0.06 0.22 0.195" euler="0 0 90" material="bench_leg"/>
    <geom name="bench_2" class="static" type="box" pos="-8.4 -1.7 0.42" size="1 0.25 0.03" material="bench_wood"/>
    <geom name="bench_2_leg_0" class="static" type="box" pos="-9.2 -1.7 0.195" size="0.06 0.22 0.195" material="bench_leg"/>
    <geom name="bench_2_leg_1" class="static" type="box" pos="-7.6 -1.7 0.195" size="0.06 0.22 0.195" material="bench_leg"/>
    <geom name="bench_3" class="static" type="box" pos="-8.4 1.7 0.42" size="1 0.25 0.03" material="bench_wood"/>
    <geom name="bench_3_leg_0" class="static" type="box" pos="-9.2 1.7 0.195" size="0.06 0.22 0.195" material="bench_leg"/>
    <geom name="bench_3_leg_1" class="static" type="box" pos="-7.6 1.7 0.195" size="0.06 0.22 0.195" material="bench_leg"/>
    <geom name="bench_4" class="static" type="box" pos="0 -4.75 0.42" size="1 0.25 0.03" material="bench_wood"/>
    <geom name="bench_4_leg_0" class="static" type="box" pos="-0.8 -4.75 0.195" size="0.06 0.22 0.195" material="bench_leg"/>
    <geom name="bench_4_leg_1" class="static" type="box" pos="0.8 -4.75 0.195" size="0.06 0.22 0.195" material="bench_leg"/>
    <!-- calibration markers (paper 002, 3.2.1): 0.6 m squares, a 2 x 2 checker whose centre is the point -->
    <geom name="marker_0" class="decor" type="box" pos="-6.6 -3.1 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_1" class="decor" type="box" pos="-5 -2 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_2" class="decor" type="box" pos="1.8 -4.5 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_3" class="decor" type="box" pos="7.3 1.8 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_4" class="decor" type="box" pos="-2.8 0.5 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_5" class="decor" type="box" pos="-8.2 3 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_6" class="decor" type="box" pos="3.6 3 0.002" size="0.3 0.3 0.002" material="marker"/>
    <geom name="marker_7" class="decor" type="box" pos="-3.9 5.6 0.002" size="0.3 0.3 0.002" material="marker"/>
    <!-- rooftop camera mounts; cam_mount_ptz 0.4 m beside cam_mount_1, looking the same way (section 6, Fig. 30) -->
    <site name="cam_mount_1" class="marker" pos="-3 -9.7 9.5" xyaxes="0.134935 0.755636 -0.640942 -0.984428 0.175791 0"/>
    <camera name="cam_1" pos="-3 -9.7 9.5" xyaxes="0.984428 -0.175791 0 0.112672 0.630961 0.76759" fovy="50"/>
    <site name="cam_mount_2" class="marker" pos="5 9.7 12" xyaxes="-0.285882 -0.668965 -0.686118 0.919551 -0.392971 0"/>
    <camera name="cam_2" pos="5 9.7 12" xyaxes="-0.919551 0.392971 0 -0.269624 -0.63092 0.727491" fovy="50"/>
    <site name="cam_mount_3" class="marker" pos="12.2 -6 6.5" xyaxes="-0.787359 0.451763 -0.419495 -0.497669 -0.867367 0"/>
    <camera name="cam_3" pos="12.2 -6 6.5" xyaxes="0.497669 0.867367 0 -0.363856 0.20877 0.907758" fovy="50"/>
    <site name="cam_mount_ptz" class="marker" pos="-2.6 -9.7 9.5" xyaxes="0.134935 0.755636 -0.640942 -0.984428 0.175791 0"/>
    <!-- a robot's spawn (placement experiments) -->
    <site name="spawn" class="marker" pos="-8 -6 0" euler="0 0 40"/>
  </worldbody>
</mujoco>
