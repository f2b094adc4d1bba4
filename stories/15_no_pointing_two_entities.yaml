name: "no pointing gesture, two objects"
description: >
  p = no and two objects named: a two-argument call without `#`.
scene: kitchen_table
turns:
  - point: none
  - user: "put the apple in the bowl"
    expect_call: "insert apple, bowl"
    expect_grounded: none
    expect_state: resolved
