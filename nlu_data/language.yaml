# Everything the generator says, as data: request frames, references, surface verbs.
# Placeholders: {c} the verb clause ("put the cup in the sink"), {np} a noun phrase.

# Request frames wrap a clause. `q: true` frames are questions (they favour "?").
frames:
  plain: {t: "{c}"}
  please_pre: {t: "please {c}"}
  please_comma: {t: "please, {c}"}
  please_post: {t: "{c} please"}
  please_post_comma: {t: "{c}, please"}
  could_you: {t: "could you {c}", q: true}
  could_you_please: {t: "could you please {c}", q: true}
  can_you: {t: "can you {c}", q: true}
  can_you_please: {t: "can you please {c}", q: true}
  would_you: {t: "would you {c}", q: true}
  would_you_please: {t: "would you please {c}", q: true}
  would_you_kindly: {t: "would you kindly {c}", q: true}
  so_kind_and: {t: "would you be so kind and {c}", q: true}
  so_kind_as_to: {t: "would you be so kind as to {c}", q: true}
  want_you_to: {t: "I want you to {c}"}
  like_you_to: {t: "I'd like you to {c}"}
  would_like_you_to: {t: "I would like you to {c}"}
  need_you_to: {t: "I need you to {c}"}
  robot_pre: {t: "robot, {c}"}
  hey_robot: {t: "hey robot, {c}"}
  hey: {t: "hey, {c}"}
  for_me: {t: "{c} for me"}
  can_you_for_me: {t: "can you {c} for me", q: true}
  go_and: {t: "go and {c}"}
  now: {t: "now {c}"}
  okay_now: {t: "okay, now {c}"}
  next: {t: "next, {c}"}
  kindly: {t: "kindly {c}"}
  do_me_a_favour: {t: "do me a favour and {c}"}
  appreciate: {t: "I'd appreciate it if you could {c}"}
  great_if: {t: "it would be great if you could {c}"}
  could_you_quickly: {t: "could you quickly {c}", q: true}
  just: {t: "just {c}"}
  please_just: {t: "please just {c}"}
  you_should: {t: "you should {c}"}
  try_to: {t: "try to {c}"}
  if_you_could: {t: "if you could {c}, that would be great"}
  will_you: {t: "will you {c}", q: true}
  help_me: {t: "help me and {c}"}
  lets: {t: "let's {c}"}
  time_to: {t: "it's time to {c}"}
  first: {t: "first {c}"}
  can_you_now: {t: "can you {c} now", q: true}
  please_now: {t: "please {c} now"}

# Frames that only fit a delivery (carry) of one object: {np} is the object phrase.
carry_np_frames:
  can_i_have: {t: "can I have {np}", q: true}
  could_i_have: {t: "could I have {np}", q: true}
  may_i_have: {t: "may I have {np}", q: true}
  id_like: {t: "I'd like {np}"}
  i_want: {t: "I want {np}"}
  i_need: {t: "I need {np}"}
  np_please: {t: "{np}, please"}
  i_would_like: {t: "I would like to have {np}"}

# Statements of need that may precede a delivery request, by kind of object.
need_prefixes:
  drink: ["I'm thirsty", "I am thirsty", "I'd like something to drink", "I'm so thirsty"]
  food: ["I'm hungry", "I am hungry", "I'm starving", "I'd like a snack"]
  any: ["I need something", "I'm busy", "my hands are full", "I can't reach it"]

# Delivery clauses (verb class carry). {x} the object; {y} the destination.
carry_clauses: ["give me {x}", "bring me {x}", "hand me {x}", "pass me {x}", "fetch me {x}",
  "get me {x}", "bring {x} to me", "give {x} to me", "hand {x} to me", "pass {x} to me",
  "bring {x} over", "bring {x} here", "bring over {x}", "hand over {x}", "carry {x} to me",
  "bring {x} over here", "get {x} for me", "grab me {x}", "pass {x} over", "give {x} here"]
carry_two_clauses: ["bring {x} to {y}", "carry {x} to {y}", "take {x} to {y}",
  "bring {x} over to {y}", "carry {x} over to {y}", "take {x} over to {y}"]

# Destinations outside the camera's view: rooms of a home and people. A robot is sent there
# ("bring this to the kitchen", "take the book to grandma"); they are never pointed at and
# never a candidate object. The argument is the bare name ("kitchen", "wife"). The rooms
# live in dialog_agent/data/rooms.yaml (the NLU runtime needs them too) and are loaded
# into `destination_rooms`.
destination_people: [grandma, grandpa, mom, dad, wife, husband, son, daughter, friend,
  neighbour, guest, baby, sister, brother, boss, mum, granny, aunt, uncle, kids, children]
