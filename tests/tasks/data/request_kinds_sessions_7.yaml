# A seventh evaluation set for the request kinds of issue 27 (24 sessions), written by hand after the
# changes that followed the sixth set's misses and measured once with that code frozen: the public
# sessions' demonstrations and one of request_kinds_sessions.yaml's with new requests of the four
# kinds. Each sentence was written directly and its expected objects worked out by hand.
# Evaluation only: never copy these sentences into templates or vocabulary.
- id: kind7-01-negation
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
    say: Not red pillars this time; I'd like them blue.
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
- id: kind7-02-attribute_reference
  kind: attribute_reference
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
    say: Every blue tile should become a wooden one.
  inventory:
  - wood_square_tile
  - wood_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
  - blue_square_tile
  - blue_square_tile
  - green_curve_block
  expected:
  - wood_square_tile
  - wood_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
- id: kind7-03-position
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
    say: Make the right one in the middle row green.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - red_short_rectangular_block
  - green_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
  - green_curve_block
  expected:
  - blue_square_tile
  - blue_square_tile
  - red_short_rectangular_block
  - green_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
- id: kind7-04-relative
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
    say: Can the walls have the same colour as the roof?
  inventory:
  - wood_square_tile
  - wood_square_tile
  - orange_short_rectangular_tile
  - orange_short_rectangular_tile
  - orange_curve_block
  - orange_curve_block
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - orange_square_tile
  expected:
  - wood_square_tile
  - wood_square_tile
  - orange_short_rectangular_tile
  - orange_short_rectangular_tile
  - orange_curve_block
  - orange_curve_block
- id: kind7-05-negation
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
    say: I don't like the orange roof. Use blue.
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
- id: kind7-06-position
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
    say: Change only the left-most wall; it should be yellow.
  inventory:
  - wood_square_tile
  - wood_square_tile
  - yellow_short_rectangular_tile
  - blue_short_rectangular_tile
  - orange_curve_block
  - orange_curve_block
  - orange_square_tile
  expected:
  - wood_square_tile
  - wood_square_tile
  - yellow_short_rectangular_tile
  - blue_short_rectangular_tile
  - orange_curve_block
  - orange_curve_block
- id: kind7-07-attribute_reference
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
    say: Turn whatever is green into red.
  inventory:
  - yellow_square_block
  - yellow_square_block
  - red_short_rectangular_block
  - red_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - green_short_rectangular_block
  - green_short_rectangular_block
  - wood_short_rectangular_block
  expected:
  - yellow_square_block
  - yellow_square_block
  - red_short_rectangular_block
  - red_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind7-08-negation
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
    say: A wooden floor, please, and definitely not blue.
  inventory:
  - wood_square_block
  - wood_square_block
  - green_short_rectangular_block
  - green_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - yellow_square_block
  - yellow_square_block
  - wood_short_rectangular_block
  expected:
  - wood_square_block
  - wood_square_block
  - green_short_rectangular_block
  - green_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind7-09-relative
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
    say: The roof should have the floor's colour.
  inventory:
  - yellow_square_block
  - yellow_square_block
  - green_short_rectangular_block
  - green_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
  - blue_curve_block
  - blue_curve_block
  - wood_short_rectangular_block
  expected:
  - yellow_square_block
  - yellow_square_block
  - green_short_rectangular_block
  - green_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
- id: kind7-10-position
  kind: position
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
    say: 'Only the top needs to change: make it green.'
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
- id: kind7-11-negation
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
    say: Everything but the roof should be red.
  inventory:
  - red_square_tile
  - red_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
  - blue_square_tile
  - blue_square_tile
  - red_square_block
  expected:
  - red_square_tile
  - red_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
- id: kind7-12-attribute_reference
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
    say: Swap the orange ones for green ones.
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
- id: kind7-13-relative
  kind: relative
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
    say: Make the floor the same as the pillars.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
  - green_square_tile
  - green_square_tile
  - yellow_short_rectangular_tile
  expected:
  - blue_square_tile
  - blue_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
- id: kind7-14-position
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
    say: The bottom should be yellow.
  inventory:
  - yellow_square_tile
  - yellow_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
  - green_square_tile
  - green_square_tile
  - yellow_short_rectangular_tile
  expected:
  - yellow_square_tile
  - yellow_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
