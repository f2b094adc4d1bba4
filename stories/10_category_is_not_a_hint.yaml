name: a category word ("that fruit") is not a hint
description: >
  "Fruit" names no single kind of object, so with an apple and a banana pointed at the robot
  asks to point or describe; "the red one" picks the apple.
scene: kitchen_table
turns:
  - point: [1, 2]
  - user: "could you pass me that fruit?"
    expect: "Please point exactly to the object you refer to or describe it."
    expect_state: awaiting_clarification
  - user: "the red one"
    expect_call: "carry #apple"
    expect_grounded: 1
    expect_state: resolved
