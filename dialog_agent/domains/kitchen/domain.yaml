# The kitchen robot of the paper (Constantin et al. 2022): the default domain.
# Format: docs/domains.md. Its skills are the 97 EPIC-KITCHENS-100 verb classes the API
# accepts; `say` lists the curated surface verbs the generator words a request with (beside
# each narration's own verb). Its objects are the 80 COCO labels of the detector, in COCO
# order, with the other nouns people use for them (`synonyms`: the hint lexicon maps
# "mug" onto `cup`) and the category words that cover them (`category`: "that fruit").
# Its two-object patterns come from its activities (the EPIC narrations), so its skills
# leave `second` out.
domain: kitchen
about: a kitchen robot that hands, puts, washes, cuts and pours (EPIC-KITCHENS-100 verbs, COCO objects)
skills:
  take: {say: [take, grab, pick-up, get, take-up]}
  put: {say: [put, place, put-down, set-down, leave, lay, place-down, put-back, put-away]}
  wash: {say: [wash, rinse, clean, wipe, wash-up]}
  open: {say: [open, open-up]}
  close: {say: [close, shut]}
  insert: {say: [put-in, put-into, place-in, insert, drop-into, slide-into, put-inside]}
  turn-on: {say: [turn-on, switch-on, start, activate]}
  cut: {say: [cut, slice, chop, dice, cut-up]}
  turn-off: {say: [turn-off, switch-off, shut-off]}
  pour: {say: [pour, pour-out]}
  mix: {say: [mix, stir, whisk, blend]}
  move: {say: [move, shift, move-over]}
  remove: {say: [remove, take-out, take-off, get-out]}
  throw: {say: [throw-away, throw-out, discard, bin, dispose-of]}
  dry: {say: [dry, dry-off]}
  shake: {say: [shake]}
  scoop: {say: [scoop, scoop-up, scoop-out, ladle]}
  adjust: {say: [adjust]}
  squeeze: {say: [squeeze, squash]}
  peel: {say: [peel]}
  empty: {say: [empty, empty-out]}
  press: {say: [press, push]}
  flip: {say: [flip, flip-over, turn-over]}
  turn: {say: [turn, rotate, spin, turn-around]}
  check: {say: [check, inspect, examine, check-on]}
  scrape: {}
  fill: {say: [fill, fill-up]}
  apply: {}
  fold: {say: [fold, fold-up]}
  scrub: {say: [scrub]}
  break: {say: [break, crack]}
  pull: {say: [pull, pull-out]}
  pat: {}
  lift: {say: [lift, lift-up, raise]}
  hold: {say: [hold]}
  eat: {}
  wrap: {say: [wrap, cover, wrap-up]}
  filter: {say: [drain, strain]}
  look: {say: [look-at]}
  unroll: {}
  sort: {say: [sort, arrange, tidy, stack, tidy-up]}
  hang: {say: [hang, hang-up]}
  sprinkle: {say: [sprinkle]}
  rip: {}
  spray: {say: [spray]}
  cook: {say: [cook, heat, boil, fry, heat-up, warm-up]}
  add: {}
  roll: {}
  search: {say: [find, search-for, look-for, locate]}
  crush: {say: [crush, mash, grind]}
  stretch: {}
  knead: {}
  divide: {}
  set: {}
  feel: {}
  rub: {say: [rub]}
  soak: {}
  brush: {}
  sharpen: {}
  drop: {say: [drop]}
  drink: {}
  slide: {}
  water: {}
  gather: {}
  attach: {}
  turn-down: {}
  coat: {}
  transition: {}
  wear: {}
  measure: {}
  increase: {}
  unscrew: {say: [unscrew]}
  wait: {}
  lower: {}
  form: {}
  smell: {}
  use: {}
  grate: {say: [grate]}
  screw: {say: [screw, screw-in, tighten]}
  let-go: {}
  finish: {}
  stab: {}
  serve: {say: [serve]}
  uncover: {}
  unwrap: {say: [unwrap, unpack]}
  choose: {}
  lock: {}
  flatten: {}
  switch: {}
  carry: {say: [bring, carry]}
  season: {say: [season]}
  unlock: {}
  prepare: {}
  bake: {}
  mark: {}
  bend: {}
  unfreeze: {}
