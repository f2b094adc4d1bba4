name: after an API call the next utterance is a new query
description: >
  One request is resolved; the user then points elsewhere and asks for something new, which
  is handled with the new gesture, not the old one.
scene: kitchen_table
turns:
  - point: [7]
  - user: "hand me that knife"
    expect_call: "carry #knife"
    expect_grounded: 7
    expect_state: resolved
  - point: [8]
    after: 5.0
  - user: "and now bring me that bottle"
    expect_call: "carry #bottle"
    expect_grounded: 8
    expect_state: resolved
