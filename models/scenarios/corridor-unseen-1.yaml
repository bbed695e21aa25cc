# The Turtlebot at the start of corridor-unseen-1: all five behaviours can be done from here.
# behaviours: each behaviour's ground truth (the robot ends in the box, heading within yaw_tol_deg
# of yaw_deg) and the scripted demonstrator's route (straight_m ahead, then turn_deg, left positive).
name: corridor-unseen-1
world: corridor-unseen-1
robot: turtlebot
start: {x: 0.0, y: 0.0, yaw_deg: 0}
plant: {time_step: 0.004}
planner_rate_hz: 10
planning_latency_s: 0.1
max_sim_s: 120
lidar: {enabled: true, rays: 270, fov_deg: 270, range_max: 5.6, noise_std: 0.01, rate_hz: 30}
behaviours:
  turn_left: {x0: -0.35, y0: -0.35, x1: 0.35, y1: 0.35, yaw_deg: 90, yaw_tol_deg: 30, straight_m: 0.0, turn_deg: 90}
  turn_right: {x0: -0.35, y0: -0.35, x1: 0.35, y1: 0.35, yaw_deg: -90, yaw_tol_deg: 30, straight_m: 0.0, turn_deg: -90}
  corridor_end: {x0: 5.2, y0: -0.525, x1: 6.2, y1: 0.525, yaw_deg: 0, yaw_tol_deg: 30, straight_m: 5.75, turn_deg: 0}
  intersection_left: {x0: 3.275, y0: -0.35, x1: 4.325, y1: 1.525, yaw_deg: 90, yaw_tol_deg: 30, straight_m: 3.8, turn_deg: 90}
  intersection_right: {x0: 3.275, y0: -1.525, x1: 4.325, y1: 0.35, yaw_deg: -90, yaw_tol_deg: 30, straight_m: 3.8, turn_deg: -90}
  # the Movo's own: turns in place (as the turns on the spot), and straight to the intersection
  inplace_left: {x0: -0.35, y0: -0.35, x1: 0.35, y1: 0.35, yaw_deg: 90, yaw_tol_deg: 30, straight_m: 0.0, turn_deg: 90}
  inplace_right: {x0: -0.35, y0: -0.35, x1: 0.35, y1: 0.35, yaw_deg: -90, yaw_tol_deg: 30, straight_m: 0.0, turn_deg: -90}
  intersection: {x0: 3.275, y0: -0.35, x1: 4.325, y1: 0.35, yaw_deg: 0, yaw_tol_deg: 30, straight_m: 3.8, turn_deg: 0}
