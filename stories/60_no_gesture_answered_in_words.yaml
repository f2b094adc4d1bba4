name: asked to point, the user names the object instead
description: >
  "bring me that" with no gesture: the robot asks to point. The user answers in words ("the
  banana"); the robot sees exactly one such object, so the request acts on it.
scene: kitchen_table
turns:
  - point: none
  - user: "bring me that"
    expect: "I do not see you pointing. Please point exactly to the object you refer to."
    expect_state: awaiting_clarification
  - user: "the yellow banana"
    expect_call: "carry #banana"
    expect_grounded: 2
    expect_state: resolved
