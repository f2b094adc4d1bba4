"""Hand-written requests to the workbench robot (an arm at a workshop bench): (source, meaning[, note]).

Written by hand from the workbench domain's skills and objects and DESIGN §2-3, without
reading the generator's templates, so the set measures how the workbench NLU generalises to
the way people talk at a bench: polite and blunt, fillers, pointing words, two-argument
requests, synonyms ("spanner" for a wrench), things the robot cannot see (screws, a plank).
The source is `p | candidates | utterance`; the meaning is what the model must write (the
pointed slot `#` for a generic reference, `#noun` for a named one). The final target is
computed by `build_workbench_requests.py` with the domain's decision, never typed here.
"""

# --- pointing, one candidate, one argument -------------------------------------------------
POINT_ONE = [
    ("yes | screwdriver | hand me that", "carry #"),
    ("yes | screwdriver | could you pass me the screwdriver please", "carry #screwdriver"),
    ("yes | screwdriver | give me the phillips screwdriver", "carry #phillips screwdriver"),
    ("yes | screwdriver | clean this screwdriver, it's greasy", "clean #screwdriver"),
    ("yes | screwdriver | um, hold that for me", "hold #"),
    ("yes | hammer | bring me that hammer", "carry #hammer"),
    ("yes | hammer | can you hand me the mallet", "carry #mallet", "mallet names a hammer"),
    ("yes | hammer | hold this for a second", "hold #"),
    ("yes | hammer | wipe the hammer", "clean #hammer"),
    ("yes | wrench | pass me the spanner", "carry #spanner", "spanner names a wrench"),
    ("yes | wrench | i need that wrench", "carry #wrench"),
    ("yes | wrench | scan this", "scan #"),
    ("yes | wrench | could you clean that tool", "clean #", "a category word is no hint"),
    ("yes | pliers | give me the pliers", "carry #pliers"),
    ("yes | pliers | hand me those", "carry #"),
    ("yes | pliers | hold the pliers steady", "hold #pliers"),
    ("yes | pliers | read the barcode of that", "scan #"),
    ("yes | drill | charge this", "charge #"),
    ("yes | drill | recharge the drill please", "charge #drill"),
    ("yes | drill | plug in the power drill", "charge #power drill"),
    ("yes | drill | bring me that drill", "carry #drill"),
    ("yes | drill | the drill is dead, can you charge it", "charge #drill"),
    ("yes | drill | scan the drill", "scan #drill"),
    ("yes | tape measure | pass me the tape measure", "carry #tape measure"),
    ("yes | tape measure | give me that measuring tape", "carry #measuring tape"),
    ("yes | tape measure | hold it", "hold #"),
    ("yes | battery | charge that battery", "charge #battery"),
    ("yes | battery | can you plug this in", "charge #"),
    ("yes | battery | throw it away, it's dead", "throw #"),
    ("yes | battery | bring me the battery pack", "carry #battery pack"),
    ("yes | battery | scan the barcode of this battery", "scan #battery"),
    ("yes | glue | give me the glue", "carry #glue"),
    ("yes | glue | open that", "open #"),
    ("yes | glue | close the glue please", "close #glue"),
    ("yes | glue | bin this, it's dried out", "throw #"),
    ("yes | glue | hand me the superglue", "carry #superglue"),
    ("yes | scissors | pass me the scissors", "carry #scissors"),
    ("yes | scissors | wipe those", "clean #"),
    ("yes | scissors | hold the scissors for me", "hold #scissors"),
    ("yes | toolbox | open the toolbox", "open #toolbox"),
    ("yes | toolbox | close that", "close #"),
    ("yes | toolbox | bring me the tool box", "carry #tool box"),
    ("yes | toolbox | clean this", "clean #"),
    ("yes | box | open this box", "open #box"),
    ("yes | box | scan that", "scan #"),
    ("yes | box | measure the box", "measure #box"),
    ("yes | box | could you throw that box away", "throw #box"),
    ("yes | box | close it", "close #"),
    ("yes | cable | hand me that cable", "carry #cable"),
    ("yes | cable | measure this", "measure #"),
    ("yes | cable | give me the extension cord", "carry #extension cord"),
    ("yes | cable | discard that old wire", "throw #old wire"),
    ("yes | cable | how long is that cable, can you measure it", "measure #cable"),
    ("yes | screwdriver | robot, could you please give me the screwdriver over there", "carry #screwdriver"),
    ("yes | hammer | hey, gimme that", "carry #"),
    ("yes | drill | i need the thing i'm pointing at", "carry #"),
    ("yes | wrench | get rid of this, it's broken", "throw #"),
    ("yes | pliers | could you uh hand me the the pliers", "carry #pliers", "ASR repetition"),
    ("yes | cable | PASS ME THAT CABLE", "carry #cable", "all capitals"),
    ("yes | tape measure | my hands are full, hold this", "hold #"),
    ("yes | scissors | i can't reach them, bring me those scissors", "carry #scissors"),
]

