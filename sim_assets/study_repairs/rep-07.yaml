id: rep-07
domain: house
seed: 107
demonstration:
  - object: yellow_square_tile
    place: {reference: 0, relation: top right}
    say: "This yellow square tile is the floor."
  - object: yellow_square_tile
    place: {reference: 1, relation: right}
    say: "More yellow floor."
  - object: green_short_rectangular_block
    place: {reference: 1, relation: top, yaw: 90}
    say: "A green short rectangular block holds up the left side."
  - object: green_short_rectangular_block
    place: {reference: 2, relation: top, yaw: 90}
    say: "Another one holds up the right side."
teach:
  object: red_square_block
  say: "This is a red square block: red, and it is used for the floor."
request:
  say: "Please build it with a red floor."
inventory: [red_square_tile, red_square_tile, red_square_block, red_square_block,
            green_short_rectangular_block, green_short_rectangular_block, yellow_square_tile]
expected: [red_square_tile, red_square_tile, green_short_rectangular_block, green_short_rectangular_block]
participant:
  max_turns: 4
  say:
    object: "the {object}s, not the cubes"
    reject: "no no, put that back"
