name: "confirmation: yes executes the grounded call"
description: >
  With confirm on, a grounded call is held back: "Do you mean the red apple?" "Yes" executes.
scene: kitchen_table
config:
  confirm: true
turns:
  - point: [1]
  - user: "could you hand me that?"
    expect: "Do you mean the red apple?"
    expect_kind: confirmation
    expect_state: awaiting_confirmation
  - user: "yes please"
    expect_call: "carry #apple"
    expect_grounded: 1
    expect_state: resolved
