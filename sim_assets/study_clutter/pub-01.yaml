id: pub-01-d
domain: house
seed: 201
demonstration:
- object: blue_square_tile
  place:
    reference: 0
    relation: top right
  say: I start the floor with a blue square tile because it is good for flooring.
- object: blue_square_tile
  place:
    reference: 1
    relation: right
  say: Another blue square tile next to it, that's the rest of the floor.
- object: red_short_rectangular_block
  place:
    reference: 1
    relation: top
    yaw: 90
  say: On the left I put a red short rectangular block as a pillar to support the
    roof.
- object: red_short_rectangular_block
  place:
    reference: 2
    relation: top
    yaw: 90
  say: And the same red block on the right for the second pillar.
- object: yellow_curve_block
  place:
    reference: 3
    relation: top
  say: This is the roof, I build it with the yellow curve block because it can shelter.
- object: yellow_curve_block
  place:
    reference: 5
    relation: right
  say: One more yellow curve block to finish the roof.
teach:
  object: green_curve_block
  say: This is a green curve block. It is green and it has the property of sheltering,
    so it can be a roof.
request:
  say: Build me a house with a green roof.
inventory:
- blue_square_tile
- blue_square_tile
- red_short_rectangular_block
- red_short_rectangular_block
- green_curve_block
- green_curve_block
- yellow_curve_block
- green_square_tile
- green_short_rectangular_block
- prop_box
- prop_can
expected:
- blue_square_tile
- blue_square_tile
- red_short_rectangular_block
- red_short_rectangular_block
- green_curve_block
- green_curve_block
