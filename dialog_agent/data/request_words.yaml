# What counts as evidence that an utterance asks the robot to do something (dialog_agent/dialog/scope.py).
# The API verbs of the domain (its skills) count as action words already; these are the other
# words people use for the same actions, and the frames that ask for an object without a verb.
verbs: [bring, give, hand, pass, fetch, get, grab, pick, put, place, set, lay, leave, take,
        carry, move, fill, empty, hold, lift, drop, throw, toss, clean, wash, rinse, wipe,
        dry, cut, slice, chop, peel, open, close, shut, turn, switch, pour, stir, mix,
        find, show, point, look, check, bring, deliver, return, store, hang, fold, push,
        pull, press, tidy, sort, serve, heat, warm, cool, cook, boil, fry, bake, microwave,
        plug, unplug, charge, water, feed, offer, give, load, unload, stack, arrange, hide,
        keep, remove, replace, swap, flip, rotate, shake, squeeze, spread, wrap, cover,
        uncover, unwrap, fix, use, eat, drink, whisk, blend, scoop, spoon, lather, clear,
        discard, bin, dump, rearrange, separate, drain, strain, taste, soak, scrub, scour]
# Asking for an object without an action verb ("can I have that cup", "I need the knife"):
# the frame counts only when an object is named or pointed at after it.
frames: ["can i have", "could i have", "may i have", "can i get", "could i get", "i want",
         "i need", "i'd like", "i would like", "i'll have", "i'll take", "give", "gimme", "please"]
# Verb classes that say nothing about what to do with an object.
not_actions: [let, wait, transition, finish, feel, form, mark, start, let-go, realize, decide]
# The first words of a question (as opposed to a request).
question_words: [what, what's, whats, who, who's, whom, whose, where, where's, when, why,
                 how, how's, which, is, are, was, were, do, does, did, am, have, has, isn't,
                 aren't, don't, doesn't]
# Words a request may start with before its verb ("could you please", "okay, now").
prefixes: ["could you", "could you please", "could you quickly", "can you", "can you please",
           "would you", "would you please", "would you kindly", "would you be so kind and",
           "would you be so kind as to", "will you", "i want you to", "i'd like you to",
           "i would like you to", "i need you to", "robot", "hey robot", "hey", "go and",
           "now", "okay now", "ok now", "okay", "ok", "next", "then", "kindly", "do me a favour and",
           "do me a favor and", "i'd appreciate it if you could", "it would be great if you could",
           "if you could", "just", "please just", "please", "you should", "you can", "try to",
           "help me and", "let's", "it's time to", "first", "um", "uh", "so", "alright",
           "well", "erm", "oh", "and", "also"]
# A first word that is never the verb of a request: pronouns, greetings, chit-chat.
not_verbs: [i, i'm, im, i'd, i'll, i've, me, my, you, you're, your, we, we're, he, she, it,
            it's, its, they, they're, there, there's, here, here's, hello, hi, hey, thanks,
            thank, good, great, nice, cool, "yes", yeah, "no", nope, sorry, bye, goodbye, not,
            never, maybe, wow, ok, okay, lol, haha, hmm, well, fine]
