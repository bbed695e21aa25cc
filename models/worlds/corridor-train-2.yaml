# A corridor world (training map) for learned symbols (dissertation ch. 7): corridors 1.2 m wide;
# side openings at the start, a crossing ahead and a dead end beyond it, a T behind the start.
# Corridors are boxes of free floor (x0, y0, x1, y1 in W, m); walls line their union.
kind: corridor
name: corridor-train-2
wall_thickness: 0.05
wall_height: 0.4
corridors:
  - {x0: -0.6, y0: -1.5, x1: 0.6, y1: 6.0}
  - {x0: -3.6, y0: -0.6, x1: -0.6, y1: 0.6}
  - {x0: 0.6, y0: -0.6, x1: 3.1, y1: 0.6}
  - {x0: -3.1, y0: 2.9, x1: -0.6, y1: 4.1}
  - {x0: 0.6, y0: 2.9, x1: 4.1, y1: 4.1}
  - {x0: -2.0, y0: -2.7, x1: 2.0, y1: -1.5}
overhead_camera:
  camera_mode: geometric
  height_m: 8.6
  camera: {width: 640, height: 480, fps: 30}
  focal_px: 420
