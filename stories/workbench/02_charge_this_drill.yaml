name: "\"charge this\" pointing at the drill"
description: >
  The second done-when dialog: one candidate and a generic reference ground the call on the
  drill, a skill the kitchen does not have.
domain: workbench
scene: drill_and_screwdrivers
turns:
  - point: [3]
  - user: "charge this"
    expect_call: "charge #drill"
    expect_grounded: 3
    expect_state: resolved
