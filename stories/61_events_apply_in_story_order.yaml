name: turns that share one clock time apply in the story's order
description: >
  No turn has an `after:`, so all of them happen at t = 0 on the story's clock. The first
  request belongs to the gesture at the knife, the second to the later gesture at the apple:
  a gesture is applied when its turn comes, never before an earlier utterance.
scene: kitchen_table
turns:
  - point: [7]
  - user: "hand me that knife"
    expect_call: "carry #knife"
    expect_grounded: 7
    expect_state: resolved
  - point: [1]
    expect_kind: none
  - user: "could you hand me that?"
    expect_call: "carry #apple"
    expect_grounded: 1
    expect_state: resolved
