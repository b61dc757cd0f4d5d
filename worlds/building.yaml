# A building: 50 x 40 m, a lobby along the left wall and sixteen rooms
# in four bands, joined by doorways. Drawn by tools/worlds/draw_building.py
# (which also writes this file); docs/WORLDS.md "Floor plans".
# 64 robots start in the lobby; 48 pucks lie in the rooms; home is the lobby's left part.
name: building
time_step_s: 0.1
time_limit_s: 7200
floor_plan:
  image: plans/building.png   # 1000 x 800 px; dark pixels are walls
  size_m: [50.0, 40.0]
# No arena: it is the plan's extent, 50 x 40 m.
home: {x_min_m: 0.3, x_max_m: 3.0, y_min_m: 0.3, y_max_m: 39.7}
pucks:
  list:
    - {x_m: 9.17, y_m: 3.05, colour: red}
    - {x_m: 13.26, y_m: 6.56, colour: red}
    - {x_m: 9.01, y_m: 7.18, colour: blue}
    - {x_m: 20.23, y_m: 2.81, colour: red}
    - {x_m: 24.79, y_m: 6.95, colour: green}
    - {x_m: 20.10, y_m: 7.29, colour: green}
    - {x_m: 31.50, y_m: 2.74, colour: blue}
    - {x_m: 35.77, y_m: 7.03, colour: green}
    - {x_m: 31.68, y_m: 7.23, colour: green}
    - {x_m: 42.09, y_m: 3.48, colour: red}
    - {x_m: 46.32, y_m: 6.92, colour: green}
    - {x_m: 42.56, y_m: 6.65, colour: red}
    - {x_m: 9.29, y_m: 12.54, colour: green}
    - {x_m: 13.87, y_m: 17.26, colour: blue}
    - {x_m: 9.37, y_m: 17.38, colour: red}
    - {x_m: 20.11, y_m: 13.20, colour: green}
    - {x_m: 24.79, y_m: 17.08, colour: green}
    - {x_m: 20.26, y_m: 17.34, colour: red}
    - {x_m: 31.74, y_m: 12.97, colour: red}
    - {x_m: 35.86, y_m: 16.56, colour: red}
    - {x_m: 31.50, y_m: 17.15, colour: red}
    - {x_m: 42.79, y_m: 13.32, colour: blue}
    - {x_m: 46.48, y_m: 16.89, colour: blue}
    - {x_m: 42.47, y_m: 16.52, colour: blue}
    - {x_m: 9.26, y_m: 22.67, colour: red}
    - {x_m: 13.32, y_m: 26.56, colour: green}
    - {x_m: 9.57, y_m: 26.63, colour: blue}
    - {x_m: 20.05, y_m: 22.89, colour: blue}
    - {x_m: 25.07, y_m: 26.58, colour: red}
    - {x_m: 20.25, y_m: 27.05, colour: green}
    - {x_m: 31.68, y_m: 23.32, colour: blue}
    - {x_m: 36.06, y_m: 26.78, colour: blue}
    - {x_m: 31.22, y_m: 26.86, colour: red}
    - {x_m: 42.68, y_m: 23.46, colour: blue}
    - {x_m: 46.35, y_m: 26.68, colour: blue}
    - {x_m: 42.03, y_m: 26.73, colour: green}
    - {x_m: 9.28, y_m: 33.09, colour: blue}
    - {x_m: 13.46, y_m: 36.50, colour: green}
    - {x_m: 9.22, y_m: 36.87, colour: green}
    - {x_m: 20.37, y_m: 33.45, colour: blue}
    - {x_m: 24.89, y_m: 37.02, colour: red}
    - {x_m: 20.42, y_m: 37.18, colour: green}
    - {x_m: 30.85, y_m: 33.40, colour: green}
    - {x_m: 35.98, y_m: 37.37, colour: red}
    - {x_m: 31.60, y_m: 36.89, colour: blue}
    - {x_m: 42.20, y_m: 32.60, colour: green}
    - {x_m: 46.83, y_m: 36.56, colour: red}
    - {x_m: 41.87, y_m: 36.71, colour: blue}
