# Pioneer-like robots for troupe's Stage import tests: a sonar ring, a
# scanning laser, a gripper and a camera on one base; a scout with a fiducial
# finder on the same base. Included by arena.world and office.world.

# One sonar transducer: a single ray cone of 15 degrees out to 5 m.
define sonar_cell sensor
(
  size [ 0.01 0.05 0.01 ]   # draws only
  range [ 0 5.0 ]
  fov 15
  samples 1
)

# Eight transducers round the front, two short infrared cells at the back.
define sonar_ring ranger
(
  sonar_cell( pose [ 0.075  0.130 0  90 ] )
  sonar_cell( pose [ 0.115  0.115 0  50 ] )
  sonar_cell( pose [ 0.150  0.080 0  30 ] )
  sonar_cell( pose [ 0.170  0.025 0  10 ] )
  sonar_cell( pose [ 0.170 -0.025 0 -10 ] )
  sonar_cell( pose [ 0.150 -0.080 0 -30 ] )
  sonar_cell( pose [ 0.115 -0.115 0 -50 ] )
  sonar_cell( pose [ 0.075 -0.130 0 -90 ] )
  sensor( pose [ -0.2  0.05 0 170 ] range [ 0.02 0.4 ] fov 20 noise [ 0.0001 0 0 ] )
  sensor( pose [ -0.2 -0.05 0 190 ] range [ 0.02 0.4 ] fov 20 noise [ 0.0001 0 0 ] )
)

# A scanning laser: a ranger whose one sensor has many samples.
define scan_head sensor
(
  range [ 0.0 8.0 ]
  fov 180
  samples 181
)
define scanner ranger
(
  color "blue"             # draws only
  size [ 0.156 0.155 0.19 ]
  scan_head()
)

define base position
(
  drive "diff"
  localization "gps"
  color "red"
  gui_nose 1
  obstacle_return 1
  fiducial_return 1
  size [ 0.4 0.4 0.3 ]
  mass 9.0
  velocity_bounds [ -0.5 0.5 0 0 0 0 -90 90 ]
)

# Overrides the base's size; its devices come with every pioneer.
define pioneer base
(
  size [ 0.44 0.38 0.22 ]
  sonar_ring( pose [ 0 0 -0.03 0 ] )
  scanner( pose [ 0.05 0 0.1 0 ] )
  gripper()
  blobfinder( colors_count 3 colors [ "red" "green" "blue" ] range 3 fov 50 image [ 160 120 ] )
)

define scout base
(
  velocity_bounds [ -0.3 0.3 0 0 0 0 -120 120 ]
  fiducial( pose [ 0.1 0 0 0 ] range_max 4 fov 120 )
  block( points 4 point[0] [ 0 0 ] point[1] [ 1 0 ] point[2] [ 1 1 ] point[3] [ 0 1 ] z [ 0 0.2 ] )
)
