name: small talk and thanks get a short social reply and change no state
description: >
  "hello", "thanks", "good job" ask for nothing: a short reply from prompts/, no lecture, no
  NLU, and the dialog state stays as it is. While a question is open it is asked again after
  the reply, and the answer still works.
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "good morning robot"
    expect: "Hello! What can I do for you?"
    expect_kind: info
    expect_state: idle
  - user: "bring me that"
    expect: "Which cup do you mean?"
    expect_state: awaiting_clarification
  - user: "good job"
    expect: "Thank you! Which cup do you mean?"
    expect_kind: info
    expect_state: awaiting_clarification
  - user: "the green one"
    expect_call: "carry #cup"
    expect_grounded: 4
    expect_state: resolved
  - user: "thanks a lot"
    expect: "You're welcome."
    expect_kind: info
    expect_state: resolved
  - user: "cheers"
    expect: "You're welcome."
    expect_state: resolved
