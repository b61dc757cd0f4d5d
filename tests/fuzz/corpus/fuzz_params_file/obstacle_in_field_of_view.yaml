# The literal reading of Obstacle Detected (SPEC section 4, "any laser range
# under 0.60 m"): every return of the 180-degree scan counts, beside the robot
# too. A robot with obstacles within 0.6 m on two opposite sides can then
# never clear the condition by turning in place, and freezes (docs/CONTROLLERS.md,
# "The jam"). Kept to show the jam and to measure what the reading changes.
collision_avoidance: {obstacle_in: field_of_view}
