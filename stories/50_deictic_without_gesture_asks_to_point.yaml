name: a pointing word without a gesture asks for the gesture
description: >
  "bring me that" with no pointing gesture: the robot cannot know which object is meant, so
  instead of the meaningless call `carry object` it asks the user to point; a gesture within
  the pointing window answers.
scene: kitchen_table
turns:
  - point: none
  - user: "bring me that"
    expect: "I do not see you pointing. Please point exactly to the object you refer to."
    expect_kind: question
    expect_state: awaiting_clarification
  - point: [8]
    after: 1.0
    expect_call: "carry #bottle"
    expect_grounded: 8
    expect_state: resolved
