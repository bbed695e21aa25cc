# A corridor world (unseen map) for learned symbols (dissertation ch. 7): corridors 1.05 m wide;
# side openings at the start, a crossing ahead and a dead end beyond it, a T behind the start.
# Corridors are boxes of free floor (x0, y0, x1, y1 in W, m); walls line their union.
kind: corridor
name: corridor-unseen-1
wall_thickness: 0.05
wall_height: 0.4
corridors:
  - {x0: -1.8, y0: -0.525, x1: 6.2, y1: 0.525}
  - {x0: -0.525, y0: 0.525, x1: 0.525, y1: 3.325}
  - {x0: -0.525, y0: -3.325, x1: 0.525, y1: -0.525}
  - {x0: 3.275, y0: 0.525, x1: 4.325, y1: 3.325}
  - {x0: 3.275, y0: -3.725, x1: 4.325, y1: -0.525}
  - {x0: -2.85, y0: -2.0, x1: -1.8, y1: 2.0}
overhead_camera:
  camera_mode: geometric
  height_m: 7.2
  camera: {width: 640, height: 480, fps: 30}
  focal_px: 420
