# The Turtlebot in the four-room world (green room start), given a temporal
# task: reach the blue room and never enter the red one.
name: cleanup-4room
world: cleanup-4room
robot: turtlebot
start: {x: 2.06, y: 0.69, yaw_deg: 90}
task: {ltl: "& F B G ! R"}
plant: {time_step: 0.004}
planner_rate_hz: 10
planning_latency_s: 0.1
max_sim_s: 300
lidar: {enabled: true, rays: 270, fov_deg: 270, range_max: 5.6, noise_std: 0.01, rate_hz: 30}
