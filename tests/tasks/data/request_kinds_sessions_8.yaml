# An eighth evaluation set for the request kinds of issue 27 (24 sessions), written by hand after the
# change that followed the seventh set's miss and measured once with that code frozen: the public
# sessions' demonstrations and one of request_kinds_sessions.yaml's with new requests of the four
# kinds. Each sentence was written directly and its expected objects worked out by hand.
# Evaluation only: never copy these sentences into templates or vocabulary.
- id: kind8-01-negation
  kind: negation
  domain: house
  seed: 6
  demonstration:
  - object: red_square_tile
    place:
      reference: 0
      relation: top right
    say: The floor starts with a red square tile.
  - object: red_square_tile
    place:
      reference: 1
      relation: right
    say: Then another red square tile.
  - object: wood_long_rectangular_tile
    place:
      reference: 1
      relation: top
      yaw: 90
    say: This long wooden tile is a wall on the left.
  - object: wood_long_rectangular_tile
    place:
      reference: 2
      relation: top
      yaw: 90
    say: And a long wood tile as the right wall.
  - object: orange_curve_block
    place:
      reference: 3
      relation: top
    say: An orange curve block for the roof.
  - object: orange_curve_block
    place:
      reference: 5
      relation: right
    say: Second orange curve block for the roof.
  teach:
    object: blue_long_rectangular_tile
    say: This is a blue long rectangular tile. It is blue and it is good for supporting.
  request:
    say: Don't give me orange on the roof again; I want green.
  inventory:
  - red_square_tile
  - red_square_tile
  - wood_long_rectangular_tile
  - wood_long_rectangular_tile
  - green_curve_block
  - green_curve_block
  - orange_curve_block
  - orange_curve_block
  - blue_long_rectangular_tile
  expected:
  - red_square_tile
  - red_square_tile
  - wood_long_rectangular_tile
  - wood_long_rectangular_tile
  - green_curve_block
  - green_curve_block
- id: kind8-02-relative
  kind: relative
  domain: house
  seed: 6
  demonstration:
  - object: red_square_tile
    place:
      reference: 0
      relation: top right
    say: The floor starts with a red square tile.
  - object: red_square_tile
    place:
      reference: 1
      relation: right
    say: Then another red square tile.
  - object: wood_long_rectangular_tile
    place:
      reference: 1
      relation: top
      yaw: 90
    say: This long wooden tile is a wall on the left.
  - object: wood_long_rectangular_tile
    place:
      reference: 2
      relation: top
      yaw: 90
    say: And a long wood tile as the right wall.
  - object: orange_curve_block
    place:
      reference: 3
      relation: top
    say: An orange curve block for the roof.
  - object: orange_curve_block
    place:
      reference: 5
      relation: right
    say: Second orange curve block for the roof.
  teach:
    object: blue_long_rectangular_tile
    say: This is a blue long rectangular tile. It is blue and it is good for supporting.
  request:
    say: The walls ought to match the floor's colour.
  inventory:
  - red_square_tile
  - red_square_tile
  - red_long_rectangular_tile
  - red_long_rectangular_tile
  - orange_curve_block
  - orange_curve_block
  - wood_long_rectangular_tile
  - wood_long_rectangular_tile
  - blue_long_rectangular_tile
  expected:
  - red_square_tile
  - red_square_tile
  - red_long_rectangular_tile
  - red_long_rectangular_tile
  - orange_curve_block
  - orange_curve_block
