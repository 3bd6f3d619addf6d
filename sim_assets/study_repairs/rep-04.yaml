id: rep-04
domain: house
seed: 104
demonstration:
  - object: orange_square_block
    place: {reference: 0, relation: top right}
    say: "An orange square block for the foundation."
  - object: orange_square_block
    place: {reference: 1, relation: right}
    say: "Second orange foundation block."
  - object: blue_short_rectangular_block
    place: {reference: 1, relation: top, yaw: 90}
    say: "Blue column on the left side."
  - object: blue_short_rectangular_block
    place: {reference: 2, relation: top, yaw: 90}
    say: "Blue column on the right side."
teach:
  object: green_curve_block
  say: "This is a green curve block, green, and it can be a roof."
request:
  say: "Same thing but give it a yellow floor."
inventory: [yellow_square_tile, yellow_square_tile, yellow_square_block, yellow_square_block,
            blue_short_rectangular_block, blue_short_rectangular_block, orange_square_block]
expected: [yellow_square_tile, yellow_square_tile, blue_short_rectangular_block, blue_short_rectangular_block]
participant:
  max_turns: 4
  say:
    object: "the thin ones, {object}s"
    place: "that {object} {place}"
