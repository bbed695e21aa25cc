# The Franka Emika Panda at Baxter's table: the same world and the same standing instruction, "put all the
# blocks except the red ones in the bin", while a person puts blocks down one at a time. The Panda stands on
# its stand beside the table's near edge (robots/panda_model.py); its arm is commanded at 20 Hz.
name: panda-table
world: baxter-table
robot: panda
task: {ltl: "& G F & S N_red G ! binned_red"}
plant: {time_step: 0.002, discrete_contact_approximation: sap, contact_model: point}
planner_rate_hz: 10
planning_latency_s: 0.1
max_sim_s: 600
lidar: {enabled: false}
