<?xml version="1.0" encoding="utf-8"?>
<!--
  rigbench lab (paper 000, static test): a 6 x 6 m room, the robot at the centre facing +x. The four
  horizontal cameras see DIFFERENT amounts of static texture, so the best remaining view is clear when the
  front one is blocked: back (bookcases at 1.4 m) > front (bench) > right (2 cabinets) > left (plain wall).
  Sites: spawn, person_start (2.5 m front-left), block_front (0.5 m in front of the front camera).
-->
<mujoco model="lab">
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
    <texture name="wall_dots" type="cube" file="textures/wall_dots.png"/>
    <texture name="wall_stripe" type="cube" file="textures/wall_stripe.png"/>
    <texture name="paint" type="cube" file="textures/paint.png"/>
    <texture name="concrete" type="cube" file="textures/concrete.png"/>
    <texture name="books" type="cube" file="textures/books.png"/>
    <texture name="rack" type="cube" file="textures/rack.png"/>
    <texture name="cabinet" type="cube" file="textures/cabinet.png"/>
    <texture name="metal" type="cube" file="textures/metal.png"/>
    <texture name="wood" type="cube" file="textures/wood.png"/>
    <texture name="monitor" type="cube" file="textures/monitor.png"/>
    <texture name="plant" type="cube" file="textures/plant.png"/>
    <texture name="poster_0" type="cube" file="textures/poster_0.png"/>
    <texture name="poster_3" type="cube" file="textures/poster_3.png"/>
    <texture name="poster_5" type="cube" file="textures/poster_5.png"/>
    <texture name="poster_6" type="cube" file="textures/poster_6.png"/>
    <texture name="whiteboard" type="cube" file="textures/whiteboard.png"/>
    <texture name="painting_1" type="cube" file="textures/painting_1.png"/>
    <texture name="window" type="cube" file="textures/window.png"/>
    <texture name="carpet" type="2d" file="textures/carpet.png"/>
    <texture name="wood_2d" type="2d" file="textures/wood.png"/>
    <texture name="ceiling" type="2d" file="textures/ceiling.png"/>
    <material name="floor" texture="carpet" rgba="0.75 0.8 0.9 1" specular="0.1" shininess="0.1" texrepeat="0.5 0.5" texuniform="true"/>
    <material name="ceiling" texture="ceiling" rgba="1 1 1 1" specular="0.1" shininess="0.1" texrepeat="0.5 0.5" texuniform="true" emission="0.6"/>
    <material name="wall_plain" texture="paint" rgba="0.95 0.93 0.88 1" specular="0.1" shininess="0.1"/>
    <material name="wall_paint_b" texture="paint" rgba="0.85 0.92 0.95 1" specular="0.1" shininess="0.1"/>
    <material name="wall_dots" texture="wall_dots" rgba="0.9 0.95 1 1" specular="0.1" shininess="0.1"/>
    <material name="wall_stripe" texture="wall_stripe" rgba="1 0.92 0.85 1" specular="0.1" shininess="0.1"/>
    <material name="books" texture="books" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="rack" texture="rack" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="cabinet" texture="cabinet" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="metal" texture="metal" rgba="0.6 0.62 0.66 1" specular="0.3" shininess="0.1"/>
    <material name="wood" texture="wood" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="bench_top" texture="wood_2d" rgba="0.8 0.8 0.8 1" specular="0.1" shininess="0.1" texrepeat="1 1" texuniform="true"/>
    <material name="monitor" texture="monitor" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="plant" texture="plant" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="pot" texture="concrete" rgba="0.5 0.6 0.85 1" specular="0.1" shininess="0.1"/>
    <material name="poster_0" texture="poster_0" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_3" texture="poster_3" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_5" texture="poster_5" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_6" texture="poster_6" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="whiteboard" texture="whiteboard" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="painting_1" texture="painting_1" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="window" texture="window" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
  </asset>

  <worldbody>
    <!-- Slanted directional lights; castshadow left unset (sim/visual.py turns shadows off). -->
    <light name="sun_1" directional="true" pos="0 0 5" dir="0.45 0.3 -1" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <light name="sun_2" directional="true" pos="0 0 5" dir="-0.5 0.25 -0.8" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <light name="sun_3" directional="true" pos="0 0 5" dir="0.1 -0.6 -0.9" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <!-- floor: z = 0; the room is x, y in [-3, 3]; the robot spawns at the centre facing +x -->
    <geom name="floor" class="static" type="plane" pos="0 0 0" size="3 3 0.1" material="floor"/>
    <geom name="ceiling" class="ceiling" type="plane" pos="0 0 2.7" size="3 3 0.5" material="ceiling" euler="180 0 0"/>
    <!-- walls: 2 m segments; the +y (left) wall is plain on purpose -->
    <geom name="wall_front_0" class="static" type="box" pos="3.05 -2.0667 1.35" size="1.0333 0.05 1.35" euler="0 0 -90" material="wall_stripe"/>
    <geom name="wall_front_1" class="static" type="box" pos="3.05 0 1.35" size="1.0333 0.05 1.35" euler="0 0 -90" material="wall_stripe"/>
    <geom name="wall_front_2" class="static" type="box" pos="3.05 2.0667 1.35" size="1.0333 0.05 1.35" euler="0 0 -90" material="wall_stripe"/>
    <geom name="wall_back_0" class="static" type="box" pos="-3.05 -2.0667 1.35" size="1.0333 0.05 1.35" euler="0 0 90" material="wall_dots"/>
    <geom name="wall_back_1" class="static" type="box" pos="-3.05 0 1.35" size="1.0333 0.05 1.35" euler="0 0 90" material="wall_dots"/>
    <geom name="wall_back_2" class="static" type="box" pos="-3.05 2.0667 1.35" size="1.0333 0.05 1.35" euler="0 0 90" material="wall_dots"/>
    <geom name="wall_left_0" class="static" type="box" pos="-1.5 3.05 1.35" size="1.5 0.05 1.35" material="wall_plain"/>
    <geom name="wall_left_1" class="static" type="box" pos="1.5 3.05 1.35" size="1.5 0.05 1.35" material="wall_plain"/>
    <geom name="wall_right_0" class="static" type="box" pos="-1.5 -3.05 1.35" size="1.5 0.05 1.35" euler="0 0 180" material="wall_paint_b"/>
    <geom name="wall_right_1" class="static" type="box" pos="1.5 -3.05 1.35" size="1.5 0.05 1.35" euler="0 0 180" material="wall_paint_b"/>
    <!-- BACK (-x, 1.3-1.6 m): the richest view: bookcases, an equipment rack, posters -->
    <geom name="bookcase_b0" class="static" type="box" pos="-1.55 -0.7 0.95" size="0.7 0.175 0.95" euler="0 0 90" material="books"/>
    <geom name="bookcase_b1" class="static" type="box" pos="-1.55 0.7 0.95" size="0.7 0.175 0.95" euler="0 0 90" material="books"/>
    <geom name="rack_b" class="static" type="box" pos="-1.45 -1.75 0.8" size="0.3 0.3 0.8" euler="0 0 90" material="rack"/>
    <geom name="bookcase_b2" class="static" type="box" pos="-2.8 1.6 0.95" size="0.7 0.175 0.95" euler="0 0 90" material="books"/>
    <!-- FRONT (+x, 2.0-2.7 m): lab bench with monitors and instruments, whiteboard and window behind -->
    <geom name="bench_top" class="static" type="box" pos="2.35 0 0.875" size="0.35 1.2 0.025" material="bench_top"/>
    <geom name="bench_body_0" class="static" type="box" pos="2.35 -0.8 0.425" size="0.33 0.38 0.425" euler="0 0 -90" material="cabinet"/>
    <geom name="bench_body_1" class="static" type="box" pos="2.35 0.8 0.425" size="0.33 0.38 0.425" euler="0 0 -90" material="cabinet"/>
    <geom name="bench_leg" class="static" type="box" pos="2.35 0 0.425" size="0.3 0.03 0.425" material="metal"/>
    <geom name="bench_monitor_0" class="static" type="box" pos="2.45 -0.45 1.1" size="0.25 0.015 0.2" euler="0 0 -90" material="monitor"/>
    <geom name="bench_monitor_1" class="static" type="box" pos="2.45 0.45 1.1" size="0.25 0.015 0.2" euler="0 0 -90" material="monitor"/>
    <geom name="bench_instrument_0" class="static" type="box" pos="2.3 -0.95 1.05" size="0.18 0.2 0.15" euler="0 0 -90" material="rack"/>
    <geom name="bench_instrument_1" class="static" type="box" pos="2.3 0.95 1" size="0.15 0.2 0.1" euler="0 0 -90" material="rack"/>
    <geom name="rack_f" class="static" type="box" pos="2.7 -1.9 0.9" size="0.3 0.3 0.9" euler="0 0 -90" material="rack"/>
    <!-- RIGHT (-y, 2.3-2.8 m): painted wall, two filing cabinets and a plant (medium) -->
    <geom name="cabinet_r1" class="static" type="box" pos="-0.1 -2.75 0.65" size="0.29 0.25 0.65" euler="0 0 180" material="cabinet"/>
    <geom name="cabinet_r2" class="static" type="box" pos="0.5 -2.75 0.65" size="0.29 0.25 0.65" euler="0 0 180" material="cabinet"/>
    <geom name="plant_r_pot" class="static" type="cylinder" pos="1.3 -2.6 0.2" size="0.2 0.2" material="pot"/>
    <geom name="plant_r_leaves" class="static" type="ellipsoid" pos="1.3 -2.6 0.85" size="0.3 0.3 0.5" material="plant"/>
    <!-- LEFT (+y, 3 m): a plain wall with one poster, a radiator and a small table (the poorest view) -->
    <geom name="radiator_l" class="static" type="box" pos="-0.9 2.93 0.45" size="0.5 0.04 0.25" material="metal"/>
    <geom name="side_table_top" class="static" type="box" pos="0 2.6 0.7" size="0.5 0.3 0.02" material="bench_top"/>
    <geom name="side_table_leg" class="static" type="cylinder" pos="0 2.6 0.34" size="0.04 0.34" material="metal"/>
    <!-- decoration (group 1) -->
    <geom name="whiteboard" class="decor" type="box" pos="2.994 0 1.7" size="0.9 0.005 0.45" euler="0 0 -90" material="whiteboard"/>
    <geom name="window_f" class="decor" type="box" pos="2.994 1.9 1.6" size="0.45 0.005 0.55" euler="0 0 -90" material="window"/>
    <geom name="poster_l" class="decor" type="box" pos="-0.9 2.994 1.5" size="0.3 0.005 0.4" material="poster_6"/>
    <geom name="poster_l1" class="decor" type="box" pos="1.1 2.994 1.25" size="0.25 0.005 0.3" material="poster_0"/>
    <geom name="poster_b0" class="decor" type="box" pos="-2.994 -0.3 2.2" size="0.3 0.005 0.3" euler="0 0 90" material="poster_0"/>
    <geom name="poster_b1" class="decor" type="box" pos="-2.994 0.6 2.2" size="0.3 0.005 0.3" euler="0 0 90" material="poster_3"/>
    <geom name="painting_r" class="decor" type="box" pos="1.8 -2.994 1.6" size="0.45 0.005 0.35" euler="0 0 180" material="painting_1"/>
    <geom name="poster_r" class="decor" type="box" pos="-2.2 -2.994 1.6" size="0.3 0.005 0.4" euler="0 0 180" material="poster_5"/>
    <!-- named sites: robot at the centre facing +x; a person 2.5 m to the front-left walks to block_front, 0.5 m in front of the front camera (camera assumed at x = 0.25 m, the PatrolBot's front) -->
    <site name="spawn" class="marker" pos="0 0 0" euler="0 0 0"/>
    <site name="person_start" class="marker" pos="1.77 1.77 0"/>
    <site name="block_front" class="marker" pos="0.75 0 0"/>
  </worldbody>
</mujoco>
