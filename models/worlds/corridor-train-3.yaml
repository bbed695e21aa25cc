# A corridor world (training map) for learned symbols (dissertation ch. 7): corridors 1.4 m wide;
# side openings at the start, a crossing ahead and a dead end beyond it.
# Corridors are boxes of free floor (x0, y0, x1, y1 in W, m); walls line their union.
kind: corridor
name: corridor-train-3
wall_thickness: 0.05
wall_height: 0.4
corridors:
  - {x0: -2.5, y0: -0.7, x1: 7.5, y1: 0.7}
  - {x0: -0.7, y0: 0.7, x1: 0.7, y1: 2.7}
  - {x0: -0.7, y0: -2.7, x1: 0.7, y1: -0.7}
  - {x0: 4.3, y0: 0.7, x1: 5.7, y1: 3.7}
  - {x0: 4.3, y0: -3.7, x1: 5.7, y1: -0.7}
overhead_camera:
  camera_mode: geometric
  height_m: 7.6
  camera: {width: 640, height: 480, fps: 30}
  focal_px: 420
