<?xml version="1.0" encoding="utf-8"?>
<!--
  rigbench corridor (paper 000, dynamic test): a straight 2.4 m wide, 16 m long corridor along +x with
  textured side walls (brick and wallpaper, doors, posters) and textured end walls, so the front and back
  cameras keep static features while the lateral ones see the walls stream past.
  Sites: spawn (x = 1 m, facing +x), person_enter (3 m ahead), corridor_end.
-->
<mujoco model="corridor">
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
    <texture name="brick" type="cube" file="textures/brick.png"/>
    <texture name="concrete" type="cube" file="textures/concrete.png"/>
    <texture name="door" type="cube" file="textures/door.png"/>
    <texture name="books" type="cube" file="textures/books.png"/>
    <texture name="cabinet" type="cube" file="textures/cabinet.png"/>
    <texture name="plant" type="cube" file="textures/plant.png"/>
    <texture name="window" type="cube" file="textures/window.png"/>
    <texture name="poster_1" type="cube" file="textures/poster_1.png"/>
    <texture name="poster_2" type="cube" file="textures/poster_2.png"/>
    <texture name="poster_4" type="cube" file="textures/poster_4.png"/>
    <texture name="poster_7" type="cube" file="textures/poster_7.png"/>
    <texture name="painting_0" type="cube" file="textures/painting_0.png"/>
    <texture name="whiteboard" type="cube" file="textures/whiteboard.png"/>
    <texture name="metal" type="cube" file="textures/metal.png"/>
    <texture name="linoleum" type="2d" file="textures/linoleum.png"/>
    <texture name="ceiling" type="2d" file="textures/ceiling.png"/>
    <material name="floor" texture="linoleum" rgba="1 1 1 1" specular="0.1" shininess="0.1" texrepeat="0.5 0.5" texuniform="true"/>
    <material name="ceiling" texture="ceiling" rgba="1 1 1 1" specular="0.1" shininess="0.1" texrepeat="0.5 0.5" texuniform="true" emission="0.6"/>
    <material name="wall_a" texture="wall_diamond" rgba="0.95 0.92 0.85 1" specular="0.1" shininess="0.1"/>
    <material name="wall_b" texture="wall_stripe" rgba="0.85 0.92 1 1" specular="0.1" shininess="0.1"/>
    <material name="brick" texture="brick" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="concrete" texture="concrete" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="door" texture="door" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="books" texture="books" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="cabinet" texture="cabinet" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="plant" texture="plant" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="pot" texture="concrete" rgba="0.85 0.5 0.35 1" specular="0.1" shininess="0.1"/>
    <material name="metal" texture="metal" rgba="0.6 0.62 0.66 1" specular="0.3" shininess="0.1"/>
    <material name="window" texture="window" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_1" texture="poster_1" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_2" texture="poster_2" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_4" texture="poster_4" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="poster_7" texture="poster_7" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="painting_0" texture="painting_0" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
    <material name="whiteboard" texture="whiteboard" rgba="1 1 1 1" specular="0.1" shininess="0.1"/>
  </asset>

  <worldbody>
    <!-- Slanted directional lights; castshadow left unset (sim/visual.py turns shadows off). -->
    <light name="sun_1" directional="true" pos="0 0 5" dir="0.45 0.3 -1" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <light name="sun_2" directional="true" pos="0 0 5" dir="-0.5 0.25 -0.8" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <light name="sun_3" directional="true" pos="0 0 5" dir="0.1 -0.6 -0.9" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <!-- floor: z = 0; the corridor runs along +x, x in [0, 16], y in [-1.2, 1.2] -->
    <geom name="floor" class="static" type="plane" pos="8 0 0" size="8 1.2 0.1" material="floor"/>
    <geom name="ceiling" class="ceiling" type="plane" pos="8 0 2.7" size="8 1.2 0.5" material="ceiling" euler="180 0 0"/>
    <!-- side walls: 2 m segments alternating brick and wallpaper -->
    <geom name="wall_l_0" class="static" type="box" pos="1 1.25 1.35" size="1 0.05 1.35" material="brick"/>
    <geom name="wall_l_1" class="static" type="box" pos="3 1.25 1.35" size="1 0.05 1.35" material="wall_a"/>
    <geom name="wall_l_2" class="static" type="box" pos="5 1.25 1.35" size="1 0.05 1.35" material="wall_b"/>
    <geom name="wall_l_3" class="static" type="box" pos="7 1.25 1.35" size="1 0.05 1.35" material="brick"/>
    <geom name="wall_l_4" class="static" type="box" pos="9 1.25 1.35" size="1 0.05 1.35" material="brick"/>
    <geom name="wall_l_5" class="static" type="box" pos="11 1.25 1.35" size="1 0.05 1.35" material="wall_a"/>
    <geom name="wall_l_6" class="static" type="box" pos="13 1.25 1.35" size="1 0.05 1.35" material="wall_b"/>
    <geom name="wall_l_7" class="static" type="box" pos="15 1.25 1.35" size="1 0.05 1.35" material="brick"/>
    <geom name="wall_r_0" class="static" type="box" pos="1 -1.25 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_b"/>
    <geom name="wall_r_1" class="static" type="box" pos="3 -1.25 1.35" size="1 0.05 1.35" euler="0 0 180" material="brick"/>
    <geom name="wall_r_2" class="static" type="box" pos="5 -1.25 1.35" size="1 0.05 1.35" euler="0 0 180" material="brick"/>
    <geom name="wall_r_3" class="static" type="box" pos="7 -1.25 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_a"/>
    <geom name="wall_r_4" class="static" type="box" pos="9 -1.25 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_b"/>
    <geom name="wall_r_5" class="static" type="box" pos="11 -1.25 1.35" size="1 0.05 1.35" euler="0 0 180" material="brick"/>
    <geom name="wall_r_6" class="static" type="box" pos="13 -1.25 1.35" size="1 0.05 1.35" euler="0 0 180" material="brick"/>
    <geom name="wall_r_7" class="static" type="box" pos="15 -1.25 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_a"/>
    <!-- end walls: the back and front cameras see these along the corridor -->
    <geom name="wall_start_0" class="static" type="box" pos="-0.05 0 1.35" size="1.3 0.05 1.35" euler="0 0 90" material="brick"/>
    <geom name="wall_end_0" class="static" type="box" pos="16.05 0 1.35" size="1.3 0.05 1.35" euler="0 0 -90" material="wall_a"/>
    <!-- doors along the walls (flush, collidable) -->
    <geom name="door_l0" class="static" type="box" pos="3 1.18 1.05" size="0.45 0.02 1.05" material="door"/>
    <geom name="door_l1" class="static" type="box" pos="7 1.18 1.05" size="0.45 0.02 1.05" material="door"/>
    <geom name="door_l2" class="static" type="box" pos="11 1.18 1.05" size="0.45 0.02 1.05" material="door"/>
    <geom name="door_l3" class="static" type="box" pos="14 1.18 1.05" size="0.45 0.02 1.05" material="door"/>
    <geom name="door_r0" class="static" type="box" pos="5 -1.18 1.05" size="0.45 0.02 1.05" euler="0 0 180" material="door"/>
    <geom name="door_r1" class="static" type="box" pos="9 -1.18 1.05" size="0.45 0.02 1.05" euler="0 0 180" material="door"/>
    <geom name="door_r2" class="static" type="box" pos="13 -1.18 1.05" size="0.45 0.02 1.05" euler="0 0 180" material="door"/>
    <!-- structures at the ends: a bookcase and cabinets at the far end, a cabinet and a plant at the start -->
    <geom name="bookcase_end" class="static" type="box" pos="15.8 -0.45 0.95" size="0.7 0.175 0.95" euler="0 0 -90" material="books"/>
    <geom name="cabinet_end_0" class="static" type="box" pos="15.73 0.55 0.65" size="0.29 0.25 0.65" euler="0 0 -90" material="cabinet"/>
    <geom name="cabinet_start" class="static" type="box" pos="0.27 0.75 0.65" size="0.29 0.25 0.65" euler="0 0 90" material="cabinet"/>
    <geom name="plant_start_pot" class="static" type="cylinder" pos="0.3 -0.85 0.2" size="0.2 0.2" material="pot"/>
    <geom name="plant_start_leaves" class="static" type="ellipsoid" pos="0.3 -0.85 0.85" size="0.3 0.3 0.5" material="plant"/>
    <geom name="plant_mid_pot" class="static" type="cylinder" pos="8 0.95 0.2" size="0.2 0.2" material="pot"/>
    <geom name="plant_mid_leaves" class="static" type="ellipsoid" pos="8 0.95 0.85" size="0.25 0.25 0.45" material="plant"/>
    <geom name="bench_mid" class="static" type="box" pos="10 -0.98 0.22" size="0.6 0.2 0.22" material="metal"/>
    <!-- decoration (group 1) -->
    <geom name="painting_end" class="decor" type="box" pos="15.994 0.55 1.8" size="0.45 0.005 0.35" euler="0 0 -90" material="painting_0"/>
    <geom name="window_start" class="decor" type="box" pos="0.006 -0.1 1.7" size="0.45 0.005 0.5" euler="0 0 90" material="window"/>
    <geom name="poster_l0" class="decor" type="box" pos="1.5 1.194 1.5" size="0.3 0.005 0.4" material="poster_1"/>
    <geom name="poster_l1" class="decor" type="box" pos="9 1.194 1.5" size="0.3 0.005 0.4" material="poster_2"/>
    <geom name="board_r0" class="decor" type="box" pos="2.5 -1.194 1.5" size="0.6 0.005 0.4" euler="0 0 180" material="whiteboard"/>
    <geom name="poster_r0" class="decor" type="box" pos="7 -1.194 1.5" size="0.3 0.005 0.4" euler="0 0 180" material="poster_4"/>
    <geom name="poster_r1" class="decor" type="box" pos="11.2 -1.194 1.5" size="0.3 0.005 0.4" euler="0 0 180" material="poster_7"/>
    <!-- named sites: spawn at the start facing +x, a person entering 3 m ahead, the corridor's end -->
    <site name="spawn" class="marker" pos="1 0 0" euler="0 0 0"/>
    <site name="person_enter" class="marker" pos="4 0 0"/>
    <site name="corridor_end" class="marker" pos="15 0 0"/>
  </worldbody>
</mujoco>
