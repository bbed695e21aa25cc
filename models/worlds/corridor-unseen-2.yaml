# A corridor world (unseen map) for learned symbols (dissertation ch. 7): corridors 1.25 m wide;
# side openings at the start, a crossing ahead and a dead end beyond it, an L turn off the left branch.
# Corridors are boxes of free floor (x0, y0, x1, y1 in W, m); walls line their union.
kind: corridor
name: corridor-unseen-2
wall_thickness: 0.05
wall_height: 0.4
corridors:
  - {x0: -0.625, y0: -2.2, x1: 0.625, y1: 7.2}
  - {x0: -3.825, y0: -0.625, x1: -0.625, y1: 0.625}
  - {x0: 0.625, y0: -0.625, x1: 2.825, y1: 0.625}
  - {x0: -3.825, y0: 3.575, x1: -0.625, y1: 4.825}
  - {x0: 0.625, y0: 3.575, x1: 3.025, y1: 4.825}
  - {x0: -3.825, y0: 3.575, x1: -2.575, y1: 6.825}
overhead_camera:
  camera_mode: geometric
  height_m: 9.2
  camera: {width: 640, height: 480, fps: 30}
  focal_px: 420