- id: kind8-03-position
  kind: position
  domain: house
  seed: 6
  demonstration:
  - object: red_square_tile
    place:
      reference: 0
      relation: top right
    say: The floor starts with a red square tile.
  - object: red_square_tile
    place:
      reference: 1
      relation: right
    say: Then another red square tile.
  - object: wood_long_rectangular_tile
    place:
      reference: 1
      relation: top
      yaw: 90
    say: This long wooden tile is a wall on the left.
  - object: wood_long_rectangular_tile
    place:
      reference: 2
      relation: top
      yaw: 90
    say: And a long wood tile as the right wall.
  - object: orange_curve_block
    place:
      reference: 3
      relation: top
    say: An orange curve block for the roof.
  - object: orange_curve_block
    place:
      reference: 5
      relation: right
    say: Second orange curve block for the roof.
  teach:
    object: blue_long_rectangular_tile
    say: This is a blue long rectangular tile. It is blue and it is good for supporting.
  request:
    say: Change just the wall on the right to blue.
  inventory:
  - red_square_tile
  - red_square_tile
  - wood_long_rectangular_tile
  - blue_long_rectangular_tile
  - orange_curve_block
  - orange_curve_block
  expected:
  - red_square_tile
  - red_square_tile
  - wood_long_rectangular_tile
  - blue_long_rectangular_tile
  - orange_curve_block
  - orange_curve_block
- id: kind8-04-attribute_reference
  kind: attribute_reference
  domain: house
  seed: 5
  demonstration:
  - object: green_square_tile
    place:
      reference: 0
      relation: top right
    say: Green square tile for the floor.
  - object: green_square_tile
    place:
      reference: 1
      relation: right
    say: And one more green square tile.
  - object: blue_short_rectangular_block
    place:
      reference: 1
      relation: top
      yaw: 90
    say: This blue short rectangular block is a column, it supports the roof.
  - object: blue_short_rectangular_block
    place:
      reference: 2
      relation: top
      yaw: 90
    say: Second blue column.
  - object: orange_curve_block
    place:
      reference: 3
      relation: top
    say: I finish with an orange curve block as the roof.
  - object: orange_curve_block
    place:
      reference: 5
      relation: right
    say: The roof needs one more orange curve block.
  teach:
    object: yellow_short_rectangular_tile
    say: Here is a yellow short rectangular tile. It is yellow and can support things.
  request:
    say: Whatever's green should turn wooden.
  inventory:
  - wood_square_tile
  - wood_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
  - green_square_tile
  - green_square_tile
  - yellow_short_rectangular_tile
  expected:
  - wood_square_tile
  - wood_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
- id: kind8-05-negation
  kind: negation
  domain: house
  seed: 5
  demonstration:
  - object: green_square_tile
    place:
      reference: 0
      relation: top right
    say: Green square tile for the floor.
  - object: green_square_tile
    place:
      reference: 1
      relation: right
    say: And one more green square tile.
  - object: blue_short_rectangular_block
    place:
      reference: 1
      relation: top
      yaw: 90
    say: This blue short rectangular block is a column, it supports the roof.
  - object: blue_short_rectangular_block
    place:
      reference: 2
      relation: top
      yaw: 90
    say: Second blue column.
  - object: orange_curve_block
    place:
      reference: 3
      relation: top
    say: I finish with an orange curve block as the roof.
  - object: orange_curve_block
    place:
      reference: 5
      relation: right
    say: The roof needs one more orange curve block.
  teach:
    object: yellow_short_rectangular_tile
    say: Here is a yellow short rectangular tile. It is yellow and can support things.
  request:
    say: 'Not blue for the supports: yellow.'
  inventory:
  - green_square_tile
  - green_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - yellow_short_rectangular_tile
  expected:
  - green_square_tile
  - green_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
