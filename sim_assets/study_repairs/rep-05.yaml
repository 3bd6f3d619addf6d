id: rep-05
domain: house
seed: 105
demonstration:
  - object: orange_square_tile
    place: {reference: 0, relation: top right}
    say: "I lay an orange square tile for the floor."
  - object: orange_square_tile
    place: {reference: 1, relation: right}
    say: "A second orange square tile next to it."
  - object: red_short_rectangular_block
    place: {reference: 1, relation: top, yaw: 90}
    say: "A red block on the left, a pillar."
  - object: red_short_rectangular_block
    place: {reference: 2, relation: top, yaw: 90}
    say: "And a red pillar on the right."
teach:
  object: green_curve_block
  say: "This is a green curve block. It is green and shelters, it is a roof piece."
request:
  say: "Build me that house again."
inventory: [orange_square_tile, orange_square_tile, orange_square_block, orange_square_block,
            red_short_rectangular_block, red_short_rectangular_block, green_curve_block]
expected: [orange_square_tile, orange_square_tile, red_short_rectangular_block, red_short_rectangular_block]
participant:
  max_turns: 5
  describe:
    1: "It is an orange square tile: orange, flat, and you use it as a floor."
  say:
    object: "the {object}, the flat one"
