name: the hint names exactly one of several candidates
description: >
  Three objects are pointed at but the user names the banana: a hint that names exactly one
  candidate grounds the call without a question.
scene: kitchen_table
turns:
  - point: [1, 2, 8]
  - user: "please bring me the banana"
    expect_call: "carry #banana"
    expect_grounded: 2
    expect_state: resolved
