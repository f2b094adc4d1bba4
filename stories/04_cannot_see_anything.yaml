name: cannot see anything, then a better gesture
description: >
  A gesture at nothing with a generic reference: "I cannot see anything. Please point
  exactly to the object you refer to." Pointing at the banana 2 s later resolves it.
scene: kitchen_table
turns:
  - point: []
  - user: "give me that"
    expect: "I cannot see anything. Please point exactly to the object you refer to."
    expect_state: awaiting_clarification
  - point: [2]
    after: 2.0
    expect_call: "carry #banana"
    expect_grounded: 2
    expect_state: resolved
