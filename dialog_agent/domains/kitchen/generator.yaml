# The kitchen domain's lists for the dataset generator (nlu_data): the COCO labels a pointed
# object may be shown as, by EPIC-KITCHENS noun category, the everyday and rare verbs of its
# verb classes, its instruments, object parts and places. The language every domain shares
# (frames, determiners, fillers, people, knobs) is nlu_data/language.yaml; a domain without
# such a file gets these lists made from its domain file (nlu_data/language.py).

# EPIC noun categories of things that stay where they are (a destination, not a thing to bring).
place_categories: [furniture, storage, appliances]
# The labels and EPIC categories a "I'm thirsty"/"I'm hungry" delivery goes with.
drink_labels: [bottle, cup, wine glass]
food_labels: [banana, apple, sandwich, orange, broccoli, carrot, hot dog, pizza, donut, cake]
drink_categories: [drinks]
food_categories: [fruits and nuts, prepared food, baked goods and grains]
# The distractors when no other label fits.
spare_distractors: [person, chair]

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

# ---- breadth: how people outside EPIC's narrations word requests ----------------------
# Everyday verbs a person may say to a robot, by the verb class (= API verb) they mean.
# An entry is a surface verb ("unplug"), a phrasal verb whose particle may move after the
# object ("shut-down": "shut down the tv" / "shut it down"), a verb with a fixed
# preposition ("hunt-for"), or a clause with {x} for the object ("get rid of {x}").
# `{v: ..., only: [...]}` restricts an entry to objects of these EPIC noun categories.
verb_lexicon:
  take: [pick-up, grab, snatch, retrieve, collect, "take hold of {x}"]
  put: [set-down, lay-down, put-down, pop-down, "set {x} aside", put-aside]
  wash: [clean, clean-up, sponge, sponge-down, rinse, rinse-off, rinse-out, wipe-down, wipe-off,
    "give {x} a wash", "give {x} a rinse", "give {x} a good clean", "give {x} a quick wipe"]
  open: [open-up, unzip, uncork, "pop {x} open", "crack {x} open", "get {x} open"]
  close: [shut, seal, close-up, "shut {x} tight", "pull {x} shut", "push {x} closed"]
  turn-on: [switch-on, start, start-up, power-on, power-up, fire-up, put-on, {v: boot-up, only: [appliances]},
    "get {x} going", "get {x} started"]
  turn-off: [switch-off, shut-off, shut-down, power-off, power-down, stop, {v: mute, only: [appliances]},
    {v: kill, only: [appliances]}]
  turn-down: [turn-down, {v: dim, only: [appliances]}, {v: quieten, only: [appliances]}, "make {x} quieter"]
  increase: [turn-up, crank-up, boost, "make {x} louder"]
  cut: [slice, slice-up, chop, chop-up, dice, mince, halve, carve, "cut {x} up"]
  peel: [peel, skin, "take the skin off {x}"]
  mix: [stir, stir-up, whisk, beat, blend, whip, "give {x} a stir", "give {x} a mix"]
  shake: [shake-up, "give {x} a shake", "give {x} a good shake"]
  pour: [pour-out, decant, "pour {x} out"]
  remove: [{v: unplug, only: [appliances]}, {v: disconnect, only: [appliances]}, take-away, clear-away,
    take-off, take-out, "get {x} out of there"]
  attach: [{v: "plug {x} in", only: [appliances]}, {v: "plug in {x}", only: [appliances]}, connect, hook-up]
  throw: [toss, toss-out, chuck, chuck-out, chuck-away, bin, trash, dump, "get rid of {x}", "throw {x} in the bin"]
  move: [shift, slide-over, push-aside, scoot-over, "get {x} out of the way"]
  dry: [dry-up, "dry {x} off", "give {x} a dry"]
  fill: [refill, top-up, fill-up]
  empty: [empty-out, clear-out, "tip {x} out"]
  cook: [heat, heat-up, warm-up, reheat, microwave, boil, fry, grill, roast, toast, simmer, steam, "warm {x} up"]
  prepare: [prepare, make, "get {x} ready", "fix up {x}"]
  check: [inspect, examine, look-over, "tell me what is in {x}", "tell me what is inside {x}",
    "let me know what is in {x}", "see what is inside {x}", "see if {x} is ready",
    "let me know when {x} is ready", "find out if {x} is hot", "check whether {x} is done",
    "tell me if {x} is clean"]
  look: ["have a look at {x}", "take a look at {x}", look-at]
  search: [look-for, search-for, hunt-for, track-down, "try to find {x}"]
  hold: ["hold onto {x}", "keep hold of {x}", "hang on to {x}"]
  lift: [raise, hoist, lift-up]
  press: [push, hit, click]
  squeeze: [squash, wring-out]
  sort: [tidy, tidy-up, organise, organize, arrange, straighten-up]
  crush: [smash, mash, mash-up, pound]
  break: [crack, snap, break-up]
  water: [water, "give {x} some water", "give {x} a drink of water"]
  serve: [serve-up, dish-up, dish-out]
  wrap: [wrap-up, cover, cover-up]
  unwrap: [unwrap, unpack]
  flip: [flip-over, turn-over, invert]
  fold: [fold-up, fold-over]
  hang: [hang-up]
  scrape: ["scrape {x} off", scrape-out]
  spray: [spritz]
  lock: [lock-up]
  drink: [drink, sip, drink-up]
  eat: [eat, taste, eat-up]

