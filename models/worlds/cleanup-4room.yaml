# The four-room Cleanup World of the LTL experiments (Gopalan et al., RSS 2018;
# planning/domains/cleanup_4room.py): red and green below, blue and yellow above,
# a door in each shared wall. Propositions R, C (green: G is an operator), B, Y.
kind: cleanup
name: cleanup-4room
cell_size: 0.3429
wall_thickness: 0.04
wall_height: 0.25
door_width: 0.45
rooms:
  - {name: room_red, colour: red, left: 0, bottom: 0, right: 4, top: 4}
  - {name: room_green, colour: green, left: 4, bottom: 0, right: 8, top: 4}
  - {name: room_blue, colour: blue, left: 0, bottom: 4, right: 4, top: 8}
  - {name: room_yellow, colour: yellow, left: 4, bottom: 4, right: 8, top: 8}
doors:
  - {name: door_red_green, x: 4, y: 2}
  - {name: door_red_blue, x: 2, y: 4}
  - {name: door_green_yellow, x: 6, y: 4}
  - {name: door_blue_yellow, x: 4, y: 6}
blocks: []
labels: {R: room_red, C: room_green, B: room_blue, Y: room_yellow}
overhead_camera:
  camera_mode: geometric
  height_m: 3.5
  camera: {width: 640, height: 480, fps: 30}
  focal_px: 420
