# A fifth evaluation set for the request kinds of issue 27, written by hand after the fourth set was
# measured and before the changes that follow its misses (position words), and measured once after
# them: the public sessions' demonstrations with new requests of the four kinds, among them other
# position words ("lower level", "right-hand", "the support on the right", "first row", "the top
# piece"). Each sentence was written directly and its expected objects worked out by hand.
# Evaluation only: never copy these sentences into templates or vocabulary.
- id: kind5-01-position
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
    say: The lower level should be blue.
  inventory:
  - blue_square_block
  - blue_square_block
  - green_short_rectangular_block
  - green_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - yellow_square_block
  - yellow_square_block
  - wood_short_rectangular_block
  expected:
  - blue_square_block
  - blue_square_block
  - green_short_rectangular_block
  - green_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind5-02-position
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
    say: Make the right-hand wall red.
  inventory:
  - red_square_tile
  - red_square_tile
  - wood_long_rectangular_tile
  - red_long_rectangular_tile
  - orange_curve_block
  - orange_curve_block
  - blue_long_rectangular_tile
  expected:
  - red_square_tile
  - red_square_tile
  - wood_long_rectangular_tile
  - red_long_rectangular_tile
  - orange_curve_block
  - orange_curve_block
- id: kind5-03-position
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
    say: Could the support on the right be orange?
  inventory:
  - yellow_square_tile
  - yellow_square_tile
  - green_short_rectangular_tile
  - orange_short_rectangular_tile
  - yellow_curve_block
  - orange_square_tile
  expected:
  - yellow_square_tile
  - yellow_square_tile
  - green_short_rectangular_tile
  - orange_short_rectangular_tile
  - yellow_curve_block
- id: kind5-04-position
  kind: position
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
    say: Turn the upper part yellow.
  inventory:
  - wood_square_tile
  - wood_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - yellow_curve_block
  - yellow_curve_block
  - orange_curve_block
  - orange_curve_block
  - orange_square_tile
  expected:
  - wood_square_tile
  - wood_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - yellow_curve_block
  - yellow_curve_block
- id: kind5-05-negation
  kind: negation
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
    say: I don't want a yellow roof this time, make it orange.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
  - yellow_curve_block
  - yellow_curve_block
  - green_curve_block
  expected:
  - blue_square_tile
  - blue_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
- id: kind5-06-relative
  kind: relative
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
    say: The roof ought to be the same colour as the floor.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - orange_short_rectangular_block
  - orange_short_rectangular_block
  - blue_curve_block
  - yellow_curve_block
  - red_square_block
  expected:
  - blue_square_tile
  - blue_square_tile
  - orange_short_rectangular_block
  - orange_short_rectangular_block
  - blue_curve_block
- id: kind5-07-attribute_reference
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
    say: Anything that's blue now should be red.
  inventory:
  - green_square_tile
  - green_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - yellow_short_rectangular_tile
  expected:
  - green_square_tile
  - green_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
- id: kind5-08-negation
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
    say: Everything except the roof should be yellow.
  inventory:
  - yellow_square_block
  - yellow_square_block
  - yellow_short_rectangular_tile
  - yellow_short_rectangular_tile
  - blue_curve_block
  - orange_square_block
  - orange_square_block
  - green_curve_block
  expected:
  - yellow_square_block
  - yellow_square_block
  - yellow_short_rectangular_tile
  - yellow_short_rectangular_tile
  - blue_curve_block
- id: kind5-09-relative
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
    say: Match the walls to the floor.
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
- id: kind5-10-position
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
    say: 'Only the left pillar: wooden please.'
  inventory:
  - green_square_tile
  - green_square_tile
  - wood_short_rectangular_block
  - blue_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
  - yellow_short_rectangular_tile
  expected:
  - green_square_tile
  - green_square_tile
  - wood_short_rectangular_block
  - blue_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
- id: kind5-11-attribute_reference
  kind: attribute_reference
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
    say: Put orange blocks where the green ones are.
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
- id: kind5-12-negation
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
    say: Not green for the walls, I want them red.
  inventory:
  - yellow_square_tile
  - yellow_square_tile
  - red_short_rectangular_tile
  - red_short_rectangular_tile
  - yellow_curve_block
  - green_short_rectangular_tile
  - green_short_rectangular_tile
  - orange_square_tile
  expected:
  - yellow_square_tile
  - yellow_square_tile
  - red_short_rectangular_tile
  - red_short_rectangular_tile
  - yellow_curve_block
- id: kind5-13-position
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
    say: Change the first row to green.
  inventory:
  - green_square_tile
  - green_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
  - blue_square_tile
  - blue_square_tile
  - green_curve_block
  expected:
  - green_square_tile
  - green_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
- id: kind5-14-relative
  kind: relative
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
    say: Colour the roof like the walls.
  inventory:
  - wood_square_tile
  - wood_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - blue_curve_block
  - blue_curve_block
  - orange_curve_block
  - orange_curve_block
  - orange_square_tile
  expected:
  - wood_square_tile
  - wood_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - blue_curve_block
  - blue_curve_block
- id: kind5-15-negation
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
    say: Leave the roof and the floor; the pillars become green.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - green_short_rectangular_block
  - green_short_rectangular_block
  - yellow_curve_block
  - orange_short_rectangular_block
  - orange_short_rectangular_block
  - red_square_block
  expected:
  - blue_square_tile
  - blue_square_tile
  - green_short_rectangular_block
  - green_short_rectangular_block
  - yellow_curve_block
- id: kind5-16-position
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
    say: The top piece should be orange.
  inventory:
  - orange_square_block
  - orange_square_block
  - red_short_rectangular_tile
  - red_short_rectangular_tile
  - orange_curve_block
  - blue_curve_block
  - green_curve_block
  expected:
  - orange_square_block
  - orange_square_block
  - red_short_rectangular_tile
  - red_short_rectangular_tile
  - orange_curve_block
