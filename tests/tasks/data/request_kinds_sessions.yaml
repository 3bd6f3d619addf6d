# Requests of four kinds the node classifier was not built for, written by hand for evaluation only
# (issue 27): negation (a colour named as not wanted), reference by current attributes ("the green
# pieces"), position words (bottom, middle, top, the left pillar) and relative attributes ("match the
# floor"). Procedure: three demonstrated houses and each request sentence were written directly, one
# per case, without the training generator's templates or vocabulary lists; the expected objects were
# worked out by hand from each sentence. Never copy these sentences into templates or vocabulary.
- id: kind-01-negation
  kind: negation
  domain: house
  seed: 701
  demonstration:
  - object: blue_square_tile
    place: &id001
      reference: 0
      relation: top right
    say: First a blue square tile, it's part of the floor.
  - object: blue_square_tile
    place: &id002
      reference: 1
      relation: right
    say: Next to it goes another blue square tile.
  - object: red_short_rectangular_block
    place: &id003
      reference: 1
      relation: top
      yaw: 90
    say: This red short rectangular block holds the roof up.
  - object: red_short_rectangular_block
    place: &id004
      reference: 2
      relation: top
      yaw: 90
    say: Same red block once more, a second support.
  - object: yellow_curve_block
    place: &id005
      reference: 3
      relation: top
    say: A yellow curve block goes on top, that's the roof.
  - object: yellow_curve_block
    place: &id006
      reference: 5
      relation: right
    say: One more yellow curve block closes the roof.
  teach:
    object: green_curve_block
    say: This is a green curve block. It is green and it can shelter, so it works as a roof.
  request:
    say: Give it a green roof this time, not a red one.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - green_curve_block
  - green_curve_block
  - yellow_curve_block
  - green_square_tile
  expected:
  - blue_square_tile
  - blue_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - green_curve_block
  - green_curve_block
- id: kind-02-negation
  kind: negation
  domain: house
  seed: 702
  demonstration:
  - object: wood_square_tile
    place: &id013
      reference: 0
      relation: top right
    say: I lay down a wooden square tile as the base.
  - object: wood_square_tile
    place: &id014
      reference: 1
      relation: right
    say: And a second wood square tile beside it.
  - object: blue_short_rectangular_tile
    place: &id015
      reference: 1
      relation: top
      yaw: 90
    say: A blue short rectangular tile standing up, that's a wall.
  - object: blue_short_rectangular_tile
    place: &id016
      reference: 2
      relation: top
      yaw: 90
    say: The other wall, also a blue short rectangular tile.
  - object: orange_curve_block
    place: &id017
      reference: 3
      relation: top
    say: An orange curve block covers it.
  - object: orange_curve_block
    place: &id018
      reference: 5
      relation: right
    say: Another orange curve block for the cover.
  teach:
    object: orange_square_tile
    say: Here is an orange square tile. It is orange and good for flooring.
  request:
    say: Put an orange floor in, not a blue one.
  inventory:
  - orange_square_tile
  - orange_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - orange_curve_block
  - orange_curve_block
  - wood_square_tile
  - blue_square_tile
  expected:
  - orange_square_tile
  - orange_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - orange_curve_block
  - orange_curve_block
- id: kind-03-negation
  kind: negation
  domain: house
  seed: 703
  demonstration:
  - object: green_square_tile
    place: &id007
      reference: 0
      relation: top right
    say: The bottom is a green square tile.
  - object: green_square_tile
    place: &id008
      reference: 1
      relation: right
    say: Then one more green square tile for the bottom.
  - object: yellow_short_rectangular_block
    place: &id009
      reference: 1
      relation: top
      yaw: 90
    say: This yellow short rectangular block is a column.
  - object: yellow_short_rectangular_block
    place: &id010
      reference: 2
      relation: top
      yaw: 90
    say: A second yellow short rectangular block as the other column.
  - object: blue_curve_block
    place: &id011
      reference: 3
      relation: top
    say: I cover it with a blue curve block.
  - object: blue_curve_block
    place: &id012
      reference: 5
      relation: right
    say: And a blue curve block next to it on top.
  teach:
    object: red_square_block
    say: This is a red square block. It is red and it can support things.
  request:
    say: Don't use blue for the top anymore, make it green instead.
  inventory:
  - green_square_tile
  - green_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - green_curve_block
  - green_curve_block
  - blue_curve_block
  - red_square_block
  expected:
  - green_square_tile
  - green_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - green_curve_block
  - green_curve_block
