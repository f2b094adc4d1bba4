name: a correction keeps the verb and the other argument
description: >
  A two-argument request is grounded in one of two pointed bowls; "the wrong bowl" moves
  the pointed slot to the other bowl, and the action and the other object stay as they were.
scene: kitchen_table
turns:
  - point: [5, 6]
  - user: "put the banana in the white bowl"
    expect_call: "insert banana, #bowl"
    expect_grounded: 5
    expect_state: resolved
  - user: "that's the wrong bowl"
    expect_call: "insert banana, #bowl"
    expect_grounded: 6
    expect_state: resolved