robots:
  - {name: robot0, x_m: 3.8, y_m: 1.0, heading_deg: 0}
  - {name: robot1, x_m: 3.8, y_m: 2.2, heading_deg: 0}
  - {name: robot2, x_m: 3.8, y_m: 3.4, heading_deg: 0}
  - {name: robot3, x_m: 3.8, y_m: 4.6, heading_deg: 0}
  - {name: robot4, x_m: 3.8, y_m: 5.8, heading_deg: 0}
  - {name: robot5, x_m: 3.8, y_m: 7.0, heading_deg: 0}
  - {name: robot6, x_m: 3.8, y_m: 8.2, heading_deg: 0}
  - {name: robot7, x_m: 3.8, y_m: 9.4, heading_deg: 0}
  - {name: robot8, x_m: 3.8, y_m: 10.6, heading_deg: 0}
  - {name: robot9, x_m: 3.8, y_m: 11.8, heading_deg: 0}
  - {name: robot10, x_m: 3.8, y_m: 13.0, heading_deg: 0}
  - {name: robot11, x_m: 3.8, y_m: 14.2, heading_deg: 0}
  - {name: robot12, x_m: 3.8, y_m: 15.4, heading_deg: 0}
  - {name: robot13, x_m: 3.8, y_m: 16.6, heading_deg: 0}
  - {name: robot14, x_m: 3.8, y_m: 17.8, heading_deg: 0}
  - {name: robot15, x_m: 3.8, y_m: 19.0, heading_deg: 0}
  - {name: robot16, x_m: 3.8, y_m: 20.2, heading_deg: 0}
  - {name: robot17, x_m: 3.8, y_m: 21.4, heading_deg: 0}
  - {name: robot18, x_m: 3.8, y_m: 22.6, heading_deg: 0}
  - {name: robot19, x_m: 3.8, y_m: 23.8, heading_deg: 0}
  - {name: robot20, x_m: 3.8, y_m: 25.0, heading_deg: 0}
  - {name: robot21, x_m: 3.8, y_m: 26.2, heading_deg: 0}
  - {name: robot22, x_m: 3.8, y_m: 27.4, heading_deg: 0}
  - {name: robot23, x_m: 3.8, y_m: 28.6, heading_deg: 0}
  - {name: robot24, x_m: 3.8, y_m: 29.8, heading_deg: 0}
  - {name: robot25, x_m: 3.8, y_m: 31.0, heading_deg: 0}
  - {name: robot26, x_m: 3.8, y_m: 32.2, heading_deg: 0}
  - {name: robot27, x_m: 3.8, y_m: 33.4, heading_deg: 0}
  - {name: robot28, x_m: 3.8, y_m: 34.6, heading_deg: 0}
  - {name: robot29, x_m: 3.8, y_m: 35.8, heading_deg: 0}
  - {name: robot30, x_m: 3.8, y_m: 37.0, heading_deg: 0}
  - {name: robot31, x_m: 3.8, y_m: 38.2, heading_deg: 0}
  - {name: robot32, x_m: 4.9, y_m: 1.6, heading_deg: 0}
  - {name: robot33, x_m: 4.9, y_m: 2.8, heading_deg: 0}
  - {name: robot34, x_m: 4.9, y_m: 4.0, heading_deg: 0}
  - {name: robot35, x_m: 4.9, y_m: 5.2, heading_deg: 0}
  - {name: robot36, x_m: 4.9, y_m: 6.4, heading_deg: 0}
  - {name: robot37, x_m: 4.9, y_m: 7.6, heading_deg: 0}
  - {name: robot38, x_m: 4.9, y_m: 8.8, heading_deg: 0}
  - {name: robot39, x_m: 4.9, y_m: 10.0, heading_deg: 0}
  - {name: robot40, x_m: 4.9, y_m: 11.2, heading_deg: 0}
  - {name: robot41, x_m: 4.9, y_m: 12.4, heading_deg: 0}
  - {name: robot42, x_m: 4.9, y_m: 13.6, heading_deg: 0}
  - {name: robot43, x_m: 4.9, y_m: 14.8, heading_deg: 0}
  - {name: robot44, x_m: 4.9, y_m: 16.0, heading_deg: 0}
  - {name: robot45, x_m: 4.9, y_m: 17.2, heading_deg: 0}
  - {name: robot46, x_m: 4.9, y_m: 18.4, heading_deg: 0}
  - {name: robot47, x_m: 4.9, y_m: 19.6, heading_deg: 0}
  - {name: robot48, x_m: 4.9, y_m: 20.8, heading_deg: 0}
  - {name: robot49, x_m: 4.9, y_m: 22.0, heading_deg: 0}
  - {name: robot50, x_m: 4.9, y_m: 23.2, heading_deg: 0}
  - {name: robot51, x_m: 4.9, y_m: 24.4, heading_deg: 0}
  - {name: robot52, x_m: 4.9, y_m: 25.6, heading_deg: 0}
  - {name: robot53, x_m: 4.9, y_m: 26.8, heading_deg: 0}
  - {name: robot54, x_m: 4.9, y_m: 28.0, heading_deg: 0}
  - {name: robot55, x_m: 4.9, y_m: 29.2, heading_deg: 0}
  - {name: robot56, x_m: 4.9, y_m: 30.4, heading_deg: 0}
  - {name: robot57, x_m: 4.9, y_m: 31.6, heading_deg: 0}
  - {name: robot58, x_m: 4.9, y_m: 32.8, heading_deg: 0}
  - {name: robot59, x_m: 4.9, y_m: 34.0, heading_deg: 0}
  - {name: robot60, x_m: 4.9, y_m: 35.2, heading_deg: 0}
  - {name: robot61, x_m: 4.9, y_m: 36.4, heading_deg: 0}
  - {name: robot62, x_m: 4.9, y_m: 37.6, heading_deg: 0}
  - {name: robot63, x_m: 4.9, y_m: 38.8, heading_deg: 0}
