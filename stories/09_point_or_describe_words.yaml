name: different objects and "this", answered with a description
description: >
  Apple and banana, "give me this": "Please point exactly to the object you refer to or
  describe it." The user describes it ("the yellow one").
scene: kitchen_table
turns:
  - point: [1, 2]
  - user: "give me this"
    expect: "Please point exactly to the object you refer to or describe it."
    expect_state: awaiting_clarification
  - user: "the yellow one"
    expect_call: "carry #banana"
    expect_grounded: 2
    expect_state: resolved
