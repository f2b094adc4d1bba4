name: cannot see anything, then a gesture at the battery
description: >
  A gesture at nothing and "charge this": the robot cannot see anything. Pointing at the
  battery 2 s later, inside the pointing window, grounds the original request.
domain: workbench
scene: toolbox_bench
turns:
  - point: []
  - user: "charge this"
    expect: "I cannot see anything. Please point exactly to the object you refer to."
    expect_state: awaiting_clarification
  - point: [4]
    after: 2.0
    expect_call: "charge #battery"
    expect_grounded: 4
    expect_state: resolved
