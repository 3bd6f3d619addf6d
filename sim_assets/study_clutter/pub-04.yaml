id: pub-04-d
domain: house
seed: 204
demonstration:
- object: blue_square_tile
  place:
    reference: 0
    relation: top right
  say: I put a blue square tile down for the floor.
- object: blue_square_tile
  place:
    reference: 1
    relation: right
  say: Another blue square tile, also floor.
- object: orange_short_rectangular_block
  place:
    reference: 1
    relation: top
    yaw: 90
  say: An orange short rectangular block is the left pillar.
- object: orange_short_rectangular_block
  place:
    reference: 2
    relation: top
    yaw: 90
  say: An orange short rectangular block is the right pillar.
- object: yellow_curve_block
  place:
    reference: 3
    relation: top
  say: The yellow curve block makes the roof.
teach:
  object: red_square_block
  say: This is a red square block. Its color is red and it has the property of flooring.
request:
  say: Replace the blue square tiles with the red square block.
inventory:
- red_square_block
- red_square_block
- blue_square_tile
- orange_short_rectangular_block
- orange_short_rectangular_block
- yellow_curve_block
- red_short_rectangular_block
- prop_box
- prop_ball
expected:
- red_square_block
- red_square_block
- orange_short_rectangular_block
- orange_short_rectangular_block
- yellow_curve_block
