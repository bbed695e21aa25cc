# A corridor world (training map) for learned symbols (dissertation ch. 7): corridors 1.3 m wide;
# side openings at the start, a crossing ahead and a dead end beyond it, a T behind the start.
# Corridors are boxes of free floor (x0, y0, x1, y1 in W, m); walls line their union.
kind: corridor
name: corridor-train-5
wall_thickness: 0.05
wall_height: 0.4
corridors:
  - {x0: -0.65, y0: -7.0, x1: 0.65, y1: 3.0}
  - {x0: 0.65, y0: -0.65, x1: 3.15, y1: 0.65}
  - {x0: -4.15, y0: -0.65, x1: -0.65, y1: 0.65}
  - {x0: 0.65, y0: -5.15, x1: 2.65, y1: -3.85}
  - {x0: -3.65, y0: -5.15, x1: -0.65, y1: -3.85}
  - {x0: -2.0, y0: 3.0, x1: 2.0, y1: 4.3}
overhead_camera:
  camera_mode: geometric
  height_m: 10.9
  camera: {width: 640, height: 480, fps: 30}
  focal_px: 420
