# A corridor world (unseen map) for learned symbols (dissertation ch. 7): corridors 1.35 m wide;
# side openings at the start, a crossing ahead and a dead end beyond it, an L turn off the right branch.
# Corridors are boxes of free floor (x0, y0, x1, y1 in W, m); walls line their union.
kind: corridor
name: corridor-unseen-3
wall_thickness: 0.05
wall_height: 0.4
corridors:
  - {x0: -2.6, y0: -0.675, x1: 5.8, y1: 0.675}
  - {x0: -0.675, y0: 0.675, x1: 0.675, y1: 2.875}
  - {x0: -0.675, y0: -3.875, x1: 0.675, y1: -0.675}
  - {x0: 2.625, y0: 0.675, x1: 3.975, y1: 3.275}
  - {x0: 2.625, y0: -4.075, x1: 3.975, y1: -0.675}
  - {x0: 0.625, y0: -4.075, x1: 3.975, y1: -2.725}
overhead_camera:
  camera_mode: geometric
  height_m: 7.4
  camera: {width: 640, height: 480, fps: 30}
  focal_px: 420
