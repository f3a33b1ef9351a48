<?xml version="1.0" encoding="utf-8"?>
<!--
  rigbench object room (paper 003): an empty 26 x 22 m room (x in [-13, 13], y in [-11, 11], inner wall faces) with
  2.7 m walls, for the multi-view recognition experiments. Nothing stands in it: the twenty objects of
  sim/objects.py are added by placements (sim.objects.add_objects). The room holds them on a 5 x 4 grid with 5 m
  spacing (x in {-10, -5, 0, 5, 10}, y in {-7.5, -2.5, 2.5, 7.5}), each circled at 1.5 m as in paper 003, III-A,
  with 2 m transit lanes between neighbouring circles, 1.5 m to the east and west walls and 2 m to the north and
  south walls. No ceiling (nothing for a depth camera to mistake for an object, and cheaper to render).
  Site: spawn, in the south-west corner area, facing the room's centre.
-->
<mujoco model="object_room">
  <!-- No top-level defaults: a robot attached with dm_control.mjcf inherits nothing from the scene. -->
  <default>
    <default class="static">
      <!-- collidable, group 0: what the occupancy grid rasterises -->
      <geom group="0"/>
    </default>
    <default class="marker">
      <site group="5" type="sphere" size="0.01" rgba="0 0 0 0"/>
    </default>
  </default>

  <asset>
    <texture name="paint" type="cube" file="textures/paint.png"/>
    <texture name="wall_stripe" type="cube" file="textures/wall_stripe.png"/>
    <texture name="wall_dots" type="cube" file="textures/wall_dots.png"/>
    <texture name="linoleum" type="2d" file="textures/linoleum.png"/>
    <material name="floor" texture="linoleum" rgba="0.9 0.9 0.88 1" specular="0.1" shininess="0.1" texrepeat="0.5 0.5" texuniform="true"/>
    <material name="wall_a" texture="paint" rgba="0.95 0.93 0.88 1" specular="0.1" shininess="0.1"/>
    <material name="wall_b" texture="wall_stripe" rgba="0.85 0.92 0.95 1" specular="0.1" shininess="0.1"/>
    <material name="wall_c" texture="wall_dots" rgba="0.92 0.95 0.88 1" specular="0.1" shininess="0.1"/>
  </asset>

  <worldbody>
    <!-- Slanted directional lights; castshadow left unset (sim/visual.py turns shadows off). -->
    <light name="sun_1" directional="true" pos="0 0 5" dir="0.45 0.3 -1" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <light name="sun_2" directional="true" pos="0 0 5" dir="-0.5 0.25 -0.8" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <light name="sun_3" directional="true" pos="0 0 5" dir="0.1 -0.6 -0.9" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <!-- floor: z = 0, exactly the room's inside -->
    <geom name="floor" class="static" type="plane" pos="0 0 0" size="13 11 0.1" material="floor"/>
    <!-- walls: 2 m (north, south) and 2.22 m (west, east) segments, each shows its texture once (cube mapping);
         local -y faces the room. The west and east walls run past the corners to close them. -->
    <geom name="wall_n_00" class="static" type="box" pos="-12 11.05 1.35" size="1 0.05 1.35" material="wall_a"/>
    <geom name="wall_n_01" class="static" type="box" pos="-10 11.05 1.35" size="1 0.05 1.35" material="wall_b"/>
    <geom name="wall_n_02" class="static" type="box" pos="-8 11.05 1.35" size="1 0.05 1.35" material="wall_a"/>
    <geom name="wall_n_03" class="static" type="box" pos="-6 11.05 1.35" size="1 0.05 1.35" material="wall_b"/>
    <geom name="wall_n_04" class="static" type="box" pos="-4 11.05 1.35" size="1 0.05 1.35" material="wall_a"/>
    <geom name="wall_n_05" class="static" type="box" pos="-2 11.05 1.35" size="1 0.05 1.35" material="wall_b"/>
    <geom name="wall_n_06" class="static" type="box" pos="0 11.05 1.35" size="1 0.05 1.35" material="wall_a"/>
    <geom name="wall_n_07" class="static" type="box" pos="2 11.05 1.35" size="1 0.05 1.35" material="wall_b"/>
    <geom name="wall_n_08" class="static" type="box" pos="4 11.05 1.35" size="1 0.05 1.35" material="wall_a"/>
    <geom name="wall_n_09" class="static" type="box" pos="6 11.05 1.35" size="1 0.05 1.35" material="wall_b"/>
    <geom name="wall_n_10" class="static" type="box" pos="8 11.05 1.35" size="1 0.05 1.35" material="wall_a"/>
    <geom name="wall_n_11" class="static" type="box" pos="10 11.05 1.35" size="1 0.05 1.35" material="wall_b"/>
    <geom name="wall_n_12" class="static" type="box" pos="12 11.05 1.35" size="1 0.05 1.35" material="wall_a"/>
    <geom name="wall_s_00" class="static" type="box" pos="-12 -11.05 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_b"/>
    <geom name="wall_s_01" class="static" type="box" pos="-10 -11.05 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_a"/>
    <geom name="wall_s_02" class="static" type="box" pos="-8 -11.05 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_b"/>
    <geom name="wall_s_03" class="static" type="box" pos="-6 -11.05 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_a"/>
    <geom name="wall_s_04" class="static" type="box" pos="-4 -11.05 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_b"/>
    <geom name="wall_s_05" class="static" type="box" pos="-2 -11.05 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_a"/>
    <geom name="wall_s_06" class="static" type="box" pos="0 -11.05 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_b"/>
    <geom name="wall_s_07" class="static" type="box" pos="2 -11.05 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_a"/>
    <geom name="wall_s_08" class="static" type="box" pos="4 -11.05 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_b"/>
    <geom name="wall_s_09" class="static" type="box" pos="6 -11.05 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_a"/>
    <geom name="wall_s_10" class="static" type="box" pos="8 -11.05 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_b"/>
    <geom name="wall_s_11" class="static" type="box" pos="10 -11.05 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_a"/>
    <geom name="wall_s_12" class="static" type="box" pos="12 -11.05 1.35" size="1 0.05 1.35" euler="0 0 180" material="wall_b"/>
    <geom name="wall_w_00" class="static" type="box" pos="-13.05 -9.99 1.35" size="1.11 0.05 1.35" euler="0 0 90" material="wall_c"/>
    <geom name="wall_w_01" class="static" type="box" pos="-13.05 -7.77 1.35" size="1.11 0.05 1.35" euler="0 0 90" material="wall_a"/>
    <geom name="wall_w_02" class="static" type="box" pos="-13.05 -5.55 1.35" size="1.11 0.05 1.35" euler="0 0 90" material="wall_c"/>
    <geom name="wall_w_03" class="static" type="box" pos="-13.05 -3.33 1.35" size="1.11 0.05 1.35" euler="0 0 90" material="wall_a"/>
    <geom name="wall_w_04" class="static" type="box" pos="-13.05 -1.11 1.35" size="1.11 0.05 1.35" euler="0 0 90" material="wall_c"/>
    <geom name="wall_w_05" class="static" type="box" pos="-13.05 1.11 1.35" size="1.11 0.05 1.35" euler="0 0 90" material="wall_a"/>
    <geom name="wall_w_06" class="static" type="box" pos="-13.05 3.33 1.35" size="1.11 0.05 1.35" euler="0 0 90" material="wall_c"/>
    <geom name="wall_w_07" class="static" type="box" pos="-13.05 5.55 1.35" size="1.11 0.05 1.35" euler="0 0 90" material="wall_a"/>
    <geom name="wall_w_08" class="static" type="box" pos="-13.05 7.77 1.35" size="1.11 0.05 1.35" euler="0 0 90" material="wall_c"/>
    <geom name="wall_w_09" class="static" type="box" pos="-13.05 9.99 1.35" size="1.11 0.05 1.35" euler="0 0 90" material="wall_a"/>
    <geom name="wall_e_00" class="static" type="box" pos="13.05 -9.99 1.35" size="1.11 0.05 1.35" euler="0 0 -90" material="wall_a"/>
    <geom name="wall_e_01" class="static" type="box" pos="13.05 -7.77 1.35" size="1.11 0.05 1.35" euler="0 0 -90" material="wall_c"/>
    <geom name="wall_e_02" class="static" type="box" pos="13.05 -5.55 1.35" size="1.11 0.05 1.35" euler="0 0 -90" material="wall_a"/>
    <geom name="wall_e_03" class="static" type="box" pos="13.05 -3.33 1.35" size="1.11 0.05 1.35" euler="0 0 -90" material="wall_c"/>
    <geom name="wall_e_04" class="static" type="box" pos="13.05 -1.11 1.35" size="1.11 0.05 1.35" euler="0 0 -90" material="wall_a"/>
    <geom name="wall_e_05" class="static" type="box" pos="13.05 1.11 1.35" size="1.11 0.05 1.35" euler="0 0 -90" material="wall_c"/>
    <geom name="wall_e_06" class="static" type="box" pos="13.05 3.33 1.35" size="1.11 0.05 1.35" euler="0 0 -90" material="wall_a"/>
    <geom name="wall_e_07" class="static" type="box" pos="13.05 5.55 1.35" size="1.11 0.05 1.35" euler="0 0 -90" material="wall_c"/>
    <geom name="wall_e_08" class="static" type="box" pos="13.05 7.77 1.35" size="1.11 0.05 1.35" euler="0 0 -90" material="wall_a"/>
    <geom name="wall_e_09" class="static" type="box" pos="13.05 9.99 1.35" size="1.11 0.05 1.35" euler="0 0 -90" material="wall_c"/>
    <!-- the robot starts in the south-west corner area (1.7 m outside the nearest 1.5 m grid circle), facing the centre -->
    <site name="spawn" class="marker" pos="-12 -10 0" euler="0 0 40"/>
  </worldbody>
</mujoco>