- id: kind-04-negation
  kind: negation
  domain: house
  seed: 704
  demonstration:
  - object: blue_square_tile
    place: *id001
    say: First a blue square tile, it's part of the floor.
  - object: blue_square_tile
    place: *id002
    say: Next to it goes another blue square tile.
  - object: red_short_rectangular_block
    place: *id003
    say: This red short rectangular block holds the roof up.
  - object: red_short_rectangular_block
    place: *id004
    say: Same red block once more, a second support.
  - object: yellow_curve_block
    place: *id005
    say: A yellow curve block goes on top, that's the roof.
  - object: yellow_curve_block
    place: *id006
    say: One more yellow curve block closes the roof.
  teach:
    object: green_curve_block
    say: This is a green curve block. It is green and it can shelter, so it works as a roof.
  request:
    say: The supports should be wooden, not blue like the floor.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - wood_short_rectangular_block
  - wood_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
  - red_short_rectangular_block
  - green_curve_block
  expected:
  - blue_square_tile
  - blue_square_tile
  - wood_short_rectangular_block
  - wood_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
- id: kind-05-attribute_reference
  kind: attribute_reference
  domain: house
  seed: 705
  demonstration:
  - object: green_square_tile
    place: *id007
    say: The bottom is a green square tile.
  - object: green_square_tile
    place: *id008
    say: Then one more green square tile for the bottom.
  - object: yellow_short_rectangular_block
    place: *id009
    say: This yellow short rectangular block is a column.
  - object: yellow_short_rectangular_block
    place: *id010
    say: A second yellow short rectangular block as the other column.
  - object: blue_curve_block
    place: *id011
    say: I cover it with a blue curve block.
  - object: blue_curve_block
    place: *id012
    say: And a blue curve block next to it on top.
  teach:
    object: red_square_block
    say: This is a red square block. It is red and it can support things.
  request:
    say: Swap the green pieces for yellow ones.
  inventory:
  - yellow_square_tile
  - yellow_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - green_square_tile
  - red_square_block
  expected:
  - yellow_square_tile
  - yellow_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind-06-attribute_reference
  kind: attribute_reference
  domain: house
  seed: 706
  demonstration:
  - object: blue_square_tile
    place: *id001
    say: First a blue square tile, it's part of the floor.
  - object: blue_square_tile
    place: *id002
    say: Next to it goes another blue square tile.
  - object: red_short_rectangular_block
    place: *id003
    say: This red short rectangular block holds the roof up.
  - object: red_short_rectangular_block
    place: *id004
    say: Same red block once more, a second support.
  - object: yellow_curve_block
    place: *id005
    say: A yellow curve block goes on top, that's the roof.
  - object: yellow_curve_block
    place: *id006
    say: One more yellow curve block closes the roof.
  teach:
    object: green_curve_block
    say: This is a green curve block. It is green and it can shelter, so it works as a roof.
  request:
    say: Turn every red block into a blue one.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
  - red_short_rectangular_block
  - green_curve_block
  expected:
  - blue_square_tile
  - blue_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
- id: kind-07-attribute_reference
  kind: attribute_reference
  domain: house
  seed: 707
  demonstration:
  - object: wood_square_tile
    place: *id013
    say: I lay down a wooden square tile as the base.
  - object: wood_square_tile
    place: *id014
    say: And a second wood square tile beside it.
  - object: blue_short_rectangular_tile
    place: *id015
    say: A blue short rectangular tile standing up, that's a wall.
  - object: blue_short_rectangular_tile
    place: *id016
    say: The other wall, also a blue short rectangular tile.
  - object: orange_curve_block
    place: *id017
    say: An orange curve block covers it.
  - object: orange_curve_block
    place: *id018
    say: Another orange curve block for the cover.
  teach:
    object: orange_square_tile
    say: Here is an orange square tile. It is orange and good for flooring.
  request:
    say: Whatever is orange now should be green.
  inventory:
  - wood_square_tile
  - wood_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - green_curve_block
  - green_curve_block
  - orange_curve_block
  - orange_square_tile
  expected:
  - wood_square_tile
  - wood_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - green_curve_block
  - green_curve_block
