id: pub-03-d
domain: house
seed: 203
demonstration:
- object: yellow_square_block
  place:
    reference: 0
    relation: top right
  say: First a yellow square block, it is the base of the house.
- object: yellow_square_block
  place:
    reference: 1
    relation: right
  say: A second yellow square block for the base.
- object: green_short_rectangular_block
  place:
    reference: 1
    relation: top
    yaw: 90
  say: Here goes a green pillar, a short rectangular block that holds things up.
- object: green_short_rectangular_block
  place:
    reference: 2
    relation: top
    yaw: 90
  say: Another green short rectangular block as the right pillar.
- object: blue_curve_block
  place:
    reference: 3
    relation: top
  say: The roof is a blue curve block.
- object: blue_curve_block
  place:
    reference: 5
    relation: right
  say: And a second blue curve block on the roof.
teach:
  object: wood_short_rectangular_block
  say: This is a wood short rectangular block. It is made of wood and it is used for
    supporting, like a pillar.
request:
  say: I want the same house but with wooden pillars.
inventory:
- yellow_square_block
- yellow_square_block
- wood_short_rectangular_block
- wood_short_rectangular_block
- green_short_rectangular_block
- blue_curve_block
- blue_curve_block
- wood_square_tile
- prop_eraser
- prop_can
expected:
- yellow_square_block
- yellow_square_block
- wood_short_rectangular_block
- wood_short_rectangular_block
- blue_curve_block
- blue_curve_block
