name: two-entity call, the pointed object in the second slot
description: >
  "Could you pour the milk into that?" while pointing at the blue bowl: `pour milk, #bowl`.
scene: kitchen_table
turns:
  - point: [6]
  - user: "could you pour the milk into that?"
    expect_call: "pour milk, #bowl"
    expect_grounded: 6
    expect_state: resolved
