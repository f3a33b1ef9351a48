<?xml version="1.0" encoding="utf-8"?>
<!--
  rigbench office (paper 004): a 10 x 10 m room, 2.7 m walls, 12 identical workstations in three blocks
  (perceptual aliasing), bookcases, filing cabinets, two pillars, plants, a printer and a door, and 0.88 m
  passages between the north/south desk rows and the pillars. Static environment only: the robot is attached
  at the "spawn" site by sim/world.py. Generated layout; textures from scenes/make_textures.py.
  Sites: spawn, loop_00 .. loop_09 (patrol loop, >= 0.35 m clearance for a 0.51 x 0.48 m robot).
-->
<mujoco model="office">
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
    <texture name="wall_diamond" type="cube" file="textures/wall_diamond.png"/>
    <texture name="wall_stripe" type="cube" file="textures/wall_stripe.png"/>
    <texture name="wall_dots" type="cube" file="textures/wall_dots.png"/>
    <texture name="concrete" type="cube" file="textures/concrete.png"/>
    <texture name="wood" type="cube" file="textures/wood.png"/>
    <texture name="books" type="cube" file="textures/books.png"/>
    <texture name="cabinet" type="cube" file="textures/cabinet.png"/>
    <texture name="fabric" type="cube" file="textures/fabric.png"/>
    <texture name="monitor" type="cube" file="textures/monitor.png"/>
    <texture name="plant" type="cube" file="textures/plant.png"/>
    <texture name="metal" type="cube" file="textures/metal.png"/>
    <texture name="door" type="cube" file="textures/door.png"/>
    <texture name="whiteboard" type="cube" file="textures/whiteboard.png"/>
    <texture name="window" type="cube" file="textures/window.png"/>
    <texture name="painting_0" type="cube" file="textures/painting_0.png"/>
    <texture name="painting_1" type="cube" file="textures/painting_1.png"/>
    <texture name="poster_0" type="cube" file="textures/poster_0.png"/>
    <texture name="poster_1" type="cube" file="textures/poster_1.png"/>
    <texture name="poster_2" type="cube" file="textures/poster_2.png"/>
    <texture name="poster_3" type="cube" file="textures/poster_3.png"/>
    <texture name="poster_4" type="cube" file="textures/poster_4.png"/>
    <texture name="poster_5" type="cube" file="textures/poster_5.png"/>
    <texture name="poster_6" type="cube" file="textures/poster_6.png"/>
    <texture name="poster_7" type="cube" file="textures/poster_7.png"/>
    <texture name="floor_tiles" type="2d" file="textures/floor_tiles.png"/>
    <texture name="wood_2d" type="2d" file="textures/wood.png"/>
    <texture name="ceiling" type="2d" file="textures/ceiling.png"/>
    <material name="floor" texture="floor_tiles" rgba="1 1 1 1" specular="0.1" shininess="0.1" texrepeat="0.5 0.5" texuniform="true"/>
    <material name="ceiling" texture="ceiling" rgba="1 1 1 1" specular="0.1" shininess="0.1" texrepeat="0.5 0.5" texuniform="true" emission="0.6"/>
    <material name="wall_a" texture="wall_diamond" rgba="0.95 0.9 0.8 1" specular="0.1" shininess="0.1"/>
    <material name="wall_b" texture="wall_stripe" rgba="0.8 0.9 0.95 1" specular="0.1" shininess="0.1"/>
    <material name="wall_c" texture="wall_dots" rgba="0.9 0.95 0.85 1" specular="0.1" shininess="0.1"/>
    <material name="concrete" texture="concrete" rgba="0.95 0.95 0.95 1" specular="0.1" shininess="0.1"/>
    <material name="wood" texture="wood" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="desk_top" texture="wood_2d" rgba="1 1 1 1" specular="0.1" shininess="0.1" texrepeat="1 1" texuniform="true"/>
    <material name="books" texture="books" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="cabinet" texture="cabinet" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="chair_fabric" texture="fabric" rgba="0.45 0.55 0.95 1" specular="0.1" shininess="0.1"/>
    <material name="desk_metal" texture="metal" rgba="0.55 0.55 0.6 1" specular="0.3" shininess="0.1"/>
    <material name="monitor" texture="monitor" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="plant" texture="plant" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="pot" texture="concrete" rgba="0.85 0.5 0.35 1" specular="0.1" shininess="0.1"/>
    <material name="printer" texture="metal" rgba="0.85 0.85 0.8 1" specular="0.1" shininess="0.1"/>
    <material name="door" texture="door" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="whiteboard" texture="whiteboard" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="window" texture="window" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="painting_0" texture="painting_0" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="painting_1" texture="painting_1" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_0" texture="poster_0" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_1" texture="poster_1" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_2" texture="poster_2" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_3" texture="poster_3" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_4" texture="poster_4" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_5" texture="poster_5" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_6" texture="poster_6" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_7" texture="poster_7" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
  </asset>

  <worldbody>
    <!-- Slanted directional lights; castshadow left unset (sim/visual.py turns shadows off). -->
    <light name="sun_1" directional="true" pos="0 0 5" dir="0.45 0.3 -1" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <light name="sun_2" directional="true" pos="0 0 5" dir="-0.5 0.25 -0.8" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <light name="sun_3" directional="true" pos="0 0 5" dir="0.1 -0.6 -0.9" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <!-- floor: z = 0, the room is x, y in [-5, 5] (inner wall faces) -->
    <geom name="floor" class="static" type="plane" pos="0 0 0" size="5 5 0.1" material="floor"/>
    <geom name="ceiling" class="ceiling" type="plane" pos="0 0 2.7" size="5 5 0.5" material="ceiling" euler="180 0 0"/>
    <!-- walls: 2.5 m segments, each shows its texture once (cube mapping); local -y faces the room -->
    <geom name="wall_n_0" class="static" type="box" pos="-3.825 5.05 1.35" size="1.275 0.05 1.35" material="wall_a"/>
    <geom name="wall_n_1" class="static" type="box" pos="-1.275 5.05 1.35" size="1.275 0.05 1.35" material="wall_b"/>
    <geom name="wall_n_2" class="static" type="box" pos="1.275 5.05 1.35" size="1.275 0.05 1.35" material="wall_a"/>
    <geom name="wall_n_3" class="static" type="box" pos="3.825 5.05 1.35" size="1.275 0.05 1.35" material="wall_b"/>
    <geom name="wall_s_0" class="static" type="box" pos="-3.825 -5.05 1.35" size="1.275 0.05 1.35" euler="0 0 180" material="wall_b"/>
    <geom name="wall_s_1" class="static" type="box" pos="-1.275 -5.05 1.35" size="1.275 0.05 1.35" euler="0 0 180" material="wall_a"/>
    <geom name="wall_s_2" class="static" type="box" pos="1.275 -5.05 1.35" size="1.275 0.05 1.35" euler="0 0 180" material="wall_b"/>
    <geom name="wall_s_3" class="static" type="box" pos="3.825 -5.05 1.35" size="1.275 0.05 1.35" euler="0 0 180" material="wall_a"/>
    <geom name="wall_w_0" class="static" type="box" pos="-5.05 -3.75 1.35" size="1.25 0.05 1.35" euler="0 0 90" material="wall_c"/>
    <geom name="wall_w_1" class="static" type="box" pos="-5.05 -1.25 1.35" size="1.25 0.05 1.35" euler="0 0 90" material="wall_a"/>
    <geom name="wall_w_2" class="static" type="box" pos="-5.05 1.25 1.35" size="1.25 0.05 1.35" euler="0 0 90" material="wall_c"/>
    <geom name="wall_w_3" class="static" type="box" pos="-5.05 3.75 1.35" size="1.25 0.05 1.35" euler="0 0 90" material="wall_a"/>
    <geom name="wall_e_0" class="static" type="box" pos="5.05 -3.75 1.35" size="1.25 0.05 1.35" euler="0 0 -90" material="wall_a"/>
    <geom name="wall_e_1" class="static" type="box" pos="5.05 -1.25 1.35" size="1.25 0.05 1.35" euler="0 0 -90" material="wall_c"/>
    <geom name="wall_e_2" class="static" type="box" pos="5.05 1.25 1.35" size="1.25 0.05 1.35" euler="0 0 -90" material="wall_a"/>
    <geom name="wall_e_3" class="static" type="box" pos="5.05 3.75 1.35" size="1.25 0.05 1.35" euler="0 0 -90" material="wall_c"/>
    <geom name="door_leaf" class="static" type="box" pos="3.05 -4.98 1.05" size="0.45 0.02 1.05" euler="0 0 180" material="door"/>
    <geom name="door_handle" class="static" type="cylinder" pos="3.38 -4.94 1" size="0.015 0.06" material="desk_metal" euler="0 90 0"/>
    <!-- central block: 2 x 3 identical workstations back to back (x in [-2.1, 2.1], y in [-0.7, 0.7]) -->
    <geom name="desk_c00_top" class="static" type="box" pos="-1.4 -0.35 0.735" size="0.7 0.35 0.015" material="desk_top"/>
    <geom name="desk_c00_leg_0" class="static" type="box" pos="-2.04 -0.64 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c00_leg_1" class="static" type="box" pos="-0.76 -0.64 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c00_leg_2" class="static" type="box" pos="-2.04 -0.06 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c00_leg_3" class="static" type="box" pos="-0.76 -0.06 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c00_panel" class="static" type="box" pos="-1.4 -0.05 0.47" size="0.62 0.01 0.22" euler="0 0 180" material="wood"/>
    <geom name="desk_c00_monitor" class="static" type="box" pos="-1.4 -0.23 1.035" size="0.275 0.015 0.165" material="monitor"/>
    <geom name="desk_c00_stand" class="static" type="box" pos="-1.4 -0.2 0.81" size="0.03 0.03 0.06" material="desk_metal"/>
    <geom name="chair_c00_base" class="static" type="cylinder" pos="-1.4 -1.1 0.03" size="0.28 0.03" material="desk_metal"/>
    <geom name="chair_c00_column" class="static" type="cylinder" pos="-1.4 -1.1 0.25" size="0.03 0.19" material="desk_metal"/>
    <geom name="chair_c00_seat" class="static" type="box" pos="-1.4 -1.1 0.47" size="0.23 0.23 0.04" material="chair_fabric"/>
    <geom name="chair_c00_back" class="static" type="box" pos="-1.4 -1.31 0.78" size="0.22 0.025 0.25" euler="0 0 180" material="chair_fabric"/>
    <geom name="desk_c01_top" class="static" type="box" pos="0 -0.35 0.735" size="0.7 0.35 0.015" material="desk_top"/>
    <geom name="desk_c01_leg_0" class="static" type="box" pos="-0.64 -0.64 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c01_leg_1" class="static" type="box" pos="0.64 -0.64 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c01_leg_2" class="static" type="box" pos="-0.64 -0.06 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c01_leg_3" class="static" type="box" pos="0.64 -0.06 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c01_panel" class="static" type="box" pos="0 -0.05 0.47" size="0.62 0.01 0.22" euler="0 0 180" material="wood"/>
    <geom name="desk_c01_monitor" class="static" type="box" pos="0 -0.23 1.035" size="0.275 0.015 0.165" material="monitor"/>
    <geom name="desk_c01_stand" class="static" type="box" pos="0 -0.2 0.81" size="0.03 0.03 0.06" material="desk_metal"/>
    <geom name="chair_c01_base" class="static" type="cylinder" pos="0 -1.1 0.03" size="0.28 0.03" material="desk_metal"/>
    <geom name="chair_c01_column" class="static" type="cylinder" pos="0 -1.1 0.25" size="0.03 0.19" material="desk_metal"/>
    <geom name="chair_c01_seat" class="static" type="box" pos="0 -1.1 0.47" size="0.23 0.23 0.04" euler="0 0 6" material="chair_fabric"/>
    <geom name="chair_c01_back" class="static" type="box" pos="0.022 -1.3088 0.78" size="0.22 0.025 0.25" euler="0 0 186" material="chair_fabric"/>
    <geom name="desk_c02_top" class="static" type="box" pos="1.4 -0.35 0.735" size="0.7 0.35 0.015" material="desk_top"/>
    <geom name="desk_c02_leg_0" class="static" type="box" pos="0.76 -0.64 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c02_leg_1" class="static" type="box" pos="2.04 -0.64 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c02_leg_2" class="static" type="box" pos="0.76 -0.06 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c02_leg_3" class="static" type="box" pos="2.04 -0.06 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c02_panel" class="static" type="box" pos="1.4 -0.05 0.47" size="0.62 0.01 0.22" euler="0 0 180" material="wood"/>
    <geom name="desk_c02_monitor" class="static" type="box" pos="1.4 -0.23 1.035" size="0.275 0.015 0.165" material="monitor"/>
    <geom name="desk_c02_stand" class="static" type="box" pos="1.4 -0.2 0.81" size="0.03 0.03 0.06" material="desk_metal"/>
    <geom name="chair_c02_base" class="static" type="cylinder" pos="1.4 -1.1 0.03" size="0.28 0.03" material="desk_metal"/>
    <geom name="chair_c02_column" class="static" type="cylinder" pos="1.4 -1.1 0.25" size="0.03 0.19" material="desk_metal"/>
    <geom name="chair_c02_seat" class="static" type="box" pos="1.4 -1.1 0.47" size="0.23 0.23 0.04" euler="0 0 -4" material="chair_fabric"/>
    <geom name="chair_c02_back" class="static" type="box" pos="1.3854 -1.3095 0.78" size="0.22 0.025 0.25" euler="0 0 176" material="chair_fabric"/>
    <geom name="desk_c10_top" class="static" type="box" pos="-1.4 0.35 0.735" size="0.7 0.35 0.015" material="desk_top"/>
    <geom name="desk_c10_leg_0" class="static" type="box" pos="-2.04 0.06 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c10_leg_1" class="static" type="box" pos="-0.76 0.06 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c10_leg_2" class="static" type="box" pos="-2.04 0.64 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c10_leg_3" class="static" type="box" pos="-0.76 0.64 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c10_panel" class="static" type="box" pos="-1.4 0.05 0.47" size="0.62 0.01 0.22" material="wood"/>
    <geom name="desk_c10_monitor" class="static" type="box" pos="-1.4 0.23 1.035" size="0.275 0.015 0.165" euler="0 0 180" material="monitor"/>
    <geom name="desk_c10_stand" class="static" type="box" pos="-1.4 0.2 0.81" size="0.03 0.03 0.06" material="desk_metal"/>
    <geom name="chair_c10_base" class="static" type="cylinder" pos="-1.4 1.1 0.03" size="0.28 0.03" material="desk_metal"/>
    <geom name="chair_c10_column" class="static" type="cylinder" pos="-1.4 1.1 0.25" size="0.03 0.19" material="desk_metal"/>
    <geom name="chair_c10_seat" class="static" type="box" pos="-1.4 1.1 0.47" size="0.23 0.23 0.04" euler="0 0 9" material="chair_fabric"/>
    <geom name="chair_c10_back" class="static" type="box" pos="-1.4329 1.3074 0.78" size="0.22 0.025 0.25" euler="0 0 9" material="chair_fabric"/>
    <geom name="desk_c11_top" class="static" type="box" pos="0 0.35 0.735" size="0.7 0.35 0.015" material="desk_top"/>
    <geom name="desk_c11_leg_0" class="static" type="box" pos="-0.64 0.06 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c11_leg_1" class="static" type="box" pos="0.64 0.06 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c11_leg_2" class="static" type="box" pos="-0.64 0.64 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c11_leg_3" class="static" type="box" pos="0.64 0.64 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c11_panel" class="static" type="box" pos="0 0.05 0.47" size="0.62 0.01 0.22" material="wood"/>
    <geom name="desk_c11_monitor" class="static" type="box" pos="0 0.23 1.035" size="0.275 0.015 0.165" euler="0 0 180" material="monitor"/>
    <geom name="desk_c11_stand" class="static" type="box" pos="0 0.2 0.81" size="0.03 0.03 0.06" material="desk_metal"/>
    <geom name="chair_c11_base" class="static" type="cylinder" pos="0 1.1 0.03" size="0.28 0.03" material="desk_metal"/>
    <geom name="chair_c11_column" class="static" type="cylinder" pos="0 1.1 0.25" size="0.03 0.19" material="desk_metal"/>
    <geom name="chair_c11_seat" class="static" type="box" pos="0 1.1 0.47" size="0.23 0.23 0.04" euler="0 0 -7" material="chair_fabric"/>
    <geom name="chair_c11_back" class="static" type="box" pos="0.0256 1.3084 0.78" size="0.22 0.025 0.25" euler="0 0 -7" material="chair_fabric"/>
    <geom name="desk_c12_top" class="static" type="box" pos="1.4 0.35 0.735" size="0.7 0.35 0.015" material="desk_top"/>
    <geom name="desk_c12_leg_0" class="static" type="box" pos="0.76 0.06 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c12_leg_1" class="static" type="box" pos="2.04 0.06 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c12_leg_2" class="static" type="box" pos="0.76 0.64 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c12_leg_3" class="static" type="box" pos="2.04 0.64 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_c12_panel" class="static" type="box" pos="1.4 0.05 0.47" size="0.62 0.01 0.22" material="wood"/>
    <geom name="desk_c12_monitor" class="static" type="box" pos="1.4 0.23 1.035" size="0.275 0.015 0.165" euler="0 0 180" material="monitor"/>
    <geom name="desk_c12_stand" class="static" type="box" pos="1.4 0.2 0.81" size="0.03 0.03 0.06" material="desk_metal"/>
    <geom name="chair_c12_base" class="static" type="cylinder" pos="1.4 1.1 0.03" size="0.28 0.03" material="desk_metal"/>
    <geom name="chair_c12_column" class="static" type="cylinder" pos="1.4 1.1 0.25" size="0.03 0.19" material="desk_metal"/>
    <geom name="chair_c12_seat" class="static" type="box" pos="1.4 1.1 0.47" size="0.23 0.23 0.04" euler="0 0 3" material="chair_fabric"/>
    <geom name="chair_c12_back" class="static" type="box" pos="1.389 1.3097 0.78" size="0.22 0.025 0.25" euler="0 0 3" material="chair_fabric"/>
    <!-- north row: 3 identical workstations, chairs towards the aisle; ends 0.88 m from pillar_n -->
    <geom name="desk_n0_top" class="static" type="box" pos="-3.7 3.9 0.735" size="0.7 0.35 0.015" material="desk_top"/>
    <geom name="desk_n0_leg_0" class="static" type="box" pos="-4.34 3.61 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_n0_leg_1" class="static" type="box" pos="-3.06 3.61 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_n0_leg_2" class="static" type="box" pos="-4.34 4.19 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_n0_leg_3" class="static" type="box" pos="-3.06 4.19 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_n0_panel" class="static" type="box" pos="-3.7 4.2 0.47" size="0.62 0.01 0.22" euler="0 0 180" material="wood"/>
    <geom name="desk_n0_monitor" class="static" type="box" pos="-3.7 4.02 1.035" size="0.275 0.015 0.165" material="monitor"/>
    <geom name="desk_n0_stand" class="static" type="box" pos="-3.7 4.05 0.81" size="0.03 0.03 0.06" material="desk_metal"/>
    <geom name="chair_n0_base" class="static" type="cylinder" pos="-3.7 3.15 0.03" size="0.28 0.03" material="desk_metal"/>
    <geom name="chair_n0_column" class="static" type="cylinder" pos="-3.7 3.15 0.25" size="0.03 0.19" material="desk_metal"/>
    <geom name="chair_n0_seat" class="static" type="box" pos="-3.7 3.15 0.47" size="0.23 0.23 0.04" euler="0 0 -10" material="chair_fabric"/>
    <geom name="chair_n0_back" class="static" type="box" pos="-3.7365 2.9432 0.78" size="0.22 0.025 0.25" euler="0 0 170" material="chair_fabric"/>
    <geom name="desk_n1_top" class="static" type="box" pos="-2.3 3.9 0.735" size="0.7 0.35 0.015" material="desk_top"/>
    <geom name="desk_n1_leg_0" class="static" type="box" pos="-2.94 3.61 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_n1_leg_1" class="static" type="box" pos="-1.66 3.61 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_n1_leg_2" class="static" type="box" pos="-2.94 4.19 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_n1_leg_3" class="static" type="box" pos="-1.66 4.19 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_n1_panel" class="static" type="box" pos="-2.3 4.2 0.47" size="0.62 0.01 0.22" euler="0 0 180" material="wood"/>
    <geom name="desk_n1_monitor" class="static" type="box" pos="-2.3 4.02 1.035" size="0.275 0.015 0.165" material="monitor"/>
    <geom name="desk_n1_stand" class="static" type="box" pos="-2.3 4.05 0.81" size="0.03 0.03 0.06" material="desk_metal"/>
    <geom name="chair_n1_base" class="static" type="cylinder" pos="-2.3 3.15 0.03" size="0.28 0.03" material="desk_metal"/>
    <geom name="chair_n1_column" class="static" type="cylinder" pos="-2.3 3.15 0.25" size="0.03 0.19" material="desk_metal"/>
    <geom name="chair_n1_seat" class="static" type="box" pos="-2.3 3.15 0.47" size="0.23 0.23 0.04" euler="0 0 5" material="chair_fabric"/>
    <geom name="chair_n1_back" class="static" type="box" pos="-2.2817 2.9408 0.78" size="0.22 0.025 0.25" euler="0 0 185" material="chair_fabric"/>
    <geom name="desk_n2_top" class="static" type="box" pos="-0.9 3.9 0.735" size="0.7 0.35 0.015" material="desk_top"/>
    <geom name="desk_n2_leg_0" class="static" type="box" pos="-1.54 3.61 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_n2_leg_1" class="static" type="box" pos="-0.26 3.61 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_n2_leg_2" class="static" type="box" pos="-1.54 4.19 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_n2_leg_3" class="static" type="box" pos="-0.26 4.19 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_n2_panel" class="static" type="box" pos="-0.9 4.2 0.47" size="0.62 0.01 0.22" euler="0 0 180" material="wood"/>
    <geom name="desk_n2_monitor" class="static" type="box" pos="-0.9 4.02 1.035" size="0.275 0.015 0.165" material="monitor"/>
    <geom name="desk_n2_stand" class="static" type="box" pos="-0.9 4.05 0.81" size="0.03 0.03 0.06" material="desk_metal"/>
    <geom name="chair_n2_base" class="static" type="cylinder" pos="-0.9 3.15 0.03" size="0.28 0.03" material="desk_metal"/>
    <geom name="chair_n2_column" class="static" type="cylinder" pos="-0.9 3.15 0.25" size="0.03 0.19" material="desk_metal"/>
    <geom name="chair_n2_seat" class="static" type="box" pos="-0.9 3.15 0.47" size="0.23 0.23 0.04" material="chair_fabric"/>
    <geom name="chair_n2_back" class="static" type="box" pos="-0.9 2.94 0.78" size="0.22 0.025 0.25" euler="0 0 180" material="chair_fabric"/>
    <!-- south row: the mirror image of the north row (perceptual aliasing) -->
    <geom name="desk_s0_top" class="static" type="box" pos="-3.7 -3.9 0.735" size="0.7 0.35 0.015" material="desk_top"/>
    <geom name="desk_s0_leg_0" class="static" type="box" pos="-4.34 -4.19 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_s0_leg_1" class="static" type="box" pos="-3.06 -4.19 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_s0_leg_2" class="static" type="box" pos="-4.34 -3.61 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_s0_leg_3" class="static" type="box" pos="-3.06 -3.61 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_s0_panel" class="static" type="box" pos="-3.7 -4.2 0.47" size="0.62 0.01 0.22" material="wood"/>
    <geom name="desk_s0_monitor" class="static" type="box" pos="-3.7 -4.02 1.035" size="0.275 0.015 0.165" euler="0 0 180" material="monitor"/>
    <geom name="desk_s0_stand" class="static" type="box" pos="-3.7 -4.05 0.81" size="0.03 0.03 0.06" material="desk_metal"/>
    <geom name="chair_s0_base" class="static" type="cylinder" pos="-3.7 -3.15 0.03" size="0.28 0.03" material="desk_metal"/>
    <geom name="chair_s0_column" class="static" type="cylinder" pos="-3.7 -3.15 0.25" size="0.03 0.19" material="desk_metal"/>
    <geom name="chair_s0_seat" class="static" type="box" pos="-3.7 -3.15 0.47" size="0.23 0.23 0.04" euler="0 0 -6" material="chair_fabric"/>
    <geom name="chair_s0_back" class="static" type="box" pos="-3.678 -2.9412 0.78" size="0.22 0.025 0.25" euler="0 0 -6" material="chair_fabric"/>
    <geom name="desk_s1_top" class="static" type="box" pos="-2.3 -3.9 0.735" size="0.7 0.35 0.015" material="desk_top"/>
    <geom name="desk_s1_leg_0" class="static" type="box" pos="-2.94 -4.19 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_s1_leg_1" class="static" type="box" pos="-1.66 -4.19 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_s1_leg_2" class="static" type="box" pos="-2.94 -3.61 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_s1_leg_3" class="static" type="box" pos="-1.66 -3.61 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_s1_panel" class="static" type="box" pos="-2.3 -4.2 0.47" size="0.62 0.01 0.22" material="wood"/>
    <geom name="desk_s1_monitor" class="static" type="box" pos="-2.3 -4.02 1.035" size="0.275 0.015 0.165" euler="0 0 180" material="monitor"/>
    <geom name="desk_s1_stand" class="static" type="box" pos="-2.3 -4.05 0.81" size="0.03 0.03 0.06" material="desk_metal"/>
    <geom name="chair_s1_base" class="static" type="cylinder" pos="-2.3 -3.15 0.03" size="0.28 0.03" material="desk_metal"/>
    <geom name="chair_s1_column" class="static" type="cylinder" pos="-2.3 -3.15 0.25" size="0.03 0.19" material="desk_metal"/>
    <geom name="chair_s1_seat" class="static" type="box" pos="-2.3 -3.15 0.47" size="0.23 0.23 0.04" euler="0 0 8" material="chair_fabric"/>
    <geom name="chair_s1_back" class="static" type="box" pos="-2.3292 -2.942 0.78" size="0.22 0.025 0.25" euler="0 0 8" material="chair_fabric"/>
    <geom name="desk_s2_top" class="static" type="box" pos="-0.9 -3.9 0.735" size="0.7 0.35 0.015" material="desk_top"/>
    <geom name="desk_s2_leg_0" class="static" type="box" pos="-1.54 -4.19 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_s2_leg_1" class="static" type="box" pos="-0.26 -4.19 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_s2_leg_2" class="static" type="box" pos="-1.54 -3.61 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_s2_leg_3" class="static" type="box" pos="-0.26 -3.61 0.36" size="0.025 0.025 0.36" material="desk_metal"/>
    <geom name="desk_s2_panel" class="static" type="box" pos="-0.9 -4.2 0.47" size="0.62 0.01 0.22" material="wood"/>
    <geom name="desk_s2_monitor" class="static" type="box" pos="-0.9 -4.02 1.035" size="0.275 0.015 0.165" euler="0 0 180" material="monitor"/>
    <geom name="desk_s2_stand" class="static" type="box" pos="-0.9 -4.05 0.81" size="0.03 0.03 0.06" material="desk_metal"/>
    <geom name="chair_s2_base" class="static" type="cylinder" pos="-0.9 -3.15 0.03" size="0.28 0.03" material="desk_metal"/>
    <geom name="chair_s2_column" class="static" type="cylinder" pos="-0.9 -3.15 0.25" size="0.03 0.19" material="desk_metal"/>
    <geom name="chair_s2_seat" class="static" type="box" pos="-0.9 -3.15 0.47" size="0.23 0.23 0.04" euler="0 0 -3" material="chair_fabric"/>
    <geom name="chair_s2_back" class="static" type="box" pos="-0.889 -2.9403 0.78" size="0.22 0.025 0.25" euler="0 0 -3" material="chair_fabric"/>
    <!-- pillars: 0.88 m passages to the north and south desk rows -->
    <geom name="pillar_n" class="static" type="box" pos="0.88 3.9 1.35" size="0.2 0.2 1.35" material="concrete"/>
    <geom name="pillar_s" class="static" type="box" pos="0.88 -3.9 1.35" size="0.2 0.2 1.35" material="concrete"/>
    <!-- bookcases: two identical ones on the north wall, two on the west wall -->
    <geom name="bookcase_n0" class="static" type="box" pos="-3.6 4.825 0.95" size="1 0.175 0.95" material="books"/>
    <geom name="bookcase_n1" class="static" type="box" pos="-1.55 4.825 0.95" size="1 0.175 0.95" material="books"/>
    <geom name="bookcase_w0" class="static" type="box" pos="-4.825 -0.76 0.95" size="0.75 0.175 0.95" euler="0 0 90" material="books"/>
    <geom name="bookcase_w1" class="static" type="box" pos="-4.825 0.76 0.95" size="0.75 0.175 0.95" euler="0 0 90" material="books"/>
    <!-- filing cabinets (identical): north wall, south wall behind the south row, east wall -->
    <geom name="cabinet_n0" class="static" type="box" pos="1.9 4.75 0.65" size="0.29 0.25 0.65" material="cabinet"/>
    <geom name="cabinet_n1" class="static" type="box" pos="2.5 4.75 0.65" size="0.29 0.25 0.65" material="cabinet"/>
    <geom name="cabinet_n2" class="static" type="box" pos="3.1 4.75 0.65" size="0.29 0.25 0.65" material="cabinet"/>
    <geom name="cabinet_n3" class="static" type="box" pos="3.7 4.75 0.65" size="0.29 0.25 0.65" material="cabinet"/>
    <geom name="cabinet_n4" class="static" type="box" pos="4.3 4.75 0.65" size="0.29 0.25 0.65" material="cabinet"/>
    <geom name="cabinet_s0" class="static" type="box" pos="-4.3 -4.75 0.65" size="0.29 0.25 0.65" euler="0 0 180" material="cabinet"/>
    <geom name="cabinet_s1" class="static" type="box" pos="-3.7 -4.75 0.65" size="0.29 0.25 0.65" euler="0 0 180" material="cabinet"/>
    <geom name="cabinet_s2" class="static" type="box" pos="-3.1 -4.75 0.65" size="0.29 0.25 0.65" euler="0 0 180" material="cabinet"/>
    <geom name="cabinet_s3" class="static" type="box" pos="-2.5 -4.75 0.65" size="0.29 0.25 0.65" euler="0 0 180" material="cabinet"/>
    <geom name="cabinet_e0" class="static" type="box" pos="4.75 1.7 0.65" size="0.29 0.25 0.65" euler="0 0 -90" material="cabinet"/>
    <geom name="cabinet_e1" class="static" type="box" pos="4.75 2.3 0.65" size="0.29 0.25 0.65" euler="0 0 -90" material="cabinet"/>
    <!-- printer and copier -->
    <geom name="printer" class="static" type="box" pos="4.65 -1.9 0.5" size="0.3 0.35 0.5" euler="0 0 -90" material="printer"/>
    <geom name="printer_tray" class="static" type="box" pos="4.65 -1.9 1.05" size="0.2 0.25 0.05" euler="0 0 -90" material="cabinet"/>
    <geom name="copier" class="static" type="box" pos="1.9 -4.6 0.5" size="0.4 0.3 0.5" euler="0 0 180" material="printer"/>
    <!-- plants: pot + foliage -->
    <geom name="plant_0_pot" class="static" type="cylinder" pos="4.55 3.6 0.2" size="0.2 0.2" material="pot"/>
    <geom name="plant_0_leaves" class="static" type="ellipsoid" pos="4.55 3.6 0.85" size="0.3 0.3 0.5" material="plant"/>
    <geom name="plant_1_pot" class="static" type="cylinder" pos="4.55 -3.3 0.2" size="0.2 0.2" material="pot"/>
    <geom name="plant_1_leaves" class="static" type="ellipsoid" pos="4.55 -3.3 0.85" size="0.3 0.3 0.5" material="plant"/>
    <geom name="plant_2_pot" class="static" type="cylinder" pos="-4.5 -3.05 0.2" size="0.2 0.2" material="pot"/>
    <geom name="plant_2_leaves" class="static" type="ellipsoid" pos="-4.5 -3.05 0.85" size="0.3 0.3 0.5" material="plant"/>
    <geom name="plant_3_pot" class="static" type="cylinder" pos="-4.55 2.75 0.2" size="0.2 0.2" material="pot"/>
    <geom name="plant_3_leaves" class="static" type="ellipsoid" pos="-4.55 2.75 0.85" size="0.3 0.3 0.5" material="plant"/>
    <geom name="plant_4_pot" class="static" type="cylinder" pos="2.3 -4.55 0.2" size="0.2 0.2" material="pot"/>
    <geom name="plant_4_leaves" class="static" type="ellipsoid" pos="2.3 -4.55 0.85" size="0.3 0.3 0.5" material="plant"/>
    <!-- decoration on the walls (group 1, no collision): posters, paintings, whiteboard, windows -->
    <geom name="whiteboard" class="decor" type="box" pos="4.994 0 1.45" size="0.9 0.005 0.55" euler="0 0 -90" material="whiteboard"/>
    <geom name="window_e0" class="decor" type="box" pos="4.994 -3.9 1.6" size="0.5 0.005 0.6" euler="0 0 -90" material="window"/>
    <geom name="window_w0" class="decor" type="box" pos="-4.994 3.6 1.6" size="0.5 0.005 0.6" euler="0 0 90" material="window"/>
    <geom name="window_w1" class="decor" type="box" pos="-4.994 -3.5 1.6" size="0.5 0.005 0.6" euler="0 0 90" material="window"/>
    <geom name="painting_n" class="decor" type="box" pos="0.2 4.994 1.7" size="0.5 0.005 0.4" material="painting_0"/>
    <geom name="painting_s" class="decor" type="box" pos="0 -4.994 1.6" size="0.5 0.005 0.4" euler="0 0 180" material="painting_1"/>
    <geom name="poster_0" class="decor" type="box" pos="-3.6 4.994 2.3" size="0.3 0.005 0.4" material="poster_0"/>
    <geom name="poster_1" class="decor" type="box" pos="-1.5 4.994 2.3" size="0.3 0.005 0.4" material="poster_1"/>
    <geom name="poster_2" class="decor" type="box" pos="2.4 4.994 1.9" size="0.3 0.005 0.4" material="poster_2"/>
    <geom name="poster_3" class="decor" type="box" pos="-3 -4.994 1.8" size="0.3 0.005 0.4" euler="0 0 180" material="poster_3"/>
    <geom name="poster_4" class="decor" type="box" pos="-1.5 -4.994 1.9" size="0.3 0.005 0.4" euler="0 0 180" material="poster_4"/>
    <geom name="poster_5" class="decor" type="box" pos="1.2 -4.994 1.1" size="0.3 0.005 0.4" euler="0 0 180" material="poster_5"/>
    <geom name="poster_6" class="decor" type="box" pos="4.994 -2.8 1.5" size="0.3 0.005 0.4" euler="0 0 -90" material="poster_6"/>
    <geom name="poster_7" class="decor" type="box" pos="-4.994 2 2.2" size="0.3 0.005 0.4" euler="0 0 90" material="poster_7"/>
    <!-- named sites: robot spawn and the patrol loop (closed, counter-clockwise around the central block) -->
    <site name="spawn" class="marker" pos="0 -2.2 0" euler="0 0 0"/>
    <site name="loop_00" class="marker" pos="0 -2.2 0"/>
    <site name="loop_01" class="marker" pos="3 -2.2 0"/>
    <site name="loop_02" class="marker" pos="3.5 -1.7 0"/>
    <site name="loop_03" class="marker" pos="3.5 1.7 0"/>
    <site name="loop_04" class="marker" pos="3 2.2 0"/>
    <site name="loop_05" class="marker" pos="0 2.2 0"/>
    <site name="loop_06" class="marker" pos="-3 2.2 0"/>
    <site name="loop_07" class="marker" pos="-3.5 1.7 0"/>
    <site name="loop_08" class="marker" pos="-3.5 -1.7 0"/>
    <site name="loop_09" class="marker" pos="-3 -2.2 0"/>
  </worldbody>
</mujoco>