- id: kind-08-attribute_reference
  kind: attribute_reference
  domain: house
  seed: 708
  demonstration:
  - object: green_square_tile
    place: *id007
    say: The bottom is a green square tile.
  - object: green_square_tile
    place: *id008
    say: Then one more green square tile for the bottom.
  - object: yellow_short_rectangular_block
    place: *id009
    say: This yellow short rectangular block is a column.
  - object: yellow_short_rectangular_block
    place: *id010
    say: A second yellow short rectangular block as the other column.
  - object: blue_curve_block
    place: *id011
    say: I cover it with a blue curve block.
  - object: blue_curve_block
    place: *id012
    say: And a blue curve block next to it on top.
  teach:
    object: red_square_block
    say: This is a red square block. It is red and it can support things.
  request:
    say: The yellow parts become red, the rest stays.
  inventory:
  - green_square_tile
  - green_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - yellow_short_rectangular_block
  - red_square_block
  expected:
  - green_square_tile
  - green_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind-09-position
  kind: position
  domain: house
  seed: 709
  demonstration:
  - object: blue_square_tile
    place: *id001
    say: First a blue square tile, it's part of the floor.
  - object: blue_square_tile
    place: *id002
    say: Next to it goes another blue square tile.
  - object: red_short_rectangular_block
    place: *id003
    say: This red short rectangular block holds the roof up.
  - object: red_short_rectangular_block
    place: *id004
    say: Same red block once more, a second support.
  - object: yellow_curve_block
    place: *id005
    say: A yellow curve block goes on top, that's the roof.
  - object: yellow_curve_block
    place: *id006
    say: One more yellow curve block closes the roof.
  teach:
    object: green_curve_block
    say: This is a green curve block. It is green and it can shelter, so it works as a roof.
  request:
    say: Make the bottom green.
  inventory:
  - green_square_tile
  - green_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
  - blue_square_tile
  - green_curve_block
  expected:
  - green_square_tile
  - green_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
- id: kind-10-position
  kind: position
  domain: house
  seed: 710
  demonstration:
  - object: wood_square_tile
    place: *id013
    say: I lay down a wooden square tile as the base.
  - object: wood_square_tile
    place: *id014
    say: And a second wood square tile beside it.
  - object: blue_short_rectangular_tile
    place: *id015
    say: A blue short rectangular tile standing up, that's a wall.
  - object: blue_short_rectangular_tile
    place: *id016
    say: The other wall, also a blue short rectangular tile.
  - object: orange_curve_block
    place: *id017
    say: An orange curve block covers it.
  - object: orange_curve_block
    place: *id018
    say: Another orange curve block for the cover.
  teach:
    object: orange_square_tile
    say: Here is an orange square tile. It is orange and good for flooring.
  request:
    say: 'Only the very top changes: use green curve blocks there.'
  inventory:
  - wood_square_tile
  - wood_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - green_curve_block
  - green_curve_block
  - orange_curve_block
  - orange_square_tile
  expected:
  - wood_square_tile
  - wood_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - green_curve_block
  - green_curve_block
- id: kind-11-position
  kind: position
  domain: house
  seed: 711
  demonstration:
  - object: green_square_tile
    place: *id007
    say: The bottom is a green square tile.
  - object: green_square_tile
    place: *id008
    say: Then one more green square tile for the bottom.
  - object: yellow_short_rectangular_block
    place: *id009
    say: This yellow short rectangular block is a column.
  - object: yellow_short_rectangular_block
    place: *id010
    say: A second yellow short rectangular block as the other column.
  - object: blue_curve_block
    place: *id011
    say: I cover it with a blue curve block.
  - object: blue_curve_block
    place: *id012
    say: And a blue curve block next to it on top.
  teach:
    object: red_square_block
    say: This is a red square block. It is red and it can support things.
  request:
    say: Make the middle layer orange.
  inventory:
  - green_square_tile
  - green_square_tile
  - orange_short_rectangular_block
  - orange_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - yellow_short_rectangular_block
  - red_square_block
  expected:
  - green_square_tile
  - green_square_tile
  - orange_short_rectangular_block
  - orange_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind-12-position
  kind: position
  domain: house
  seed: 712
  demonstration:
  - object: blue_square_tile
    place: *id001
    say: First a blue square tile, it's part of the floor.
  - object: blue_square_tile
    place: *id002
    say: Next to it goes another blue square tile.
  - object: red_short_rectangular_block
    place: *id003
    say: This red short rectangular block holds the roof up.
  - object: red_short_rectangular_block
    place: *id004
    say: Same red block once more, a second support.
  - object: yellow_curve_block
    place: *id005
    say: A yellow curve block goes on top, that's the roof.
  - object: yellow_curve_block
    place: *id006
    say: One more yellow curve block closes the roof.
  teach:
    object: green_curve_block
    say: This is a green curve block. It is green and it can shelter, so it works as a roof.
  request:
    say: Change the left pillar to a wooden one.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - wood_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
  - green_curve_block
  expected:
  - blue_square_tile
  - blue_square_tile
  - wood_short_rectangular_block
  - red_short_rectangular_block
  - yellow_curve_block
  - yellow_curve_block
