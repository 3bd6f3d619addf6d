id: rep-02
domain: house
seed: 102
demonstration:
  - object: yellow_square_block
    place: {reference: 0, relation: top right}
    say: "Yellow square block as the base."
  - object: yellow_square_block
    place: {reference: 1, relation: right}
    say: "One more yellow base block."
  - object: green_short_rectangular_block
    place: {reference: 1, relation: top, yaw: 90}
    say: "Green pillar here, it holds up the top."
  - object: green_short_rectangular_block
    place: {reference: 2, relation: top, yaw: 90}
    say: "Same green pillar on the other side."
teach:
  object: wood_short_rectangular_block
  say: "This is a wood short rectangular block, made of wood, and it supports things like a pillar."
request:
  say: "Build it again with wooden pillars."
inventory: [yellow_square_block, yellow_square_block, wood_short_rectangular_block, wood_short_rectangular_block,
            wood_short_rectangular_tile, wood_short_rectangular_tile, green_short_rectangular_block]
expected: [yellow_square_block, yellow_square_block, wood_short_rectangular_tile, wood_short_rectangular_tile]
participant:
  max_turns: 4
  say:
    object: "the flat ones, the {object}s"
    place: "the {object} {place}, please"
    reject: "not that one, I meant the flat wooden piece"