- id: kind7-15-negation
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
    say: 'Keep the floor and pillars, but the roof shouldn''t be orange: make it blue.'
  inventory:
  - green_square_tile
  - green_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - orange_curve_block
  - orange_curve_block
  - yellow_short_rectangular_tile
  expected:
  - green_square_tile
  - green_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind7-16-attribute_reference
  kind: attribute_reference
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
    say: Replace the wooden pieces with blue ones.
  inventory:
  - red_square_tile
  - red_square_tile
  - blue_long_rectangular_tile
  - blue_long_rectangular_tile
  - orange_curve_block
  - orange_curve_block
  - wood_long_rectangular_tile
  - wood_long_rectangular_tile
  expected:
  - red_square_tile
  - red_square_tile
  - blue_long_rectangular_tile
  - blue_long_rectangular_tile
  - orange_curve_block
  - orange_curve_block
- id: kind7-17-position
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
    say: Make the left wall red.
  inventory:
  - red_square_tile
  - red_square_tile
  - red_long_rectangular_tile
  - wood_long_rectangular_tile
  - orange_curve_block
  - orange_curve_block
  - blue_long_rectangular_tile
  expected:
  - red_square_tile
  - red_square_tile
  - red_long_rectangular_tile
  - wood_long_rectangular_tile
  - orange_curve_block
  - orange_curve_block
- id: kind7-18-relative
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
    say: Colour the floor like the roof.
  inventory:
  - orange_square_tile
  - orange_square_tile
  - wood_long_rectangular_tile
  - wood_long_rectangular_tile
  - orange_curve_block
  - orange_curve_block
  - red_square_tile
  - red_square_tile
  - blue_long_rectangular_tile
  expected:
  - orange_square_tile
  - orange_square_tile
  - wood_long_rectangular_tile
  - wood_long_rectangular_tile
  - orange_curve_block
  - orange_curve_block
- id: kind7-19-negation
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
    say: The floor must be blue rather than orange.
  inventory:
  - blue_square_block
  - blue_square_block
  - red_short_rectangular_tile
  - red_short_rectangular_tile
  - blue_curve_block
  - orange_square_block
  - orange_square_block
  - green_curve_block
  expected:
  - blue_square_block
  - blue_square_block
  - red_short_rectangular_tile
  - red_short_rectangular_tile
  - blue_curve_block
- id: kind7-20-position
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
    say: Only the right pillar should be green.
  inventory:
  - orange_square_block
  - orange_square_block
  - red_short_rectangular_tile
  - green_short_rectangular_tile
  - blue_curve_block
  - green_curve_block
  expected:
  - orange_square_block
  - orange_square_block
  - red_short_rectangular_tile
  - green_short_rectangular_tile
  - blue_curve_block
- id: kind7-21-relative
  kind: relative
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
    say: Let the floor take the colour of the walls.
  inventory:
  - green_square_tile
  - green_square_tile
  - green_short_rectangular_tile
  - green_short_rectangular_tile
  - yellow_curve_block
  - yellow_square_tile
  - yellow_square_tile
  - orange_square_tile
  expected:
  - green_square_tile
  - green_square_tile
  - green_short_rectangular_tile
  - green_short_rectangular_tile
  - yellow_curve_block
- id: kind7-22-attribute_reference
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
    say: Anything yellow should now be blue.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - green_short_rectangular_tile
  - green_short_rectangular_tile
  - blue_curve_block
  - yellow_square_tile
  - yellow_square_tile
  - orange_square_tile
  expected:
  - blue_square_tile
  - blue_square_tile
  - green_short_rectangular_tile
  - green_short_rectangular_tile
  - blue_curve_block
- id: kind7-23-negation
  kind: negation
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
    say: No yellow pillars, make them green instead.
  inventory:
  - green_square_tile
  - green_square_tile
  - green_short_rectangular_block
  - green_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - red_square_block
  expected:
  - green_square_tile
  - green_square_tile
  - green_short_rectangular_block
  - green_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind7-24-position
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
    say: The upper layer should be orange.
  inventory:
  - green_square_tile
  - green_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
  - blue_curve_block
  - blue_curve_block
  - red_square_block
  expected:
  - green_square_tile
  - green_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - orange_curve_block
  - orange_curve_block
