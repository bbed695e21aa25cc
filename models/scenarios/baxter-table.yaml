# Baxter at a table (dissertation 5.3.2): "put all the blocks except the red ones in the bin", a standing
# instruction while a person puts blocks down one at a time. The left arm is commanded at 10 Hz.
name: baxter-table
world: baxter-table
robot: baxter
task: {ltl: "& G F & S N_red G ! binned_red"}
plant: {time_step: 0.002, discrete_contact_approximation: sap, contact_model: point}
planner_rate_hz: 10
planning_latency_s: 0.1
max_sim_s: 600
lidar: {enabled: false}
