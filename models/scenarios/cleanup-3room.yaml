# The Turtlebot in the 3-room Cleanup World: "take the block to the blue room".
name: cleanup-3room
world: cleanup-3room
robot: turtlebot
start: {x: 2.06, y: 2.06, yaw_deg: -90}
task: {goal: blockInRoom block0 roomIsBlue}
plant: {time_step: 0.004}
planner_rate_hz: 10
planning_latency_s: 0.1
max_sim_s: 300
lidar: {enabled: true, rays: 270, fov_deg: 270, range_max: 5.6, noise_std: 0.01, rate_hz: 30}
