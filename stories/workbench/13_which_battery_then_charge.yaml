name: two batteries, "charge this battery", answered with a colour
description: >
  Two batteries are pointed at and the battery is named: "I see multiple batteries. Which
  battery do you mean?" (the plural of battery); "the green one" picks the second.
domain: workbench
scene: two_batteries
turns:
  - point: [1, 2]
  - user: "charge this battery"
    expect: "I see multiple batteries. Which battery do you mean?"
    expect_state: awaiting_clarification
  - user: "the green one"
    expect_call: "charge #battery"
    expect_grounded: 2
    expect_state: resolved