# People said without "my"/"the" as often as with them.
bare_people: [grandma, grandpa, mom, dad, mum, granny]
# ...and those "the" fits ("the kids", not "the wife").
the_people: [kids, children, baby, guest, neighbour, boss]
# {x} the object, {y} the destination; keyed by the API verb they mean.
destination_clauses:
  carry: ["bring {x} to {y}", "take {x} to {y}", "carry {x} to {y}", "bring {x} over to {y}",
    "take {x} over to {y}", "carry {x} into {y}", "bring {x} into {y}", "take {x} into {y}"]
  put: ["put {x} in {y}", "leave {x} in {y}", "place {x} in {y}"]
  move: ["move {x} to {y}", "move {x} into {y}"]
# Prepositions a "put X on Y" request may use instead of "on" (the API call is the same).
put_alternatives: [next to, beside, near, behind, in front of, under, by]

# Generic references to the pointed object (never a hint: the slot becomes `#`).
deictics: ["this", "that", "it", "this one", "that one", "that thing", "this thing",
  "this object", "that object", "the object", "this item", "that item", "the thing",
  "this here", "that over there", "the one I'm pointing at", "the thing I'm pointing at",
  "what I'm pointing at"]
# Deictic words used as determiners before a noun ("this apple").
deictic_determiners: ["this", "that", "this", "that", "the", "this here", "that there"]
# Determiners for a plain noun phrase (no pointing meaning).
determiners: ["the", "the", "the", "the", "", "a", "my", "your", "some", "the", "the"]

# Category words ("that fruit") by COCO label: they name no object, so the slot is `#`.
categories:
  fruit: [apple, banana, orange]
  vegetable: [carrot, broccoli]
  veggie: [carrot, broccoli]
  utensil: [fork, knife, spoon]
  piece of cutlery: [fork, knife, spoon]
  drink: [bottle, cup, wine glass]
  container: [bowl, cup, bottle, vase]
  dish: [bowl]
  food: [sandwich, pizza, donut, cake, hot dog, apple, banana, orange, carrot, broccoli]
  snack: [sandwich, donut, cake, banana, apple]
  dessert: [cake, donut]
  device: [cell phone, laptop, remote, mouse, keyboard]
  gadget: [cell phone, remote, mouse]
  toy: [teddy bear, sports ball, frisbee]
  plant: [potted plant]
  tool: [scissors, knife]
  kitchen tool: [scissors, knife, fork, spoon]

colours: [red, green, blue, yellow, white, black, small, big, large, little, empty, clean,
  dirty, full, old, new, plastic, metal, wooden, glass]

fillers_pre: ["um, ", "uh, ", "okay, ", "ok ", "so, ", "alright, ", "well, ", "erm ", "oh, "]
fillers_post: [", thanks", ", thank you", " thanks", ", thank you very much", " now",
  ", would you"]

# Surface verbs a class may be said with (a curated subset of verb_classes.csv instances:
# real English, right sense). Hyphens become particles: "pick-up" -> "pick up X"/"pick X up".
surface_verbs:
  take: [take, grab, pick-up, get, take-up]
  put: [put, place, put-down, set-down, leave, lay, place-down, put-back, put-away]
  wash: [wash, rinse, clean, wipe, wash-up]
  open: [open, open-up]
  close: [close, shut]
  insert: [put-in, put-into, place-in, insert, drop-into, slide-into, put-inside]
  turn-on: [turn-on, switch-on, start, activate]
  cut: [cut, slice, chop, dice, cut-up]
  turn-off: [turn-off, switch-off, shut-off]
  pour: [pour, pour-out]
  mix: [mix, stir, whisk, blend]
  move: [move, shift, move-over]
  remove: [remove, take-out, take-off, get-out]
  throw: [throw-away, throw-out, discard, bin, dispose-of]
  dry: [dry, dry-off]
  shake: [shake]
  scoop: [scoop, scoop-up, scoop-out, ladle]
  adjust: [adjust]
  squeeze: [squeeze, squash]
  peel: [peel]
  empty: [empty, empty-out]
  press: [press, push]
  flip: [flip, flip-over, turn-over]
  turn: [turn, rotate, spin, turn-around]
  check: [check, inspect, examine, check-on]
  fill: [fill, fill-up]
  scrub: [scrub]
  pull: [pull, pull-out]
  lift: [lift, lift-up, raise]
  hold: [hold]
  wrap: [wrap, cover, wrap-up]
  sort: [sort, arrange, tidy, stack, tidy-up]
  carry: [bring, carry]
  search: [find, search-for, look-for, locate]
  look: [look-at]
  cook: [cook, heat, boil, fry, heat-up, warm-up]
  unscrew: [unscrew]
  screw: [screw, screw-in, tighten]
  break: [break, crack]
  grate: [grate]
  crush: [crush, mash, grind]
  hang: [hang, hang-up]
  drop: [drop]
  serve: [serve]
  unwrap: [unwrap, unpack]
  fold: [fold, fold-up]
  spray: [spray]
  rub: [rub]
  sprinkle: [sprinkle]
  season: [season]
  filter: [drain, strain]

