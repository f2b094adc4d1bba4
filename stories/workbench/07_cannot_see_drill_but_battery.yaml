name: one candidate that is not the named object
description: >
  The user points at the battery but asks to charge the drill, which the bench does not
  hold: "I cannot see the drill, but I see a battery. Please point exactly to the drill."
domain: workbench
scene: toolbox_bench
turns:
  - point: [4]
  - user: "charge the drill"
    expect: "I cannot see the drill, but I see a battery. Please point exactly to the drill."
    expect_state: awaiting_clarification
