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
  wondering: {t: "I was wondering if you could {c}"}
  please_could_you: {t: "please could you {c}", q: true}
  could_you_maybe: {t: "could you maybe {c}", q: true}
  any_chance: {t: "any chance you could {c}", q: true}
  do_you_think: {t: "do you think you could {c}", q: true}
  can_you_go_ahead: {t: "can you go ahead and {c}", q: true}
  you_can: {t: "you can {c}"}
  ok_robot: {t: "ok robot, {c}"}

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
# are the `places` of the domain file (the NLU runtime needs them too), loaded into
# `destination_rooms`.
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
# Determiners before a category word ("that fruit").
category_determiners: ["this", "that", "the", "this", "that"]
# Determiners of the pointed object of a delivery to a room or person ("take this to mom").
destination_determiners: ["this", "that", "this", "that", "the"]
# Determiners of the pointed object of a two-object request (beside "the", see knobs).
two_object_determiners: ["this", "that", "this", "that", "this here"]
# Determiners of the unpointed object of a two-object request with pointing.
other_object_determiners: ["the", "the", "the", "", "my", "a"]
# Determiners of a room ("the kitchen", "my bedroom").
room_determiners: ["the", "the", "the", "my"]
# What a bare "this" for the second object may become ("put it on this one").
second_object_deictics: ["this one", "that one", "that thing", "this thing"]
# Verbs (besides carry) that send an object to a room.
room_verbs: [put, move]
# How a statement ends (a question ends with "?" as often as knobs.surface says).
statement_ends: [".", ".", "!", ""]

colours: [red, green, blue, yellow, white, black, small, big, large, little, empty, clean,
  dirty, full, old, new, plastic, metal, wooden, glass]

fillers_pre: ["um, ", "uh, ", "okay, ", "ok ", "so, ", "alright, ", "well, ", "erm ", "oh, ", "actually, ", "wait, "]
fillers_post: [", thanks", ", thank you", " thanks", ", thank you very much", " now",
  ", would you"]

# Nouns left out (body parts, abstract or garbled heads).
skip_nouns: [hand, foot, face, air, heat, rest, power, kitchen, left, right, something,
  hand:left, hand:right, light:bulb]
# Noun heads that only say "part of": "side:wok" becomes "wok".
part_heads: [side, top, edge, content, contents, back, end, bit, piece, part, half, centre,
  center, front, bottom, inside, remaining, surface, rest, corner, stack, pile]
# Modifiers dropped when rendering a noun ("spoon:using" -> "spoon").
bad_modifiers: [using, wash, second, other, new, open, place, top, remaining, rest, some,
  more, last, first, another, next, few, same, empty, dirty, clean, used, of]

# Prepositions that may join the two objects of a two-entity clause.
prepositions: [in, into, "on", onto, from, with, to, under, over, inside, "off", out,
  through, around, across, at, against, by, for, towards, behind]
# Particles that may follow the object ("pick the cup up").
movable_particles: [up, down, "off", "on", out, away, back, over, around, aside]

