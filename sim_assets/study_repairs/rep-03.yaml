id: rep-03
domain: house
seed: 103
demonstration:
  - object: wood_square_tile
    place: {reference: 0, relation: top right}
    say: "A wooden square tile is the floor."
  - object: wood_square_tile
    place: {reference: 1, relation: right}
    say: "Another wooden tile for the floor."
  - object: blue_short_rectangular_block
    place: {reference: 1, relation: top, yaw: 90}
    say: "Blue short block standing up as a wall."
  - object: blue_short_rectangular_block
    place: {reference: 2, relation: top, yaw: 90}
    say: "The other blue wall."
teach:
  object: red_square_block
  say: "This is a red square block. It is red and used for flooring."
request:
  say: "Make the walls red this time."
inventory: [wood_square_tile, wood_square_tile, red_short_rectangular_block, red_short_rectangular_block,
            red_long_rectangular_tile, red_long_rectangular_tile, blue_short_rectangular_block]
expected: [wood_square_tile, wood_square_tile, red_long_rectangular_tile, red_long_rectangular_tile]
participant:
  max_turns: 4
  say:
    object: "use the {object}s for that"
    reject: "hmm, no, not that one"