# Rarer verbs and verbs outside the curated surface verbs, by the verb class (API verb)
# they are nearest to; the same entry kinds as verb_lexicon. `search` takes "tell me where
# {x} is": the object is what is looked for.
rare_verbs:
  cook: [grill, barbecue, sear, poach, braise, saute, bake, "put {x} on the grill", "char"]
  sharpen: [sharpen, hone, "give {x} an edge"]
  mark: [label, tag, mark, "put a label on {x}", "write a label for {x}", "stick a label on {x}"]
  pat: [tap, pat, dab, "give {x} a tap", "tap on {x}"]
  wrap: [clip, clamp, "clip {x} shut", "seal {x} with a clip"]
  gather: [collect, gather, gather-up, round-up, "pick up all of {x}"]
  search: ["tell me where {x} is", "show me where {x} is", "find out where {x} is", "help me find {x}",
    "look around for {x}", locate, find]
  switch: [swap, exchange, "swap out {x}", switch-out]
  take: [fetch, nab, snag]
  throw: [recycle, compost, "put {x} in the recycling"]
  wash: [sanitize, disinfect, sterilize, "scrub {x} clean"]
  cut: [trim, shred, julienne, "cut {x} into bits"]
  dry: [towel-off, "wipe {x} dry", blot]
  fill: [replenish, "top {x} up"]
  check: [test, "have a quick look at {x}", monitor]
  move: [relocate, reposition, drag]
  open: [unseal, unlock, unlatch, "pry {x} open"]
  close: [latch, "close {x} up", "zip {x} up"]

# Tools a task of a verb class may be done with, beyond the narrations that name one
# ("cut the paper with the scissors", "use this to cut the paper"), and their EPIC category.
instruments:
  cut: [knife, scissors, bread knife]
  peel: [peeler, knife]
  wash: [sponge, cloth, brush, dish brush]
  dry: [towel, tea towel, cloth, paper towel]
  mix: [spoon, whisk, fork, spatula, wooden spoon]
  scoop: [spoon, ladle]
  apply: [knife, spatula]
  flip: [spatula, fork]
  crush: [fork, masher]
  scrape: [spatula, knife, spoon]
  grate: [grater]
  pat: [paper towel, cloth]
  scrub: [brush, sponge]
  open: [knife, bottle opener]

instrument_kinds: {knife: cutlery, bread knife: cutlery, scissors: utensils, peeler: utensils,
  sponge: cleaning equipment and material, cloth: cleaning equipment and material,
  brush: cleaning equipment and material, dish brush: cleaning equipment and material,
  towel: cleaning equipment and material, tea towel: cleaning equipment and material,
  paper towel: cleaning equipment and material, spoon: cutlery, wooden spoon: utensils,
  whisk: utensils, fork: cutlery, spatula: utensils, ladle: utensils, masher: utensils,
  grater: utensils, bottle opener: utensils}

instrument_categories: [utensils, cutlery, cleaning equipment and material, cookware]

# Things said with a partitive "some" ("pour some milk into it").
mass_categories: [drinks, dairy and eggs, spices and herbs and sauces, vegetables, fruits and nuts,
  baked goods and grains, prepared food, meat and substitute]

# Parts of an object ("press the power button on this"): the part is the first argument,
# the object it is on the second (`press power button, #`), both whole phrases. By the API
# verb; `holders` are things such parts are on, as COCO labels.
object_parts:
  press: [power button, start button, off button, red button, reset button, play button, stop button,
    on button, green button, volume button, home button, side button]
  turn: [volume knob, temperature dial, knob, dial, timer dial, little wheel]
  pull: [door handle, handle, lever, cord, drawer handle]
  open: [battery cover, lid, side door, front flap, back cover]
  adjust: [volume, temperature setting, timer, brightness, screen]

object_part_holders: [remote, microwave, oven, laptop, tv, toaster, cell phone, keyboard, clock,
  refrigerator, mouse]

background_places: [sink, counter, table, shelf, fridge, stove, window, door, oven, microwave, cupboard,
  drawer, bench, desk, couch, bed, chair, tv, kettle, toaster, bin, wall, plant, laptop, books]

# Head nouns that are no place to bring something to ("bring the cup to the temperature").
not_places: [temperature, time, light, plug, phone, watch, dial, button, switch, setting, water,
  gas, flame, alarm, wire, cable, camera, cd, fan, nozzle, timer, knob, power, heat, battery,
  remote, control, computer, lever, handle, hole, item, base, support, work, tile, wall, grid,
  mobile, maker, fire, tap, cap, door, flap, hop, mixer, scale, kettle, blender, grinder,
  processor, v60, aeropress, moka]

# Narration verbs never used as the surface verb (typos, or a sense a request would not
# have: "hand the towel" is annotated `hang` but means giving). The class is kept.
bad_surface_verbs: [hand, pout, rise, desee, pet-down, put-of, put-unto, mix-so, pose, create,
  loose, half, dish, fork, realize, zero, expand, hoover, score, catch, draw, dose, reture,
  spay, sprincle, scatte, tun-on, switch-of, turn-of, take-of, wipe-of, scrape-of, slide-acros,
  back, lie, pace, save, thin, forge, stem, cool, plate, plate-on, plate-up, oil, damp]

# Verb classes left out: they make no sense as a request to a robot.
skip_verb_classes: [wait, transition, finish, let-go, realize, decide]
