name: one candidate that is not the named object
description: >
  The user points at the banana but asks for the apple. The robot sees an apple elsewhere,
  so instead of "I cannot see the apple, but I see a banana" (story 57) it says so and asks
  to point at it. Pointing at the apple within the window fixes it.
scene: kitchen_table
turns:
  - point: [2]
  - user: "could you give me this apple?"
    expect: "I see an apple, but not where you point. Please point exactly to the apple."
    expect_state: awaiting_clarification
  - point: [1]
    after: 1.5
    expect_call: "carry #apple"
    expect_grounded: 1
    expect_state: resolved
