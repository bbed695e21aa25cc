# The 3-room Cleanup World of the RSS 2017 corpus (datasets/cleanup-rss2017),
# 9 ft x 9 ft between the outer walls' centre lines (8 cells of 0.3429 m).
# Grid extents are walls-inclusive cell coordinates; poses are metres in W.
kind: cleanup
name: cleanup-3room
cell_size: 0.3429
wall_thickness: 0.04
wall_height: 0.25
door_width: 0.45
rooms:
  - {name: room0, colour: red, left: 0, bottom: 0, right: 8, top: 4}
  - {name: room1, colour: green, left: 0, bottom: 4, right: 4, top: 8}
  - {name: room2, colour: blue, left: 4, bottom: 4, right: 8, top: 8}
doors:
  - {name: door0, x: 6, y: 4}
  - {name: door1, x: 2, y: 4}
blocks:
  - {name: block0, x: 1.03, y: 0.69, size: 0.11, shape: chair, colour: yellow, tag_id: 1}
labels: {R: room0, C: room1, B: room2}
overhead_camera:
  camera_mode: geometric
  height_m: 3.5
  camera: {width: 640, height: 480, fps: 30}
  focal_px: 420