- id: kind8-06-relative
  kind: relative
  domain: house
  seed: 1
  demonstration:
  - object: blue_square_tile
    place:
      reference: 0
      relation: top right
    say: I start the floor with a blue square tile because it is good for flooring.
  - object: blue_square_tile
    place:
      reference: 1
      relation: right
    say: Another blue square tile next to it, that's the rest of the floor.
  - object: red_short_rectangular_block
    place:
      reference: 1
      relation: top
      yaw: 90
    say: On the left I put a red short rectangular block as a pillar to support the roof.
  - object: red_short_rectangular_block
    place:
      reference: 2
      relation: top
      yaw: 90
    say: And the same red block on the right for the second pillar.
  - object: yellow_curve_block
    place:
      reference: 3
      relation: top
    say: This is the roof, I build it with the yellow curve block because it can shelter.
  - object: yellow_curve_block
    place:
      reference: 5
      relation: right
    say: One more yellow curve block to finish the roof.
  teach:
    object: green_curve_block
    say: This is a green curve block. It is green and it has the property of sheltering, so it can be a roof.
  request:
    say: Could you colour the pillars like the floor?
  inventory:
  - blue_square_tile
  - blue_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
  - red_short_rectangular_block
  - red_short_rectangular_block
  - green_curve_block
  expected:
  - blue_square_tile
  - blue_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
- id: kind8-07-position
  kind: position
  domain: house
  seed: 1
  demonstration:
  - object: blue_square_tile
    place:
      reference: 0
      relation: top right
    say: I start the floor with a blue square tile because it is good for flooring.
  - object: blue_square_tile
    place:
      reference: 1
      relation: right
    say: Another blue square tile next to it, that's the rest of the floor.
  - object: red_short_rectangular_block
    place:
      reference: 1
      relation: top
      yaw: 90
    say: On the left I put a red short rectangular block as a pillar to support the roof.
  - object: red_short_rectangular_block
    place:
      reference: 2
      relation: top
      yaw: 90
    say: And the same red block on the right for the second pillar.
  - object: yellow_curve_block
    place:
      reference: 3
      relation: top
    say: This is the roof, I build it with the yellow curve block because it can shelter.
  - object: yellow_curve_block
    place:
      reference: 5
      relation: right
    say: One more yellow curve block to finish the roof.
  teach:
    object: green_curve_block
    say: This is a green curve block. It is green and it has the property of sheltering, so it can be a roof.
  request:
    say: The left pillar has to be orange.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - orange_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
  - green_curve_block
  expected:
  - blue_square_tile
  - blue_square_tile
  - orange_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
- id: kind8-08-attribute_reference
  kind: attribute_reference
  domain: house
  seed: 2
  demonstration:
  - object: wood_square_tile
    place:
      reference: 0
      relation: top right
    say: The floor is made of a wood square tile.
  - object: wood_square_tile
    place:
      reference: 1
      relation: right
    say: Then a second wooden tile for the floor.
  - object: blue_short_rectangular_tile
    place:
      reference: 1
      relation: top
      yaw: 90
    say: A blue short rectangular tile stands here as a wall.
  - object: blue_short_rectangular_tile
    place:
      reference: 2
      relation: top
      yaw: 90
    say: The other wall is also a blue short rectangular tile, it supports the top.
  - object: orange_curve_block
    place:
      reference: 3
      relation: top
    say: For the roof I use an orange curve block.
  - object: orange_curve_block
    place:
      reference: 5
      relation: right
    say: And another orange curve block for the roof.
  teach:
    object: orange_square_tile
    say: This one is an orange square tile. It is orange and you can use it for flooring.
  request:
    say: All the blue ones should be red now.
  inventory:
  - wood_square_tile
  - wood_square_tile
  - red_short_rectangular_tile
  - red_short_rectangular_tile
  - orange_curve_block
  - orange_curve_block
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - orange_square_tile
  expected:
  - wood_square_tile
  - wood_square_tile
  - red_short_rectangular_tile
  - red_short_rectangular_tile
  - orange_curve_block
  - orange_curve_block
