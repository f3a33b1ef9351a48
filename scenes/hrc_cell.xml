<?xml version="1.0" encoding="utf-8"?>
<!--
  rigbench HRC cell (paper 001): a 4 x 4 m fenced manufacturing cell with a work table, two static robot arms
  (primitives), coloured bricks with high-contrast fiducial marks, a foam ball ("ball"), a green box
  ("green_box") and the identification target ("target_brick": a 0.6 x 0.3 x 0.18 m parts crate in the bricks'
  livery, on the table; template image textures/target_brick_template.png, its top face), all
  three free bodies; four fixed cameras cam_1 .. cam_4 look at the table.
  Sites: spawn, person_start, table_centre.
-->
<mujoco model="hrc_cell">
  <!-- No top-level defaults: a robot attached with dm_control.mjcf inherits nothing from the scene. -->
  <default>
    <default class="static">
      <!-- collidable, group 0: what the occupancy grid rasterises -->
      <geom group="0"/>
    </default>
    <default class="decor">
      <!-- thin decoration (posters, paintings, boards): visible, never collides, not an obstacle -->
      <geom group="1" contype="0" conaffinity="0"/>
    </default>
    <default class="ceiling">
      <!-- group 2 so a viewer can hide it for a top-down look; never collides -->
      <geom group="2" contype="0" conaffinity="0"/>
    </default>
    <default class="marker">
      <site group="5" type="sphere" size="0.01" rgba="0 0 0 0"/>
    </default>
  </default>

  <asset>
    <texture name="cell_wall" type="cube" file="textures/cell_wall.png"/>
    <texture name="metal" type="cube" file="textures/metal.png"/>
    <texture name="worktable" type="cube" file="textures/worktable.png"/>
    <texture name="brick_red" type="cube" file="textures/brick_red.png"/>
    <texture name="brick_blue" type="cube" file="textures/brick_blue.png"/>
    <texture name="brick_yellow" type="cube" file="textures/brick_yellow.png"/>
    <texture name="target_brick" type="cube" file="textures/target_brick.png"/>
    <texture name="green_box" type="cube" file="textures/green_box.png"/>
    <texture name="foam" type="cube" file="textures/foam.png"/>
    <texture name="rack" type="cube" file="textures/rack.png"/>
    <texture name="cabinet" type="cube" file="textures/cabinet.png"/>
    <texture name="poster_2" type="cube" file="textures/poster_2.png"/>
    <texture name="poster_5" type="cube" file="textures/poster_5.png"/>
    <texture name="floor_tiles" type="2d" file="textures/floor_tiles.png"/>
    <material name="floor" texture="floor_tiles" rgba="0.75 0.78 0.8 1" specular="0.1" shininess="0.1" texrepeat="0.5 0.5" texuniform="true"/>
    <material name="cell_wall" texture="cell_wall" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="table_top" texture="worktable" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="metal" texture="metal" rgba="0.6 0.62 0.66 1" specular="0.3" shininess="0.1"/>
    <material name="arm_orange" texture="metal" rgba="1 0.55 0.15 1" specular="0.3" shininess="0.1"/>
    <material name="arm_blue" texture="metal" rgba="0.3 0.5 1 1" specular="0.3" shininess="0.1"/>
    <material name="arm_joint" texture="metal" rgba="0.25 0.25 0.28 1" specular="0.1" shininess="0.1"/>
    <material name="brick_red" texture="brick_red" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="brick_blue" texture="brick_blue" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="brick_yellow" texture="brick_yellow" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="target_brick" texture="target_brick" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="green_box" texture="green_box" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="rack" texture="rack" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="cabinet" texture="cabinet" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_2" texture="poster_2" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_5" texture="poster_5" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="ball" texture="foam" rgba="1 1 1 1" specular="0" shininess="0.1"/>
  </asset>

  <worldbody>
    <!-- Slanted directional lights; castshadow left unset (sim/visual.py turns shadows off). -->
    <light name="sun_1" directional="true" pos="0 0 5" dir="0.45 0.3 -1" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <light name="sun_2" directional="true" pos="0 0 5" dir="-0.5 0.25 -0.8" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <light name="sun_3" directional="true" pos="0 0 5" dir="0.1 -0.6 -0.9" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <!-- floor: z = 0; the cell is x, y in [-2, 2], fenced -->
    <geom name="floor" class="static" type="plane" pos="0 0 0" size="2 2 0.1" material="floor"/>
    <!-- fence panels: 2 m segments (textured safety panels) -->
    <geom name="fence_n_0" class="static" type="box" pos="-1.05 2.05 1.1" size="1.05 0.05 1.1" material="cell_wall"/>
    <geom name="fence_n_1" class="static" type="box" pos="1.05 2.05 1.1" size="1.05 0.05 1.1" material="cell_wall"/>
    <geom name="fence_s_0" class="static" type="box" pos="-1.05 -2.05 1.1" size="1.05 0.05 1.1" euler="0 0 180" material="cell_wall"/>
    <geom name="fence_s_1" class="static" type="box" pos="1.05 -2.05 1.1" size="1.05 0.05 1.1" euler="0 0 180" material="cell_wall"/>
    <geom name="fence_w_0" class="static" type="box" pos="-2.05 -1 1.1" size="1 0.05 1.1" euler="0 0 90" material="cell_wall"/>
    <geom name="fence_w_1" class="static" type="box" pos="-2.05 1 1.1" size="1 0.05 1.1" euler="0 0 90" material="cell_wall"/>
    <geom name="fence_e_0" class="static" type="box" pos="2.05 -1 1.1" size="1 0.05 1.1" euler="0 0 -90" material="cell_wall"/>
    <geom name="fence_e_1" class="static" type="box" pos="2.05 1 1.1" size="1 0.05 1.1" euler="0 0 -90" material="cell_wall"/>
    <!-- work table: 1.6 x 0.9 m, top at 0.80 m -->
    <geom name="table_top" class="static" type="box" pos="0 0 0.78" size="0.8 0.45 0.02" material="table_top"/>
    <geom name="table_leg_0" class="static" type="box" pos="-0.74 -0.39 0.38" size="0.03 0.03 0.38" material="metal"/>
    <geom name="table_leg_1" class="static" type="box" pos="0.74 -0.39 0.38" size="0.03 0.03 0.38" material="metal"/>
    <geom name="table_leg_2" class="static" type="box" pos="-0.74 0.39 0.38" size="0.03 0.03 0.38" material="metal"/>
    <geom name="table_leg_3" class="static" type="box" pos="0.74 0.39 0.38" size="0.03 0.03 0.38" material="metal"/>
    <!-- two static robot arms on the table's short ends (primitives) -->
    <geom name="arm_1_base" class="static" type="cylinder" pos="-0.68 0.25 0.85" size="0.09 0.05" material="arm_orange"/>
    <geom name="arm_1_link_0" class="static" type="capsule" fromto="-0.68 0.25 0.9 -0.68 0.25 1.25" size="0.06" material="arm_orange"/>
    <geom name="arm_1_link_1" class="static" type="capsule" fromto="-0.68 0.25 1.25 -0.3981 0.1474 1.45" size="0.05" material="arm_orange"/>
    <geom name="arm_1_link_2" class="static" type="capsule" fromto="-0.3981 0.1474 1.45 -0.1632 0.0619 1.25" size="0.04" material="arm_orange"/>
    <geom name="arm_1_link_3" class="static" type="capsule" fromto="-0.1632 0.0619 1.25 -0.1162 0.0448 1.1" size="0.03" material="arm_orange"/>
    <geom name="arm_1_joint_1" class="static" type="sphere" pos="-0.68 0.25 1.25" size="0.072" material="arm_joint"/>
    <geom name="arm_1_joint_2" class="static" type="sphere" pos="-0.3981 0.1474 1.45" size="0.062" material="arm_joint"/>
    <geom name="arm_1_joint_3" class="static" type="sphere" pos="-0.1632 0.0619 1.25" size="0.052" material="arm_joint"/>
    <geom name="arm_1_gripper" class="static" type="box" pos="-0.1162 0.0448 1.07" size="0.05 0.015 0.03" euler="0 0 -20" material="arm_joint"/>
    <geom name="arm_2_base" class="static" type="cylinder" pos="0.68 -0.25 0.85" size="0.09 0.05" material="arm_blue"/>
    <geom name="arm_2_link_0" class="static" type="capsule" fromto="0.68 -0.25 0.9 0.68 -0.25 1.25" size="0.06" material="arm_blue"/>
    <geom name="arm_2_link_1" class="static" type="capsule" fromto="0.68 -0.25 1.25 0.3981 -0.1474 1.45" size="0.05" material="arm_blue"/>
    <geom name="arm_2_link_2" class="static" type="capsule" fromto="0.3981 -0.1474 1.45 0.1632 -0.0619 1.25" size="0.04" material="arm_blue"/>
    <geom name="arm_2_link_3" class="static" type="capsule" fromto="0.1632 -0.0619 1.25 0.1162 -0.0448 1.1" size="0.03" material="arm_blue"/>
    <geom name="arm_2_joint_1" class="static" type="sphere" pos="0.68 -0.25 1.25" size="0.072" material="arm_joint"/>
    <geom name="arm_2_joint_2" class="static" type="sphere" pos="0.3981 -0.1474 1.45" size="0.062" material="arm_joint"/>
    <geom name="arm_2_joint_3" class="static" type="sphere" pos="0.1632 -0.0619 1.25" size="0.052" material="arm_joint"/>
    <geom name="arm_2_gripper" class="static" type="box" pos="0.1162 -0.0448 1.07" size="0.05 0.015 0.03" euler="0 0 160" material="arm_joint"/>
    <!-- coloured bricks with fiducial marks (static), 0.20 x 0.10 x 0.06 m -->
    <geom name="brick_0" class="static" type="box" pos="-0.45 -0.3 0.83" size="0.1 0.05 0.03" material="brick_red"/>
    <geom name="brick_1" class="static" type="box" pos="-0.5 -0.05 0.83" size="0.1 0.05 0.03" euler="0 0 15" material="brick_blue"/>
    <geom name="brick_2" class="static" type="box" pos="0.25 0.2 0.83" size="0.1 0.05 0.03" euler="0 0 -30" material="brick_yellow"/>
    <geom name="brick_3" class="static" type="box" pos="0.1 0.3 0.83" size="0.1 0.05 0.03" euler="0 0 90" material="brick_red"/>
    <geom name="brick_4" class="static" type="box" pos="-0.35 0.12 0.83" size="0.1 0.05 0.03" euler="0 0 40" material="brick_blue"/>
    <geom name="brick_5" class="static" type="box" pos="0.45 0.05 0.83" size="0.1 0.05 0.03" material="brick_yellow"/>
    <geom name="brick_6" class="static" type="box" pos="0.45 0.05 0.89" size="0.1 0.05 0.03" euler="0 0 10" material="brick_red"/>
    <!-- side furniture: a parts rack and a cabinet inside the fence -->
    <geom name="parts_rack" class="static" type="box" pos="1.8 0 0.8" size="0.4 0.2 0.8" euler="0 0 -90" material="rack"/>
    <geom name="cabinet_cell" class="static" type="box" pos="-1.7 -1.3 0.6" size="0.29 0.25 0.6" euler="0 0 90" material="cabinet"/>
    <geom name="poster_n" class="decor" type="box" pos="-0.8 1.994 1.4" size="0.3 0.005 0.4" material="poster_2"/>
    <geom name="poster_w" class="decor" type="box" pos="-1.994 0.9 1.4" size="0.3 0.005 0.4" euler="0 0 90" material="poster_5"/>
    <!-- movable objects (free bodies, so a person script can move them) -->
    <body name="ball" pos="0.05 0.05 0.86">
      <freejoint name="ball_free"/>
      <geom name="ball_geom" class="static" type="sphere" pos="0 0 0" size="0.06" material="ball" density="40"/>
    </body>
    <body name="green_box" pos="-0.15 0.05 0.84" euler="0 0 20">
      <freejoint name="green_box_free"/>
      <geom name="green_box_geom" class="static" type="box" pos="0 0 0" size="0.075 0.05 0.04" material="green_box" density="300"/>
    </body>
    <!-- The target is crate-sized: a brick of 0.2 m covers about 20 px of these 320 x 240 cameras, too few for SIFT to
         match its template at all (measured: about one ratio-test match per frame, whatever the camera). -->
    <body name="target_brick" pos="0.05 -0.22 0.89" euler="0 0 0">
      <freejoint name="target_brick_free"/>
      <geom name="target_brick_geom" class="static" type="box" pos="0 0 0" size="0.3 0.15 0.09" material="target_brick" density="600"/>
    </body>
    <!-- four fixed surveillance cameras around the cell, 2.0 - 2.4 m high, looking at the table (fovy 50) -->
    <camera name="cam_1" pos="1.8 -1.8 2.3" xyaxes="0.7071 0.7071 0 -0.359 0.359 0.8615" fovy="50"/>
    <camera name="cam_2" pos="1.8 1.8 2.1" xyaxes="-0.7071 0.7071 0 -0.3216 -0.3216 0.8906" fovy="50"/>
    <camera name="cam_3" pos="-1.8 1.8 2.4" xyaxes="-0.7071 -0.7071 0 0.3763 -0.3763 0.8466" fovy="50"/>
    <camera name="cam_4" pos="-1.8 -1.8 2" xyaxes="0.7071 -0.7071 0 0.3015 0.3015 0.9045" fovy="50"/>
    <!-- named sites: a robot spawn pose beside the table, a person's start, the table centre -->
    <site name="spawn" class="marker" pos="0 -1.4 0" euler="0 0 90"/>
    <site name="person_start" class="marker" pos="1.3 -1.4 0"/>
    <site name="table_centre" class="marker" pos="0 0 0.8"/>
  </worldbody>
</mujoco>
