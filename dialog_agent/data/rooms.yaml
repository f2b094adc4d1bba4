# Rooms of a home. A robot is sent there ("bring this to the kitchen", "put the box in the
# hall"); they are never pointed at and never a candidate object, and nothing is *inserted*
# into one ("put the box in the hall" is `put box, hall`, "put the box in the bin" is
# `insert box, bin`). The dataset generator draws its destinations from this list; the NLU
# runtime uses it to tell the two apart.
rooms: [kitchen, living room, bedroom, bathroom, office, hallway, dining room,
  garage, garden, balcony, kids room, laundry room, basement, study, pantry, hall, lounge,
  nursery, patio, guest room, attic, porch, terrace, utility room, cellar, spare room]