- id: kind8-09-negation
  kind: negation
  domain: house
  seed: 2
  demonstration:
  - object: wood_square_tile
    place:
      reference: 0
      relation: top right
    say: The floor is made of a wood square tile.
  - object: wood_square_tile
    place:
      reference: 1
      relation: right
    say: Then a second wooden tile for the floor.
  - object: blue_short_rectangular_tile
    place:
      reference: 1
      relation: top
      yaw: 90
    say: A blue short rectangular tile stands here as a wall.
  - object: blue_short_rectangular_tile
    place:
      reference: 2
      relation: top
      yaw: 90
    say: The other wall is also a blue short rectangular tile, it supports the top.
  - object: orange_curve_block
    place:
      reference: 3
      relation: top
    say: For the roof I use an orange curve block.
  - object: orange_curve_block
    place:
      reference: 5
      relation: right
    say: And another orange curve block for the roof.
  teach:
    object: orange_square_tile
    say: This one is an orange square tile. It is orange and you can use it for flooring.
  request:
    say: The floor should be green and not wooden.
  inventory:
  - green_square_tile
  - green_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - orange_curve_block
  - orange_curve_block
  - wood_square_tile
  - wood_square_tile
  - orange_square_tile
  expected:
  - green_square_tile
  - green_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - orange_curve_block
  - orange_curve_block
- id: kind8-10-position
  kind: position
  domain: house
  seed: 3
  demonstration:
  - object: yellow_square_block
    place:
      reference: 0
      relation: top right
    say: First a yellow square block, it is the base of the house.
  - object: yellow_square_block
    place:
      reference: 1
      relation: right
    say: A second yellow square block for the base.
  - object: green_short_rectangular_block
    place:
      reference: 1
      relation: top
      yaw: 90
    say: Here goes a green pillar, a short rectangular block that holds things up.
  - object: green_short_rectangular_block
    place:
      reference: 2
      relation: top
      yaw: 90
    say: Another green short rectangular block as the right pillar.
  - object: blue_curve_block
    place:
      reference: 3
      relation: top
    say: The roof is a blue curve block.
  - object: blue_curve_block
    place:
      reference: 5
      relation: right
    say: And a second blue curve block on the roof.
  teach:
    object: wood_short_rectangular_block
    say: This is a wood short rectangular block. It is made of wood and it is used for supporting, like a pillar.
  request:
    say: Only change the lowest layer, to red.
  inventory:
  - red_square_block
  - red_square_block
  - green_short_rectangular_block
  - green_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - yellow_square_block
  - yellow_square_block
  - wood_short_rectangular_block
  expected:
  - red_square_block
  - red_square_block
  - green_short_rectangular_block
  - green_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind8-11-relative
  kind: relative
  domain: house
  seed: 3
  demonstration:
  - object: yellow_square_block
    place:
      reference: 0
      relation: top right
    say: First a yellow square block, it is the base of the house.
  - object: yellow_square_block
    place:
      reference: 1
      relation: right
    say: A second yellow square block for the base.
  - object: green_short_rectangular_block
    place:
      reference: 1
      relation: top
      yaw: 90
    say: Here goes a green pillar, a short rectangular block that holds things up.
  - object: green_short_rectangular_block
    place:
      reference: 2
      relation: top
      yaw: 90
    say: Another green short rectangular block as the right pillar.
  - object: blue_curve_block
    place:
      reference: 3
      relation: top
    say: The roof is a blue curve block.
  - object: blue_curve_block
    place:
      reference: 5
      relation: right
    say: And a second blue curve block on the roof.
  teach:
    object: wood_short_rectangular_block
    say: This is a wood short rectangular block. It is made of wood and it is used for supporting, like a pillar.
  request:
    say: Give the pillars the colour the roof has.
  inventory:
  - yellow_square_block
  - yellow_square_block
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - green_short_rectangular_block
  - green_short_rectangular_block
  - wood_short_rectangular_block
  expected:
  - yellow_square_block
  - yellow_square_block
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind8-12-negation
  kind: negation
  domain: house
  seed: 4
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
    say: Leave the floor; the pillars shouldn't be orange, make them wooden.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - wood_short_rectangular_block
  - wood_short_rectangular_block
  - yellow_curve_block
  - orange_short_rectangular_block
  - orange_short_rectangular_block
  - red_square_block
  expected:
  - blue_square_tile
  - blue_square_tile
  - wood_short_rectangular_block
  - wood_short_rectangular_block
  - yellow_curve_block
