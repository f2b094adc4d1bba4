name: a colour said in the request picks one of the pointed candidates
description: >
  Two cups of different colours are pointed at and the request itself names the colour:
  the request's words go through the same attribute clarifier as answers do, so no
  question is needed.
scene: kitchen_table
turns:
  - point: [3, 4]
  - user: "could you pass me the green cup?"
    expect_call: "carry #cup"
    expect_grounded: 4
    expect_state: resolved
