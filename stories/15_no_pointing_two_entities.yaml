name: "no pointing gesture, two objects"
description: >
  p = no and two objects named: a two-argument call without `#`. The robot sees one apple
  (grounded) and two bowls (not grounded: the call says only "bowl").
scene: kitchen_table
turns:
  - point: none
  - user: "put the apple in the bowl"
    expect_call: "insert apple, bowl"
    expect_grounded: 1
    expect_state: resolved
