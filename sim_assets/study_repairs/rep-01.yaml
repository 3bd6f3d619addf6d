id: rep-01
domain: house
seed: 101
demonstration:
  - object: blue_square_tile
    place: {reference: 0, relation: top right}
    say: "The floor starts with this blue square tile."
  - object: blue_square_tile
    place: {reference: 1, relation: right}
    say: "Then a second blue tile beside it."
  - object: red_short_rectangular_block
    place: {reference: 1, relation: top, yaw: 90}
    say: "A red short rectangular block stands on the left as a pillar."
  - object: red_short_rectangular_block
    place: {reference: 2, relation: top, yaw: 90}
    say: "And another red pillar on the right."
teach:
  object: orange_square_tile
  say: "This is an orange square tile. It is orange and works as flooring."
request:
  say: "Now make the floor green."
inventory: [green_square_tile, green_square_tile, green_square_block, green_square_block,
            red_short_rectangular_block, red_short_rectangular_block, blue_square_tile]
expected: [green_square_block, green_square_block, red_short_rectangular_block, red_short_rectangular_block]
participant:
  max_turns: 4
  say:
    object: "I'd like the {object}s"
    reject: "no, that's the wrong piece"
