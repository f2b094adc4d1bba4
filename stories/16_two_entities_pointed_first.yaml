name: two-entity call, the pointed object in the first slot
description: >
  "Please put this in the bowl" while pointing at the apple, with one bowl on the table:
  `insert #apple, bowl` (the bowl is grounded too, as extra information on the result).
scene: fruit_bowl
turns:
  - point: [1]
  - user: "please put this in the bowl"
    expect_call: "insert #apple, bowl"
    expect_grounded: 1
    expect_state: resolved
