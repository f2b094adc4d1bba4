name: repeating the same gesture within the window is no new answer
description: >
  After "Which cup do you mean?" the user points at the same two cups again inside the
  window: that says nothing new, so the question stays open (the chat says why, with the
  real time for a late gesture); a gesture at one cup then answers it.
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "could you bring me that?"
    expect: "Which cup do you mean?"
    expect_state: awaiting_clarification
  - point: [3, 4]
    after: 1.0
    expect_kind: none
    expect_state: awaiting_clarification
  - point: [4]
    after: 1.0
    expect_call: "carry #cup"
    expect_grounded: 4
    expect_state: resolved
