name: the question about the second object can be answered by pointing
description: >
  "Which bowl do you mean?" about the container is answered by pointing at one of the bowls
  within the window; the call keeps the object pointed at first.
scene: kitchen_table
turns:
  - point: [1]
  - user: "put this apple in the bowl"
    expect: "Which bowl do you mean?"
    expect_state: awaiting_clarification
  - point: [6]
    after: 1.0
    expect_call: "insert #apple, bowl"
    expect_grounded: 1
    expect_state: resolved
