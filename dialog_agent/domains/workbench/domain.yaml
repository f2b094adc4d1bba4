# The workbench robot: an arm at a workshop bench that hands tools over, holds, puts away,
# charges, scans, measures, finds, throws away, opens, closes and cleans. Written by hand for
# issue 24 (docs/domains.md describes every key).
domain: workbench
about: an arm at a workshop bench

skills:
  carry:
    say: [give, hand, pass, bring, fetch, get, hand over, pass over, carry]
    second: [person, place]
  hold:
    say: [hold, hold on to, keep hold of, grip, hold up, hold steady, keep steady]
    second: []
  put:
    say: [put, place, set, lay, leave, hang, store, put back, put away]
    second: [place, container]
  charge:
    say: [charge, recharge, plug in, top up]
    second: [instrument]
  scan:
    say: [scan, read the barcode of, scan the barcode of, check the barcode of, read the label of]
    second: []
  measure:
    say: [measure, get the length of, check the length of, take the measurements of]
    second: []
  find:
    say: [find, look for, search for, locate, track down, "where is {x}", "where are {x}"]
    second: []
  throw:
    say: [throw away, bin, discard, get rid of, chuck out, throw out, toss out, dump]
    second: [container]
  open:
    say: [open, open up, pop open]
    second: []
  close:
    say: [close, shut, close up]
    second: []
  clean:
    say: [clean, wipe, wipe down, dust off, clean off, wipe off, scrub]
    second: []

objects:
  screwdriver:
    synonyms: [screw driver, phillips screwdriver, phillips, flathead screwdriver, flat head screwdriver, flathead, torx screwdriver, electric screwdriver]
    category: [tool, hand tool]
  hammer:
    synonyms: [claw hammer, mallet, rubber mallet, sledgehammer, sledge hammer]
    category: [tool, hand tool]
  wrench:
    synonyms: [spanner, adjustable wrench, adjustable spanner, monkey wrench, socket wrench, pipe wrench, ring spanner]
    category: [tool, hand tool]
  pliers:
    synonyms: [pair of pliers, needle nose pliers, needle-nose pliers, pincers, combination pliers, side cutters, wire cutters]
    category: [tool, hand tool]
  drill:
    synonyms: [power drill, cordless drill, electric drill, drill driver, impact driver, hammer drill]
    category: [tool, power tool]
  tape measure:
    synonyms: [measuring tape, measure tape, tape-measure, tape rule]
    category: [tool, hand tool]
  battery:
    synonyms: [battery pack, power pack, drill battery, spare battery, accumulator, rechargeable battery]
    category: [part]
  glue:
    synonyms: [glue stick, superglue, super glue, wood glue, adhesive, glue bottle, tube of glue, glue tube]
    category: [supply]
  scissors:
    synonyms: [shears, pair of scissors, snips, tin snips]
    category: [tool, hand tool]
  toolbox:
    synonyms: [tool box, toolkit, tool kit, tool case, tool chest]
    category: [container]
    container: true
  box:
    synonyms: [cardboard box, crate, carton, parts box, storage box, parts bin]
    category: [container]
    container: true
  cable:
    synonyms: [wire, cord, lead, extension cord, extension cable, power cable, charging cable, charger cable, power cord, usb cable]
    category: [part]

places: [bench, workbench, shelf, top shelf, bottom shelf, drawer, top drawer, bottom drawer,
  cabinet, cupboard, rack, tool rack, pegboard, wall, hook, floor, table, cart, trolley,
  corner, charger, charging station, bin, window sill, tray, counter, stool, jar, bucket,
  radiator]

activities:
  train: activities_train.txt
  validation: activities_validation.txt
# Words that point at a tool without naming which ("hand me that tool"): no hint.
generic: [tool, tools, power tool, hand tool, part, parts, supply, supplies]
responses: {}