# Narration verbs never used as the surface verb (typos, or a sense a request would not
# have: "hand the towel" is annotated `hang` but means giving). The class is kept.
bad_surface_verbs: [hand, pout, rise, desee, pet-down, put-of, put-unto, mix-so, pose, create,
  loose, half, dish, fork, realize, zero, expand, hoover, score, catch, draw, dose, reture,
  spay, sprincle, scatte, tun-on, switch-of, turn-of, take-of, wipe-of, scrape-of, slide-acros,
  back, lie, pace, save, thin, forge, stem, cool, plate, plate-on, plate-up, oil, damp]

# Verb classes left out: they make no sense as a request to a robot.
skip_verb_classes: [wait, transition, finish, let-go, realize, decide]
# Nouns left out (body parts, abstract or garbled heads).
skip_nouns: [hand, foot, face, air, heat, rest, power, kitchen, left, right, something,
  hand:left, hand:right, light:bulb]
# Noun heads that only say "part of": "side:wok" becomes "wok".
part_heads: [side, top, edge, content, contents, back, end, bit, piece, part, half, centre,
  center, front, bottom, inside, remaining, surface, rest, corner, stack, pile]
# Modifiers dropped when rendering a noun ("spoon:using" -> "spoon").
bad_modifiers: [using, wash, second, other, new, open, place, top, remaining, rest, some,
  more, last, first, another, next, few, same, empty, dirty, clean, used, of]

# Head nouns that are no place to bring something to ("bring the cup to the temperature").
not_places: [temperature, time, light, plug, phone, watch, dial, button, switch, setting, water,
  gas, flame, alarm, wire, cable, camera, cd, fan, nozzle, timer, knob, power, heat, battery,
  remote, control, computer, lever, handle, hole, item, base, support, work, tile, wall, grid,
  mobile, maker, fire, tap, cap, door, flap, hop, mixer, scale, kettle, blender, grinder,
  processor, v60, aeropress, moka]

# Prepositions that may join the two objects of a two-entity clause.
prepositions: [in, into, "on", onto, from, with, to, under, over, inside, "off", out,
  through, around, across, at, against, by, for, towards, behind]
# Particles that may follow the object ("pick the cup up").
movable_particles: [up, down, "off", "on", out, away, back, over, around, aside]

# COCO labels a pointed object is swapped for, by EPIC noun category (the pointing
# candidates are COCO labels). `handheld` is what a person points at on a table.
coco_pools:
  handheld: [bottle, wine glass, cup, fork, knife, spoon, bowl, banana, apple, sandwich,
    orange, broccoli, carrot, hot dog, pizza, donut, cake, laptop, mouse, remote, keyboard,
    cell phone, book, clock, vase, scissors, teddy bear, potted plant, toothbrush,
    hair drier, backpack, handbag, umbrella, sports ball]
  cutlery: [fork, knife, spoon]
  crockery: [cup, bowl, wine glass]
  containers: [bottle, cup, bowl, vase, backpack, handbag]
  vegetables: [carrot, broccoli]
  fruits and nuts: [apple, banana, orange]
  baked goods and grains: [cake, donut, sandwich, pizza]
  prepared food: [pizza, sandwich, cake, donut, hot dog]
  meat and substitute: [sandwich, hot dog, pizza]
  dairy and eggs: [bottle, cup, bowl]
  drinks: [bottle, cup, wine glass]
  spices and herbs and sauces: [bottle, bowl, cup]
  appliances: [microwave, oven, toaster, refrigerator, cell phone, laptop, remote, tv, clock]
  utensils: [scissors, knife, spoon, fork]
  cookware: [bowl, cup]
  materials: [book, teddy bear, backpack, handbag, umbrella]
  other: [book, clock, vase, teddy bear, cell phone]
  furniture: [chair, dining table, couch, sink, potted plant]
  storage: [refrigerator, oven, microwave]
  cleaning equipment and material: [sink, bottle, toothbrush]
  rubbish: [bowl, bottle]
# Labels that may appear among the candidates as distractors.
distractors: [bottle, wine glass, cup, fork, knife, spoon, bowl, banana, apple, sandwich,
  orange, broccoli, carrot, pizza, donut, cake, laptop, mouse, remote, keyboard, cell phone,
  book, clock, vase, scissors, teddy bear, potted plant, chair, dining table, person, tv,
  microwave, oven, sink, refrigerator, toaster, couch, hot dog, backpack, handbag, umbrella,
  toothbrush, sports ball, frisbee]
# Verb classes whose object may be any handheld object (swap for any COCO label).
any_object_verbs: [take, put, carry, move, hold, lift, insert, remove, throw, drop, check,
  look, wash, dry, turn, flip, shake, search, hang, sort, wrap, pull, press, adjust, clean]
# Verbs that talk to people when used with "me": the class is carry.
