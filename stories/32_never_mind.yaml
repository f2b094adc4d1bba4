name: "'never mind' drops the open request"
description: >
  While the robot asks which cup, the user changes their mind; the request is dropped and
  the next utterance is a new query.
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "could you bring me that?"
    expect: "Which cup do you mean?"
    expect_state: awaiting_clarification
  - user: "never mind"
    expect: "OK, I forget that request. What should I do?"
    expect_state: idle
  - point: [2]
    after: 5.0
  - user: "give me the banana"
    expect_call: "carry #banana"
    expect_grounded: 2
    expect_state: resolved
