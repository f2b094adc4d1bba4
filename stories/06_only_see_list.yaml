name: several candidates, none of them the named object
description: >
  Apple and banana are pointed at but the user wants the cup: "I only see an apple and a
  banana. Please point exactly to the cup." Then the user points at the red cup.
scene: kitchen_table
turns:
  - point: [1, 2]
  - user: "bring me that cup please"
    expect: "I only see an apple and a banana. Please point exactly to the cup."
    expect_state: awaiting_clarification
  - point: [3]
    after: 2.0
    expect_call: "carry #cup"
    expect_grounded: 3
    expect_state: resolved
