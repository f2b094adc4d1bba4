name: "no pointing gesture: a plain API call"
description: >
  p = no: the output is always an API call without `#`; the receiver finds the fridge itself.
scene: kitchen_table
turns:
  - point: none
  - user: "please open the fridge"
    expect_call: "open fridge"
    expect_grounded: none
    expect_state: resolved