# --- pointing, one candidate, two arguments -------------------------------------------------
POINT_TWO = [
    ("yes | pliers | put the pliers in the toolbox", "put #pliers, toolbox"),
    ("yes | screwdriver | put this in the drawer", "put #, drawer"),
    ("yes | hammer | put that hammer back on the shelf", "put #hammer, shelf"),
    ("yes | wrench | put this on the bench", "put #, bench"),
    ("yes | glue | put the glue in the box", "put #glue, box"),
    ("yes | scissors | leave those on the table", "put #, table"),
    ("yes | battery | put this battery on the charger", "put #battery, charger"),
    ("yes | toolbox | put the wrench in that", "put wrench, #"),
    ("yes | toolbox | put the screwdriver in this toolbox", "put screwdriver, #toolbox"),
    ("yes | box | put the screws in that box", "put screws, #box", "screws are not an object of the domain"),
    ("yes | box | throw the nails in here", "throw nails, #"),
    ("yes | drill | give this to tom", "carry #, tom"),
    ("yes | drill | bring the drill to anna", "carry #drill, anna"),
    ("yes | hammer | pass that to my colleague", "carry #, colleague"),
    ("yes | tape measure | bring the tape measure to the workbench", "carry #tape measure, workbench"),
    ("yes | cable | put the cable on the rack", "put #cable, rack"),
    ("yes | glue | hand the glue to Maria", "carry #glue, Maria", "a name keeps its capital"),
    ("yes | battery | charge the drill with this battery", "charge drill, #battery"),
    ("yes | cable | plug the drill in with that cable", "charge drill, #cable"),
    ("yes | box | throw this box in the bin", "throw #box, bin"),
    ("yes | screwdriver | hang the screwdriver on the pegboard", "put #screwdriver, pegboard"),
    ("yes | wrench | put it in the top drawer", "put #, top drawer"),
]

# --- no pointing ----------------------------------------------------------------------------
NO_POINT = [
    ("no |  | hand me the screwdriver", "carry screwdriver"),
    ("no |  | where is the hammer", "find hammer"),
    ("no |  | can you find the tape measure", "find tape measure"),
    ("no |  | look for my pliers", "find pliers"),
    ("no |  | charge the drill", "charge drill"),
    ("no |  | recharge the spare battery please", "charge spare battery"),
    ("no |  | open the toolbox", "open toolbox"),
    ("no |  | close the drawer", "close drawer"),
    ("no |  | wipe the bench", "clean bench"),
    ("no |  | measure the plank", "measure plank", "a plank is not an object of the domain"),
    ("no |  | scan the box", "scan box"),
    ("no |  | bring me some screws", "carry screws"),
    ("no |  | throw away the sandpaper", "throw sandpaper"),
    ("no |  | where are the nails", "find nails"),
    ("no | wrench | pass me the hammer", "carry hammer", "labels without a gesture say nothing"),
    ("no | drill, battery | hold the drill", "hold drill"),
    ("no |  | put the pliers in the toolbox", "put pliers, toolbox"),
    ("no |  | put the drill on the shelf", "put drill, shelf"),
    ("no |  | bring the wrench to tom", "carry wrench, tom"),
    ("no |  | put the glue back in the drawer", "put glue, drawer"),
    ("no |  | plug the drill in", "charge drill"),
]

# --- pointing that needs a clarification ----------------------------------------------------
CLARIFY = [
    # 0 candidates, a named object -> cannot_see_hint
    ("yes |  | hand me that screwdriver", "carry #screwdriver"),
    ("yes |  | charge this drill", "charge #drill"),
    ("yes |  | scan that box", "scan #box"),
    ("yes |  | give me the spanner", "carry #spanner"),
    ("yes |  | put this hammer in the toolbox", "put #hammer, toolbox"),
    # 0 candidates, generic -> cannot_see_anything
    ("yes |  | give me that", "carry #"),
    ("yes |  | charge this", "charge #"),
    ("yes |  | measure that one", "measure #"),
    ("yes |  | throw this away", "throw #"),
    ("yes |  | hold that tool", "hold #"),
    # 1 candidate, another name -> cannot_see_hint_but_one
    ("yes | hammer | pass me the wrench", "carry #wrench"),
    ("yes | drill | charge the battery", "charge #battery"),
    ("yes | box | open the toolbox", "open #toolbox"),
    ("yes | cable | give me that screwdriver", "carry #screwdriver"),
    ("yes | glue | hand me the scissors", "carry #scissors"),
    ("yes | tape measure | measure the plank", "measure #plank"),
    # several candidates, name not among them -> only_see_list
    ("yes | hammer, wrench | give me the pliers", "carry #pliers"),
    ("yes | screwdriver, screwdriver, drill | pass me the hammer", "carry #hammer"),
    ("yes | battery, cable | charge the drill", "charge #drill"),
    ("yes | box, toolbox, glue | scan the tape measure", "scan #tape measure"),
    ("yes | scissors, pliers | hand me the drill bit", "carry #drill bit", "a drill bit is not an object of the domain"),
    # several candidates, the name seen more than once -> multiple_hint
    ("yes | screwdriver, screwdriver | hand me that screwdriver", "carry #screwdriver"),
    ("yes | screwdriver, screwdriver, drill | give me the screwdriver", "carry #screwdriver"),
    ("yes | battery, battery | charge this battery", "charge #battery"),
    ("yes | box, box, toolbox | open the box", "open #box"),
    ("yes | cable, cable | pass me the cord", "carry #cord", "cord names a cable"),
    ("yes | wrench, wrench, hammer | bring me the spanner", "carry #spanner"),
    # several candidates of one class, generic -> which_one_class
    ("yes | screwdriver, screwdriver | hand me that", "carry #"),
    ("yes | battery, battery | charge this one", "charge #"),
    ("yes | box, box | open that", "open #"),
    ("yes | cable, cable | measure that", "measure #"),
    ("yes | hammer, hammer | give me that tool", "carry #"),
    # several classes, generic -> point_or_describe
    ("yes | screwdriver, drill | give me that", "carry #"),
    ("yes | hammer, wrench, pliers | pass me that tool", "carry #"),
    ("yes | battery, cable | plug that in", "charge #"),
    ("yes | toolbox, box | open this", "open #"),
    ("yes | glue, scissors | scan the thing i'm pointing at", "scan #"),
    ("yes | tape measure, pliers | hold it", "hold #"),
]

ROWS = POINT_ONE + POINT_TWO + NO_POINT + CLARIFY
