name: a request attribute that fits several candidates narrows the question
description: >
  Three bowls, two of them share the colour the request names: the robot keeps those two
  and asks between them by position; the answer picks one.
scene: three_bowls
turns:
  - point: [1, 2, 3]
  - user: "wash the white bowl"
    expect: "Which white bowl do you mean: the left one or the right one?"
    expect_state: awaiting_clarification
  - user: "the right one"
    expect_call: "wash #bowl"
    expect_grounded: 3
    expect_state: resolved
