id: pub-08-d
domain: house
seed: 208
demonstration:
- object: yellow_square_tile
  place:
    reference: 0
    relation: top right
  say: A yellow square tile is the floor.
- object: yellow_square_tile
  place:
    reference: 1
    relation: right
  say: A second yellow square tile for the floor.
- object: green_short_rectangular_tile
  place:
    reference: 1
    relation: top
    yaw: 90
  say: A green short rectangular tile as a support.
- object: green_short_rectangular_tile
  place:
    reference: 2
    relation: top
    yaw: 90
  say: Another green short rectangular tile as a support.
- object: yellow_curve_block
  place:
    reference: 3
    relation: top
  say: A yellow curve block as the roof.
teach:
  object: orange_square_tile
  say: This is an orange square tile, it is orange and it is for flooring.
request:
  say: Build the house again exactly like I showed you.
inventory:
- yellow_square_tile
- yellow_square_tile
- green_short_rectangular_tile
- green_short_rectangular_tile
- yellow_curve_block
- orange_square_tile
- orange_curve_block
- prop_ball
- prop_box
expected:
- yellow_square_tile
- yellow_square_tile
- green_short_rectangular_tile
- green_short_rectangular_tile
- yellow_curve_block
