id: rep-06
domain: house
seed: 106
demonstration:
  - object: green_square_block
    place: {reference: 0, relation: top right}
    say: "Green cube at the bottom as the base."
  - object: green_square_block
    place: {reference: 1, relation: right}
    say: "Another green cube for the base."
  - object: yellow_short_rectangular_block
    place: {reference: 1, relation: top, yaw: 90}
    say: "Yellow pillar to hold the roof."
  - object: yellow_short_rectangular_block
    place: {reference: 2, relation: top, yaw: 90}
    say: "The second yellow pillar."
teach:
  object: blue_long_rectangular_tile
  say: "This is a blue long rectangular tile. It is blue and it can support, like a wall."
request:
  say: "I want blue pillars instead of the yellow ones."
inventory: [green_square_block, green_square_block, blue_short_rectangular_block, blue_short_rectangular_block,
            blue_long_rectangular_tile, blue_long_rectangular_tile, yellow_short_rectangular_block]
expected: [green_square_block, green_square_block, blue_short_rectangular_block, blue_short_rectangular_block]
participant:
  max_turns: 4
  say:
    colour: "the {colour} ones"
    object: "go with the {object}s"
    reject: "wrong one, not the long tile"
