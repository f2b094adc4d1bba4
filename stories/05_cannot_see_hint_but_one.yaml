name: one candidate that is not the named object
description: >
  The user points at the banana but asks for the apple: "I cannot see the apple, but I see a
  banana. Please point exactly to the apple." Pointing at the apple within the window fixes it.
scene: kitchen_table
turns:
  - point: [2]
  - user: "could you give me this apple?"
    expect: "I cannot see the apple, but I see a banana. Please point exactly to the apple."
    expect_state: awaiting_clarification
  - point: [1]
    after: 1.5
    expect_call: "carry #apple"
    expect_grounded: 1
    expect_state: resolved
