# The workbench robot: an arm at a workshop bench. (Draft: keys follow docs/domains.md at M1.)
name: workbench
description: an arm at a workshop bench that hands tools, puts them away, charges, scans and measures

skills:
  carry:
    forms: [give, hand, pass, bring, fetch, get, hand over, pass over]
    args: [object, "person|place?"]
  hold:
    forms: [hold, hold on to, keep hold of, grip, keep steady, hold up, hold steady]
    args: [object]
  put:
    forms: [put, place, set, lay, leave, hang, store, put back, put away, stick]
    args: [object, "place|container"]
  charge:
    forms: [charge, recharge, plug in, top up, put on charge]
    args: [object, "instrument?"]
  scan:
    forms: [scan, read the barcode of, scan the barcode of, check the barcode of, read the label of]
    args: [object]
  measure:
    forms: [measure, get the length of, check the length of, measure up, take the measurements of]
    args: [object]
  find:
    forms: [find, look for, search for, locate, where is, where are, track down]
    args: [object]
  throw:
    forms: [throw away, bin, discard, get rid of, toss, chuck, chuck out, throw out, dump]
    args: [object, "container?"]
  open:
    forms: [open, open up, unlock, pop open]
    args: [object]
  close:
    forms: [close, shut, close up, seal]
    args: [object]
  clean:
    forms: [clean, wipe, wipe down, dust off, clean off, wipe off, scrub]
    args: [object]

objects:
  screwdriver:
    synonyms: [screw driver, phillips screwdriver, phillips, flathead screwdriver, flat head screwdriver, flathead, torx screwdriver, electric screwdriver]
    category: tool
  hammer:
    synonyms: [claw hammer, mallet, rubber mallet, sledgehammer, sledge hammer]
    category: tool
  wrench:
    synonyms: [spanner, adjustable wrench, adjustable spanner, monkey wrench, socket wrench, pipe wrench, ring spanner]
    category: tool
  pliers:
    synonyms: [pair of pliers, needle nose pliers, needle-nose pliers, pincers, combination pliers, side cutters, wire cutters]
    category: tool
  drill:
    synonyms: [power drill, cordless drill, electric drill, drill driver, impact driver, hammer drill]
    category: tool
  tape measure:
    synonyms: [measuring tape, measure tape, tape-measure, tape rule]
    category: tool
  battery:
    synonyms: [battery pack, power pack, drill battery, spare battery, accumulator, rechargeable battery]
    category: part
  glue:
    synonyms: [glue stick, superglue, super glue, wood glue, adhesive, glue bottle, tube of glue, glue tube]
    category: supply
  scissors:
    synonyms: [shears, pair of scissors, snips, tin snips]
    category: tool
  toolbox:
    synonyms: [tool box, toolkit, tool kit, tool case, tool chest]
    category: container
    container: true
  box:
    synonyms: [cardboard box, crate, carton, parts box, storage box, parts bin]
    category: container
    container: true
  cable:
    synonyms: [wire, cord, lead, extension cord, extension cable, power cable, charging cable, charger cable, power cord, usb cable]
    category: part

places: [bench, workbench, shelf, top shelf, bottom shelf, drawer, top drawer, bottom drawer,
  cabinet, cupboard, rack, tool rack, pegboard, wall, hook, floor, table, cart, trolley,
  corner, charger, charging station, bin, window sill, tray, counter, vise, stool]

categories:
  tool: [screwdriver, hammer, wrench, pliers, drill, tape measure, scissors]
  tools: [screwdriver, hammer, wrench, pliers, drill, tape measure, scissors]
  power tool: [drill]
  hand tool: [screwdriver, hammer, wrench, pliers, tape measure, scissors]
  container: [toolbox, box]

persons: [me, tom, anna, maria, ben, the apprentice, my colleague, the foreman, him, her]
