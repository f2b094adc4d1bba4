name: one pointed object, generic reference -> grounded call
description: >
  The user points at the apple alone and says "that": exactly one candidate fits, so the
  API call comes out at once with the apple's box (DESIGN §3, one candidate, no hint).
scene: kitchen_table
turns:
  - point: [1]
  - user: "could you hand me that?"
    expect_call: "carry #apple"
    expect_grounded: 1
    expect_state: resolved
