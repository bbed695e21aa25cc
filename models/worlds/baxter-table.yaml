# The table-top world of the Baxter pick-and-place experiment (dissertation 5.3.2).
# W on the floor, z up; Baxter's base is welded at the origin facing +x, its
# left arm (shoulder near (0.06, 0.26, 1.06)) does the work. Rectangles are
# axis-aligned: centre (x, y) in W, length along x, width along y (m). Bin, aside
# and reveal lie where the left arm reaches the table top-down, holding a block (x 0.55 to 0.78;
# nearer the body the elbow meets the torso).
kind: table
name: baxter-table
table: {x: 0.75, y: 0.2, z: 0.75, length: 0.6, width: 1.2, thickness: 0.04}
bin: {x: 0.57, y: 0.6, length: 0.2, width: 0.2, wall_height: 0.08, wall_thickness: 0.01, floor_thickness: 0.01}
aside: {x: 0.63, y: 0.0, length: 0.16, width: 0.16}
reveal: {x: 0.68, y: 0.3, length: 0.2, width: 0.24}
block_size: 0.04
tag_edge: 0.036          # the printed square including its white border
block_contact: hydroelastic   # or "corners": point contact at corner spheres, about half the simulation cost
colours:
  red: [0.85, 0.15, 0.15]
  green: [0.15, 0.65, 0.25]
  blue: [0.15, 0.3, 0.85]
  yellow: [0.95, 0.85, 0.15]
tags:                    # tag36h11 ids per colour: every block has its own id
  red: [0, 1, 2, 3]
  green: [4, 5, 6, 7]
  blue: [8, 9, 10, 11]
  yellow: [12, 13, 14, 15]
camera: {width: 640, height: 400, fov_y_deg: 50, depth_min: 0.1, depth_max: 2.0}
