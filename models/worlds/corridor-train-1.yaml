# A corridor world (training map) for learned symbols (dissertation ch. 7): corridors 1.0 m wide;
# side openings at the start, a crossing ahead and a dead end beyond it, an L turn off the left branch.
# Corridors are boxes of free floor (x0, y0, x1, y1 in W, m); walls line their union.
kind: corridor
name: corridor-train-1
wall_thickness: 0.05
wall_height: 0.4
corridors:
  - {x0: -2.0, y0: -0.5, x1: 6.5, y1: 0.5}
  - {x0: -0.5, y0: 0.5, x1: 0.5, y1: 3.0}
  - {x0: -0.5, y0: -3.5, x1: 0.5, y1: -0.5}
  - {x0: 3.5, y0: 0.5, x1: 4.5, y1: 3.5}
  - {x0: 3.5, y0: -3.0, x1: 4.5, y1: -0.5}
  - {x0: 3.5, y0: 2.5, x1: 6.5, y1: 3.5}
overhead_camera:
  camera_mode: geometric
  height_m: 7.1
  camera: {width: 640, height: 480, fps: 30}
  focal_px: 420
