id: pub-06-d
domain: house
seed: 206
demonstration:
- object: red_square_tile
  place:
    reference: 0
    relation: top right
  say: The floor starts with a red square tile.
- object: red_square_tile
  place:
    reference: 1
    relation: right
  say: Then another red square tile.
- object: wood_long_rectangular_tile
  place:
    reference: 1
    relation: top
    yaw: 90
  say: This long wooden tile is a wall on the left.
- object: wood_long_rectangular_tile
  place:
    reference: 2
    relation: top
    yaw: 90
  say: And a long wood tile as the right wall.
- object: orange_curve_block
  place:
    reference: 3
    relation: top
  say: An orange curve block for the roof.
- object: orange_curve_block
  place:
    reference: 5
    relation: right
  say: Second orange curve block for the roof.
teach:
  object: blue_long_rectangular_tile
  say: This is a blue long rectangular tile. It is blue and it is good for supporting.
request:
  say: Please build a house with blue walls and a yellow roof.
inventory:
- red_square_tile
- red_square_tile
- blue_long_rectangular_tile
- blue_long_rectangular_tile
- wood_long_rectangular_tile
- yellow_curve_block
- yellow_curve_block
- orange_curve_block
- blue_square_tile
- prop_eraser
expected:
- red_square_tile
- red_square_tile
- blue_long_rectangular_tile
- blue_long_rectangular_tile
- yellow_curve_block
- yellow_curve_block