- id: kind8-13-attribute_reference
  kind: attribute_reference
  domain: house
  seed: 4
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
    say: Change every yellow thing to green.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - orange_short_rectangular_block
  - orange_short_rectangular_block
  - green_curve_block
  - yellow_curve_block
  - red_square_block
  expected:
  - blue_square_tile
  - blue_square_tile
  - orange_short_rectangular_block
  - orange_short_rectangular_block
  - green_curve_block
- id: kind8-14-position
  kind: position
  domain: house
  seed: 7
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
    say: The left pillar should turn yellow.
  inventory:
  - orange_square_block
  - orange_square_block
  - yellow_short_rectangular_tile
  - red_short_rectangular_tile
  - blue_curve_block
  - green_curve_block
  expected:
  - orange_square_block
  - orange_square_block
  - yellow_short_rectangular_tile
  - red_short_rectangular_tile
  - blue_curve_block
- id: kind8-15-relative
  kind: relative
  domain: house
  seed: 7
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
    say: Make the pillars the same colour as the roof.
  inventory:
  - orange_square_block
  - orange_square_block
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - blue_curve_block
  - red_short_rectangular_tile
  - red_short_rectangular_tile
  - green_curve_block
  expected:
  - orange_square_block
  - orange_square_block
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - blue_curve_block
- id: kind8-16-negation
  kind: negation
  domain: house
  seed: 7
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
    say: All of it green except the roof.
  inventory:
  - green_square_block
  - green_square_block
  - green_short_rectangular_tile
  - green_short_rectangular_tile
  - blue_curve_block
  - orange_square_block
  - orange_square_block
  - green_curve_block
  expected:
  - green_square_block
  - green_square_block
  - green_short_rectangular_tile
  - green_short_rectangular_tile
  - blue_curve_block
- id: kind8-17-position
  kind: position
  domain: house
  seed: 8
  demonstration:
  - object: yellow_square_tile
    place:
      reference: 0
      relation: top right
    say: A yellow square tile is the floor.
  - object: yellow_square_tile
    place:
      reference: 1
      relation: right
    say: A second yellow square tile for the floor.
  - object: green_short_rectangular_tile
    place:
      reference: 1
      relation: top
      yaw: 90
    say: A green short rectangular tile as a support.
  - object: green_short_rectangular_tile
    place:
      reference: 2
      relation: top
      yaw: 90
    say: Another green short rectangular tile as a support.
  - object: yellow_curve_block
    place:
      reference: 3
      relation: top
    say: A yellow curve block as the roof.
  teach:
    object: orange_square_tile
    say: This is an orange square tile, it is orange and it is for flooring.
  request:
    say: I want the top in blue.
  inventory:
  - yellow_square_tile
  - yellow_square_tile
  - green_short_rectangular_tile
  - green_short_rectangular_tile
  - blue_curve_block
  - yellow_curve_block
  - orange_square_tile
  expected:
  - yellow_square_tile
  - yellow_square_tile
  - green_short_rectangular_tile
  - green_short_rectangular_tile
  - blue_curve_block
- id: kind8-18-attribute_reference
  kind: attribute_reference
  domain: house
  seed: 8
  demonstration:
  - object: yellow_square_tile
    place:
      reference: 0
      relation: top right
    say: A yellow square tile is the floor.
  - object: yellow_square_tile
    place:
      reference: 1
      relation: right
    say: A second yellow square tile for the floor.
  - object: green_short_rectangular_tile
    place:
      reference: 1
      relation: top
      yaw: 90
    say: A green short rectangular tile as a support.
  - object: green_short_rectangular_tile
    place:
      reference: 2
      relation: top
      yaw: 90
    say: Another green short rectangular tile as a support.
  - object: yellow_curve_block
    place:
      reference: 3
      relation: top
    say: A yellow curve block as the roof.
  teach:
    object: orange_square_tile
    say: This is an orange square tile, it is orange and it is for flooring.
  request:
    say: Swap green for orange everywhere.
  inventory:
  - yellow_square_tile
  - yellow_square_tile
  - orange_short_rectangular_tile
  - orange_short_rectangular_tile
  - yellow_curve_block
  - green_short_rectangular_tile
  - green_short_rectangular_tile
  - orange_square_tile
  expected:
  - yellow_square_tile
  - yellow_square_tile
  - orange_short_rectangular_tile
  - orange_short_rectangular_tile
  - yellow_curve_block
