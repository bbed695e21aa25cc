# A corridor world (training map) for learned symbols (dissertation ch. 7): corridors 1.1 m wide;
# side openings at the start, a crossing ahead and a dead end beyond it, an L turn off the right branch.
# Corridors are boxes of free floor (x0, y0, x1, y1 in W, m); walls line their union.
kind: corridor
name: corridor-train-4
wall_thickness: 0.05
wall_height: 0.4
corridors:
  - {x0: -5.5, y0: -0.55, x1: 2.0, y1: 0.55}
  - {x0: -0.55, y0: -4.05, x1: 0.55, y1: -0.55}
  - {x0: -0.55, y0: 0.55, x1: 0.55, y1: 3.55}
  - {x0: -3.55, y0: -4.05, x1: -2.45, y1: -0.55}
  - {x0: -3.55, y0: 0.55, x1: -2.45, y1: 2.55}
  - {x0: -3.55, y0: 1.45, x1: -0.45, y1: 2.55}
overhead_camera:
  camera_mode: geometric
  height_m: 7.7
  camera: {width: 640, height: 480, fps: 30}
  focal_px: 420