# Adjuncts: phrases of manner, result, purpose or time that are no argument of the call
# ("cut this into small pieces" is `cut #`). `by_verb` fit one verb class; `purpose` fits the
# verbs in `purpose_verbs`; `any` fits every request; `front` goes before the request.
adjuncts:
  by_verb:
    cut: [into small pieces, into pieces, into slices, into thin slices, in half, in two,
      into cubes, into chunks, finely, into quarters, lengthwise, into strips]
    divide: [in half, into two parts, into portions, into equal parts]
    flip: [upside down, onto its other side, the other way round]
    turn: [upside down, around, the other way, a bit to the left, a bit to the right, clockwise]
    mix: [well, thoroughly, for a minute, until smooth, gently, until it is smooth]
    wash: [thoroughly, properly, really well, carefully]
    scrub: [thoroughly, properly, really hard]
    dry: [properly, completely, well]
    cook: [for ten minutes, until golden, a bit longer, until it is done, for five minutes]
    shake: [well, hard, a few times, really well]
    pour: [slowly, carefully, gently]
    fold: [in half, neatly, twice]
    squeeze: [hard, gently, a bit]
    open: [a bit, a little, all the way, halfway, wide]
    close: [properly, tightly, all the way, quietly]
    adjust: [a bit, a little, a little bit, slightly]
    increase: [a bit, a little, a little bit, slightly]
    turn-down: [a bit, a little, a little bit, slightly]
    move: [out of the way, a bit, a little to the left, a little closer, over a bit]
    hold: [for a second, steady, still, tight]
    lift: [a bit, slightly, up high]
    put: [carefully, gently, back where it was]
    throw: [right away, straight away]
    check: [again, quickly, once more]
    sort: [neatly, properly]
    wrap: [tightly, properly]
  purpose: [for dinner, for lunch, for breakfast, for later, for tonight, for the salad, for the soup,
    for the party, for tomorrow]
  purpose_verbs: [cut, peel, cook, wash, prepare, mix, serve, divide, grate, season, bake, fill, pour, crush, squeeze]
  any: [right now, now, quickly, carefully, as soon as possible, when you can, in a minute, straight away,
    again, one more time, real quick, gently, at once, please]
  front: [after that, when you're done, when you have a moment, in a minute, once you're done, right away,
    before you go, while you're at it]

# Reasons said with a request ("I'm cold. Could you close that?", "kind of hot in here, open
# the window", "close it, I'm cold"). They name no object of the request. By verb class;
# `any` fits every request.
reasons:
  close: ["I'm cold", "it's freezing in here", "there's a draft", "it's getting chilly", "the cat might get in"]
  open: ["it's hot in here", "kind of hot in here", "it's stuffy in here", "I need some fresh air", "it smells in here"]
  turn-on: ["it's dark in here", "I can barely see", "I want to listen to something", "it's too quiet"]
  turn-off: ["it's too loud", "I'm trying to sleep", "that's too bright", "we're leaving", "I'm on a call"]
  turn-down: ["it's too loud", "I'm on the phone", "the baby is sleeping", "that's too bright"]
  increase: ["I can't hear anything", "it's too quiet", "it's too dark"]
  wash: ["it's dirty", "that's filthy", "we have guests coming", "it's all sticky", "it's covered in crumbs"]
  dry: ["it's wet", "it's still dripping", "it's soaking wet"]
  throw: ["it's gone off", "that's old", "it's broken", "we don't need it any more", "it smells bad"]
  cut: ["I'm making a salad", "I'm hungry", "dinner is in ten minutes", "the kids are hungry"]
  cook: ["I'm starving", "I'm hungry", "dinner is soon", "it's cold"]
  prepare: ["I'm starving", "guests are coming", "it's almost dinner time"]
  fill: ["it's empty", "I'm thirsty", "it's almost empty"]
  empty: ["it's full", "it's overflowing", "we need the space"]
  check: ["I'm not sure it's ready", "I can't remember", "it's been a while", "I think it's done"]
  search: ["I can't find it", "I lost it", "I need it right now"]
  sort: ["it's a mess", "guests are coming", "it's so messy"]
  move: ["it's in the way", "I need the space", "I keep bumping into it"]
  any: ["I'm busy", "my hands are full", "I'm in a hurry", "I can't reach it", "I'm tired", "I'm running late",
    "I'm cooking", "I'm on the phone"]
# How a reason joins the request: before it ("{r}, {q}", "{r}. {q}", "{r}, so {q}") or after it.
reason_joins:
  before: ["{r}, {q}", "{r}. {q}", "{r}, so {q}", "{r} so {q}", "{r}. {q}"]
  after: ["{q}, {r}", "{q} because {r}", "{q}, because {r}", "{q}. {r}"]

# The instrument of a two-object call ("wipe the pan with the sponge"), said first:
# "use that to wipe the pan", "take the sponge and wipe the pan". {y} the instrument, {c}
# the one-object clause. Only for second objects of the domain's `instrument_categories`.
instrument_frames: ["use {y} to {c}", "use {y} to {c}", "take {y} and {c}", "{c} using {y}", "grab {y} and {c}"]
# ---- failure classes seen on outside speakers: general mechanisms, not their sentences ----
# Vocatives: who the request is said to. They name nobody's object ("open it for me, my
# friend" is `open #`). {q} the request, {v} the vocative.
vocatives: [my friend, friend, buddy, mate, pal, dear, my dear, robot, little robot, my good robot,
  sweetie, champ, boss, sir, my man, darling, honey, love, old friend, my helper]
vocative_joins: ["{q}, {v}", "{v}, {q}", "{q} {v}", "{q}, {v}, thanks"]
# Benefactives: for whom it is done ("cut this for my son"); no argument either. {p} a person.
benefactives: ["for my {p}", "for the {p}", "for {n}", "for us", "for dinner with {n}", "for my {p} and me"]
benefactive_people: [son, daughter, wife, husband, sister, brother, friend, guest, mom, dad, kids,
  neighbour, grandma, boss, children, family]
# Where the person a thing goes to is: "take this to my sister in the kitchen" is
# `carry #, sister` (the room says where she is). {r} a room.
person_locations: ["in the {r}", "in the {r} over there", "upstairs", "downstairs", "outside",
  "in the other room", "at the door", "by the window"]
# Names of people a thing goes to ("give this to Maria"): the argument is the name as the
# user wrote it (`carry #, Maria`).
person_names: [Maria, Tom, Anna, Peter, Lisa, John, Sarah, David, Emma, Paul, Julia, Mark,
  Sophie, Ben, Laura, Max, Nina, Sam, Kate, Leo, Mia, Jack, Lena, Alex, Chris, Eva, Jonas,
  Fatima, Ahmed, Yuki, Chen, Priya, Carlos, Olga, Marco, Ines, Tim, Hannah, Lucas, Zoe]
# Background sentences: where the object is, what the user is up to, how things are. They
# name things that are no argument ("I need that plate. It's next to the sink."; "hand me
# the scissors, I have to cut some string"). {place} a piece of furniture, {clause} a task
# of another narration ("cut some string"), {thing} another object.
backgrounds:
  location: ["it's next to the {place}", "it's on the {place}", "it's by the {place}", "it's over by the {place}",
    "it should be on the {place}", "I left it on the {place}", "it's right there on the {place}",
    "it's somewhere near the {place}", "you'll find it by the {place}"]
  purpose: ["I have to {clause}", "I need to {clause}", "I want to {clause}", "I'm going to {clause}",
    "I'd like to {clause}", "I'm about to {clause}", "I still have to {clause}"]
  scene: ["the {thing} is dirty", "the {thing} is in the way", "I just used the {thing}", "we're out of {thing}",
    "the {thing} is already done", "I can't find the {thing}", "the {thing} is over there"]
background_determiners: [the, some, the, my]
background_joins:
  before: ["{b}. {q}", "{b}, so {q}", "{b}. {q}", "{b}, {q}"]
  after: ["{q}. {b}", "{q}, {b}", "{q} because {b}", "{q}. {b}"]
object_part_joins: ["on", "of"]
# A pointed container said as a place: "pour some juice in here" is `pour juice, #`.
container_deictics: [in here, in there, into here, right in here, in this, into this one]

# ---- knobs: every probability and count the generator draws with, in one place ---------
# A value `p` is one draw `rng.random() < p` (the share of the draws that take the branch);
# `*_below` keys are cumulative bounds of ONE draw (read in order); lists of numbers are the
# counts one `rng.choice` picks from (a count written twice is twice as likely); `weights`
# maps are relative weights. Changing any value changes the samples of every seed.
knobs:
  # Shares of the samples that use each capability (recorded in a sample's `capabilities`).
  capabilities:
    verb_lexicon: 0.3       # of one-object requests with a lexicon entry for their class
    verb_lexicon_two: 0.15  # of two-object requests (plain or phrasal entries only)
    adjunct: 0.14           # an adjunct after the clause
    front_adjunct: 0.03     # an adjunct before the request
    reason: 0.08            # a reason before or after the request
    instrument_task: 0.12   # of two-object requests: a one-object task done with a tool
    instrument_frame: 0.45  # of two-object calls whose second object is an instrument
    partitive: 0.4          # of two-object requests whose first object is a mass noun
    typo: 0.05              # one character swapped, dropped or doubled in a non-argument word
    casing: 0.03            # random capitals (the model's input is lower-cased; other NLUs read it)
    vocative: 0.05          # a vocative before or after the request ("..., my friend")
    benefactive: 0.06       # of one-object calls (not deliveries): "for my son" after the clause
    background: 0.07        # a background sentence that names other things
    rare_verb: 0.25         # of one-object requests whose class has a rare verb (rare_verbs)
    noun_typo: 0.0          # a slip in a word of an argument, read back by dialog_agent/spelling.py (slices only so far)
  # How the pointed object is shown (its COCO label) and named (hint or generic reference).
  references:
    own_label: 0.7            # an object with a COCO class is shown as that class
    any_handheld_label: 0.6   # take/bring-like verbs: shown as any handheld object instead
    narration_noun_unmapped: 0.35  # a clarification's hint: the narration's noun no COCO class names
    narration_noun_own_label: 0.4  # the narration's noun as hint when it is the shown class
    synonym: 0.25             # a synonym of the label as hint
    colour: 0.1               # a colour or size word before a one-word handheld hint
    category_word: 0.3        # a generic reference by category ("that fruit")
    hint: 0.55                # an API call names a hint ("that cup") rather than "this"
    deictic_plain_np: 0.08    # an unpointed noun phrase with "this"/"that"
    related_distractor: 0.4   # a distractor from the pointed label's own pool
    repeated_label: 0.3       # "I only see ..." lists one label twice
    hint_distractor_weights: {0: 0.35, 1: 0.35, 2: 0.2, 3: 0.1}  # distractors beside the hinted one
    only_see_counts: [2, 2, 3, 3, 4]
    multiple_hint_counts: [2, 2, 2, 3]
    multiple_hint_distractor_counts: [0, 0, 1, 2]
    which_one_counts: [2, 2, 2, 3, 4]
    point_or_describe_distractor_counts: [1, 1, 2, 3]
  # The request around the clause: verb word, adjunct, reason, frame.
  wording:
    narration_verb: 0.5       # the narration's own verb (when usable) over any curated form
    adjunct_pool_weights: {any: 0.3, by_verb: 0.5, purpose: 0.25}
    own_reason: 0.75          # a reason of the verb's class over one that fits any request
    reason_before: 0.7        # a reason before a statement (questions always have it before)
    background_before: 0.5    # a background (not a location) before a statement
    carry_np_frame: 0.2       # a delivery said as "can I have X"
    plain_frame: 0.22         # the bare clause as the request
    need_prefix: 0.25         # a delivery of food or drink after "I'm hungry, ..."
  # Fillers, casing, punctuation and the spacing of the source line.
  surface:
    filler_before: 0.07
    filler_after: 0.05
    question_mark: 0.8        # a question ends with "?"
    lower_case_below: 0.3     # speech-recognition-like: lower case, no commas
    capitalised_below: 0.75   # the first letter upper case
    capital_i_below: 0.8      # " i " written " I "
    empty_labels_comma: 0.1   # no candidates written " , "
    trailing_comma_below: 0.04
    no_outer_spaces_below: 0.07
    no_spaces_below: 0.09
    double_spaces_below: 0.10
  # Typing noise (random capitals once chosen).
  noise:
    all_caps_below: 0.2
    title_case_below: 0.5
  # Particles of phrasal verbs.
  phrases:
    particle_after_object: 0.35  # "pick the cup up" over "pick up the cup"
    particle_before_objects: 0.6 # two objects: "pick up the cup from the table"
  # One-object requests.
  one_entity:
    carry_pointing: 0.3       # a delivery ("bring me this") among pointing requests
    carry_unpointed: 0.18     # ... among requests without pointing
    label_as_noun: 0.3        # an unpointed movable object named by its COCO label
    no_labels: 0.45           # no candidates beside an unpointed request
    distractor_counts: [1, 1, 2, 3]
    the_determiner: 0.25      # "the cup" for the pointed object instead of a deictic
  # Deliveries to a room or person the camera does not see.
  destination:
    person: 0.3               # a person rather than a room
    name: 0.5                 # the person by name ("give this to Maria")
    person_location: 0.25     # where the person is ("to my sister in the kitchen")
    carry_to_room: 0.7        # bring/take to a room rather than put/move
    no_labels: 0.5
    distractor_counts: [1, 2, 3]
  # Two-object requests.
  two_entity:
    destination: 0.25         # a delivery to a room or person
    object_part: 0.05         # a part of an object ("press the power button on this")
    container_here: 0.6       # a pointed container said as a place ("pour some milk in here")
    to_place: 0.2             # "bring X to the table" (a carryable thing to a place)
    first_pointed: 0.6        # the pointed object is the first one
    the_determiner: 0.25      # "the X" for a pointed first object
    bare_deictic_one: 0.5     # a bare "this" for the second object becomes "this one"
    other_label: 0.3          # the unpointed object's label among the candidates
    no_labels: 0.5
    distractor_counts: [1, 2, 3]
    put_alternative: 0.15     # "put X next to Y" instead of "on"
