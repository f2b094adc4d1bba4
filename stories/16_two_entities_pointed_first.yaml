name: two-entity call, the pointed object in the first slot
description: >
  "Please put this in the bowl" while pointing at the apple: `insert #apple, bowl`.
scene: kitchen_table
turns:
  - point: [1]
  - user: "please put this in the bowl"
    expect_call: "insert #apple, bowl"
    expect_grounded: 1
    expect_state: resolved
