name: two cups and "that", answered with a colour
description: >
  The classic example of Constantin et al.: two cups, "bring me that", the robot asks "Which cup do
  you mean?", the user answers "the green one".
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "robot, bring me that"
    expect: "Which cup do you mean?"
    expect_kind: question
    expect_state: awaiting_clarification
  - user: "the green one"
    expect_call: "carry #cup"
    expect_grounded: 4
    expect_state: resolved