- id: kind8-19-negation
  kind: negation
  domain: house
  seed: 8
  demonstration:
  - object: yellow_square_tile
    place:
      reference: 0
      relation: top right
    say: A yellow square tile is the floor.
  - object: yellow_square_tile
    place:
      reference: 1
      relation: right
    say: A second yellow square tile for the floor.
  - object: green_short_rectangular_tile
    place:
      reference: 1
      relation: top
      yaw: 90
    say: A green short rectangular tile as a support.
  - object: green_short_rectangular_tile
    place:
      reference: 2
      relation: top
      yaw: 90
    say: Another green short rectangular tile as a support.
  - object: yellow_curve_block
    place:
      reference: 3
      relation: top
    say: A yellow curve block as the roof.
  teach:
    object: orange_square_tile
    say: This is an orange square tile, it is orange and it is for flooring.
  request:
    say: 'No more yellow floor: a red one.'
  inventory:
  - red_square_tile
  - red_square_tile
  - green_short_rectangular_tile
  - green_short_rectangular_tile
  - yellow_curve_block
  - yellow_square_tile
  - yellow_square_tile
  - orange_square_tile
  expected:
  - red_square_tile
  - red_square_tile
  - green_short_rectangular_tile
  - green_short_rectangular_tile
  - yellow_curve_block
- id: kind8-20-relative
  kind: relative
  domain: house
  seed: 703
  demonstration:
  - object: green_square_tile
    place:
      reference: 0
      relation: top right
    say: The bottom is a green square tile.
  - object: green_square_tile
    place:
      reference: 1
      relation: right
    say: Then one more green square tile for the bottom.
  - object: yellow_short_rectangular_block
    place:
      reference: 1
      relation: top
      yaw: 90
    say: This yellow short rectangular block is a column.
  - object: yellow_short_rectangular_block
    place:
      reference: 2
      relation: top
      yaw: 90
    say: A second yellow short rectangular block as the other column.
  - object: blue_curve_block
    place:
      reference: 3
      relation: top
    say: I cover it with a blue curve block.
  - object: blue_curve_block
    place:
      reference: 5
      relation: right
    say: And a blue curve block next to it on top.
  teach:
    object: red_square_block
    say: This is a red square block. It is red and it can support things.
  request:
    say: Let the floor have the same colour as the roof.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - green_square_tile
  - green_square_tile
  - red_square_block
  expected:
  - blue_square_tile
  - blue_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind8-21-position
  kind: position
  domain: house
  seed: 703
  demonstration:
  - object: green_square_tile
    place:
      reference: 0
      relation: top right
    say: The bottom is a green square tile.
  - object: green_square_tile
    place:
      reference: 1
      relation: right
    say: Then one more green square tile for the bottom.
  - object: yellow_short_rectangular_block
    place:
      reference: 1
      relation: top
      yaw: 90
    say: This yellow short rectangular block is a column.
  - object: yellow_short_rectangular_block
    place:
      reference: 2
      relation: top
      yaw: 90
    say: A second yellow short rectangular block as the other column.
  - object: blue_curve_block
    place:
      reference: 3
      relation: top
    say: I cover it with a blue curve block.
  - object: blue_curve_block
    place:
      reference: 5
      relation: right
    say: And a blue curve block next to it on top.
  teach:
    object: red_square_block
    say: This is a red square block. It is red and it can support things.
  request:
    say: The second row should be red.
  inventory:
  - green_square_tile
  - green_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - red_square_block
  expected:
  - green_square_tile
  - green_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind8-22-attribute_reference
  kind: attribute_reference
  domain: house
  seed: 703
  demonstration:
  - object: green_square_tile
    place:
      reference: 0
      relation: top right
    say: The bottom is a green square tile.
  - object: green_square_tile
    place:
      reference: 1
      relation: right
    say: Then one more green square tile for the bottom.
  - object: yellow_short_rectangular_block
    place:
      reference: 1
      relation: top
      yaw: 90
    say: This yellow short rectangular block is a column.
  - object: yellow_short_rectangular_block
    place:
      reference: 2
      relation: top
      yaw: 90
    say: A second yellow short rectangular block as the other column.
  - object: blue_curve_block
    place:
      reference: 3
      relation: top
    say: I cover it with a blue curve block.
  - object: blue_curve_block
    place:
      reference: 5
      relation: right
    say: And a blue curve block next to it on top.
  teach:
    object: red_square_block
    say: This is a red square block. It is red and it can support things.
  request:
    say: Replace all blue blocks with yellow ones.
  inventory:
  - green_square_tile
  - green_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
  - blue_curve_block
  - blue_curve_block
  - red_square_block
  expected:
  - green_square_tile
  - green_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