- id: kind-13-relative
  kind: relative
  domain: house
  seed: 713
  demonstration:
  - object: blue_square_tile
    place: *id001
    say: First a blue square tile, it's part of the floor.
  - object: blue_square_tile
    place: *id002
    say: Next to it goes another blue square tile.
  - object: red_short_rectangular_block
    place: *id003
    say: This red short rectangular block holds the roof up.
  - object: red_short_rectangular_block
    place: *id004
    say: Same red block once more, a second support.
  - object: yellow_curve_block
    place: *id005
    say: A yellow curve block goes on top, that's the roof.
  - object: yellow_curve_block
    place: *id006
    say: One more yellow curve block closes the roof.
  teach:
    object: green_curve_block
    say: This is a green curve block. It is green and it can shelter, so it works as a roof.
  request:
    say: Make the roof match the floor.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - yellow_curve_block
  - green_curve_block
  expected:
  - blue_square_tile
  - blue_square_tile
  - red_short_rectangular_block
  - red_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind-14-relative
  kind: relative
  domain: house
  seed: 714
  demonstration:
  - object: green_square_tile
    place: *id007
    say: The bottom is a green square tile.
  - object: green_square_tile
    place: *id008
    say: Then one more green square tile for the bottom.
  - object: yellow_short_rectangular_block
    place: *id009
    say: This yellow short rectangular block is a column.
  - object: yellow_short_rectangular_block
    place: *id010
    say: A second yellow short rectangular block as the other column.
  - object: blue_curve_block
    place: *id011
    say: I cover it with a blue curve block.
  - object: blue_curve_block
    place: *id012
    say: And a blue curve block next to it on top.
  teach:
    object: red_square_block
    say: This is a red square block. It is red and it can support things.
  request:
    say: Give the columns the same colour as the roof.
  inventory:
  - green_square_tile
  - green_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
  - yellow_short_rectangular_block
  - red_square_block
  expected:
  - green_square_tile
  - green_square_tile
  - blue_short_rectangular_block
  - blue_short_rectangular_block
  - blue_curve_block
  - blue_curve_block
- id: kind-15-relative
  kind: relative
  domain: house
  seed: 715
  demonstration:
  - object: wood_square_tile
    place: *id013
    say: I lay down a wooden square tile as the base.
  - object: wood_square_tile
    place: *id014
    say: And a second wood square tile beside it.
  - object: blue_short_rectangular_tile
    place: *id015
    say: A blue short rectangular tile standing up, that's a wall.
  - object: blue_short_rectangular_tile
    place: *id016
    say: The other wall, also a blue short rectangular tile.
  - object: orange_curve_block
    place: *id017
    say: An orange curve block covers it.
  - object: orange_curve_block
    place: *id018
    say: Another orange curve block for the cover.
  teach:
    object: orange_square_tile
    say: Here is an orange square tile. It is orange and good for flooring.
  request:
    say: Let the base take the colour of the walls.
  inventory:
  - blue_square_tile
  - blue_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - orange_curve_block
  - orange_curve_block
  - wood_square_tile
  - orange_square_tile
  expected:
  - blue_square_tile
  - blue_square_tile
  - blue_short_rectangular_tile
  - blue_short_rectangular_tile
  - orange_curve_block
  - orange_curve_block
- id: kind-16-relative
  kind: relative
  domain: house
  seed: 716
  demonstration:
  - object: green_square_tile
    place: *id007
    say: The bottom is a green square tile.
  - object: green_square_tile
    place: *id008
    say: Then one more green square tile for the bottom.
  - object: yellow_short_rectangular_block
    place: *id009
    say: This yellow short rectangular block is a column.
  - object: yellow_short_rectangular_block
    place: *id010
    say: A second yellow short rectangular block as the other column.
  - object: blue_curve_block
    place: *id011
    say: I cover it with a blue curve block.
  - object: blue_curve_block
    place: *id012
    say: And a blue curve block next to it on top.
  teach:
    object: red_square_block
    say: This is a red square block. It is red and it can support things.
  request:
    say: Paint the top like the bottom.
  inventory:
  - green_square_tile
  - green_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - green_curve_block
  - green_curve_block
  - blue_curve_block
  - red_square_block
  expected:
  - green_square_tile
  - green_square_tile
  - yellow_short_rectangular_block
  - yellow_short_rectangular_block
  - green_curve_block
  - green_curve_block
