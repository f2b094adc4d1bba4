name: a pointing gesture that comes too late is no answer
description: >
  "Which cup do you mean?" is asked, and the gesture at the red cup comes 4.5 s later, after
  the 3 s window: it is no answer, the robot still waits. The user then answers in words.
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "bring me that one"
    expect: "Which cup do you mean?"
    expect_state: awaiting_clarification
  - point: [3]
    after: 4.5
    expect_kind: none
    expect_state: awaiting_clarification
  - user: "the red one"
    after: 1.0
    expect_call: "carry #cup"
    expect_grounded: 3
    expect_state: resolved
