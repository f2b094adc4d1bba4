name: a synonym named twice asks in the user's own word
description: >
  Two cups pointed at and the user says "mug": "I see multiple mugs. Which mug do you mean?"
  (X is the hint as the user said it). "The left one" picks the red cup.
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "hand me that mug please"
    expect: "I see multiple mugs. Which mug do you mean?"
    expect_state: awaiting_clarification
  - user: "the left one"
    expect_call: "carry #cup"
    expect_grounded: 3
    expect_state: resolved
