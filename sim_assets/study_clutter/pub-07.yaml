id: pub-07-d
domain: house
seed: 207
demonstration:
- object: orange_square_block
  place:
    reference: 0
    relation: top right
  say: an orange square block for the floor
- object: orange_square_block
  place:
    reference: 1
    relation: right
  say: another orange square block
- object: red_short_rectangular_tile
  place:
    reference: 1
    relation: top
    yaw: 90
  say: red short tile standing up as a pillar
- object: red_short_rectangular_tile
  place:
    reference: 2
    relation: top
    yaw: 90
  say: and the other red pillar
- object: blue_curve_block
  place:
    reference: 3
    relation: top
  say: blue curve block on top for the roof
teach:
  object: green_curve_block
  say: this is a green curve block it is green and it shelters like a roof
request:
  say: can you build it with a green top
inventory:
- orange_square_block
- orange_square_block
- red_short_rectangular_tile
- red_short_rectangular_tile
- green_curve_block
- blue_curve_block
- green_square_block
- green_short_rectangular_tile
- prop_box
- prop_can
expected:
- orange_square_block
- orange_square_block
- red_short_rectangular_tile
- red_short_rectangular_tile
- green_curve_block
