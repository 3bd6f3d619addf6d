id: pub-02-d
domain: house
seed: 202
demonstration:
- object: wood_square_tile
  place:
    reference: 0
    relation: top right
  say: The floor is made of a wood square tile.
- object: wood_square_tile
  place:
    reference: 1
    relation: right
  say: Then a second wooden tile for the floor.
- object: blue_short_rectangular_tile
  place:
    reference: 1
    relation: top
    yaw: 90
  say: A blue short rectangular tile stands here as a wall.
- object: blue_short_rectangular_tile
  place:
    reference: 2
    relation: top
    yaw: 90
  say: The other wall is also a blue short rectangular tile, it supports the top.
- object: orange_curve_block
  place:
    reference: 3
    relation: top
  say: For the roof I use an orange curve block.
- object: orange_curve_block
  place:
    reference: 5
    relation: right
  say: And another orange curve block for the roof.
teach:
  object: orange_square_tile
  say: This one is an orange square tile. It is orange and you can use it for flooring.
request:
  say: Now make the house with an orange floor.
inventory:
- orange_square_tile
- orange_square_tile
- wood_square_tile
- blue_short_rectangular_tile
- blue_short_rectangular_tile
- orange_curve_block
- orange_curve_block
- orange_short_rectangular_block
- blue_square_tile
- prop_box
- prop_can
expected:
- orange_square_tile
- orange_square_tile
- blue_short_rectangular_tile
- blue_short_rectangular_tile
- orange_curve_block
- orange_curve_block
