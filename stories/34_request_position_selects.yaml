name: a position said in the request picks one of the pointed candidates
description: >
  Two alike objects side by side are pointed at; "the one on the right" in the request is
  read as a position among them.
scene: two_cups
turns:
  - point: [1, 2]
  - user: "hand me the one on the right"
    expect_call: "carry #cup"
    expect_grounded: 2
    expect_state: resolved
