name: a plural hint is not made plural again
description: >
  "bring me those cups" while pointing at two cups: the question says "multiple cups" and
  "Which cup", never "cupses"; the answer then picks one.
scene: two_cups
turns:
  - user: "bring me those cups"
    expect: "I see multiple cups. Which cup do you mean?"
    expect_state: awaiting_clarification
  - user: "the green one"
    expect_call: "carry #cup"
    expect_grounded: 2
    expect_state: resolved