- id: kind8-23-negation
  kind: negation
  domain: house
  seed: 3
  demonstration:
  - object: yellow_square_block
    place:
      reference: 0
      relation: top right
    say: First a yellow square block, it is the base of the house.
  - object: yellow_square_block
    place:
      reference: 1
      relation: right
    say: A second yellow square block for the base.
  - object: green_short_rectangular_block
    place:
      reference: 1
      relation: top
      yaw: 90
    say: Here goes a green pillar, a short rectangular block that holds things up.
  - object: green_short_rectangular_block
    place:
      reference: 2
      relation: top
      yaw: 90
    say: Another green short rectangular block as the right pillar.
  - object: blue_curve_block
    place:
      reference: 3
      relation: top
    say: The roof is a blue curve block.
  - object: blue_curve_block
    place:
      reference: 5
      relation: right
    say: And a second blue curve block on the roof.
  teach:
    object: wood_short_rectangular_block
    say: This is a wood short rectangular block. It is made of wood and it is used for supporting, like a pillar.
  request:
    say: Keep the roof as it is, and make the pillars orange, not yellow.
  inventory:
  - yellow_square_block
  - yellow_square_block
  - orange_short_rectangular_block
  - orange_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - green_short_rectangular_block
  - green_short_rectangular_block
  - wood_short_rectangular_block
  expected:
  - yellow_square_block
  - yellow_square_block
  - orange_short_rectangular_block
  - orange_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind8-24-position
  kind: position
  domain: house
  seed: 5
  demonstration:
  - object: green_square_tile
    place:
      reference: 0
      relation: top right
    say: Green square tile for the floor.
  - object: green_square_tile
    place:
      reference: 1
      relation: right
    say: And one more green square tile.
  - object: blue_short_rectangular_block
    place:
      reference: 1
      relation: top
      yaw: 90
    say: This blue short rectangular block is a column, it supports the roof.
  - object: blue_short_rectangular_block
    place:
      reference: 2
      relation: top
      yaw: 90
    say: Second blue column.
  - object: orange_curve_block
    place:
      reference: 3
      relation: top
    say: I finish with an orange curve block as the roof.
  - object: orange_curve_block
    place:
      reference: 5
      relation: right
    say: The roof needs one more orange curve block.
  teach:
    object: yellow_short_rectangular_tile
    say: Here is a yellow short rectangular tile. It is yellow and can support things.
  request:
    say: Make the rightmost pillar red and the roof yellow.
  inventory:
  - green_square_tile
  - green_square_tile
  - blue_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
  - orange_curve_block
  - orange_curve_block
  - yellow_short_rectangular_tile
  expected:
  - green_square_tile
  - green_square_tile
  - blue_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
