name: "cannot see the X: a gesture that hits nothing, then a better gesture"
description: >
  The gesture is recognised but hits no object while the user names an apple: "I cannot see
  the apple. Please point exactly to it." A new gesture 1.2 s later (inside the 3 s window)
  grounds the original query.
scene: kitchen_table
turns:
  - point: []
  - user: "can you pass me that apple?"
    expect: "I cannot see the apple. Please point exactly to it."
    expect_kind: question
    expect_state: awaiting_clarification
  - point: [1]
    after: 1.2
    expect_call: "carry #apple"
    expect_grounded: 1
    expect_state: resolved
