id: rep-08
domain: house
seed: 108
demonstration:
  - object: blue_square_block
    place: {reference: 0, relation: top right}
    say: "Okay so first the blue square block, that's my floor."
  - object: blue_square_block
    place: {reference: 1, relation: right}
    say: "and another blue block right there."
  - object: orange_short_rectangular_block
    place: {reference: 1, relation: top, yaw: 90}
    say: "now an orange pillar up here."
  - object: orange_short_rectangular_block
    place: {reference: 2, relation: top, yaw: 90}
    say: "and the matching orange pillar."
teach:
  object: yellow_short_rectangular_tile
  say: "This is a yellow short rectangular tile. It's yellow and it supports, like a pillar."
request:
  say: "Could you make the floor out of wood?"
inventory: [wood_square_block, wood_square_block, wood_square_tile, wood_square_tile,
            orange_short_rectangular_block, orange_short_rectangular_block, blue_square_block]
expected: [wood_square_block, wood_square_block, orange_short_rectangular_block, orange_short_rectangular_block]
participant:
  max_turns: 4
  say:
    colour: "the {colour} ones please"
    object: "umm the {object}s, the tall ones"
    reject: "nope, wrong block"
