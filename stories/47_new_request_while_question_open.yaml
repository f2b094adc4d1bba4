name: a new request while a question is open is a new request
description: >
  The robot asks which cup is meant; the user asks for something else instead. The open
  question is dropped (said in one sentence) and the new request is handled; no round is
  used up and the old question does not come back.
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "bring me that"
    expect: "Which cup do you mean?"
    expect_state: awaiting_clarification
  - point: none
    after: 1.0
    expect_kind: none
    expect_state: awaiting_clarification
  - user: "please open the fridge"
    expect_note: "OK, I drop my question."
    expect_call: "open fridge"
    expect_state: resolved
