id: pub-05-d
domain: house
seed: 205
demonstration:
- object: green_square_tile
  place:
    reference: 0
    relation: top right
  say: Green square tile for the floor.
- object: green_square_tile
  place:
    reference: 1
    relation: right
  say: And one more green square tile.
- object: blue_short_rectangular_block
  place:
    reference: 1
    relation: top
    yaw: 90
  say: This blue short rectangular block is a column, it supports the roof.
- object: blue_short_rectangular_block
  place:
    reference: 2
    relation: top
    yaw: 90
  say: Second blue column.
- object: orange_curve_block
  place:
    reference: 3
    relation: top
  say: I finish with an orange curve block as the roof.
- object: orange_curve_block
  place:
    reference: 5
    relation: right
  say: The roof needs one more orange curve block.
teach:
  object: yellow_short_rectangular_tile
  say: Here is a yellow short rectangular tile. It is yellow and can support things.
request:
  say: Build the same house but with yellow pillars.
inventory:
- green_square_tile
- green_square_tile
- yellow_short_rectangular_tile
- yellow_short_rectangular_tile
- blue_short_rectangular_block
- orange_curve_block
- orange_curve_block
- yellow_curve_block
- yellow_square_tile
- prop_eraser
- prop_box
expected:
- green_square_tile
- green_square_tile
- yellow_short_rectangular_tile
- yellow_short_rectangular_tile
- orange_curve_block
- orange_curve_block