objects:
  person: {synonyms: [man, woman, guy, lady]}
  bicycle: {}
  car: {}
  motorcycle: {}
  airplane: {}
  bus: {}
  train: {}
  truck: {}
  boat: {}
  traffic light: {}
  fire hydrant: {}
  stop sign: {}
  parking meter: {}
  bench: {place: true}
  bird: {}
  cat: {}
  dog: {}
  horse: {}
  sheep: {}
  cow: {}
  elephant: {}
  bear: {}
  zebra: {}
  giraffe: {}
  backpack: {synonyms: [rucksack, school bag], container: true}
  umbrella: {}
  handbag: {synonyms: [purse], container: true}
  tie: {}
  suitcase: {}
  frisbee: {category: [toy]}
  skis: {}
  snowboard: {}
  sports ball: {synonyms: [ball, football, soccer ball, tennis ball], category: [toy]}
  kite: {}
  baseball bat: {}
  baseball glove: {}
  skateboard: {}
  surfboard: {}
  tennis racket: {}
  bottle: {synonyms: [water bottle, wine bottle, beer bottle, milk bottle, flask, bottle of water, bottle of wine, bottle of milk, juice bottle, plastic bottle, glass bottle, oil bottle], category: [drink, container], container: true}
  wine glass: {synonyms: [glass, wineglass, goblet, champagne glass, drinking glass, water glass, glass of wine], category: [drink]}
  cup: {synonyms: [mug, teacup, tea cup, coffee cup, coffee mug, tea mug, beaker, tumbler, espresso cup], category: [drink, container], container: true}
  fork: {synonyms: [prong, dinner fork, cake fork, salad fork], category: [utensil, piece of cutlery, kitchen tool]}
  knife: {synonyms: [kitchen knife, bread knife, butter knife, chef knife, chef's knife, paring knife, carving knife, steak knife, cleaver], category: [utensil, piece of cutlery, tool, kitchen tool]}
  spoon: {synonyms: [teaspoon, tablespoon, soup spoon, wooden spoon, dessert spoon, coffee spoon, tea spoon, serving spoon], category: [utensil, piece of cutlery, kitchen tool]}
  bowl: {synonyms: [salad bowl, cereal bowl, mixing bowl, soup bowl, fruit bowl, glass bowl], category: [container, dish], container: true}
  banana: {category: [fruit, food, snack]}
  apple: {category: [fruit, food, snack]}
  sandwich: {synonyms: [sub, toastie], category: [food, snack]}
  orange: {synonyms: [tangerine, mandarin, clementine], category: [fruit, food]}
  broccoli: {category: [vegetable, veggie, food]}
  carrot: {category: [vegetable, veggie, food]}
  hot dog: {synonyms: [hotdog], category: [food]}
  pizza: {synonyms: [pizza slice, slice of pizza], category: [food]}
  donut: {synonyms: [doughnut], category: [food, snack, dessert]}
  cake: {synonyms: [cupcake, piece of cake], category: [food, snack, dessert]}
  chair: {synonyms: [stool], place: true}
  couch: {synonyms: [sofa], place: true}
  potted plant: {synonyms: [plant, houseplant, house plant, pot plant, flower pot, flowerpot], category: [plant]}
  bed: {place: true}
  dining table: {synonyms: [table, kitchen table], place: true}
  toilet: {place: true}
  tv: {synonyms: [television, telly, tv screen, tv set, monitor]}
  laptop: {synonyms: [computer, notebook computer, macbook], category: [device]}
  mouse: {synonyms: [computer mouse], category: [device, gadget]}
  remote: {synonyms: [remote control, controller, tv remote, clicker, control:remote], category: [device, gadget]}
  keyboard: {synonyms: [computer keyboard], category: [device]}
  cell phone: {synonyms: [phone, mobile, mobile phone, cellphone, smartphone, smart phone, iphone, handy, telephone], category: [device, gadget]}
  microwave: {synonyms: [microwave oven]}
  oven: {synonyms: [cooker]}
  toaster: {}
  sink: {synonyms: [basin, kitchen sink], place: true}
  refrigerator: {synonyms: [fridge, freezer, fridge freezer]}
  book: {synonyms: [recipe book, cookbook, cook book, novel, notebook, textbook]}
  clock: {synonyms: [wall clock, alarm clock]}
  vase: {synonyms: [flower vase], category: [container], container: true}
  scissors: {synonyms: [shears, pair of scissors, kitchen scissors], category: [tool, kitchen tool]}
  teddy bear: {synonyms: [teddy, stuffed animal, stuffed bear, plush bear, cuddly toy, soft toy], category: [toy]}
  hair drier: {synonyms: [hair dryer, hairdryer, blow dryer]}
  toothbrush: {synonyms: [tooth brush]}
# Rooms of a home. A robot is sent there ("bring this to the kitchen", "put the box in the
# hall"); they are never pointed at and never a candidate object, and nothing is *inserted*
# into one ("put the box in the hall" is `put box, hall`, "put the box in the bin" is
# `insert box, bin`). The dataset generator draws its destinations from this list; the NLU
# runtime uses it to tell the two apart.
places: [kitchen, living room, bedroom, bathroom, office, hallway, dining room, garage, garden, balcony, kids room, laundry room, basement, study, pantry, hall, lounge, nursery, patio, guest room, attic, porch, terrace, utility room, cellar, spare room]
# Nouns the attribute clarifier reads as "one of these labels" in a clarification ("the
# fruit", "the utensil", "the mug"): a group of labels, or a label the lexicon does not know
# (yet). A word the lexicon resolves itself (a synonym) takes the lexicon's label. Plurals
# are listed where they are meant: a word is matched as written. (Left out, a domain's
# group words are its category words and their plurals.)
group_words:
  fruit: [apple, banana, orange]
  fruits: [apple, banana, orange]
  cutlery: [fork, knife, spoon]
  utensil: [fork, knife, spoon]
  utensils: [fork, knife, spoon]
  mug: [cup]
  mugs: [cup]
  phone: [cell phone]
  phones: [cell phone]
  mobile: [cell phone]
  smartphone: [cell phone]
  glass: [wine glass, cup]
  glasses: [wine glass, cup]
  computer: [laptop]
  notebook: [laptop, book]
  plate: [bowl]
  dish: [bowl]
# What happens in this world: the EPIC-KITCHENS-100 narrations (train / validation split,
# their verb and noun class tables), shipped under dialog_agent/data/epic (CC BY-NC 4.0).
activities: {epic: ../../data/epic}
# The generator's lists of this domain (label pools by EPIC noun category, verb lexicon, tools).
generator: generator.yaml
responses: {}
