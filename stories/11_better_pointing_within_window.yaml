name: a better pointing gesture within 3 seconds answers the question
description: >
  Two cups, "can you bring me that?": "Which cup do you mean?" Instead of speaking, the user
  points at the green cup alone 1.5 s later; the NLU re-runs on the original query.
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "can you bring me that?"
    expect: "Which cup do you mean?"
    expect_state: awaiting_clarification
  - point: [4]
    after: 1.5
    expect_kind: api_call
    expect_call: "carry #cup"
    expect_grounded: 4
    expect_state: resolved
