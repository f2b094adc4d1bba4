name: an empty utterance is not sent to the NLU
description: >
  Silence (an empty line) gets a short prompt and changes nothing; the next request works.
scene: kitchen_table
turns:
  - point: [2]
  - user: "   "
    expect: "I did not hear anything. What should I do?"
    expect_kind: info
    expect_state: idle
  - user: "give me the banana"
    expect_call: "carry #banana"
    expect_grounded: 2
    expect_state: resolved
