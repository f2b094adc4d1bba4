name: two-entity call, the pointed slot needs a clarification
description: >
  Two bowls pointed at, "put the apple in that bowl": "I see multiple bowls. Which bowl do
  you mean?" "The blue one" grounds the second slot.
scene: kitchen_table
turns:
  - point: [5, 6]
  - user: "put the apple in that bowl"
    expect: "I see multiple bowls. Which bowl do you mean?"
    expect_state: awaiting_clarification
  - user: "the blue one"
    expect_call: "insert apple, #bowl"
    expect_grounded: 6
    expect_state: resolved
