name: "a gesture that hits nothing, the named object elsewhere in the scene, then a better gesture"
description: >
  The gesture is recognised but hits no object while the user names an apple. The robot
  sees an apple elsewhere on the table, so it does not say "I cannot see the apple" (the
  DESIGN §3 response, story 57) but where it sees it: "I see an apple, but not where you
  point. ..." A new gesture 1.2 s later (inside the 3 s window) grounds the original query.
scene: kitchen_table
turns:
  - point: []
  - user: "can you pass me that apple?"
    expect: "I see an apple, but not where you point. Please point exactly to the apple."
    expect_kind: question
    expect_state: awaiting_clarification
  - point: [1]
    after: 1.2
    expect_call: "carry #apple"
    expect_grounded: 1
    expect_state: resolved
